#pragma once
// The flow observer (12)–(13): an open-loop copy of the leak-free MOC model (5)–(7), driven by
// the measured heads at both ends, for any number of reaches N >= 2. O(N) per step. With M
// sub-steps per sample (DerivedPipe::substeps, docs/algorithm.md "The grid"), prepare() takes
// the first M − 1 with the end heads interpolated linearly from the previous sample's, and
// step() the last: O(N·M) per sample. With M = 1 prepare() does nothing.

#include <span>
#include <vector>

#include "leakd/core/friction_law.hpp"
#include "leakd/core/pipe_parameters.hpp"

namespace leakd::core {

/// Regressors of (21)–(22): the boundary flows are linear in f, Q = α − f·β.
struct FrictionRegressors {
    double alpha_in = 0.0;
    double beta_in = 0.0;
    double alpha_out = 0.0;
    double beta_out = 0.0;
};

class MocObserver {
  public:
    explicit MocObserver(const DerivedPipe& pipe);

    /// Sets the state to the Darcy–Weisbach steady state for the given end heads: the same flow
    /// at every node, heads linear (docs/algorithm.md (12)–(13)); with a flow-dependent law, by
    /// fixed-point iteration. Both interleaved sub-grids alike (docs/algorithm.md (5)–(7)).
    void initialise_steady(double h_in, double h_out, const FrictionLaw& law);

    /// Steady flow through the whole pipe for the given head drop (Darcy–Weisbach, any law).
    [[nodiscard]] double steady_flow(double h_in, double h_out, const FrictionLaw& law) const;

    /// (21)–(22) evaluated on the current state (time k−1) and the new end heads (time k),
    /// before step() moves the state on.
    [[nodiscard]] FrictionRegressors regressors(double h_in, double h_out) const;

    /// One time step (12): new state from the previous one, with the heads of the new sample
    /// as boundary conditions (7). The friction of each characteristic is evaluated at the flow
    /// of the node it starts from, so a flow-dependent law acts per reach.
    void step(double h_in, double h_out, const FrictionLaw& law);

    /// Same, with one friction factor for the whole pipe (the paper's scheme); faster.
    void step(double h_in, double h_out, double friction);

    /// The first M − 1 sub-steps towards the new end heads (before regressors() and step()).
    void prepare(double h_in, double h_out, const FrictionLaw& law);
    void prepare(double h_in, double h_out, double friction);
    [[nodiscard]] int substeps() const { return m_; }

    /// With M > 1 and one friction factor being estimated: the sample's M sub-steps run twice,
    /// with f and with f·(1 + 1e-3), from the same state; the boundary flows' dependence on f
    /// over the whole sample gives (21)–(22)'s regressors (Q = α − f·β, the sample's, not the
    /// last sub-step's alone: with the last sub-step's the adaptive loop of (26)–(28) rings and
    /// diverges once M·N grows). finish_sample() then sets the state to the one of the
    /// estimated f, interpolated between the two runs (each sub-step is linear in f). With M = 1
    /// they are regressors() and step() (docs/algorithm.md, "The grid").
    [[nodiscard]] FrictionRegressors prepare_sample(double h_in, double h_out, double friction);
    void finish_sample(double h_in, double h_out, double friction);

    [[nodiscard]] double q_in() const { return q_.front(); }
    [[nodiscard]] double q_out() const { return q_.back(); }
    [[nodiscard]] std::span<const double> flows() const { return q_; }
    [[nodiscard]] std::span<const double> heads() const { return h_; }
    [[nodiscard]] int reaches() const { return n_; }
    [[nodiscard]] const DerivedPipe& pipe() const { return pipe_; }

    /// Overwrites the state (tests, and the state-space cross-check of (35)).
    void set_state(std::span<const double> flows, std::span<const double> heads);

  private:
    template <class FrictionAt>
    void advance(double h_in, double h_out, const FrictionAt& friction_at);
    template <class FrictionAt>
    void advance_substeps(double h_in, double h_out, const FrictionAt& friction_at);

    DerivedPipe pipe_;
    int n_;
    int m_;
    std::vector<double> q_, h_;            // time k
    std::vector<double> q_next_, h_next_;  // scratch for time k+1, sized at construction
    std::vector<double> q_base_, h_base_;  // prepare_sample(): the state at k−1, then run A
    double f_a_ = 0.0, f_b_ = 0.0;         // the two runs' friction factors
};

}  // namespace leakd::core
