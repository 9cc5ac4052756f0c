#pragma once
// What the engine learns while MONITORING a leak-free pipe, as commercial systems do, and
// freezes at the alarm together with the friction (docs/algorithm.md, "Learning"):
//   - the differential offset between the two flow meters, δ = E[Qin − Qout], and how it moves
//     with the flow, δ(Q) = δ̄ + b·(Q − Q̄) (docs/algorithm.md, "The meters' offset and the flow");
//   - the friction at the operating point, f̄ = E[f̂], and the flow there, Q̄, which anchor a
//     friction law f(Q) that follows the flow after the alarm;
//   - the level and spread of Φ, for a threshold that follows tuning guideline 1 on line.
// The statistics are exponentially weighted with a time constant, and fed through a delay line,
// so that at the alarm they describe the pipe as it was `delay` before it: a leak is detected
// some time after it starts, and the data of that time must not be learnt as leak-free.
// Allocation-free after construction.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "leakd/core/cross_correlation_detector.hpp"
#include "leakd/core/drifting_level_filter.hpp"
#include "leakd/core/friction_law.hpp"
#include "leakd/core/steadiness_detector.hpp"

namespace leakd::core {

struct LearnerParams {
    double time_constant_s = 120.0;  ///< of the exponentially weighted statistics
    double delay_s = 60.0;           ///< data reaches the statistics this much later
    double sample_period_s = 0.118;
    double min_s = 60.0;  ///< the statistics are valid after this much data
    // The friction law fitted to the leak-free data: its shape (Swamee–Jain through the
    // recent operating point, or Re^−n), and its level, the exponentially weighted mean of
    // f̂(k)/shape(Q(k)) — each sample normalised by the shape at its own flow, so that data
    // from several operating points agree instead of blending.
    FrictionLaw::Kind law = FrictionLaw::Kind::constant;
    double diameter_m = 0.0;
    double reynolds_per_flow = 0.0;       ///< D/(A·ν)
    double exponent = 0.2;                ///< power law's n
    double shape_time_constant_s = 60.0;  ///< data behind the shape, chosen once
    /// The law is learnt from the steady-state equation the isolation solves,
    /// Hin − Hout = K·Z·f(Q)·Q|Q| with K = 1/(2gDA²), on steady samples only (the
    /// SteadinessDetector's blocks), so that the learnt law and the isolation agree to the last
    /// digit. 0 for K: learn f̂ instead.
    double k_s2_m5 = 0.0;
    double length_m = 0.0;
    /// The level's measurements: batches of this much steady time (DriftingLevelFilter).
    double level_batch_s = 60.0;
    /// The level may drift along a slope (DriftingLevelFilter's trend models).
    bool level_trend = true;
    /// The prior standard deviation of b = dδ/dQ, the change of the meters' difference per
    /// change of the flow: two meters' span errors make b their difference. 0: δ is one number.
    double offset_flow_slope_max = 0.0;
    /// The balance guard (docs/algorithm.md, "A step in the balance"): a steady sample whose
    /// balance, averaged over guard_window_s, is off the learnt line by more than
    /// guard_sigmas of that average's learnt leak-free spread is not learnt, nor is anything
    /// after it until the balance is back, for at most guard_hold_s. 0 sigmas: no guard.
    double guard_sigmas = 0.0;
    double guard_window_s = 10.0;
    double guard_hold_s = 600.0;
    /// The alarm needs the balance at or above its leak-free mean (EngineConfig::
    /// learning_balance_confirms_alarm): Φ's statistics are then those of the samples an alarm
    /// could come from, the guard's window not below its mean (docs/algorithm.md, "The balance
    /// confirms the alarm").
    bool balance_confirms_alarm = false;
    /// The law's exponent beyond its shape, learnt from the level's batches either side of
    /// operating-point changes, is used once it is this many of its standard errors from the
    /// shape's (docs/algorithm.md, "The law's exponent"). 0: the shape's exponent is kept.
    double exponent_resolved_sigmas = 0.0;
    /// The standard uncertainty of the law's exponent where the data say nothing of it (one
    /// operating point): the interval counts it (docs/algorithm.md, "The exponent's
    /// uncertainty").
    double exponent_prior_std = 0.0;
};

/// One sample as the learner sees it.
struct LearnerInput {
    double q_in = 0.0, q_out = 0.0;  ///< filtered flows
    double h_in = 0.0, h_out = 0.0;  ///< filtered heads
    double friction = 0.0;           ///< f̂(k)
    double phi = 0.0;                ///< Φ(k)
    double t_s = 0.0;
    std::uint64_t block = 0;         ///< its SteadinessDetector block
    double reynolds_per_flow = 0.0;  ///< D/(A·ν) at its temperature; 0: the configured ν
    /// Φ's moments when it was computed (CrossCorrelationDetector::moments()) and the meter
    /// offset then taken off the residuals: at the end of the delay line Φ is corrected to the
    /// offset learnt by then, so that its statistics describe the leak-free pipe with the
    /// offset the live Φ will have (without them, Φ is learnt as it is).
    bool has_moments = false;
    CrossCorrelationDetector::Moments moments{};
    double offset_applied = 0.0;
    /// False while (15)'s memory holds residuals from before and after the offset was first
    /// taken off them: the correction assumes one offset over the memory.
    bool phi_usable = true;
};

/// Exponentially weighted mean and variance (West's update).
class EwStat {
  public:
    void add(double x, double w) {
        if (n_ == 0) {
            mean_ = x;
            var_ = 0.0;
        } else {
            const double d = x - mean_;
            mean_ += w * d;
            var_ = (1.0 - w) * (var_ + w * d * d);
        }
        ++n_;
    }
    void clear() { n_ = 0, mean_ = var_ = 0.0; }
    [[nodiscard]] double mean() const { return mean_; }
    [[nodiscard]] double stddev() const { return std::sqrt(std::max(var_, 0.0)); }
    [[nodiscard]] std::size_t count() const { return n_; }

