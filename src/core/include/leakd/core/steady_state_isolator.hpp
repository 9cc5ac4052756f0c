#pragma once
// Isolation by the steady-state equations of the leaking pipe, with a friction law that follows
// the flow (docs/accuracy.md §2, "Steady-state isolation"; docs/algorithm.md, "The position"):
//   Hin − Hout = K·[ z·F(Qin) + (Z − z)·F(Qout) ],   F(Q) = f(Q)·Q|Q|,   K = 1/(2gDA²)
// i.e. z·a = b with a = K·(F(Qin) − F(Qout)) and b = (Hin − Hout) − K·Z·F(Qout). Every steady
// sample after the leak has settled gives one such equation; which samples are steady is the
// SteadinessDetector's decision, block by block, so a block's sums wait here until it is
// decided. The samples are averaged over each steady segment (between transients) first, and z
// is the least-squares solution of the segment means, weighted by their lengths: a
// least-squares fit of the raw samples would be biased towards the pipe's middle by the flow
// noise in a (errors in variables: the bias is (Z − 2z)·var(a)/a²), whereas a segment's mean
// carries the noise of the mean only. So operating-point changes after the alarm are more
// segments. Its uncertainty combines the noise (batch means, Student's t), the friction law's
// level and the meters' learnt offset.
// With a slope prior (learning.level_trend: fit, or auto without temperatures), the level's drift
// after the alarm is fitted with z from the batch means instead (docs/algorithm.md, "The level's
// slope after the alarm", (A1)–(A4)): the water warms, the level moves, and z would follow it.
// Allocation-free.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "leakd/core/friction_law.hpp"

namespace leakd::core {

struct SteadyIsolatorParams {
    double length_m = 0.0;  ///< Z
    double k_s2_m5 = 0.0;   ///< K = 1/(2gDA²)
    double sample_period_s = 0.118;
    double batch_s = 60.0;  ///< batch length for the noise part of the uncertainty
};

/// The 97.5 % quantile of Student's t with `dof` degrees of freedom (1.96 as dof → ∞).
double student_t975(std::size_t dof);

class SteadyStateIsolator {
  public:
    explicit SteadyStateIsolator(const SteadyIsolatorParams& p);

    /// Starts a new estimate with the friction law frozen at the alarm, the learnt differential
    /// flow-meter offset (split evenly between the meters) and the standard uncertainties of
    /// the law's level (relative) and of the offset (m³/s).
    void start(const FrictionLaw& law, double flow_offset_m3s, double law_relative_std,
               double offset_std_m3s);
    void stop() { active_ = false; }
    /// The level's uncertainty grows while the pipe drifts after the alarm.
    void set_law_uncertainty(double law_relative_std) { law_std_ = law_relative_std; }
    /// So does the offset's (m³/s).
    void set_offset_uncertainty(double offset_std_m3s) { offset_std_ = offset_std_m3s; }
    /// The degrees of freedom behind the level's and the offset's variances (estimated from
    /// few batches, their 95 % quantile is Student's t, not 1.96).
    void set_uncertainty_dof(double level_dof, double offset_dof) {
        level_dof_ = level_dof;
        offset_dof_ = offset_dof;
    }
    /// Standard uncertainty of the mean head difference from the heads' resolution (m).
    void set_head_bias(double std_m) { head_bias_ = std_m; }
    /// The law's level moved by this factor since the alarm (its learnt slope).
    void set_level_factor(double factor) { level_factor_ = factor > 0.0 ? factor : 1.0; }
    /// Fit the level's slope jointly with the position (docs/algorithm.md, "The level's slope
    /// after the alarm"): the level is that of the law at `t0_s` (its data's time) and moves by
    /// the relative slope β per second, known before the leak as N(beta, beta_var). Every steady
    /// batch after the leak then adds one equation y = z·a + β·τ·h (τ = t − t0_s).
    /// `beta_var_wide` (≥ beta_var) is the variance of the slopes the leak-free data cannot
    /// tell from none: the interval also covers the position fitted with it (A5).
    void set_slope_prior(double t0_s, double beta, double beta_var, double beta_var_wide = 0.0) {
        fit_slope_ = std::isfinite(beta) && std::isfinite(beta_var) && beta_var >= 0.0;
        t0_ = t0_s;
        beta0_ = fit_slope_ ? beta : 0.0;
        beta_var_ = fit_slope_ ? beta_var : 0.0;
        beta_var_wide_ = fit_slope_ && !std::isnan(beta_var_wide) ? beta_var_wide : 0.0;
    }
    /// δ's slope b in the flow, learnt across operating points (a span error of the meters),
    /// and the flow Q̄ (m³/s) δ was frozen at. As δ is split evenly, so is b: each meter is
    /// taken to misread a change of its own flow since the alarm by b/2 of it
    /// (docs/algorithm.md, "The meters' offset and the flow"). b = 0 (the default): δ alone.
    void set_offset_slope(double slope, double flow_m3s) {
        span_ = std::isfinite(slope) && std::isfinite(flow_m3s) ? slope : 0.0;
        span_flow_ = span_ != 0.0 ? flow_m3s : 0.0;
    }
    /// The widest half-width reported: the whole pipe seen from the position z.
    [[nodiscard]] double whole_pipe_from(double z) const {
        return std::max({std::abs(z), std::abs(p_.length_m - z), p_.length_m});
    }
    /// The water's viscosity moved (temperature inputs): D/(A·ν) for the law.
    void set_reynolds_per_flow(double rpf) { law_.reynolds_per_flow = rpf; }

