#include "leakd/core/leak_free_learner.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace leakd::core {
namespace {

/// A drifting filter's R comes from the changes of its batch values two batches apart once
/// there are two such changes, from their spread (batches − 1 degrees of freedom) before. The
/// changes overlap (y_b − y_{b−2} and y_{b+2} − y_b share y_b: correlation −1/2), so k of
/// them carry about 2k/3 degrees of freedom (the variance of their mean square is 3/2 times
/// that of k independent ones).
double variance_dof(std::size_t batches) {
    const auto b = static_cast<double>(batches);
    return std::max(1.0, batches > 3 ? 2.0 * (b - 2.0) / 3.0 : b - 1.0);
}

}  // namespace

LeakFreeLearner::LeakFreeLearner(const LearnerParams& p)
    : p_(p),
      weight_(1.0 - std::exp(-p.sample_period_s / std::max(p.time_constant_s, p.sample_period_s))),
      delay_samples_(static_cast<std::size_t>(std::ceil(p.delay_s / p.sample_period_s))),
      line_(delay_samples_ + 1),
      guard_line_(delay_samples_ + 1),
      level_({p.level_batch_s, p.time_constant_s, p.level_trend}, p.sample_period_s),
      level_shifted_({p.level_batch_s, p.time_constant_s, p.level_trend}, p.sample_period_s),
      offset_drift_({p.level_batch_s, p.time_constant_s}, p.sample_period_s),
      recent_weight_(1.0 - std::exp(-p.sample_period_s /
                                    std::max(p.shape_time_constant_s, p.sample_period_s))),
      shape_(FrictionLaw::constant_f(1.0)),
      shape_after_(std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil(p.shape_time_constant_s / p.sample_period_s)))),
      guard_weight_(1.0 -
                    std::exp(-p.sample_period_s / std::max(p.guard_window_s, p.sample_period_s))) {}

FrictionLaw LeakFreeLearner::shape() const {
    // An absolute shape (Swamee–Jain with the roughness through the recent operating point, or
    // Re^−n), fixed once chosen, so that normalised samples of any operating point agree.
    if (p_.law == FrictionLaw::Kind::constant || recent_flow_.count() == 0)
        return FrictionLaw::constant_f(1.0);
    FrictionLaw law = FrictionLaw::anchored(p_.law, recent_friction_.mean(), recent_flow_.mean(),
                                            p_.diameter_m, p_.reynolds_per_flow, p_.exponent);
    law.scale = 1.0;
    if (law.kind == FrictionLaw::Kind::power) law.c = 1.0;
    return law;
}

void LeakFreeLearner::add(const LearnerInput& in, const SteadinessDetector& steadiness) {
    learn(in, steadiness);
    if (level_.batches() != shifted_batches_) learn_exponent();
}

void LeakFreeLearner::forget_exponent() {
    exponent_shift_ = exponent_shift_var_ = exponent_dx2_ = 0.0;
    exponent_learnt_ = exponent_learnt_var_ = std::numeric_limits<double>::quiet_NaN();
}

double LeakFreeLearner::exponent_std() const {
    // Used, the data's exponent has its own (shrunk) variance. Kept, the shape may still be
    // off by what the data showed, up to exponent_resolved_sigmas of their standard errors:
    // the root mean square of the data's Δn about the shape, at most the prior's. Without an
    // operating-point change nothing tells the exponent: the prior's (docs/algorithm.md, "The
    // exponent's uncertainty").
    const double prior = p_.exponent_prior_std;
    if (exponent_shift_ != 0.0) return std::sqrt(exponent_shift_var_);
    if (std::isfinite(exponent_learnt_) && std::isfinite(exponent_learnt_var_))
        return std::min(prior,
                        std::sqrt(exponent_learnt_ * exponent_learnt_ + exponent_learnt_var_));
    return prior;
}

