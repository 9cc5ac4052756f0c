#pragma once
// Isolation by the steady-state equations of the leaking pipe, with a friction law that follows
// the flow (docs/algorithm.md, "Steady-state isolation"):
//   Hin − Hout = K·[ z·F(Qin) + (Z − z)·F(Qout) ],   F(Q) = f(Q)·Q|Q|,   K = 1/(2gDA²)
// i.e. z·a = b with a = K·(F(Qin) − F(Qout)) and b = (Hin − Hout) − K·Z·F(Qout). Every steady
// sample after the leak has settled gives one such equation; z is their least-squares solution,
// so operating-point changes after the alarm are handled sample by sample. Its uncertainty comes
// from batch means of the same sums (noise) and from the friction law's uncertainty.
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
    // Sums over all steady samples: S_aa = Σa², S_ah = Σa·ΔH, S_af = Σa·F_out·K (a at s = 1).
    double s_aa_ = 0.0, s_ah_ = 0.0, s_af_ = 0.0;
    std::size_t used_ = 0;
    // The current batch and the statistics of the batch positions (Welford).
    double b_aa_ = 0.0, b_ah_ = 0.0, b_af_ = 0.0;
    std::size_t b_n_ = 0;
    std::size_t batches_ = 0;
    double batch_mean_ = 0.0, batch_m2_ = 0.0;
    // The current steady segment's leak flow.
    double seg_sum_ = 0.0;
    std::size_t seg_n_ = 0;
};

}  // namespace leakd::core
