// The DAQ driver the configuration names (daq.driver): the real board, the simulated plant,
// or a recording.

#include "leakd/daemon/daq_factory.hpp"

#include "leakd/common/config_error.hpp"
#include "leakd/common/scenario.hpp"
#include "leakd/hal/comedi_daq.hpp"
#include "leakd/hal/replay_daq.hpp"
#include "leakd/hal/sim_daq.hpp"

namespace leakd::daemon {

std::unique_ptr<hal::Daq> make_daq(const common::Config& config) {
    switch (config.daq.driver) {
        case common::DaqDriver::comedi:
            return std::make_unique<hal::ComediDaq>(config.daq);
        case common::DaqDriver::replay:
            if (config.daq.replay.input.empty())
                throw common::ConfigError({config.path, 0, 0}, "daq.replay.input",
                                          "the replay driver needs a recording to play");
            return std::make_unique<hal::ReplayDaq>(config.daq.replay.input,
                                                    config.engine.sample_period_s);
        case common::DaqDriver::sim: {
            if (config.daq.sim.scenario.empty())
                throw common::ConfigError(
                    {config.path, 0, 0}, "daq.sim.scenario",
                    "the sim driver needs a scenario (docs/configuration.md, scenario files)");
            auto scenario = common::load_scenario(config.daq.sim.scenario, config);
            const auto plant = config.plant ? *config.plant : common::configured_plant(config);
            return std::make_unique<hal::SimDaq>(config.daq, plant, std::move(scenario),
                                                 config.engine.sample_period_s);
        }
    }
    throw common::ConfigError({config.path, 0, 0}, "daq.driver", "unknown driver");
}

}  // namespace leakd::daemon