  private:
    std::size_t n_ = 0;
    double mean_ = 0.0, var_ = 0.0;
};

/// The learnt values, as frozen at the alarm.
struct LearntState {
    bool valid = false;             ///< enough leak-free data (LearnerParams::min_s) has been seen
    bool offset_valid = false;      ///< δ has min_s of steady data behind it
    bool phi_valid = false;         ///< Φ's statistics have min_s of data (the law may not yet)
    double flow_offset = 0.0;       ///< δ = E[Qin − Qout], m³/s
    double friction = 0.0;          ///< f̄
    double friction_std = 0.0;      ///< spread of f̂ (not of its mean)
    double flow = 0.0;              ///< Q̄ = E[(Qin + Qout)/2], recent (shape time constant)
    FrictionLaw law;                ///< f(Q) fitted to the leak-free data
    double law_relative_std = 0.0;  ///< standard uncertainty of its level, relative
    double level = 0.0;             ///< the law's level (its scale, or f for a constant law)
    double level_variance = 0.0;    ///< of the law's level (DriftingLevelFilter), absolute
    /// The level's prediction after its data (its slope, and its variance's growth: the
    /// forecast's c0 is level_variance).
    LevelForecast level_forecast{};
    double level_time_s = 0.0;    ///< ... the time of its last data
    double exponent_shift = 0.0;  ///< the law's exponent in use beyond its shape's
    /// The data's exponent beyond the shape's and its standard error, used or not (NaN
    /// without an operating-point change; docs/algorithm.md, "The law's exponent").
    double exponent_learnt = std::numeric_limits<double>::quiet_NaN();
    double exponent_learnt_std = std::numeric_limits<double>::quiet_NaN();
    /// The standard uncertainty of the law's exponent in use, and the Reynolds number of the
    /// level's last batch, about which an error of it turns the law (where it leaves the
    /// level unchanged).
    double exponent_std = 0.0;
    double exponent_pivot_re = 1.0;
    double level_memory_batches = 0.0;  ///< the likeliest model's memory (0: all the data)
    double level_trend_weight = 0.0;    ///< the trend models' weight, 0–1
    double flow_offset_std = 0.0;       ///< standard uncertainty of δ at flow_offset_time_s...
    double flow_offset_drift = 0.0;     ///< ... and its variance's growth per second after it
    double flow_offset_time_s = 0.0;
    /// δ(Q) = flow_offset + flow_offset_slope·(Q − flow_offset_flow), b's variance
    /// flow_offset_slope_var (its prior's where the steady data span one flow).
    double flow_offset_slope = 0.0;
    double flow_offset_slope_var = 0.0;
    double flow_offset_flow = 0.0;
    [[nodiscard]] double offset_at(double q) const {
        return flow_offset + flow_offset_slope * (q - flow_offset_flow);
    }
    /// δ's standard uncertainty at flow q: the mean's and b's over the distance from Q̄ (a
    /// line's prediction).
    [[nodiscard]] double offset_std_at(double q) const {
        const double dq = q - flow_offset_flow;
        return std::sqrt(flow_offset_std * flow_offset_std + flow_offset_slope_var * dq * dq);
    }
    /// Degrees of freedom of the level's and the offset's variances: the independent batch
    /// changes they were estimated from, so that their 95 % quantile is Student's t
    /// (docs/algorithm.md, "The position").
    double level_dof = 1.0;
    double offset_dof = 1.0;
    double head_drop = 0.0;  ///< E[Hin − Hout]
    double phi_mean = 0.0;
    double phi_std = 0.0;
    double seconds = 0.0;      ///< leak-free time behind the statistics
    double phi_seconds = 0.0;  ///< leak-free time behind Φ's statistics
    /// The balance guard holds the learning: the balance has moved off the learnt line by more
    /// than the leak-free data explain (LearnerParams::guard_sigmas).
    bool guarded = false;
};

class LeakFreeLearner {
  public:
    explicit LeakFreeLearner(const LearnerParams& p);

    /// Feeds a leak-free (MONITORING) sample; it reaches the statistics after the delay, when
    /// `steadiness` has decided its block (the delay is longer than two blocks).
    void add(const LearnerInput& in, const SteadinessDetector& steadiness);
    /// Forgets the delay line only (a fault or a transient the data must not bridge).
    void flush_delay();
    /// Forgets everything (rearm).
    void clear();

