// The sim driver's keys of `daq:` (sim_settings.hpp).

#include "leakd/hal/sim_settings.hpp"

#include <string>

#include "leakd/plant/plant.hpp"

namespace leakd::hal {
namespace {

constexpr std::int64_t max_count = 1'000'000'000'000;

void read_sim(common::YamlMap m, SimSettings& s, const std::string& file) {
    s.scenario = common::resolve_config_path(file, m.string("scenario", ""));
    if (auto f = m.optional_map("faults")) {
        s.error_every_n = f->integer("error_every_n", 0, 0, max_count);
        s.error_burst = f->integer("error_burst", 1, 1, max_count);
        if (s.error_every_n > 0 && s.error_burst >= s.error_every_n)
            f->fail("error_burst", "must be less than error_every_n (" +
                                       std::to_string(s.error_every_n) +
                                       "), or no read would succeed");
        s.errors_from_cycle = f->integer("errors_from_cycle", 0, 0, max_count);
        s.lost_at_cycle = f->integer("lost_at_cycle", -1, -1, max_count);
        s.lost_for_cycles = f->integer("lost_for_cycles", 0, 0, max_count);
        s.slow_from_cycle = f->integer("slow_from_cycle", -1, -1, max_count);
        s.slow_cycles = f->integer("slow_cycles", 0, 0, max_count);
        // At most 10 s a read: longer would be the watchdog's business, not a slow cycle.
        s.slow_read_s = f->number("slow_read_s", 0.0, common::Range::closed(0.0, 10.0));
        f->finish();
    }
    m.finish();
}

void read(common::YamlMap& m, common::DaqConfig& daq, const common::DaqReadContext& context) {
    SimSettings s;
    if (auto section = m.optional_map("sim")) read_sim(*section, s, context.config_file);
    daq.driver_settings[SimSettings::driver] = s;
}

std::optional<common::PlantCheckFailure> check_plant(const plant::PlantConfig& p) {
    try {
        plant::validate(p);
    } catch (const plant::PlantError& e) {
        return common::PlantCheckFailure{e.key(), e.message()};
    }
    return std::nullopt;
}

}  // namespace

common::DaqDriverReader sim_settings_reader() {
    return {SimSettings::driver, common::BoardConfig{8, 8, 16}, read, check_plant};
}

}  // namespace leakd::hal
