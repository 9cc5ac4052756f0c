#pragma once
// Readers of the individual configuration sections; each lives in its own file.

#include <optional>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/config/yaml_reader.hpp"

namespace leakd::common {

void load_pipe_section(YamlMap pipe, core::EngineConfig& engine);
void load_detector_section(YamlMap detector, core::EngineConfig& engine);
std::vector<ValveConfig> load_valves_section(const std::vector<YamlMap>& valves,
                                             const core::PositionMap& map);
/// `daq:` (optional: absent gives the simulated board); after the valves, which it refers to.
DaqConfig load_daq_section(std::optional<YamlMap> daq, const std::vector<ValveConfig>& valves,
                           double sample_period_s, const std::string& config_file);
/// `daemon:` and `recording:` (optional: absent gives the defaults of daemon_config.hpp).
DaemonConfig load_daemon_section(std::optional<YamlMap> daemon);
RecordingConfig load_recording_section(std::optional<YamlMap> recording);
/// `mqtt:` (optional: absent gives the defaults of mqtt_config.hpp, publishing nothing).
MqttConfig load_mqtt_section(std::optional<YamlMap> mqtt);
/// `modbus:` (optional: absent gives the defaults of modbus_config.hpp: off).
ModbusConfig load_modbus_section(std::optional<YamlMap> modbus);
/// `plant:` (optional: absent gives nullopt); after pipe, valves and daq, which it builds on.
std::optional<plant::PlantConfig> load_plant_section(std::optional<YamlMap> plant,
                                                     const Config& config);
/// The prototype's plant on the configuration's pipe, valves and DAQ encoding.
plant::PlantConfig base_plant_config(const Config& config);
/// Applies the keys of a `plant:` mapping (all optional) to `p` (also a scenario's `plant:`).
void read_plant_overrides(YamlMap m, plant::PlantConfig& p);
/// Applies one instrument's keys (all optional) to `s` (also a scenario's `sensors:`).
void read_sensor_overrides(YamlMap m, plant::SensorSpec& s);
/// Applies the per-channel mappings of a `sensors:` mapping (q_in, q_out, h_in, h_out and the
/// temperature transmitters t_in, t_out, which must exist) to `p`; the caller finishes it.
void read_channel_overrides(YamlMap& sensors, plant::PlantConfig& p);

}  // namespace leakd::common