void LeakFreeLearner::learn_exponent() {
    shifted_batches_ = level_.batches();
    forget_exponent();
    const std::size_t n = level_.history();
    if (!(p_.exponent_resolved_sigmas > 0.0) || n < 4) return;
    // ln y = ln L − Δn·(x − x_ref), x = ln Re, from the changes between consecutive batches
    // (a slow drift of the level barely enters them). Only the operating-point changes say
    // anything of Δn: elsewhere x moves by the flow meters' noise alone, which enters y too, as
    // −(2 − n)·e (y ∝ 1/Q²): regressed on it, y would give an exponent of that noise's, not of
    // the friction. A change counts when |Δx| is beyond 5 robust spreads of the changes (their
    // median absolute value / 0.6745).
    std::array<double, DriftingLevelFilter::history_size> abs_dx{};
    std::size_t pairs = 0;
    for (std::size_t i = 1; i < n; ++i)
        abs_dx[pairs++] = std::abs(level_.batch(i).covariate - level_.batch(i - 1).covariate);
    auto* mid = abs_dx.begin() + static_cast<std::ptrdiff_t>(pairs / 2);
    std::nth_element(abs_dx.begin(), mid, abs_dx.begin() + static_cast<std::ptrdiff_t>(pairs));
    const double step = 5.0 * *mid / 0.6745;
    // The level's drift over each change, β·Δt, would pass for the exponent at a step (a
    // warming pipe's level falls between the batches either side of it): Δy = −Δn·Δx + β·Δt,
    // β from all the changes, Δn from the steps alone (Δx of the others taken as 0).
    double sxx = 0.0, sxt = 0.0, stt = 0.0, sxy = 0.0, sty = 0.0, syy = 0.0;
    std::size_t steps = 0, used = 0;
    for (std::size_t i = 1; i < n; ++i) {
        const auto& a = level_.batch(i - 1);
        const auto& b = level_.batch(i);
        if (!(a.value > 0.0 && b.value > 0.0)) continue;
        const double raw_dx = b.covariate - a.covariate;
        const double dx = std::abs(raw_dx) > step ? raw_dx : 0.0;
        const double dt = b.t_s - a.t_s, dy = std::log(b.value / a.value);
        sxx += dx * dx;
        sxt += dx * dt;
        stt += dt * dt;
        sxy += dx * dy;
        sty += dt * dy;
        syy += dy * dy;
        steps += dx != 0.0 ? 1 : 0;
        ++used;
    }
    if (steps == 0 || used < steps + 3 || !(sxx > 0.0) || !(stt > 0.0)) return;
    const double det0 = sxx * stt - sxt * sxt;
    if (!(det0 > 0.0)) return;
    // Least squares of Δy = c·Δx + β·Δt (c = −Δn), and its residuals' variance.
    const double c0 = (stt * sxy - sxt * sty) / det0;
    const double beta0 = (sxx * sty - sxt * sxy) / det0;
    const double rss = std::max(0.0, syy - c0 * sxy - beta0 * sty);
    const double noise = rss / static_cast<double>(used - 2) + 1e-30;
    // The shape's exponent is the prior; the data's replaces it only when it is many of its
    // standard errors from it (exponent_resolved_sigmas): one step's Δn is at the mercy of the
    // batches either side of it (a noisy start, a transient's tail), and a shape that is right
    // must not be moved by them. Used, it is shrunk by var/Δn², as the meters' offset slope is.
    const double dn = -c0, var = noise * stt / det0;
    const double k = p_.exponent_resolved_sigmas;
    const double shrink = dn * dn > k * k * var ? 1.0 - var / (dn * dn) : 0.0;
    exponent_learnt_ = dn;
    exponent_learnt_var_ = var;
    if (shrink == 0.0) return;
    exponent_shift_ = shrink * dn;
    exponent_shift_var_ = shrink * var;
    // The level filter again, on the batches with the exponent taken off (at the last
    // batch's Reynolds number the law is unchanged).
    const double x_ref = level_.batch(n - 1).covariate;
    exponent_re_ = std::exp(x_ref);
    level_shifted_.clear();
    double dx2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& b = level_.batch(i);
        const double dx = b.covariate - x_ref;
        level_shifted_.add_batch(b.t_s, b.value * std::exp(exponent_shift_ * dx), b.covariate);
        dx2 += dx * dx;
    }
    exponent_dx2_ = dx2 / static_cast<double>(n);
}

