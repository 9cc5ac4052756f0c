#pragma once
// Leak detection by cross-correlation of the flow residuals, (15)–(16):
//   φ(k,τ) = λ·φ(k−1,τ) + (1−λ)·r_in(k)·r_out(k−τ),   Φ(k) = Σ_{τ=0..m} φ(k,τ),
// alarm when Φ(k) < a (a < 0). A leak makes r_in > 0 and r_out < 0, so Φ goes negative; an error
// common to both ends (friction, operating-point transients) makes it positive.

#include <cstddef>
#include <vector>

namespace leakd::core {

class CrossCorrelationDetector {
  public:
    CrossCorrelationDetector(double lambda, int shifts)
        : lambda_(lambda),
          phi_(static_cast<std::size_t>(shifts) + 1, 0.0),
          r_out_history_(static_cast<std::size_t>(shifts) + 1, 0.0) {}

    /// Feeds one pair of residuals and returns Φ(k).
    double update(double r_in, double r_out) {
        const std::size_t m1 = phi_.size();
        head_ = (head_ + m1 - 1) % m1;  // r_out_history_[head_] is r_out(k), then k−1, ...
        r_out_history_[head_] = r_out;
        if (filled_ < m1) ++filled_;
        double total = 0.0;
        for (std::size_t tau = 0; tau < m1; ++tau) {
            // Shifts reaching before the first sample have no product yet: they decay only.
            const double product = tau < filled_ ? r_in * r_out_history_[(head_ + tau) % m1] : 0.0;
            phi_[tau] = lambda_ * phi_[tau] + (1.0 - lambda_) * product;
            total += phi_[tau];
        }
        big_phi_ = total;
        return total;
    }

    void reset() {
        for (double& p : phi_)
            p = 0.0;
        for (double& r : r_out_history_)
            r = 0.0;
        filled_ = 0;
        big_phi_ = 0.0;
    }

    [[nodiscard]] double value() const { return big_phi_; }
    [[nodiscard]] double phi(int tau) const { return phi_[static_cast<std::size_t>(tau)]; }
    [[nodiscard]] int shifts() const { return static_cast<int>(phi_.size()) - 1; }

  private:
    double lambda_;
    std::vector<double> phi_;
    std::vector<double> r_out_history_;
    std::size_t head_ = 0;
    std::size_t filled_ = 0;
    double big_phi_ = 0.0;
};

}  // namespace leakd::core
