// The sim driver's registry entry (sim_driver.hpp).

#include "leakd/hal/sim_driver.hpp"

#include "leakd/config/config_error.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/hal/sim_settings.hpp"
#include "leakd/scenario/scenario.hpp"

namespace leakd::hal {
namespace {

std::unique_ptr<Daq> create(const common::Config& config) {
    const auto& s = config.daq.settings<SimSettings>();
    if (s.scenario.empty())
        throw common::ConfigError(
            {config.path, 0, 0}, "daq.sim.scenario",
            "the sim driver needs a scenario (docs/configuration.md, scenario files)");
    auto scenario = common::load_scenario(s.scenario, config);
    const auto plant = config.plant ? *config.plant : common::configured_plant(config);
    return std::make_unique<SimDaq>(config.daq, plant, std::move(scenario),
                                    config.engine.sample_period_s);
}

}  // namespace

Driver sim_driver() {
    return {sim_settings_reader(), create, {}, [](common::Config& c, const std::string& path) {
                c.daq.settings<SimSettings>().scenario = path;
            }};
}

}  // namespace leakd::hal