void LeakFreeLearner::learn(const LearnerInput& in, const SteadinessDetector& steadiness) {
    watch(in);
    line_[head_] = in;
    head_ = (head_ + 1) % line_.size();
    if (filled_ < line_.size()) ++filled_;
    if (filled_ < line_.size()) return;
    // The oldest entry is `delay_samples_` samples old: learn it.
    const LearnerInput& x = line_[head_];
    const GuardMark& mark = guard_line_[head_];
    // Until one time constant of data is in, weigh samples equally (a plain mean), so that
    // the first samples do not dominate.
    const double w = std::max(weight_, 1.0 / static_cast<double>(learnt_ + 1));
    ++learnt_;
    friction_.add(x.friction, w);
    flow_.add(0.5 * (x.q_in + x.q_out), w);
    drop_.add(x.h_in - x.h_out, w);
    // Φ describes the leak-free pipe once the offset is known, with that offset: corrected
    // from the one it was computed with.
    const OffsetAtFlow at_x = offset_at_flow(0.5 * (x.q_in + x.q_out));
    const bool steady = steadiness.steady(x.block);
    // A sample the balance guard holds is not learnt at all, in a transient neither: the
    // leak's own opening is one, and its Φ learnt widened the threshold ahead of the leak's Φ
    // (docs/algorithm.md, "A step in the balance"). The transients of a leak-free pipe are
    // learnt while the balance is within its spread.
    if (mark.held) {
        level_.interrupt();
        offset_drift_.interrupt();
        return;
    }
    if (steady && mark.window_valid)
        guard_spread_.add(mark.window,
                          std::max(weight_, 1.0 / static_cast<double>(guard_spread_.count() + 1)));
    // With the balance confirming the alarm, a Φ the balance contradicts raises none, and is
    // no part of the leak-free Φ an alarm is told from: on the real run 4 an outlet meter's
    // spikes widened the threshold (docs/algorithm.md, "The balance confirms the alarm").
    if (offset_valid() && x.phi_usable && at_x.known && !mark.contradicts) {
        const double phi = x.has_moments ? CrossCorrelationDetector::offset_corrected(
                                               x.moments, at_x.value - x.offset_applied)
                                         : x.phi;
        phi_.add(phi, std::max(weight_, 1.0 / static_cast<double>(phi_.count() + 1)));
    }
    // The rest from steady samples only: in a transient the pipe's storage makes the two flows
    // differ, and the steady-state equation does not hold.
    if (!steady) {
        level_.interrupt();
        offset_drift_.interrupt();
        return;
    }
    {
        // West's update of the covariance, on the means before this sample.
        const double wo = std::max(weight_, 1.0 / static_cast<double>(offset_.count() + 1));
        const double q = 0.5 * (x.q_in + x.q_out);
        const double dq = q - offset_flow_.mean(), dd = (x.q_in - x.q_out) - offset_.mean();
        offset_cov_ = offset_.count() == 0 ? 0.0 : (1.0 - wo) * (offset_cov_ + wo * dq * dd);
        offset_.add(x.q_in - x.q_out, wo);
        offset_flow_.add(q, wo);
    }
    offset_drift_.add(x.t_s, x.q_in - x.q_out);
    const double q = 0.5 * (x.q_in + x.q_out);
    // The friction the law is learnt from: that of the steady-state equation, or f̂ when the
    // equation's constants are not given.
    double f = x.friction;
    if (p_.k_s2_m5 > 0.0) {
        if (!(std::abs(q) > 0.0)) return;
        f = (x.h_in - x.h_out) / (p_.k_s2_m5 * p_.length_m * q * std::abs(q));
    }
    const double wr = std::max(recent_weight_, 1.0 / static_cast<double>(steady_samples_ + 1));
    recent_friction_.add(f, wr);
    recent_flow_.add(q, wr);
    ++steady_samples_;
    // The shape is chosen once a time constant of the recent operating point is in; the level
    // is learnt from then on, each sample normalised by the shape at its own Reynolds number.
    if (!shape_chosen_) {
        if (steady_samples_ < shape_after_) return;
        shape_ = shape();
        shape_chosen_ = true;
    }
    FrictionLaw at = shape_;
    if (x.reynolds_per_flow > 0.0) at.reynolds_per_flow = x.reynolds_per_flow;
    const double sh = at(q);
    if (sh > 0.0) {
        level_.add(x.t_s, f / sh, std::log(std::max(at.reynolds(q), 1.0)));
        level_mean_.add(f / sh,
                        std::max(weight_, 1.0 / static_cast<double>(level_mean_.count() + 1)));
    }
}

