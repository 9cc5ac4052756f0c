// The replay driver's keys of `daq:` (replay_settings.hpp).

#include "leakd/hal/replay_settings.hpp"

namespace leakd::hal {
namespace {

void read(common::YamlMap& m, common::DaqConfig& daq, const common::DaqReadContext& context) {
    ReplaySettings s;
    if (auto r = m.optional_map("replay")) {
        s.input = common::resolve_config_path(context.config_file, r->string("input", ""));
        s.resample = r->boolean("resample", false);
        s.max_gap_s = r->number("max_gap_s", s.max_gap_s, common::Range::positive());
        r->finish();
    }
    daq.driver_settings[ReplaySettings::driver] = s;
}

}  // namespace

common::DaqDriverReader replay_settings_reader() {
    return {ReplaySettings::driver, common::BoardConfig{8, 8, 16}, read, {}};
}

}  // namespace leakd::hal
