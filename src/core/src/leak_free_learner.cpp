#include "leakd/core/leak_free_learner.hpp"

#include <algorithm>

namespace leakd::core {

LeakFreeLearner::LeakFreeLearner(const LearnerParams& p)
    : p_(p),
      weight_(1.0 - std::exp(-p.sample_period_s / std::max(p.time_constant_s, p.sample_period_s))),
      delay_samples_(static_cast<std::size_t>(std::ceil(p.delay_s / p.sample_period_s))),
      line_(delay_samples_ + 1),
      recent_weight_(1.0 - std::exp(-p.sample_period_s /
                                    std::max(p.shape_time_constant_s, p.sample_period_s))),
      shape_(FrictionLaw::constant_f(1.0)),
      shape_after_(std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil(p.shape_time_constant_s / p.sample_period_s)))),
      holdoff_samples_(static_cast<std::size_t>(std::ceil(p.holdoff_s / p.sample_period_s))) {}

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

void LeakFreeLearner::add(const LearnerInput& in) {
    line_[head_] = in;
    head_ = (head_ + 1) % line_.size();
    if (filled_ < line_.size()) ++filled_;
    if (filled_ < line_.size()) return;
    // The oldest entry is `delay_samples_` samples old: learn it.
    const LearnerInput& x = line_[head_];
    // Until one time constant of data is in, weigh samples equally (a plain mean), so that
    // the first samples do not dominate.
    const double w = std::max(weight_, 1.0 / static_cast<double>(learnt_ + 1));
    offset_.add(x.q_in - x.q_out, w);
    friction_.add(x.friction, w);
    flow_.add(0.5 * (x.q_in + x.q_out), w);
    drop_.add(x.h_in - x.h_out, w);
    phi_.add(x.phi, w);
    const double q = 0.5 * (x.q_in + x.q_out);
    // The friction the law is learnt from: that of the steady-state equation on steady samples,
    // or f̂ when the equation's constants are not given.
    double f = x.friction;
    if (p_.k_s2_m5 > 0.0) {
        const double max_step = p_.max_head_rate_ms * p_.sample_period_s;
        const bool transient = have_prev_ && (std::abs(x.h_in - prev_h_in_) > max_step ||
                                              std::abs(x.h_out - prev_h_out_) > max_step);
        prev_h_in_ = x.h_in;
        prev_h_out_ = x.h_out;
        have_prev_ = true;
        if (transient) holdoff_left_ = holdoff_samples_;
        if (holdoff_left_ > 0) {
            --holdoff_left_;
            ++learnt_;
            return;
        }
        if (!(std::abs(q) > 0.0)) {
            ++learnt_;
            return;
        }
        f = (x.h_in - x.h_out) / (p_.k_s2_m5 * p_.length_m * q * std::abs(q));
    }
    const double wr = std::max(recent_weight_, 1.0 / static_cast<double>(steady_samples_ + 1));
    recent_friction_.add(f, wr);
    recent_flow_.add(q, wr);
    ++steady_samples_;
    ++learnt_;
    // The shape is chosen once a time constant of the recent operating point is in; the level
    // is learnt from then on.
    if (!shape_chosen_) {
        if (steady_samples_ < shape_after_) return;
        shape_ = shape();
        shape_chosen_ = true;
    }
    const double sh = shape_(q);
    if (sh > 0.0)
        level_.add(f / sh, std::max(weight_, 1.0 / static_cast<double>(level_.count() + 1)));
}

void LeakFreeLearner::flush_delay() {
    head_ = filled_ = 0;
}

void LeakFreeLearner::clear() {
    flush_delay();
    offset_.clear();
    friction_.clear();
    flow_.clear();
    drop_.clear();
    phi_.clear();
    recent_friction_.clear();
    recent_flow_.clear();
    level_.clear();
    shape_ = FrictionLaw::constant_f(1.0);
    shape_chosen_ = false;
    holdoff_left_ = steady_samples_ = 0;
    have_prev_ = false;
    learnt_ = 0;
}

LearntState LeakFreeLearner::state() const {
    LearntState s;
    s.seconds = static_cast<double>(learnt_) * p_.sample_period_s;
    s.valid = learnt_ > 0 && s.seconds >= p_.min_s &&
              (p_.law == FrictionLaw::Kind::constant || level_.count() > 0);
    s.flow_offset = offset_.mean();
    s.friction = friction_.mean();
    s.friction_std = friction_.stddev();
    s.flow = recent_flow_.count() ? recent_flow_.mean() : flow_.mean();
    s.law = shape_;
    if (s.law.kind == FrictionLaw::Kind::constant) {
        // shape ≡ 1: the level is the mean friction of the steady equation (or of f̂)
        const EwStat& m = level_.count() ? level_ : friction_;
        s.law.f = m.mean();
        s.law_relative_std = m.mean() > 0 ? m.stddev() / m.mean() : 0.0;
    } else {
        s.law.scale *= level_.mean();
        s.law_relative_std = level_.mean() > 0 ? level_.stddev() / level_.mean() : 0.0;
    }
    s.head_drop = drop_.mean();
    s.phi_mean = phi_.mean();
    s.phi_std = phi_.stddev();
    return s;
}

}  // namespace leakd::core