bool LeakFreeLearner::offset_valid() const {
    return offset_.count() > 0 &&
           static_cast<double>(offset_.count()) * p_.sample_period_s >= p_.min_s;
}

LeakFreeLearner::OffsetAtFlow LeakFreeLearner::offset_at_flow(double q) const {
    // The mean of every steady sample; the drifting filter gives only δ's uncertainty. Its
    // likeliest memory wanders on white noise (docs/algorithm.md, "Learning: the level's
    // drift"), and following its level whenever that memory was finite moved the 10 km line's
    // 1 % leaks by up to 127 m instead of 91 m (3 seeds) for no gain on the real recordings.
    // At another flow, along the learnt b.
    const double sd = offset_std_now();
    const OffsetSlope b = offset_slope(sd);
    const double dq = q - offset_flow_.mean();
    // Φ describes the pipe with the offset known: not where b's uncertainty over the distance
    // from the learnt flows is more than the mean's (a flow the meters have not been seen at).
    // (A meter pair without any noise has sd = 0: the floor is a part in 10⁹ of the flow.)
    return {offset_.mean() + b.b * dq, b.var * dq * dq <= std::max(sd * sd, 1e-18 * q * q),
            b.var * dq * dq};
}

void LeakFreeLearner::watch(const LearnerInput& in) {
    // docs/algorithm.md, "A step in the balance". A leak moves Qin − Qout by its flow within
    // seconds. Learnt as leak-free once the delay has passed, it would move δ and widen the
    // threshold's offset term and Φ's spread, so that a leak not found within the delay would
    // not be found at all, nor would one that opens over minutes. The live samples are watched
    // (the statistics lag them by the delay), so that the step's samples are marked before
    // they reach the statistics.
    GuardMark& mark = guard_line_[head_];
    mark = {};
    guard_z_ = std::numeric_limits<double>::quiet_NaN();
    if (!(p_.guard_sigmas > 0.0) || !offset_valid()) return;
    const double q = 0.5 * (in.q_in + in.q_out);
    const OffsetAtFlow at = offset_at_flow(q);
    const double r = (in.q_in - in.q_out) - at.value;
    guard_mean_ = guard_n_ == 0 ? r : guard_mean_ + guard_weight_ * (r - guard_mean_);
    ++guard_n_;
    if (static_cast<double>(guard_n_) * p_.sample_period_s < p_.guard_window_s) {
        mark.held = guard_on_;
        return;
    }
    mark.window = guard_mean_;
    mark.window_valid = true;
    // Engaged once the spread has twenty windows behind it (about ten independent ones).
    if (static_cast<double>(guard_spread_.count()) * p_.sample_period_s >=
        std::max(p_.min_s, 20.0 * p_.guard_window_s)) {
        // The window's leak-free spread, and b's uncertainty at this flow (a flow not yet
        // seen is not a step); a noise-free balance still has its rounding.
        const double sd =
            std::max(std::sqrt(guard_spread_.stddev() * guard_spread_.stddev() + at.slope_var),
                     1e-9 * std::abs(q));
        // On beyond guard_sigmas, off within half of it: a step hovering about the limit
        // does not slip in.
        guard_z_ = (guard_mean_ - guard_spread_.mean()) / sd;
        const double dev = std::abs(guard_mean_ - guard_spread_.mean());
        const bool off = dev > (guard_on_ ? 0.5 : 1.0) * p_.guard_sigmas * sd;
        guard_since_calm_ = dev <= 0.5 * p_.guard_sigmas * sd ? 0 : guard_since_calm_ + 1;
        if (!off) {
            guard_on_ = guard_disarmed_ = false;
        } else if (!guard_on_ && !guard_disarmed_) {
            guard_on_ = true;
            guard_since_s_ = in.t_s;
            // The window crossed after the step began: the samples since it was last within
            // the release level, and one window before (the window lags the step), are held
            // too; at least three windows. A leak that real meters' wander half hides crosses
            // late: run 2's slowest one a minute after its onset.
            const auto window =
                static_cast<std::size_t>(std::ceil(p_.guard_window_s / p_.sample_period_s));
            const std::size_t back =
                std::min(line_.size() - 1, std::max(3 * window, guard_since_calm_ + window));
            for (std::size_t i = 1; i <= back; ++i)
                guard_line_[(head_ + line_.size() - i) % line_.size()].held = true;
        } else if (guard_on_ && in.t_s - guard_since_s_ > p_.guard_hold_s) {
            // A step that raised no alarm for this long is the meters': learnt from here on,
            // the spread grows with it until the balance is within it again.
            guard_on_ = false;
            guard_disarmed_ = true;
        }
    }
    mark.held = guard_on_;
    mark.contradicts = contradicts(guard_z_);
}

