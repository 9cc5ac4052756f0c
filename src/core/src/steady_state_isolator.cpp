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
    b_a_ = b_h_ = b_f_ = b_g_ = 0.0;
    b_n_ = batches_ = 0;
    batch_mean_ = batch_m2_ = 0.0;
    fit_slope_ = false;
    t0_ = beta0_ = beta_var_ = beta_var_wide_ = 0.0;
    fit_ = {};
    n_rows_ = 0;
    inflation_ = inflation_wide_ = 1.0;
    span_ = span_flow_ = 0.0;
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
                              std::uint64_t block, double t_s) {
    if (!active_) return;
    Block& b = pending_[block % pending_.size()];
    if (b.id != block) b = {.id = block};
    // The differential offset belongs to neither meter in particular: split it evenly, and so
    // its slope in the flow. Each meter's error moves by b/2 of its reading's change from its
    // leak-free reading at Q̄ (Q̄ ± δ/2): taken from Q̄ itself, both flows would shift by b·δ/4
    // at no leak, which the learnt level does not hold (2 m on the bench-like meters).
    const double qi = q_in - 0.5 * offset_ - 0.5 * span_ * (q_in - span_flow_ - 0.5 * offset_);
    const double qo = q_out + 0.5 * offset_ + 0.5 * span_ * (q_out - span_flow_ + 0.5 * offset_);
    const double k = p_.k_s2_m5 * level_factor_;
    const double f_in = k * law_(qi) * qi * std::abs(qi);
    const double f_out = k * law_(qo) * qo * std::abs(qo);
    b.a += f_in - f_out;
    b.h += h_in - h_out;
    b.f += f_out;
    b.leak += qi - qo;
    b.g += (t_s - t0_) * (h_in - h_out);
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
    b_g_ += b.g;
    b_n_ += b.n;
    if (b_n_ >= batch_samples_) {
        add_fit_batch(fit_, b_a_, b_g_, b_h_ - p_.length_m * b_f_, b_n_);
        if (fit_slope_ && n_rows_ < rows_.size()) {
            const double n = static_cast<double>(b_n_);
            rows_[n_rows_++] = {b_a_ / n, b_g_ / n, (b_h_ - p_.length_m * b_f_) / n, n};
            update_inflation();
        }
        if (b_a_ > 0.0) {
            // The batch's ratio of means (no errors-in-variables bias either).
            const double z = (b_h_ - p_.length_m * b_f_) / b_a_;
            ++batches_;
            const double d = z - batch_mean_;
            batch_mean_ += d / static_cast<double>(batches_);
            batch_m2_ += d * (z - batch_mean_);
        }
        b_a_ = b_h_ = b_f_ = b_g_ = 0.0;
        b_n_ = 0;
    }
}

void SteadyStateIsolator::add_fit_batch(FitSums& s, double a, double g, double y, std::size_t n) {
    if (n == 0) return;
    // n·x̄·ȳ = (Σx)(Σy)/n: each batch weighs by its samples.
    const double w = 1.0 / static_cast<double>(n);
    s.aa += a * a * w;
    s.ag += a * g * w;
    s.gg += g * g * w;
    s.ay += a * y * w;
    s.gy += g * y * w;
    s.yy += y * y * w;
    ++s.batches;
}

void SteadyStateIsolator::update_inflation() {
    inflation_ = inflation_for(beta_var_);
    inflation_wide_ = wide() ? inflation_for(beta_var_wide_) : inflation_;
}

