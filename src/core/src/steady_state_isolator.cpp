#include "leakd/core/steady_state_isolator.hpp"

#include <algorithm>

namespace leakd::core {

double student_t975(std::size_t dof) {
    static constexpr std::array<double, 30> table{
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
        2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
        2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
    if (dof == 0) return std::numeric_limits<double>::infinity();
    if (dof <= table.size()) return table[dof - 1];
    return 1.96 + 2.4 / static_cast<double>(dof);  // within 0.002 of the quantile beyond 30
}

SteadyStateIsolator::SteadyStateIsolator(const SteadyIsolatorParams& p)
    : p_(p),
      batch_samples_(std::max<std::size_t>(
          2, static_cast<std::size_t>(std::ceil(p.batch_s / p.sample_period_s)))) {}

void SteadyStateIsolator::start(const FrictionLaw& law, double flow_offset_m3s,
                                double law_relative_std, double offset_std_m3s) {
    law_ = law;
    offset_ = flow_offset_m3s;
    law_std_ = law_relative_std;
    level_factor_ = 1.0;
    head_bias_ = 0.0;
    offset_std_ = offset_std_m3s;
    level_dof_ = offset_dof_ = std::numeric_limits<double>::infinity();
    active_ = true;
    pending_ = {};
    seg_ = {};
    closed_ = {};
    used_ = 0;
    leak_total_ = 0.0;
    b_a_ = b_h_ = b_f_ = 0.0;
    b_n_ = batches_ = 0;
    batch_mean_ = batch_m2_ = 0.0;
}

SteadyStateIsolator::Sums SteadyStateIsolator::sums() const {
    Sums s = closed_;
    if (seg_.n > 0) {
        const double n = static_cast<double>(seg_.n);
        s.aa += seg_.a * seg_.a / n;
        s.ah += seg_.a * seg_.h / n;
        s.af += seg_.a * seg_.f / n;
    }
    return s;
}

void SteadyStateIsolator::close_segment() {
    closed_ = sums();
    seg_ = {};
}

void SteadyStateIsolator::interrupt() {
    pending_ = {};
    close_segment();
}

void SteadyStateIsolator::add(double q_in, double q_out, double h_in, double h_out,
                              std::uint64_t block) {
    if (!active_) return;
    Block& b = pending_[block % pending_.size()];
    if (b.id != block) b = {.id = block};
    // The differential offset belongs to neither meter in particular: split it evenly.
    const double qi = q_in - 0.5 * offset_;
    const double qo = q_out + 0.5 * offset_;
    const double k = p_.k_s2_m5 * level_factor_;
    const double f_in = k * law_(qi) * qi * std::abs(qi);
    const double f_out = k * law_(qo) * qo * std::abs(qo);
    b.a += f_in - f_out;
    b.h += h_in - h_out;
    b.f += f_out;
    b.leak += qi - qo;
    ++b.n;
}

void SteadyStateIsolator::decide(std::uint64_t block, bool steady) {
    if (!active_) return;
    Block& b = pending_[block % pending_.size()];
    if (b.id != block) {
        if (!steady) close_segment();
        return;
    }
    if (steady && b.n > 0) {
        commit(b);
    } else {
        close_segment();
    }
    b = {};
}

void SteadyStateIsolator::commit(const Block& b) {
    seg_.a += b.a;
    seg_.h += b.h;
    seg_.f += b.f;
    seg_.leak += b.leak;
    seg_.n += b.n;
    used_ += b.n;
    leak_total_ += b.leak;
    b_a_ += b.a;
    b_h_ += b.h;
    b_f_ += b.f;
    b_n_ += b.n;
    if (b_n_ >= batch_samples_) {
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
}

double SteadyStateIsolator::position() const {
    const Sums s = sums();
    if (!(s.aa > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return (s.ah - p_.length_m * s.af) / s.aa;
}

namespace {

/// Student's t for a fractional number of degrees of freedom (an effective one), linear
/// between the integers; 1.96 for an infinite one.
double t975_of(double dof) {
    if (!(dof < 1e6)) return 1.96;
    const double d = std::max(1.0, dof);
    const double lo = std::floor(d);
    const double t_lo = student_t975(static_cast<std::size_t>(lo));
    const double t_hi = student_t975(static_cast<std::size_t>(lo) + 1);
    return t_lo + (d - lo) * (t_hi - t_lo);
}

}  // namespace

double SteadyStateIsolator::ci95() const {
    const Sums s = sums();
    if (!(s.aa > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double z = (s.ah - p_.length_m * s.af) / s.aa;
    const double whole_pipe = std::max({std::abs(z), std::abs(p_.length_m - z), p_.length_m});
    // Noise: the spread of the batch positions over √(number of batches), with Student's t for
    // the few batches there are; fewer than two batches say nothing of the noise.
    if (batches_ < 2) return whole_pipe;
    const double noise = std::sqrt(batch_m2_ / static_cast<double>(batches_ - 1)) /
                         std::sqrt(static_cast<double>(batches_));
    // The law's level s multiplies f everywhere: z(s) = (S_ah/s − Z·S_af)/S_aa, dz/ds = −S_ah/S_aa.
    const double law = std::abs(s.ah / s.aa) * law_std_;
    // The offset δ: dz/dδ = (z − Z/2)/Q_L, with Q_L the offset-corrected leak flow.
    const double q_leak = used_ > 0 ? leak_total_ / static_cast<double>(used_) : 0.0;
    const double offset = std::abs(q_leak) > 0.0
                              ? std::abs(z - 0.5 * p_.length_m) / std::abs(q_leak) * offset_std_
                              : 0.0;
    // The heads' resolution: a bias δ of Hin − Hout moves z by δ/ā, ā the data's RMS a.
    const double a_rms = used_ > 0 ? std::sqrt(s.aa / static_cast<double>(used_)) : 0.0;
    const double heads = a_rms > 0.0 ? head_bias_ / a_rms : 0.0;
    const double t = student_t975(batches_ - 1);
    const double tl = t975_of(level_dof_), to = t975_of(offset_dof_);
    const double half = std::sqrt(t * t * noise * noise + tl * tl * law * law +
                                  to * to * offset * offset + 1.96 * 1.96 * heads * heads);
    return std::min(half, whole_pipe);
}

double SteadyStateIsolator::leak_flow() const {
    if (seg_.n == 0) return std::numeric_limits<double>::quiet_NaN();
    return seg_.leak / static_cast<double>(seg_.n);
}

}  // namespace leakd::core