double LeakFreeLearner::offset_std_now() const {
    const double offset_s = static_cast<double>(offset_.count()) * p_.sample_period_s;
    const double batches = offset_s / std::max(p_.level_batch_s, 1e-9);
    double sd = offset_.stddev() / std::sqrt(std::max(1.0, batches));
    if (offset_drift_.batches() >= 2)
        sd = std::max(sd, std::sqrt(offset_drift_.variance(offset_drift_.last_time())));
    return sd;
}

LeakFreeLearner::OffsetSlope LeakFreeLearner::offset_slope(double offset_std) const {
    // A Bayesian line through the batches (docs/algorithm.md, "The meters' offset and the
    // flow"): prior b ~ N(0, b_max²); n batches of variance R = n·σ_δ² each (σ_δ the
    // uncertainty of their mean) with the flows' spread S_QQ = n·var(Q) and S_Qδ = n·cov:
    // b = (S_Qδ/R)/(S_QQ/R + 1/b_max²), var(b) = 1/(S_QQ/R + 1/b_max²). At one flow b is the
    // prior's 0 ± b_max; the exponential window holds about 2·T of data.
    const double b_max = p_.offset_flow_slope_max;
    if (!(b_max > 0.0)) return {};
    const double span_s = std::min(static_cast<double>(offset_.count()) * p_.sample_period_s,
                                   2.0 * p_.time_constant_s);
    const double n = std::max(1.0, span_s / std::max(p_.level_batch_s, 1e-9));
    const double r = std::max(n * offset_std * offset_std, 1e-300);
    const double var_q = offset_flow_.stddev() * offset_flow_.stddev();
    const double precision = n * var_q / r + 1.0 / (b_max * b_max);
    return {(n * offset_cov_ / r) / precision, 1.0 / precision};
}

void LeakFreeLearner::flush_delay() {
    head_ = filled_ = 0;
    guard_n_ = 0;
    guard_since_calm_ = 0;
    guard_z_ = std::numeric_limits<double>::quiet_NaN();
    level_.interrupt();
    offset_drift_.interrupt();
}

void LeakFreeLearner::clear() {
    flush_delay();
    offset_.clear();
    offset_flow_.clear();
    offset_cov_ = 0.0;
    friction_.clear();
    flow_.clear();
    drop_.clear();
    phi_.clear();
    recent_friction_.clear();
    recent_flow_.clear();
    level_.clear();
    level_shifted_.clear();
    forget_exponent();
    exponent_re_ = 1.0;
    shifted_batches_ = 0;
    offset_drift_.clear();
    level_mean_.clear();
    guard_spread_.clear();
    guard_on_ = guard_disarmed_ = false;
    shape_ = FrictionLaw::constant_f(1.0);
    shape_chosen_ = false;
    steady_samples_ = 0;
    learnt_ = 0;
}