double SteadyStateIsolator::inflation_for(double beta_var) const {
    // Slow noise (a real meter's or a pump's wander) leaves the batch residuals correlated, and
    // their variance then understates the noise of the fit, the more so as the fitted slope
    // carries z back to τ = 0 (A4). With an AR(1) correlation ρ of the batch residuals, the
    // estimator's variance is Σ_ij c_i c_j σ_i σ_j ρ^|i−j| (c_i the weight of batch i in z),
    // against Σ_i c_i² σ_i² for independent batches: their ratio scales the fit's variance.
    const FitSums& s = fit_;
    const double det0 = s.aa * s.gg - s.ag * s.ag;
    if (n_rows_ < 6 || !(det0 > 1e-12 * s.aa * s.gg)) return 1.0;
    const double z = (s.gg * s.ay - s.ag * s.gy) / det0;
    const double beta = (s.aa * s.gy - s.ag * s.ay) / det0;
    double e_prev = 0.0, lag = 0.0, sq = 0.0, rss = 0.0;
    for (std::size_t i = 0; i < n_rows_; ++i) {
        const Row& r = rows_[i];
        // Standardised residuals: batch means of n samples carry σ²/n.
        const double e = (r.y - z * r.a - beta * r.g) * std::sqrt(r.n);
        if (i > 0) lag += e * e_prev;
        sq += e * e;
        rss += e * e;
        e_prev = e;
    }
    if (!(sq > 0.0)) return 1.0;
    // The lag-1 estimate from n residuals is low: by about (1 + 3ρ)/n about a mean (Kendall,
    // 1954), and by about (2 + 5.5ρ)/n about the fit's two parameters (A4, scripts/lag1-bias:
    // detrended AR(1) series, within 0.07 of the true ρ in median for n ≥ 10). With fewer
    // batches that inversion is too noisy, and Kendall's is the lower bound kept.
    const double n = static_cast<double>(n_rows_);
    const double r1 = lag / sq;
    const double rho = std::clamp(
        n_rows_ >= 10 ? (r1 + 2.0 / n) / (1.0 - 5.5 / n) : r1 + (1.0 + 3.0 * r1) / n, 0.0, 0.9);
    if (rho <= 0.0) return 1.0;
    // The weights of the batches in z, for the estimator with the prior's λ.
    const double sigma2 = rss / (n - 2.0);
    const double lambda = beta_var > 0.0 ? sigma2 / beta_var : 1e300;
    const double gl = s.gg + std::min(lambda, 1e300);
    const double det = s.aa * gl - s.ag * s.ag;
    if (!(det > 0.0)) return 1.0;
    // Row of M⁻¹ for z: (gl, −ag)/det; c_i = n_i·(gl·a_i − ag·g_i)/det, σ_i = 1/√n_i.
    double independent = 0.0, correlated = 0.0;
    double carry = 0.0;  // Σ_{j<i} c_j σ_j ρ^{i−j}
    for (std::size_t i = 0; i < n_rows_; ++i) {
        const Row& r = rows_[i];
        const double cs = std::sqrt(r.n) * (gl * r.a - s.ag * r.g) / det;  // c_i·σ_i
        independent += cs * cs;
        carry *= rho;
        correlated += cs * cs + 2.0 * cs * carry;
        carry += cs;
    }
    return independent > 0.0 && correlated > independent ? correlated / independent : 1.0;
}

SteadyStateIsolator::Fit SteadyStateIsolator::fit(double beta_var, double inflation) const {
    Fit r;
    FitSums s = fit_;
    add_fit_batch(s, b_a_, b_g_, b_h_ - p_.length_m * b_f_, b_n_);
    if (!fit_slope_ || !(s.aa > 0.0)) return r;
    // Weighted least squares of the batch means, y = z·a + β·g, with β's prior N(β0, V0)
    // (docs/algorithm.md, "The level's slope after the alarm", (A1)–(A3)). The prior weighs
    // against the data by λ = σ²/V0, σ² the residuals' variance per sample weight, which
    // takes an unconstrained fit of at least four batches.
    auto rss = [&](double z, double beta) {
        return std::max(0.0, s.yy - 2.0 * z * s.ay - 2.0 * beta * s.gy + z * z * s.aa +
                                 2.0 * z * beta * s.ag + beta * beta * s.gg);
    };
    const double det0 = s.aa * s.gg - s.ag * s.ag;
    if (s.batches >= 4 && det0 > 1e-12 * s.aa * s.gg) {
        const double z_free = (s.gg * s.ay - s.ag * s.gy) / det0;
        const double b_free = (s.aa * s.gy - s.ag * s.ay) / det0;
        const double sigma2 = inflation * rss(z_free, b_free) / static_cast<double>(s.batches - 2);
        const double lambda =
            beta_var > 0.0 ? sigma2 / beta_var : std::numeric_limits<double>::infinity();
        if (std::isfinite(lambda)) {
            const double gl = s.gg + lambda;
            const double det = s.aa * gl - s.ag * s.ag;  // (A2)
            r.z = (gl * s.ay - s.ag * (s.gy + lambda * beta0_)) / det;
            r.beta = (s.aa * (s.gy + lambda * beta0_) - s.ag * s.ay) / det;
            r.z_var = sigma2 * gl / det;  // (A3)
        } else {
            r.beta = beta0_;
            r.z = (s.ay - beta0_ * s.ag) / s.aa;
            r.z_var = sigma2 / s.aa;
        }
        r.dof = s.batches - 2;
        return r;
    }
    // Too few batches for the residuals' variance: the slope is the prior's; the noise is the
    // batch positions' spread (ci95) and the prior's variance moves z by dz/dβ = −S_ag/S_aa.
    r.beta = beta0_;
    r.z = (s.ay - beta0_ * s.ag) / s.aa;
    return r;
}

