#pragma once
// The valve drives: opening % → 4–20 mA → volts for the V→I converter, clamped; and the way
// back (volts → mA → %) for SimDaq, whose plant turns the AO volts into a valve opening.
// The OutputFrame holds the configured outputs in config order. Allocation-free per cycle.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "leakd/config/daq_config.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::hal {

class ValveOutputs {
  public:
    /// Throws DaqError when more outputs are configured than an OutputFrame holds.
    explicit ValveOutputs(const common::DaqConfig& config);

    [[nodiscard]] std::size_t count() const noexcept { return count_; }
    /// Index of the output driving `valve` in the frame, or npos (the board does not drive it).
    [[nodiscard]] std::size_t index_of(std::string_view valve) const noexcept;
    static constexpr std::size_t npos = static_cast<std::size_t>(-1);
    [[nodiscard]] const common::DaqOutputConfig& output(std::size_t i) const { return outputs_[i]; }

    /// 0–100 % (clipped; NaN gives the safe opening) → mA = 4 + 16·p/100.
    [[nodiscard]] double percent_to_ma(std::size_t i, double percent) const noexcept;
    /// mA → volts of the V→I converter's input, clamped to the output's limits.
    [[nodiscard]] double ma_to_volts(std::size_t i, double ma) const noexcept;
    [[nodiscard]] double percent_to_volts(std::size_t i, double percent) const noexcept {
        return ma_to_volts(i, percent_to_ma(i, percent));
    }
    /// The inverse path (SimDaq, loopback tests): volts → mA → % clipped to 0–100.
    [[nodiscard]] double volts_to_ma(std::size_t i, double volts) const noexcept;
    [[nodiscard]] static double ma_to_percent(double ma) noexcept;

    /// Sets output i of `frame` to `percent` (frame.count is set to count()).
    void set(OutputFrame& frame, std::size_t i, double percent) const noexcept;
    /// All outputs from a percent per output (config order).
    void fill(OutputFrame& frame, const std::array<double, max_outputs>& percent) const noexcept;
    /// Every output at its safe opening: written on activate, on fault and on shutdown.
    [[nodiscard]] const OutputFrame& safe() const noexcept { return safe_; }
    [[nodiscard]] double safe_percent(std::size_t i) const noexcept {
        return outputs_[i].safe_open_percent;
    }

  private:
    std::array<common::DaqOutputConfig, max_outputs> outputs_{};
    std::size_t count_ = 0;
    OutputFrame safe_;
};

}  // namespace leakd::hal