LearntState LeakFreeLearner::state() const {
    LearntState s;
    s.seconds = static_cast<double>(learnt_) * p_.sample_period_s;
    const double offset_s = static_cast<double>(offset_.count()) * p_.sample_period_s;
    s.offset_valid = offset_valid();
    s.phi_seconds = static_cast<double>(phi_.count()) * p_.sample_period_s;
    s.phi_valid = phi_.count() > 0 && s.phi_seconds >= p_.min_s;
    s.guarded = guard_on_;
    const bool have_level = level_.valid() || level_mean_.count() > 0;
    s.valid = learnt_ > 0 && s.seconds >= p_.min_s &&
              (p_.law == FrictionLaw::Kind::constant || have_level);
    // δ's uncertainty: the spread of (Qin − Qout) over the independent batches behind it.
    // Once there are batches, the drifting filter's level and variance (the meters' offset
    // wanders: real meters' by a few tenths of a per cent in minutes); before, the mean of the
    // steady samples with the spread of (Qin − Qout) over the independent batches behind it.
    s.flow_offset = offset_.mean();
    const double offset_batches = offset_s / std::max(p_.level_batch_s, 1e-9);
    s.flow_offset_std = offset_std_now();
    s.offset_dof = std::max(1.0, offset_batches - 1.0);
    if (offset_drift_.batches() >= 2) {
        s.offset_dof = variance_dof(offset_drift_.batches());
        s.flow_offset_drift = offset_drift_.drift();
        s.flow_offset_time_s = offset_drift_.last_time();
    }
    s.flow_offset_flow = offset_flow_.mean();
    const OffsetSlope b = offset_slope(s.flow_offset_std);
    s.flow_offset_slope = b.b;
    s.flow_offset_slope_var = b.var;
    s.friction = friction_.mean();
    s.friction_std = friction_.stddev();
    s.flow = recent_flow_.count() ? recent_flow_.mean() : flow_.mean();
    s.law = shape_;
    // The level: the drifting filter's once it has a batch; before, the mean of the steady
    // samples (or of f̂ when there are none), with their spread as its uncertainty.
    const EwStat& samples = level_mean_.count() ? level_mean_ : friction_;
    double level = 0.0, var = 0.0;
    s.level_dof = std::max(1.0, static_cast<double>(samples.count()) * p_.sample_period_s /
                                        std::max(p_.level_batch_s, 1e-9) -
                                    1.0);
    if (level_.valid()) {
        const DriftingLevelFilter& lf = level_in_use();
        s.level_dof = variance_dof(lf.batches());
        level = lf.level();
        var = lf.variance(lf.last_time());
        s.level_forecast = lf.forecast();
        s.level_time_s = lf.last_time();
        s.level_memory_batches = lf.memory_batches();
        s.level_trend_weight = lf.trend_weight();
        if (s.law.kind != FrictionLaw::Kind::constant) {
            s.law.exponent_shift = exponent_shift_;
            s.law.exponent_re = exponent_re_;
        }
        s.exponent_shift = exponent_shift_;
        s.exponent_learnt = exponent_learnt_;
        s.exponent_learnt_std = std::sqrt(exponent_learnt_var_);
        s.exponent_std = exponent_std();
        s.exponent_pivot_re = std::exp(lf.batch(lf.history() - 1).covariate);
        // The exponent's uncertainty reaches the level through the batches it moved: their
        // mean square distance in ln Re from the present operating point.
        var += level * level * exponent_shift_var_ * exponent_dx2_;
    } else {
        level = samples.mean();
        var = samples.stddev() * samples.stddev();
    }
    // Before the filter has two batches it knows no variance (the noise between batches is
    // unknown): the spread of the steady samples' level over the batches they span, at least
    // one, is the honest stand-in.
    if (!std::isfinite(var) || !(var > 0.0)) {
        const double span_s = static_cast<double>(samples.count()) * p_.sample_period_s;
        var = samples.stddev() * samples.stddev() /
              std::max(1.0, span_s / std::max(p_.level_batch_s, 1e-9));
    }
    if (s.law.kind == FrictionLaw::Kind::constant) {
        s.law.f = level;
    } else {
        s.law.scale *= level;
    }
    s.level = level;
    s.level_variance = var;
    s.level_forecast.level = level;
    s.level_forecast.c0 = var;
    s.law_relative_std = level > 0.0 && std::isfinite(var) ? std::sqrt(var) / level : 1.0;
    s.head_drop = drop_.mean();
    s.phi_mean = phi_.mean();
    s.phi_std = phi_.stddev();
    return s;
}

}  // namespace leakd::core
