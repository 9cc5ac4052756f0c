#include "leakd/core/steady_state_isolator.hpp"

#include <algorithm>

namespace leakd::core {

SteadyStateIsolator::SteadyStateIsolator(const SteadyIsolatorParams& p)
    : p_(p),
      holdoff_samples_(static_cast<std::size_t>(std::ceil(p.holdoff_s / p.sample_period_s))),
      batch_samples_(std::max<std::size_t>(
          2, static_cast<std::size_t>(std::ceil(p.batch_s / p.sample_period_s)))) {}

void SteadyStateIsolator::start(const FrictionLaw& law, double flow_offset_m3s,
                                double law_relative_std) {
    law_ = law;
    offset_ = flow_offset_m3s;
    law_std_ = law_relative_std;
    active_ = true;
    holdoff_left_ = 0;
    have_prev_ = false;
    closed_ = {};
    used_ = 0;
    b_a_ = b_h_ = b_f_ = 0.0;
    b_n_ = batches_ = 0;
    batch_mean_ = batch_m2_ = 0.0;
    seg_a_ = seg_h_ = seg_f_ = seg_sum_ = 0.0;
    seg_n_ = 0;
}

SteadyStateIsolator::Sums SteadyStateIsolator::sums() const {
    Sums s = closed_;
    if (seg_n_ > 0) {
        const double n = static_cast<double>(seg_n_);
        s.aa += seg_a_ * seg_a_ / n;
        s.ah += seg_a_ * seg_h_ / n;
        s.af += seg_a_ * seg_f_ / n;
    }
    return s;
}

void SteadyStateIsolator::close_segment() {
    closed_ = sums();
    seg_a_ = seg_h_ = seg_f_ = seg_sum_ = 0.0;
    seg_n_ = 0;
}

void SteadyStateIsolator::add(double q_in, double q_out, double h_in, double h_out) {
    if (!active_) return;
    const double max_step = p_.max_head_rate_ms * p_.sample_period_s;
    const bool transient = have_prev_ && (std::abs(h_in - prev_h_in_) > max_step ||
                                          std::abs(h_out - prev_h_out_) > max_step);
    prev_h_in_ = h_in;
    prev_h_out_ = h_out;
    have_prev_ = true;
    if (transient) {
        holdoff_left_ = holdoff_samples_;
        close_segment();
        return;
    }
    if (holdoff_left_ > 0) {
        --holdoff_left_;
        return;
    }
    // The differential offset belongs to neither meter in particular: split it evenly.
    const double qi = q_in - 0.5 * offset_;
    const double qo = q_out + 0.5 * offset_;
    const double f_in = p_.k_s2_m5 * law_(qi) * qi * std::abs(qi);
    const double f_out = p_.k_s2_m5 * law_(qo) * qo * std::abs(qo);
    const double a = f_in - f_out;
    const double dh = h_in - h_out;
    seg_a_ += a;
    seg_h_ += dh;
    seg_f_ += f_out;
    ++used_;
    b_a_ += a;
    b_h_ += dh;
    b_f_ += f_out;
    if (++b_n_ == batch_samples_) {
        if (b_a_ > 0.0) {
            // The batch's ratio of means (no errors-in-variables bias either).
            const double z = (b_h_ - p_.length_m * b_f_) / b_a_;
            ++batches_;
            const double d = z - batch_mean_;
            batch_mean_ += d / static_cast<double>(batches_);
            batch_m2_ += d * (z - batch_mean_);
        }
        b_a_ = b_h_ = b_f_ = 0.0;
        b_n_ = 0;
    }
    seg_sum_ += qi - qo;
    ++seg_n_;
}

double SteadyStateIsolator::position() const {
    const Sums s = sums();
    if (!(s.aa > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return (s.ah - p_.length_m * s.af) / s.aa;
}

double SteadyStateIsolator::ci95() const {
    const Sums s = sums();
    if (!(s.aa > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    // Noise: the spread of the batch positions over √(number of batches).
    double noise = std::numeric_limits<double>::infinity();
    if (batches_ >= 2)
        noise = std::sqrt(batch_m2_ / static_cast<double>(batches_ - 1)) /
                std::sqrt(static_cast<double>(batches_));
    // The law's level s multiplies f everywhere: z(s) = (S_ah/s − Z·S_af)/S_aa, dz/ds = −S_ah/S_aa.
    const double law = std::abs(s.ah / s.aa) * law_std_;
    return 1.96 * std::sqrt(noise * noise + law * law);
}

double SteadyStateIsolator::leak_flow() const {
    if (seg_n_ == 0) return std::numeric_limits<double>::quiet_NaN();
    return seg_sum_ / static_cast<double>(seg_n_);
}

}  // namespace leakd::core
