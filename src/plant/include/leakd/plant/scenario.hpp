#pragma once
// A scenario for the simulated plant (docs/configuration.md "Scenario files"): how long, which
// seed, the pump's set points, the leaks, the sensor faults, the operator's valve commands and the
// water's temperature. Loaded from YAML by leakd::common::load_scenario
// (src/scenario/src/scenario_loader.cpp), which also applies the scenario's `plant:` and `sensors:`
// overrides to the configured plant.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "leakd/plant/plant_config.hpp"

namespace leakd::plant {

/// VFD speed set point, a fraction of full speed; the drive ramps to it.
struct SpeedSetPoint {
    double t_s = 0.0;
    double speed = 0.0;
};

/// A leak: at an equivalent position through its own orifice, or through a configured valve.
struct LeakEvent {
    double t_s = 0.0;                     ///< the opening starts
    std::optional<double> position_m;     ///< orifice leak: at the node nearest to this
    std::optional<double> flow_m3s;       ///< its flow at full opening under the heads just before
    std::optional<double> emitter_coeff;  ///< or its coefficient C (m^2.5/s): Q_L = C·√H
    double opening_s = 30.0;              ///< linear opening ramp of an orifice leak
    std::string valve;                    ///< valve leak: a configured valve, opened at t_s ...
    double open_percent = 100.0;          ///< ... to this, through its actuator
};

enum class FaultKind : std::uint8_t { none = 0, open_loop, short_circuit, stuck, spike, drift };

/// A sensor fault from t_s for duration_s (infinity: to the end). NaN parameters take the
/// configured defaults (SensorsSpec::faults).
struct FaultEvent {
    double t_s = 0.0;
    double duration_s = std::numeric_limits<double>::infinity();
    Channel channel = Channel::q_in;
    FaultKind kind = FaultKind::open_loop;
    double current_ma = std::numeric_limits<double>::quiet_NaN();  ///< open_loop, short
    double amplitude = std::numeric_limits<double>::quiet_NaN();   ///< spike, SI units
    double width_s = std::numeric_limits<double>::quiet_NaN();     ///< spike
    double interval_s = std::numeric_limits<double>::quiet_NaN();  ///< spike, mean
    double rate = std::numeric_limits<double>::quiet_NaN();        ///< drift, SI units per s
};

/// What an operator would send (applied by the caller: leaksim directly, HIL tests through
/// leakctl), not by the plant.
struct ValveCommand {
    double t_s = 0.0;
    std::string valve;
    double open_percent = 0.0;
};

/// A point of the water-temperature profile (piecewise linear, held beyond its ends).
struct TemperaturePoint {
    double t_s = 0.0;
    double celsius = 20.0;
};

struct Scenario {
    double duration_s = 0.0;
    std::uint64_t seed = 1;
    std::vector<SpeedSetPoint> pump;  ///< increasing times; the first speed is the initial one
    std::vector<LeakEvent> leaks;
    std::vector<FaultEvent> faults;
    std::vector<ValveCommand> valve_commands;
    /// The water's temperature over time, increasing times. Empty: a constant
    /// PlantConfig::fluid_temperature_c and the configured viscosity. Otherwise the plant's
    /// viscosity follows it (docs/plant.md §2).
    std::vector<TemperaturePoint> temperature;
    /// The configured plant with this scenario's `plant:` and `sensors:` overrides applied
    /// (set by load_scenario). When present, Plant uses it instead of its PlantConfig argument.
    std::optional<PlantConfig> plant;
};

std::string_view fault_kind_name(FaultKind k);

}  // namespace leakd::plant