    /// One filtered sample of SteadinessDetector block `block`, taken at t_s.
    void add(double q_in, double q_out, double h_in, double h_out, std::uint64_t block, double t_s);
    /// The detector's decision on `block`: its sums join the current segment when steady and
    /// close it when not.
    void decide(std::uint64_t block, bool steady);
    /// A fault: the open blocks are dropped and the segment is closed.
    void interrupt();

    [[nodiscard]] bool active() const { return active_; }
    [[nodiscard]] std::size_t samples() const { return used_; }
    /// The least-squares position (NaN before the first steady block).
    [[nodiscard]] double position() const;
    /// 95 % half-width: noise, the law's level and the offset, combined. Before two batches it
    /// is the whole pipe seen from position() (never an interval narrower than the data allow).
    [[nodiscard]] double ci95() const;
    /// Mean of (Qin − Qout) corrected by the offset over the current steady segment; NaN
    /// before its first sample.
    [[nodiscard]] double leak_flow() const;
    /// Samples in the current steady segment.
    [[nodiscard]] std::size_t segment_samples() const { return seg_.n; }
    [[nodiscard]] std::size_t batches() const { return batches_; }
    /// The level's relative slope in use (1/s): fitted with the prior when set, else 0.
    [[nodiscard]] double slope() const { return fit().beta; }

  private:
    struct Block {
        std::uint64_t id = std::numeric_limits<std::uint64_t>::max();
        double a = 0.0, h = 0.0, f = 0.0, leak = 0.0, g = 0.0;
        std::size_t n = 0;
    };
    /// Σ n_b·x̄_b·ȳ_b over the batches of the slope's fit (x, y ∈ a, g = τ·h, y = h − Z·f).
    struct FitSums {
        double aa = 0.0, ag = 0.0, gg = 0.0, ay = 0.0, gy = 0.0, yy = 0.0;
        std::size_t batches = 0;
    };
    struct Fit {
        double z = std::numeric_limits<double>::quiet_NaN();
        double beta = 0.0;
        double z_var = std::numeric_limits<double>::infinity();  ///< noise and slope (m²)
        std::size_t dof = 0;
    };
    struct Sums {
        double aa = 0.0, ah = 0.0, af = 0.0;
    };

    SteadyIsolatorParams p_;
    FrictionLaw law_;
    double offset_ = 0.0;
    double law_std_ = 0.0;
    double level_factor_ = 1.0;
    double head_bias_ = 0.0;
    double offset_std_ = 0.0;
    double span_ = 0.0, span_flow_ = 0.0;  ///< δ's slope b and the flow Q̄ it is frozen at
    double level_dof_ = std::numeric_limits<double>::infinity();
    bool fit_slope_ = false;
    double t0_ = 0.0, beta0_ = 0.0, beta_var_ = 0.0, beta_var_wide_ = 0.0;
    FitSums fit_;
    /// The batch means behind fit_ (the first rows_.size() of them), for the residuals'
    /// correlation from batch to batch.
    struct Row {
        double a = 0.0, g = 0.0, y = 0.0, n = 0.0;
    };
    std::array<Row, 256> rows_{};
    std::size_t n_rows_ = 0;
    double inflation_ = 1.0;       ///< the fit's variance over that of independent batches (A4)
    double inflation_wide_ = 1.0;  ///< the same for the wide prior's fit (A5)
    void update_inflation();
    [[nodiscard]] double inflation_for(double beta_var) const;
    [[nodiscard]] bool wide() const { return fit_slope_ && beta_var_wide_ > beta_var_; }
    double offset_dof_ = std::numeric_limits<double>::infinity();
    bool active_ = false;
    std::size_t batch_samples_;
    std::array<Block, 4> pending_{};  ///< blocks not decided yet, by id % 4
    Block seg_;                       ///< the current steady segment's sums
    Sums closed_;  ///< over the closed segments, each term n·ā·x̄ = (Σa)(Σx)/n
    std::size_t used_ = 0;
    double leak_total_ = 0.0;  ///< Σ(Qin − Qout) over every steady sample
    // The current batch and the statistics of the batch positions (Welford).
    double b_a_ = 0.0, b_h_ = 0.0, b_f_ = 0.0, b_g_ = 0.0;
    std::size_t b_n_ = 0;
    std::size_t batches_ = 0;
    double batch_mean_ = 0.0, batch_m2_ = 0.0;

    void commit(const Block& b);
    void close_segment();
    /// The totals with the current segment included.
    [[nodiscard]] Sums sums() const;
    /// The joint least-squares position and slope, with the slope's prior.
    [[nodiscard]] Fit fit() const { return fit(beta_var_, inflation_); }
    [[nodiscard]] Fit fit(double beta_var, double inflation) const;
    static void add_fit_batch(FitSums& s, double a, double g, double y, std::size_t n);
};

}  // namespace leakd::core
