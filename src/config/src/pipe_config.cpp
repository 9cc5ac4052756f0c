// The `pipe:` section: the physical pipe (docs/algorithm.md (1)–(3), "The prototype") and its
// position map.

#include "leakd/config/config_sections.hpp"

namespace leakd::common {

void load_pipe_section(YamlMap pipe, core::EngineConfig& engine) {
    core::PipeParameters& p = engine.pipe;
    p.length_m = pipe.number("length_m", Range::positive());
    p.diameter_m = pipe.number("diameter_m", Range::positive());
    p.wall_thickness_m = pipe.number("wall_thickness_m", Range::positive());
    p.wall_modulus_pa = pipe.number("wall_modulus_pa", Range::positive());
    p.gravity_ms2 = pipe.number("gravity_ms2", Range::positive());
    p.wave_speed_ms = pipe.optional_number("wave_speed_ms", Range::positive());
    YamlMap fluid = pipe.map("fluid");
    p.density_kgm3 = fluid.number("density_kgm3", Range::positive());
    p.bulk_modulus_pa = fluid.number("bulk_modulus_pa", Range::positive());
    p.kinematic_viscosity_m2s = fluid.number("kinematic_viscosity_m2s", Range::positive());
    fluid.finish();

    engine.position_map.clear();
    for (YamlMap pair : pipe.list("positions", false)) {
        core::PositionPair pp;
        pp.real_m = pair.number("real_m", Range::non_negative());
        pp.equivalent_m = pair.number("equivalent_m", Range::non_negative());
        if (!engine.position_map.empty()) {
            const auto& prev = engine.position_map.back();
            if (!(pp.real_m > prev.real_m))
                pair.fail("real_m", "positions must increase: " + std::to_string(pp.real_m) +
                                        " m follows " + std::to_string(prev.real_m) + " m");
            if (!(pp.equivalent_m > prev.equivalent_m))
                pair.fail("equivalent_m",
                          "positions must increase: " + std::to_string(pp.equivalent_m) +
                              " m follows " + std::to_string(prev.equivalent_m) + " m");
        }
        if (pp.equivalent_m > p.length_m)
            pair.fail("equivalent_m",
                      "beyond the pipe's equivalent length " + std::to_string(p.length_m) + " m");
        pair.finish();
        engine.position_map.push_back(pp);
    }
    if (engine.position_map.size() == 1)
        pipe.fail("positions", "needs at least two (real, equivalent) pairs, e.g. both sensors");
    pipe.finish();
}

std::vector<ValveConfig> load_valves_section(const std::vector<YamlMap>& valves,
                                             const core::PositionMap& map) {
    std::vector<ValveConfig> out;
    for (YamlMap v : valves) {
        ValveConfig c;
        c.name = v.string("name");
        if (c.name.empty()) v.fail("name", "must not be empty");
        for (const auto& other : out)
            if (other.name == c.name) v.fail("name", "'" + c.name + "' is configured twice");
        c.position_m = v.number("position_m", Range::non_negative());
        c.real_m = v.number("real_m", map.to_real(c.position_m), Range::non_negative());
        c.diameter_m = v.number("diameter_m", Range::positive());
        c.opening_time_s = v.number("opening_time_s", Range::non_negative());
        v.finish();
        out.push_back(c);
    }
    return out;
}

}  // namespace leakd::common
