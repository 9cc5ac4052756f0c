#pragma once
// Counts ↔ volts for an ideal linear converter: what comedi_to_phys does for an uncalibrated
// range, and what SimDaq's simulated board does. Calibrated boards use their polynomial
// (ComediDaq); this is the fallback and the simulation.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace leakd::hal {

class LinearConverter {
  public:
    LinearConverter() = default;
    /// `maxdata` is the largest count (2^bits − 1); counts 0..maxdata span [min_v, max_v].
    LinearConverter(std::uint32_t maxdata, double min_v, double max_v)
        : maxdata_(maxdata), min_v_(min_v), max_v_(max_v) {}

    [[nodiscard]] double to_volts(std::uint32_t counts) const noexcept {
        return min_v_ +
               (max_v_ - min_v_) * static_cast<double>(counts) / static_cast<double>(maxdata_);
    }
    /// Rounded to the nearest count and clipped to the rails, as a real converter clips.
    [[nodiscard]] std::uint32_t to_counts(double volts) const noexcept {
        if (!(volts == volts)) return 0;  // NaN: the bottom rail
        const double c =
            std::nearbyint((volts - min_v_) / (max_v_ - min_v_) * static_cast<double>(maxdata_));
        return static_cast<std::uint32_t>(std::clamp(c, 0.0, static_cast<double>(maxdata_)));
    }
    /// One count in volts.
    [[nodiscard]] double lsb_v() const noexcept {
        return (max_v_ - min_v_) / static_cast<double>(maxdata_);
    }
    [[nodiscard]] std::uint32_t maxdata() const noexcept { return maxdata_; }
    [[nodiscard]] double min_v() const noexcept { return min_v_; }
    [[nodiscard]] double max_v() const noexcept { return max_v_; }

  private:
    std::uint32_t maxdata_ = 65535;
    double min_v_ = -10.0;
    double max_v_ = 10.0;
};

}  // namespace leakd::hal
