#pragma once
// The measured signals' path after the board's converter: volts → mA (the I→V converter) →
// NAMUR NE 43 class → engineering units over the sensor's 4–20 mA range, into the
// leakd::core::Sample the engine steps on. Allocation-free per cycle.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>

#include "leakd/config/daq_config.hpp"
#include "leakd/core/sample.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::hal {

/// One converted read: the engine's sample (with per-channel status) and the loop currents.
struct ConvertedInput {
    core::Sample sample;
    /// Loop current per signal (Channel order); NaN when the driver gave engineering values
    /// (replay) or the read failed.
    std::array<double, input_count> ma{};

    /// The temperature inputs (TemperatureInput order), beside the sample's t_in_c/t_out_c.
    /// `temperature_present`: measured at all (configured; replay: the column is there).
    /// `temperature_status`: the NAMUR class of a present input (not_finite for a NaN
    /// engineering value, daq_error for a failed read); ok for one not present. Never part of
    /// sample.status: a temperature is auxiliary and does not fault the engine.
    std::array<bool, temperature_input_count> temperature_present{};
    std::array<double, temperature_input_count> temperature_ma{
        std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    std::array<core::ChannelStatus, temperature_input_count> temperature_status{};
    /// Conversions in which a present temperature input failed (status not ok; the failed
    /// reads of the DAQ itself are counted by its DaqCounters), since this object was made.
    std::array<std::uint64_t, temperature_input_count> temperature_failures{};
};

class InputConversion {
  public:
    explicit InputConversion(const common::DaqConfig& config);

    /// volts → mA → value with the NAMUR class. For `in.engineering` frames (replay) the
    /// values are taken as they are (status not_finite for NaN). The sample's time is
    /// `in.t_s` when the driver knows it, else `t_s`. The temperatures likewise, into
    /// sample.t_in_c/t_out_c: °C when the class is ok, NaN otherwise or when not measured
    /// (a volts frame's temperature is measured when the driver delivers it and it is
    /// configured).
    void convert(const InputFrame& in, double t_s, ConvertedInput& out) const noexcept;
    /// A failed read: every channel daq_error, values and currents NaN; the temperatures NaN
    /// (daq_error for those present in the last conversion).
    static void mark_failed(double t_s, ConvertedInput& out) noexcept;

    /// The single steps, for the tests and for SimDaq's inverse path.
    [[nodiscard]] double volts_to_ma(core::Channel c, double volts) const noexcept;
    [[nodiscard]] double ma_to_volts(core::Channel c, double ma) const noexcept;
    [[nodiscard]] double ma_to_value(core::Channel c, double ma) const noexcept;
    [[nodiscard]] double value_to_ma(core::Channel c, double value) const noexcept;

    /// The same for a temperature input (°C); NaN for one that is not configured.
    [[nodiscard]] bool measures(TemperatureInput t) const noexcept {
        return temperatures_[static_cast<std::size_t>(t)].has_value();
    }
    [[nodiscard]] double volts_to_ma(TemperatureInput t, double volts) const noexcept;
    [[nodiscard]] double ma_to_volts(TemperatureInput t, double ma) const noexcept;
    [[nodiscard]] double ma_to_value(TemperatureInput t, double ma) const noexcept;
    [[nodiscard]] double value_to_ma(TemperatureInput t, double value) const noexcept;

  private:
    std::array<common::DaqInputConfig, input_count> inputs_;
    std::array<std::optional<common::DaqInputConfig>, temperature_input_count> temperatures_;
    common::NamurThresholds namur_;
};

}  // namespace leakd::hal
