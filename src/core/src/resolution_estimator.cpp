#include "leakd/core/resolution_estimator.hpp"

namespace leakd::core {

namespace {

/// The variance of round(x) for x ~ N(φ, r²), in steps², averaged over φ ∈ [0, 1).
double rounded_variance(double r) {
    constexpr int offsets = 32;
    constexpr int levels = 6;  // ±6 steps hold all the mass for r ≤ 1
    const auto below = [r](double u) { return 0.5 * std::erfc(-u / (r * std::numbers::sqrt2)); };
    double total = 0.0;
    for (int i = 0; i < offsets; ++i) {
        const double phi = (i + 0.5) / offsets;
        double m1 = 0.0, m2 = 0.0;
        for (int j = -levels; j <= levels; ++j) {
            const double p = below(j + 0.5 - phi) - below(j - 0.5 - phi);
            m1 += j * p;
            m2 += j * j * p;
        }
        total += m2 - m1 * m1;
    }
    return total / offsets;
}

}  // namespace

ResolutionEstimator::ResolutionEstimator(double time_constant_samples)
    : weight_(1.0 / std::max(1.0, time_constant_samples)) {
    for (std::size_t i = 0; i < table_size; ++i)
        v_[i] = rounded_variance(r_step * static_cast<double>(i + 1));
    for (std::size_t i = 0; i <= table_size; ++i)
        g_[i] = harmonics(r_step * static_cast<double>(i));
}

double ResolutionEstimator::harmonics(double r) {
    const double a = 4.0 * std::numbers::pi * std::numbers::pi * r * r;
    if (a > 15.0) return std::exp(-0.5 * a);  // the second harmonic's square e^-45 of the first's
    // The terms fall as 1/k² at worst (r = 0): 10 000 of them, and the rest, Σ_{k>K} 1/k²
    // ≈ 1/(K + 1/2), bounded by its value without noise.
    constexpr int terms = 10000;
    double sum = 0.0;
    for (int k = 1; k <= terms; ++k) {
        const double kk = static_cast<double>(k) * static_cast<double>(k);
        const double t = std::exp(-a * kk) / kk;
        sum += t;
        if (t < 1e-17 * sum) return std::sqrt(sum);
    }
    return std::sqrt(sum + std::exp(-a * terms * terms) / (terms + 0.5));
}

void ResolutionEstimator::clear() {
    last_ = 0.0;
    has_last_ = false;
    step_ = std::numeric_limits<double>::infinity();
    ms_ = 0.0;
    n_ = 0;
}

double ResolutionEstimator::noise() const {
    const double var = 0.5 * ms_;  // of the readings: a step is the difference of two
    if (!std::isfinite(step_) || !(step_ > 0.0)) return std::sqrt(var);
    const double q = step_;
    const double v = var / (q * q);
    if (v >= v_.back()) return q * std::sqrt(std::max(0.0, v - 1.0 / 12.0));  // Sheppard
    // V is increasing: the first table point above v, and the line from the one below (or
    // from the origin).
    const auto it = std::upper_bound(v_.begin(), v_.end(), v);
    const auto i = static_cast<std::size_t>(it - v_.begin());
    const double v0 = i == 0 ? 0.0 : v_[i - 1];
    const double r0 = r_step * static_cast<double>(i);
    const double r = r0 + r_step * (v - v0) / (v_[i] - v0);
    return q * r;
}

}  // namespace leakd::core