    /// Whether δ has min_s of steady data behind it (state().offset_valid, without the rest).
    [[nodiscard]] bool offset_valid() const;

    /// The statistics now (they lag the data by the delay).
    [[nodiscard]] LearntState state() const;
    /// The balance guard's window now, signed, in its leak-free spreads off their mean (a
    /// loss positive); NaN while the guard is not engaged (docs/algorithm.md, "The balance
    /// confirms the alarm").
    [[nodiscard]] double balance_sigmas() const { return guard_z_; }
    /// With balance_confirms_alarm: the balance now contradicts a leak (below its leak-free
    /// mean), so Φ raises no alarm and is not learnt.
    [[nodiscard]] bool balance_contradicts_a_leak() const { return contradicts(guard_z_); }

  private:
    LearnerParams p_;
    double weight_;
    std::size_t delay_samples_;
    std::vector<LearnerInput> line_;
    /// The balance guard's mark on each sample of the delay line: its window's value, and
    /// whether it is held back from the statistics.
    struct GuardMark {
        double window = 0.0;
        bool window_valid = false, held = false;
        bool contradicts = false;  ///< balance_contradicts_a_leak() at the live sample
    };
    std::vector<GuardMark> guard_line_;
    std::size_t head_ = 0, filled_ = 0;
    [[nodiscard]] FrictionLaw shape() const;
    /// b = dδ/dQ and its variance, from the steady samples' spread of Q (offset_flow_) and its
    /// covariance with Qin − Qout, over the batches behind them.
    struct OffsetSlope {
        double b = 0.0, var = 0.0;
    };
    [[nodiscard]] OffsetSlope offset_slope(double offset_std) const;
    [[nodiscard]] double offset_std_now() const;
    /// δ as state() gives it at flow q, and whether it is known there about as well as at the
    /// learnt flows.
    struct OffsetAtFlow {
        double value = 0.0;
        bool known = true;
        double slope_var = 0.0;  ///< b's part of δ's variance at q: var(b)·(q − Q̄)²
    };
    [[nodiscard]] OffsetAtFlow offset_at_flow(double q) const;
    /// The balance guard's look at a live sample: its mark in guard_line_.
    void watch(const LearnerInput& in);

    EwStat offset_, friction_, flow_, drop_, phi_;
    EwStat offset_flow_;       ///< Q of the steady samples behind δ, same weights
    double offset_cov_ = 0.0;  ///< their exponentially weighted covariance with Qin − Qout
    EwStat recent_friction_, recent_flow_;  ///< short window: the shape's operating point
    DriftingLevelFilter level_;             ///< f/shape(Re), drifting
    /// level_'s batches with the learnt exponent taken off, refitted as each batch closes.
    DriftingLevelFilter level_shifted_;
    double exponent_shift_ = 0.0, exponent_shift_var_ = 0.0, exponent_re_ = 1.0;
    double exponent_dx2_ = 0.0;
    /// The data's Δn and its variance, used or not (NaN without an operating-point change).
    double exponent_learnt_ = std::numeric_limits<double>::quiet_NaN();
    double exponent_learnt_var_ =
        std::numeric_limits<double>::quiet_NaN();  ///< mean square of the batches' ln Re − the last
                                                   ///< one's
    std::size_t shifted_batches_ = 0;
    /// After a level batch closed: the exponent from the batches, and level_shifted_.
    void learn_exponent();
    void forget_exponent();  ///< the shape's exponent, none learnt
    [[nodiscard]] double exponent_std() const;
    [[nodiscard]] const DriftingLevelFilter& level_in_use() const {
        return exponent_shift_ != 0.0 ? level_shifted_ : level_;
    }
    void learn(const LearnerInput& in, const SteadinessDetector& steadiness);
    DriftingLevelFilter offset_drift_;  ///< Qin − Qout, drifting
    EwStat level_mean_;                 ///< f/shape(Re) of every steady sample
    double recent_weight_;
    FrictionLaw shape_;  ///< absolute shape, fixed once chosen
    std::size_t shape_after_;
    bool shape_chosen_ = false;
    std::size_t steady_samples_ = 0;
    std::size_t learnt_ = 0;
    // The balance guard: the windowed residual of Qin − Qout from δ's line, its leak-free
    // spread, and whether (and since when) it holds the learning.
    double guard_weight_;
    double guard_mean_ = 0.0;
    std::size_t guard_n_ = 0;
    EwStat guard_spread_;
    bool guard_on_ = false, guard_disarmed_ = false;
    double guard_z_ = std::numeric_limits<double>::quiet_NaN();  ///< balance_sigmas()
    [[nodiscard]] bool contradicts(double z) const { return p_.balance_confirms_alarm && z < 0.0; }
    double guard_since_s_ = 0.0;
    /// Live samples since the balance's window was last within the guard's release level
    /// (guard_sigmas/2 spreads): where a step that crosses the guard later began.
    std::size_t guard_since_calm_ = 0;
};

}  // namespace leakd::core
