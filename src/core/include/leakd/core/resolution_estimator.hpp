#pragma once
// The resolution of a quantised signal and the bias it leaves in a mean (docs/algorithm.md,
// "The heads' resolution"). A reading rounded to a step q keeps an error that averaging does
// not remove when the noise before the rounding is small against q: for Gaussian noise of
// spread σ the mean of the rounded values is off by a periodic function of the true value whose
// first harmonic has amplitude
//   b = (q/π)·exp(−2π²σ²/q²)
// (Widrow's quantisation theory). Its k-th harmonic is (q/(πk))·exp(−2π²k²σ²/q²): negligible
// beside the first for σ above q/5, but without noise the bias is a sawtooth whose RMS over the
// true value, q/√12, is 1.28 times the first harmonic's, so all of them are counted. q is learnt as
// the smallest non-zero step between two readings (a rounded signal moves by whole steps; a
// continuous one soon shows steps far below its noise, and b → 0), σ from the mean square step:
// half of it is the variance of the rounded readings, which for σ ≥ q is σ² + q²/12 (Sheppard) and
// below grows like σ·q; the curve V(σ/q), averaged over where the true value falls between two
// steps, is tabulated at construction and inverted. Held readings (zero steps) and correlated noise
// make σ smaller and b larger: the conservative side. Allocation-free after construction.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

namespace leakd::core {

class ResolutionEstimator {
  public:
    /// `time_constant_samples`: memory of the mean square step.
    explicit ResolutionEstimator(double time_constant_samples = 5000.0);

    void add(double v) {
        if (has_last_) {
            const double d = std::abs(v - last_);
            // Steps below the arithmetic's noise (a reading through 4–20 mA and back) are none.
            if (d > 1e-9 * std::max(1.0, std::abs(v))) step_ = std::min(step_, d);
            double sq = d * d;
            if (n_ > 32) sq = std::min(sq, 9.0 * ms_);  // operating-point changes are not noise
            ++n_;
            ms_ += std::max(weight_, 1.0 / static_cast<double>(n_)) * (sq - ms_);
        }
        last_ = v;
        has_last_ = true;
    }
    /// The learnt step q (∞ before two different readings).
    [[nodiscard]] double step() const { return step_; }
    /// The noise before the rounding, σ.
    [[nodiscard]] double noise() const;
    /// b: the amplitude of the bias of a long mean of the readings, √(Σ b_k²) over its
    /// harmonics b_k (√2 times its RMS over the true value): (q/π)·harmonics(σ/q), the first
    /// harmonic's (q/π)·exp(−2π²σ²/q²) but for σ ≪ q, q/√6 without noise (0 before 32 steps or
    /// with no step).
    [[nodiscard]] double mean_bias() const {
        if (n_ < 32 || !std::isfinite(step_) || !(step_ > 0.0)) return 0.0;
        const double r = noise() / step_;
        if (r >= 1.0) return step_ / std::numbers::pi * harmonics(r);
        // g_ holds harmonics() at r = 0, r_step, ..., 1: interpolated, allocation- and loop-free.
        const double x = r / r_step;
        const auto i = std::min(static_cast<std::size_t>(x), table_size - 1);
        const double w = x - static_cast<double>(i);
        return step_ / std::numbers::pi * ((1.0 - w) * g_[i] + w * g_[i + 1]);
    }
    void clear();

    /// √(Σ_k exp(−4π²k²r²)/k²), k ≥ 1: the bias's amplitude over q/π for noise r = σ/q
    /// (π/√6 at r = 0; exp(−2π²r²), the first harmonic's, within 0.11 % from r = 0.2).
    static double harmonics(double r);

    /// Number of points of the table of V(r), r = σ/q from r_step to 1.
    static constexpr std::size_t table_size = 50;
    static constexpr double r_step = 1.0 / static_cast<double>(table_size);

  private:
    std::array<double, table_size> v_{};      ///< V(r) = E[var of the rounded readings]/q²
    std::array<double, table_size + 1> g_{};  ///< harmonics(r) at r = 0, r_step, ..., 1
    double weight_;
    double last_ = 0.0;
    bool has_last_ = false;
    double step_ = std::numeric_limits<double>::infinity();
    double ms_ = 0.0;
    std::size_t n_ = 0;
};

}  // namespace leakd::core
