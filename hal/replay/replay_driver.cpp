// The replay driver's registry entry (replay_driver.hpp).

#include "leakd/hal/replay_driver.hpp"

#include "leakd/config/config_error.hpp"
#include "leakd/hal/replay_daq.hpp"
#include "leakd/hal/replay_settings.hpp"

namespace leakd::hal {
namespace {

std::unique_ptr<Daq> create(const common::Config& config) {
    const auto& s = config.daq.settings<ReplaySettings>();
    if (s.input.empty())
        throw common::ConfigError({config.path, 0, 0}, "daq.replay.input",
                                  "the replay driver needs a recording to play");
    return std::make_unique<ReplayDaq>(s.input, config.engine.sample_period_s, s.resample,
                                       s.max_gap_s);
}

}  // namespace

Driver replay_driver() {
    return {replay_settings_reader(), create, {}, [](common::Config& c, const std::string& path) {
                c.daq.settings<ReplaySettings>().input = path;
            }};
}

}  // namespace leakd::hal
