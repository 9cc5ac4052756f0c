#pragma once
// The `daq:` section: which driver, which board, which AI channel carries which 4–20 mA signal
// and how it is scaled, which AO channel drives which valve, NAMUR NE 43 thresholds and the
// failure policy. Loaded by src/config/src/daq_config.cpp; used by hal/ (docs/algorithm.md "The
// prototype": NI PCI-6014, sensors through I→V converters, valves through V→I converters). The keys
// of one driver (comedi's device, sim's scenario, ...) are its own: hal/<driver>/ reads them into
// DaqConfig::driver_settings (daq_drivers.hpp).
//
// Every key is optional: `daq: {driver: sim}` (or no section at all) gives the defaults below,
// which describe the prototype (sensor ranges of docs/algorithm.md "The prototype", 250 Ω shunts,
// ±10 V spans).

#include <any>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "leakd/core/sample.hpp"

namespace leakd::common {

/// Analog reference of a channel (Comedi's AREF_GROUND, AREF_COMMON, AREF_DIFF, AREF_OTHER).
enum class AnalogReference : std::uint8_t { ground, common, diff, other };

/// The board's size, checked against the channel map at load time and against the device
/// itself when the driver opens it. Defaults: the driver's (the PCI-6014 for `comedi`; 8 AI /
/// 8 AO, the size of the kernel's comedi_test board, for `sim` and `replay`).
struct BoardConfig {
    int ai_channels = 16;  ///< PCI-6014: 16 single-ended AI
    int ao_channels = 2;   ///< PCI-6014: 2 AO
    int bits = 16;         ///< resolution of SimDaq's simulated converter (counts = 2^bits)
};

/// A voltage span [min_v, max_v]; the driver picks the board range that contains it
/// (comedi_find_range), never a fixed range index.
struct VoltageSpan {
    double min_v = -10.0;
    double max_v = 10.0;
};

/// NAMUR NE 43 signal classes, in mA (defaults are the recommendation's values).
struct NamurThresholds {
    double open_loop_below_ma = 3.6;  ///< below: failed, open loop (wire break)
    double measure_min_ma = 3.8;      ///< [measure_min, measure_max]: a measurement
    double measure_max_ma = 20.5;
    double short_above_ma = 21.0;  ///< above: failed, short circuit
    // between open_loop_below and measure_min, or measure_max and short_above: saturated
};

/// One measured 4–20 mA signal on an AI channel.
/// I→V converter: volts = offset_v + volts_per_ma · mA (a shunt of R Ω: volts_per_ma = R/1000).
struct DaqInputConfig {
    int channel = 0;             ///< AI channel
    double volts_per_ma = 0.25;  ///< 250 Ω shunt: 4–20 mA → 1–5 V
    double offset_v = 0.0;
    double at_4ma = 0.0;   ///< engineering value (SI) at 4 mA
    double at_20ma = 0.0;  ///< engineering value (SI) at 20 mA
};

/// One valve drive on an AO channel.
/// Opening 0–100 % → 4–20 mA → V→I converter input: volts = offset_v + volts_per_ma · mA,
/// clamped to [clamp_min_v, clamp_max_v].
struct DaqOutputConfig {
    std::string valve;          ///< a name from `valves:`
    int channel = 0;            ///< AO channel
    double volts_per_ma = 0.5;  ///< 0–10 V → 0–20 mA converter
    double offset_v = 0.0;
    double clamp_min_v = 0.0;
    double clamp_max_v = 10.0;
    double safe_open_percent = 0.0;  ///< written on activate, on fault and on shutdown
};

struct DaqConfig {
    std::string driver = "sim";  ///< a registered driver's name (hal/<driver>/)
    BoardConfig board;
    VoltageSpan ai_span;  ///< the AI range asked of comedi_find_range
    VoltageSpan ao_span;  ///< the AO range asked of comedi_find_range
    AnalogReference ai_aref = AnalogReference::ground;
    AnalogReference ao_aref = AnalogReference::ground;

    /// Per signal, in leakd::core::Channel order (q_in, q_out, h_in, h_out). Defaults: AI 0–3,
    /// 250 Ω, flow 0–6 L/s and head 0–7 m over 4–20 mA (docs/algorithm.md "The prototype").
    std::array<DaqInputConfig, core::channel_count> inputs{{{0, 0.25, 0.0, 0.0, 0.006},
                                                            {1, 0.25, 0.0, 0.0, 0.006},
                                                            {2, 0.25, 0.0, 0.0, 7.0},
                                                            {3, 0.25, 0.0, 0.0, 7.0}}};
    /// The optional water-temperature inputs t_in, t_out (°C over 4–20 mA); absent: not
    /// measured, and the engine uses the configured viscosity.
    /// Their keys under `daq.inputs`: temperature_input_names (t_in, t_out). No default
    /// channel or range: `channel`, `at_4ma` and `at_20ma` are required.
    std::array<std::optional<DaqInputConfig>, 2> temperature_inputs;
    NamurThresholds namur;
    /// Absent in the file: every valve of `valves:` in order on AO 0, 1, ... with the defaults
    /// of DaqOutputConfig (an error when the board has too few AO channels).
    std::vector<DaqOutputConfig> outputs;

    /// A failed read is retried this many times within the same cycle before the cycle's
    /// sample is marked failed (daq_error).
    int read_retries = 1;
    /// After this many consecutive failed cycles the outputs go to their safe values and the
    /// device is treated as lost (reopened between cycles).
    int max_consecutive_failures = 10;

    /// Each registered driver's own settings (its keys of `daq:`) by driver name, as the
    /// driver's settings struct; read through settings<T>().
    std::map<std::string, std::any, std::less<>> driver_settings;

    /// The settings of the driver `Settings::driver` (e.g. hal::SimSettings): as read, or its
    /// defaults when it was not registered when the file was read.
    template <class Settings>
    [[nodiscard]] const Settings& settings() const {
        static const Settings defaults{};
        const auto it = driver_settings.find(Settings::driver);
        return it == driver_settings.end() ? defaults : std::any_cast<const Settings&>(it->second);
    }
    /// The same, to change (tests, command-line options); created with its defaults if absent.
    template <class Settings>
    Settings& settings() {
        std::any& a = driver_settings[Settings::driver];
        if (!a.has_value()) a = Settings{};
        return std::any_cast<Settings&>(a);
    }

    [[nodiscard]] const DaqInputConfig& input(core::Channel c) const {
        return inputs[static_cast<std::size_t>(c)];
    }
    /// At least one temperature input is configured (the recording then has t_in_c, t_out_c).
    [[nodiscard]] bool measures_temperature() const {
        return temperature_inputs[0].has_value() || temperature_inputs[1].has_value();
    }
    /// The output that drives `valve`, or nullptr (a valve the board does not drive).
    [[nodiscard]] const DaqOutputConfig* output_for(const std::string& valve) const {
        for (const auto& o : outputs)
            if (o.valve == valve) return &o;
        return nullptr;
    }
};

/// The keys of DaqConfig::temperature_inputs under `daq.inputs`, in its order.
inline constexpr std::array<const char*, 2> temperature_input_names = {"t_in", "t_out"};

/// "ground", "common", "diff", "other".
[[nodiscard]] const char* aref_name(AnalogReference a);

}  // namespace leakd::common
