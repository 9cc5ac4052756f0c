#pragma once
// On-line friction estimation (21)–(28) and its freezing at the alarm (29).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "leakd/core/moc_observer.hpp"
#include "leakd/core/running_window.hpp"

namespace leakd::core {

struct FrictionEstimatorParams {
    double zeta = 0.05;         ///< ζ of (28)
    double min_flow_m3s = 0.0;  ///< below this boundary flow β is too small to divide by
    double f_min = 0.0;         ///< plausible range of the combined estimate
    double f_max = 1.0;
};

/// The two least-squares estimators (26)–(27) and their combination (28).
class FrictionEstimator {
  public:
    FrictionEstimator(const FrictionEstimatorParams& p, double friction_term_s_per_m3)
        : p_(p), beta_min_(friction_term_s_per_m3 * p.min_flow_m3s * p.min_flow_m3s) {}

    void reset(double f0) {
        f_hat_ = f0;
        f_in_ = f_out_ = std::numeric_limits<double>::quiet_NaN();
    }

    /// One update with the regressors at time k and the measured (filtered) boundary flows.
    /// Returns f̂(k). An estimator whose β is below the guard is left out; with both left out
    /// f̂ keeps its value. The mean of the two is clamped to [f_min, f_max] before (28): a leak
    /// moves f_in and f_out in opposite directions, possibly out of range one by one, while
    /// their mean stays plausible, so a single estimator must not be discarded for its value.
    double update(const FrictionRegressors& r, double q_in, double q_out) {
        f_in_ = estimate(r.alpha_in, r.beta_in, q_in);      // (26)
        f_out_ = estimate(r.alpha_out, r.beta_out, q_out);  // (27)
        double sum = 0.0;
        int count = 0;
        if (!std::isnan(f_in_)) {
            sum += f_in_;
            ++count;
        }
        if (!std::isnan(f_out_)) {
            sum += f_out_;
            ++count;
        }
        if (count > 0) {
            const double mean = std::clamp(sum / count, p_.f_min, p_.f_max);
            f_hat_ = p_.zeta * f_hat_ + (1.0 - p_.zeta) * mean;  // (28)
        }
        return f_hat_;
    }

    [[nodiscard]] double value() const { return f_hat_; }
    [[nodiscard]] double f_in() const { return f_in_; }
    [[nodiscard]] double f_out() const { return f_out_; }

  private:
    [[nodiscard]] double estimate(double alpha, double beta, double q) const {
        if (!(std::abs(beta) > beta_min_) || beta == 0.0)
            return std::numeric_limits<double>::quiet_NaN();
        const double f = (alpha - q) / beta;
        return std::isfinite(f) ? f : std::numeric_limits<double>::quiet_NaN();
    }

    FrictionEstimatorParams p_;
    double beta_min_;
    double f_hat_ = 0.0;
    double f_in_ = std::numeric_limits<double>::quiet_NaN();
    double f_out_ = std::numeric_limits<double>::quiet_NaN();
};

/// Keeps the history of f̂ needed by (29): f_frz = (1/W)·Σ_{j=k_a−ω0−W+1..k_a−ω0} f̂(j).
class FrictionFreezer {
  public:
    FrictionFreezer(int window_w, int offset_omega0)
        : w_(static_cast<std::size_t>(window_w)),
          omega0_(static_cast<std::size_t>(offset_omega0)),
          history_(static_cast<std::size_t>(window_w + offset_omega0)) {}

    /// Records f̂(k) for the sample just processed.
    void push(double f_hat) { history_.push(f_hat); }

    void clear() { history_.clear(); }

    /// The frozen value at the alarm sample k_a (the last one pushed). When the history is
    /// shorter than ω0 + W (an alarm soon after start or a fault), it averages the samples of
    /// the window that exist, and falls back to the oldest value when none do.
    [[nodiscard]] double freeze() const {
        const std::size_t n = history_.size();
        if (n == 0) return std::numeric_limits<double>::quiet_NaN();
        // history_.oldest(n−1) is f̂(k_a); f̂(k_a − j) is oldest(n − 1 − j).
        double sum = 0.0;
        std::size_t count = 0;
        for (std::size_t j = omega0_; j < omega0_ + w_; ++j) {
            if (j >= n) break;
            sum += history_.oldest(n - 1 - j);
            ++count;
        }
        return count ? sum / static_cast<double>(count) : history_.oldest(0);
    }

    [[nodiscard]] std::size_t window() const { return w_; }
    [[nodiscard]] std::size_t offset() const { return omega0_; }

  private:
    std::size_t w_, omega0_;
    RunningWindow history_;
};

}  // namespace leakd::core
