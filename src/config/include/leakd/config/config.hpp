#pragma once
// The whole configuration of leakd, leaksim and the HAL, as plain structs.
// Each section is loaded by its own reader (src/config/src/*_config.cpp).

#include <optional>
#include <string>
#include <vector>

#include "leakd/config/daemon_config.hpp"
#include "leakd/config/daq_config.hpp"
#include "leakd/config/modbus_config.hpp"
#include "leakd/config/mqtt_config.hpp"
#include "leakd/core/engine_config.hpp"
#include "leakd/plant/plant_config.hpp"

namespace leakd::common {

/// A leak-test valve (V-1..V-3 on the prototype).
struct ValveConfig {
    std::string name;
    double position_m = 0.0;  ///< equivalent-length position
    double real_m = 0.0;      ///< real position along the pipe
    double diameter_m = 0.0;
    double opening_time_s = 0.0;  ///< full stroke
};

struct Config {
    std::string path;           ///< where it was loaded from
    core::EngineConfig engine;  ///< sections pipe and detector
    std::vector<ValveConfig> valves;
    DaqConfig daq;              ///< section daq (hal/)
    DaemonConfig daemon;        ///< section daemon (leakd)
    RecordingConfig recording;  ///< section recording (leakd)
    MqttConfig mqtt;            ///< section mqtt (leakd's MQTT publisher, docs/fleet.md)
    ModbusConfig modbus;        ///< section modbus (leakd, docs/scada.md)
    /// section plant (src/plant): absent in a real board's config; scenario.hpp's
    /// configured_plant() gives the prototype's plant then.
    std::optional<plant::PlantConfig> plant;

    [[nodiscard]] const ValveConfig* valve(const std::string& name) const {
        for (const auto& v : valves)
            if (v.name == name) return &v;
        return nullptr;
    }
};

/// Loads and validates a configuration file. Throws ConfigError naming file, line, column and
/// key for a syntax error, an unknown key, a wrong type, a missing or out-of-range value, and
/// for the cross-checks of the core (sampling period against Z/(N·b), ...).
Config load_config(const std::string& path);
/// The same with "dotted.key=value" overrides applied first (leaksim --set).
Config load_config(const std::string& path, const std::vector<std::string>& overrides);
/// The same from text; `name` stands for the file in messages.
Config parse_config(const std::string& text, const std::string& name);

}  // namespace leakd::common
