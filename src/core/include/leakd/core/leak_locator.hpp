#pragma once
// Leak position from the steady-state head profile, docs/algorithm.md (17)–(19).
// Exactly in steady state z_L = Z·(Q̂² − Qout²)/(Qin² − Qout²); the paper evaluates it with the
// residuals' autocorrelations in place of their squares.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace leakd::core {

enum class IsolationMethod {
    exact,         ///< (17) with the autocorrelations of (18)–(19)
    linearised,    ///< z_L = Z·(−r_out)/(r_in − r_out)
    sign_free,     ///< z_L = Z·√Φ_out/(√Φ_in + √Φ_out)
    steady_state,  ///< the steady-state equations with a friction law (SteadyStateIsolator)
};

/// Smoothed residual statistics for isolation; updated every sample, evaluated on demand.
class LeakLocator {
  public:
    /// mu: the weight of (19); shifts: autocorrelation shifts averaged in (18) (0 = r² only).
    LeakLocator(double length_m, double mu, int shifts)
        : length_m_(length_m),
          mu_(mu),
          phi_in_(static_cast<std::size_t>(shifts) + 1, 0.0),
          phi_out_(static_cast<std::size_t>(shifts) + 1, 0.0),
          hist_in_(static_cast<std::size_t>(shifts) + 1, 0.0),
          hist_out_(static_cast<std::size_t>(shifts) + 1, 0.0) {}

    void update(double r_in, double r_out, double q_hat_in, double q_hat_out) {
        const double w = 1.0 - mu_;
        if (!primed_) {
            // Smoothed means start at the first value; the autocorrelations start at zero
            // and fill as (19) says.
            r_in_bar_ = r_in;
            r_out_bar_ = r_out;
            q_in_bar_ = q_hat_in;
            q_out_bar_ = q_hat_out;
            primed_ = true;
        } else {
            r_in_bar_ = mu_ * r_in_bar_ + w * r_in;
            r_out_bar_ = mu_ * r_out_bar_ + w * r_out;
            q_in_bar_ = mu_ * q_in_bar_ + w * q_hat_in;
            q_out_bar_ = mu_ * q_out_bar_ + w * q_hat_out;
        }
        const std::size_t m1 = phi_in_.size();
        head_ = (head_ + m1 - 1) % m1;
        hist_in_[head_] = r_in;
        hist_out_[head_] = r_out;
        if (filled_ < m1) ++filled_;
        for (std::size_t tau = 0; tau < m1; ++tau) {
            const std::size_t i = (head_ + tau) % m1;
            const double pin = tau < filled_ ? r_in * hist_in_[i] : 0.0;
            const double pout = tau < filled_ ? r_out * hist_out_[i] : 0.0;
            phi_in_[tau] = mu_ * phi_in_[tau] + w * pin;  // (19)
            phi_out_[tau] = mu_ * phi_out_[tau] + w * pout;
        }
    }

    /// Φ_in of (18): the autocorrelations averaged over their shifts.
    [[nodiscard]] double big_phi_in() const { return mean(phi_in_); }
    [[nodiscard]] double big_phi_out() const { return mean(phi_out_); }
    [[nodiscard]] double r_in_bar() const { return r_in_bar_; }
    [[nodiscard]] double r_out_bar() const { return r_out_bar_; }

    /// The position (m, equivalent length) by the chosen method; NaN when undefined.
    [[nodiscard]] double position(IsolationMethod method) const {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        switch (method) {
            case IsolationMethod::exact: {
                // (17): Qin² − Q̂in² ≈ 2Q̂in·r̄_in + Φ_in, likewise at the outlet.
                const double out = 2.0 * q_out_bar_ * r_out_bar_ + big_phi_out();
                const double in = 2.0 * q_in_bar_ * r_in_bar_ + big_phi_in();
                const double den = out - in;
                return den != 0.0 ? length_m_ * out / den : nan;
            }
            case IsolationMethod::linearised: {
                const double den = r_in_bar_ - r_out_bar_;
                return den != 0.0 ? length_m_ * (-r_out_bar_) / den : nan;
            }
            case IsolationMethod::steady_state:
                return nan;  // not this class's: SteadyStateIsolator
            case IsolationMethod::sign_free: {
                const double a = std::sqrt(std::max(big_phi_in(), 0.0));
                const double b = std::sqrt(std::max(big_phi_out(), 0.0));
                return a + b > 0.0 ? length_m_ * b / (a + b) : nan;
            }
        }
        return nan;
    }

  private:
    static double mean(const std::vector<double>& v) {
        double s = 0.0;
        for (double x : v)
            s += x;
        return s / static_cast<double>(v.size());
    }

    double length_m_;
    double mu_;
    std::vector<double> phi_in_, phi_out_;
    std::vector<double> hist_in_, hist_out_;
    std::size_t head_ = 0;
    std::size_t filled_ = 0;
    bool primed_ = false;
    double r_in_bar_ = 0.0, r_out_bar_ = 0.0;
    double q_in_bar_ = 0.0, q_out_bar_ = 0.0;
};

}  // namespace leakd::core
