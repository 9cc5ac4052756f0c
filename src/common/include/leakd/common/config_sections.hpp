#pragma once
// Readers of the individual configuration sections; each lives in its own file.

#include "leakd/common/config.hpp"
#include "leakd/common/yaml_reader.hpp"

namespace leakd::common {

void load_pipe_section(YamlMap pipe, core::EngineConfig& engine);
void load_detector_section(YamlMap detector, core::EngineConfig& engine);
std::vector<ValveConfig> load_valves_section(std::vector<YamlMap> valves,
                                             const core::PositionMap& map);

}  // namespace leakd::common
