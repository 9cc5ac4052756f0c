#pragma once
// The plant's friction law f(Q) and the friction head term f(Q)·Q|Q| that the characteristics
// need on every reach at every fine step. Swamee–Jain costs a log and a pow; the table makes
// the term a lookup (docs/plant.md: accuracy and cost).

#include <cmath>
#include <vector>

#include "grid.hpp"
#include "leakd/plant/plant_config.hpp"

namespace leakd::plant::detail {

/// Darcy friction factor at Reynolds number re: laminar 64/Re below 2000, Swamee–Jain (1976)
/// above 4000, linear in Re between (the transition EPANET also bridges).
double darcy_friction(double re, double roughness_m, double diameter_m);

class FrictionTable {
  public:
    FrictionTable(const FrictionSpec& spec, const Grid& grid, const NumericsSpec& numerics);

    /// f(Q), evaluated directly.
    [[nodiscard]] double factor(double q) const noexcept;

    /// f(|Q|)·Q|Q|, from the table (direct beyond it). Real-time safe.
    [[nodiscard]] double term(double q) const noexcept {
        if (constant_) return f_ * q * std::abs(q);
        const double a = std::abs(q);
        const double x = a * inv_step_;
        if (x < last_) {
            const auto j = static_cast<std::size_t>(x);
            const double w = x - static_cast<double>(j);
            const double t = table_[j] + w * (table_[j + 1] - table_[j]);
            return q < 0.0 ? -t : t;
        }
        return factor(q) * q * a;
    }

  private:
    bool constant_ = true;
    double f_ = 0.0;
    double roughness_m_ = 0.0;
    double diameter_m_ = 0.0;
    double reynolds_per_flow_ = 0.0;
    double inv_step_ = 0.0;
    double last_ = 0.0;          ///< index of the last table point, as a double
    std::vector<double> table_;  ///< f(q)·q² at q = j·step
};

}  // namespace leakd::plant::detail
