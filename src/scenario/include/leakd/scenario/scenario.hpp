#pragma once
// Scenario files (docs/configuration.md) for leaksim and SimDaq, read as strictly as the
// configuration: an unknown key, a wrong type, a missing or out-of-range value, times going
// backwards, a leak beyond the pipe or at a valve that does not exist are ConfigErrors naming
// file, line, column and key.

#include <string>

#include "leakd/config/config.hpp"
#include "leakd/plant/plant.hpp"

namespace leakd::common {

/// The plant the configuration describes: its `plant:` section, or, when it has none (the
/// real board's config), the prototype's plant on its pipe, valves and DAQ encoding.
plant::PlantConfig configured_plant(const Config& config);

/// Loads a scenario for `config`. Scenario::plant is set to the configured plant with the
/// scenario's `plant:` and `sensors:` applied; the scenario is checked by building the plant.
plant::Scenario load_scenario(const std::string& path, const Config& config);
/// The same from text; `name` stands for the file in messages.
plant::Scenario parse_scenario(const std::string& text, const std::string& name,
                               const Config& config);

}  // namespace leakd::common
