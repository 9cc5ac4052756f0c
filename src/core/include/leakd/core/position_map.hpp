#pragma once
// Equivalent-length position ↔ real position along the pipe: piecewise linear through the
// configured (real, equivalent) pairs (the paper's Table 2).

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace leakd::core {

struct PositionPair {
    double real_m = 0.0;
    double equivalent_m = 0.0;
};

class PositionMap {
  public:
    PositionMap() = default;
    /// Pairs must be strictly increasing in both coordinates; at least two are needed
    /// (typically the two sensors). An empty list maps a position to itself.
    explicit PositionMap(std::vector<PositionPair> pairs) : pairs_(std::move(pairs)) {
        if (pairs_.size() == 1)
            throw std::invalid_argument(
                "the position map needs at least two (real, equivalent) pairs");
        for (std::size_t i = 1; i < pairs_.size(); ++i) {
            if (!(pairs_[i].real_m > pairs_[i - 1].real_m) ||
                !(pairs_[i].equivalent_m > pairs_[i - 1].equivalent_m)) {
                throw std::invalid_argument("position map pair " + std::to_string(i + 1) +
                                            " is not strictly increasing in both coordinates");
            }
        }
    }

    /// Real position for an equivalent one; extrapolates along the end segments.
    [[nodiscard]] double to_real(double equivalent_m) const {
        return map(equivalent_m, &PositionPair::equivalent_m, &PositionPair::real_m);
    }
    [[nodiscard]] double to_equivalent(double real_m) const {
        return map(real_m, &PositionPair::real_m, &PositionPair::equivalent_m);
    }
    [[nodiscard]] const std::vector<PositionPair>& pairs() const { return pairs_; }

  private:
    [[nodiscard]] double map(double x, double PositionPair::*from, double PositionPair::*to) const {
        if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
        if (pairs_.empty()) return x;
        std::size_t i = 1;
        while (i + 1 < pairs_.size() && x > pairs_[i].*from)
            ++i;
        const PositionPair& a = pairs_[i - 1];
        const PositionPair& b = pairs_[i];
        return a.*to + (x - a.*from) * (b.*to - a.*to) / (b.*from - a.*from);
    }

    std::vector<PositionPair> pairs_;
};

}  // namespace leakd::core
