#pragma once
// Isolation by the steady-state equations of the leaking pipe, with a friction law that follows
// the flow (docs/algorithm.md, "Steady-state isolation"):
//   Hin − Hout = K·[ z·F(Qin) + (Z − z)·F(Qout) ],   F(Q) = f(Q)·Q|Q|,   K = 1/(2gDA²)
// i.e. z·a = b with a = K·(F(Qin) − F(Qout)) and b = (Hin − Hout) − K·Z·F(Qout). Every steady
// sample after the leak has settled gives one such equation. The samples are averaged over each
// steady segment (between transients) first, and z is the least-squares solution of the segment
// means, weighted by their lengths: a least-squares fit of the raw samples would be biased
// towards the pipe's middle by the flow noise in a (errors in variables: the bias is
// (Z − 2z)·var(a)/a², −0.4 m at 75 m for a 1 % leak with three times the prototype's noise),
// whereas a segment's mean carries the noise of the mean only. So operating-point changes after
// the alarm are more segments. Its uncertainty comes from batch ratios (noise) and from the
// friction law's uncertainty.
// Allocation-free.

#include <cmath>
#include <cstddef>
#include <limits>

#include "leakd/core/friction_law.hpp"

namespace leakd::core {

struct SteadyIsolatorParams {
    double length_m = 0.0;  ///< Z
    double k_s2_m5 = 0.0;   ///< K = 1/(2gDA²)
    double sample_period_s = 0.118;
    double max_head_rate_ms = 0.02;  ///< a faster change of a filtered head is a transient
    double holdoff_s = 15.0;         ///< samples this long after a transient are skipped
    double batch_s = 10.0;           ///< batch length for the noise part of the uncertainty
};

class SteadyStateIsolator {
  public:
    explicit SteadyStateIsolator(const SteadyIsolatorParams& p);

    /// Starts a new estimate with the friction law frozen at the alarm, the learnt differential
    /// flow-meter offset (split evenly between the meters) and the relative uncertainty of the
    /// law's level.
    void start(const FrictionLaw& law, double flow_offset_m3s, double law_relative_std);
    void stop() { active_ = false; }

    /// One filtered sample. Transients (fast head changes) and the hold-off after them are
    /// left out.
    void add(double q_in, double q_out, double h_in, double h_out);

    [[nodiscard]] bool active() const { return active_; }
    [[nodiscard]] std::size_t samples() const { return used_; }
    /// The least-squares position (NaN before the first steady sample).
    [[nodiscard]] double position() const;
    /// 95 % half-width: batch-means noise and the law's level uncertainty, combined.
    [[nodiscard]] double ci95() const;
    /// Mean of (Qin − Qout) corrected by the offset over the current steady segment; NaN
    /// before its first sample.
    [[nodiscard]] double leak_flow() const;
    /// Samples in the current steady segment.
    [[nodiscard]] std::size_t segment_samples() const { return seg_n_; }

  private:
    SteadyIsolatorParams p_;
    FrictionLaw law_;
    double offset_ = 0.0;
    double law_std_ = 0.0;
    bool active_ = false;
    std::size_t holdoff_samples_, batch_samples_;
    std::size_t holdoff_left_ = 0;
    bool have_prev_ = false;
    double prev_h_in_ = 0.0, prev_h_out_ = 0.0;
    /// Closes the current segment into the totals.
    void close_segment();
    struct Sums {
        double aa = 0.0, ah = 0.0, af = 0.0;
    };
    /// The totals with the current segment included.
    [[nodiscard]] Sums sums() const;

    // Over the closed segments, each term n·ā·x̄ = (Σa)(Σx)/n: S_aa (x = a), S_ah (x = ΔH),
    // S_af (x = K·F_out), a at a law scale of 1.
    Sums closed_;
    std::size_t used_ = 0;
    // The current batch and the statistics of the batch positions (Welford).
    double b_a_ = 0.0, b_h_ = 0.0, b_f_ = 0.0;
    std::size_t b_n_ = 0;
    std::size_t batches_ = 0;
    double batch_mean_ = 0.0, batch_m2_ = 0.0;
    // The current steady segment: Σa, ΔH, K·F_out and the leak flow.
    double seg_a_ = 0.0, seg_h_ = 0.0, seg_f_ = 0.0;
    double seg_sum_ = 0.0;
    std::size_t seg_n_ = 0;
};

}  // namespace leakd::core