double SteadyStateIsolator::position() const {
    if (fit_slope_) return fit().z;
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
    const Fit slope_fit = fit();
    const double z = fit_slope_ ? slope_fit.z : (s.ah - p_.length_m * s.af) / s.aa;
    const double whole_pipe = whole_pipe_from(z);
    // Noise: the spread of the batch positions over √(number of batches), with Student's t for
    // the few batches there are; fewer than two batches say nothing of the noise.
    if (batches_ < 2) return whole_pipe;
    const double noise = std::sqrt(batch_m2_ / static_cast<double>(batches_ - 1)) /
                         std::sqrt(static_cast<double>(batches_));
    // The law's level s multiplies f everywhere: z(s) = (S_ah/s − Z·S_af)/S_aa, dz/ds = −S_ah/S_aa.
    const double law = std::abs(s.ah / s.aa) * law_std_;
    const double q_leak = used_ > 0 ? leak_total_ / static_cast<double>(used_) : 0.0;
    // The heads' resolution: a bias δ of Hin − Hout moves z by δ/ā, ā the data's RMS a.
    const double a_rms = used_ > 0 ? std::sqrt(s.aa / static_cast<double>(used_)) : 0.0;
    const double heads = a_rms > 0.0 ? head_bias_ / a_rms : 0.0;
    const double tl = t975_of(level_dof_), to = t975_of(offset_dof_);
    // The half-width about a position zf whose random part (noise, and the slope's when
    // fitted) is `random`.
    auto half_about = [&](double zf, double random) {
        // The offset δ: an error e of it in the inlet meter moves z by −z·e/Q_L, in the outlet
        // meter by (Z − z)·e/Q_L (Q_L the offset-corrected leak flow), and the data do not say
        // which meter drifted. The even split the position uses is the mean over a share α of
        // the inlet's, uniform on [0, 1]; the interval takes its RMS,
        // √(((Z − z)³ + z³)/(3Z))·e/Q_L, not the split's |z − Z/2|·e/Q_L, which is 0 at mid-pipe
        // (docs/algorithm.md, "Which meter the offset's error is in").
        const double length = p_.length_m, zc = std::clamp(zf, 0.0, length);
        const double up = length - zc;
        const double dz_de = std::sqrt((up * up * up + zc * zc * zc) / (3.0 * length));
        const double offset = std::abs(q_leak) > 0.0 ? dz_de / std::abs(q_leak) * offset_std_ : 0.0;
        return std::sqrt(random + tl * tl * law * law + to * to * offset * offset +
                         1.96 * 1.96 * heads * heads);
    };
    double t = student_t975(batches_ - 1);
    double random = t * t * noise * noise;
    if (fit_slope_ && slope_fit.dof > 0) {
        // The joint fit's variance holds the noise and the slope's.
        t = student_t975(slope_fit.dof);
        random = t * t * slope_fit.z_var;
    } else if (fit_slope_) {
        const double dz_dbeta = fit_.aa > 0.0 ? fit_.ag / fit_.aa : 0.0;
        random += 1.96 * 1.96 * dz_dbeta * dz_dbeta * beta_var_;
    }
    double half = half_about(z, random);
    if (wide() && slope_fit.dof > 0) {
        // (A5) The slopes the leak-free data cannot tell from none: the interval reaches the
        // position fitted with them and that fit's own interval.
        const Fit w = fit(beta_var_wide_, inflation_wide_);
        if (std::isfinite(w.z) && w.dof > 0) {
            const double tw = student_t975(w.dof);
            half = std::max(half, std::abs(w.z - z) + half_about(w.z, tw * tw * w.z_var));
        }
    }
    return std::min(half, whole_pipe);
}

double SteadyStateIsolator::leak_flow() const {
    if (seg_.n == 0) return std::numeric_limits<double>::quiet_NaN();
    return seg_.leak / static_cast<double>(seg_.n);
}

}  // namespace leakd::core
