// The `plant:` section: the simulated plant's physics, boundaries, leak valves, instruments and
// numerics (docs/configuration.md, docs/plant.md). Every key is optional: the base is the
// prototype (plant_config.hpp's initialisers) with the pipe of `pipe:`, the valves of
// `valves:` and the DAQ encoding of `daq:`. A scenario's `plant:` uses the same reader on top
// of the configured plant.

#include "leakd/plant/plant_config.hpp"

#include <optional>
#include <sstream>
#include <string>

#include "leakd/config/config_sections.hpp"
#include "leakd/config/daq_drivers.hpp"
#include "leakd/plant/water.hpp"

namespace leakd::common {
namespace {

using plant::ClosureSpec;
using plant::DownstreamSpec;
using plant::FrictionSpec;
using plant::UpstreamSpec;

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

void read_pipe(YamlMap m, plant::PipeSpec& p) {
    p.length_m = m.number("length_m", p.length_m, Range::positive());
    p.diameter_m = m.number("diameter_m", p.diameter_m, Range::positive());
    p.wall_thickness_m = m.number("wall_thickness_m", p.wall_thickness_m, Range::positive());
    p.wall_modulus_pa = m.number("wall_modulus_pa", p.wall_modulus_pa, Range::positive());
    p.gravity_ms2 = m.number("gravity_ms2", p.gravity_ms2, Range::positive());
    if (m.has("wave_speed_ms")) p.wave_speed_ms = m.number("wave_speed_ms", Range::positive());
    if (auto fluid = m.optional_map("fluid")) {
        p.density_kgm3 = fluid->number("density_kgm3", p.density_kgm3, Range::positive());
        p.bulk_modulus_pa = fluid->number("bulk_modulus_pa", p.bulk_modulus_pa, Range::positive());
        p.kinematic_viscosity_m2s =
            fluid->number("kinematic_viscosity_m2s", p.kinematic_viscosity_m2s, Range::positive());
        fluid->finish();
    }
    m.finish();
}

void read_friction(YamlMap m, FrictionSpec& f) {
    f.model = m.choice<FrictionSpec::Model>("model", f.model,
                                            {{"swamee_jain", FrictionSpec::Model::swamee_jain},
                                             {"constant", FrictionSpec::Model::constant}});
    if (f.model == FrictionSpec::Model::constant)
        f.f = m.number("f", f.f, Range{0.0, 1.0, false, false});
    else
        f.roughness_m = m.number("roughness_m", f.roughness_m, Range{0.0, 0.01, false, false});
    m.finish();
}

void read_upstream(YamlMap m, UpstreamSpec& u) {
    u.kind = m.choice<UpstreamSpec::Kind>(
        "type", u.kind,
        {{"pump", UpstreamSpec::Kind::pump}, {"reservoir", UpstreamSpec::Kind::reservoir}});
    if (u.kind == UpstreamSpec::Kind::reservoir) {
        u.head_m = m.number("head_m", u.head_m, Range::any());
    } else {
        plant::PumpSpec& p = u.pump;
        p.suction_head_m = m.number("suction_head_m", p.suction_head_m, Range::any());
        p.shutoff_head_m = m.number("shutoff_head_m", p.shutoff_head_m, Range::positive());
        p.linear_coeff = m.number("linear_coeff", p.linear_coeff, Range::any());
        p.quadratic_coeff = m.number("quadratic_coeff", p.quadratic_coeff, Range::non_negative());
        p.acceleration_time_s =
            m.number("acceleration_time_s", p.acceleration_time_s, Range::non_negative());
    }
    m.finish();
}

void read_closure(YamlMap m, ClosureSpec& c) {
    c.law = m.choice<ClosureSpec::Law>("law", c.law,
                                       {{"none", ClosureSpec::Law::none},
                                        {"linear_flow", ClosureSpec::Law::linear_flow},
                                        {"orifice", ClosureSpec::Law::orifice}});
    c.t_s = m.number("t_s", c.t_s, Range::non_negative());
    c.duration_s = m.number("duration_s", c.duration_s, Range::non_negative());
    if (c.law == ClosureSpec::Law::orifice)
        c.exponent = m.number("exponent", c.exponent, Range{0.0, 10.0, true, false});
    m.finish();
}

void read_downstream(YamlMap m, DownstreamSpec& d) {
    d.kind = m.choice<DownstreamSpec::Kind>("type", d.kind,
                                            {{"outlet", DownstreamSpec::Kind::outlet},
                                             {"demand", DownstreamSpec::Kind::demand},
                                             {"valve", DownstreamSpec::Kind::valve}});
    switch (d.kind) {
        case DownstreamSpec::Kind::outlet:
            d.tank_head_m = m.number("tank_head_m", d.tank_head_m, Range::any());
            d.loss_coeff = m.number("loss_coeff", d.loss_coeff, Range::non_negative());
            break;
        case DownstreamSpec::Kind::demand:
            d.flow_m3s = m.number("flow_m3s", d.flow_m3s, Range::any());
            break;
        case DownstreamSpec::Kind::valve:
            d.flow_m3s = m.number("flow_m3s", d.flow_m3s, Range::non_negative());
            d.downstream_head_m = m.number("downstream_head_m", d.downstream_head_m, Range::any());
            if (auto c = m.optional_map("closure")) read_closure(*c, d.closure);
            break;
    }
    m.finish();
}

}  // namespace

void read_sensor_overrides(YamlMap m, plant::SensorSpec& s) {
    s.range_min = m.number("range_min", s.range_min, Range::any());
    s.range_max = m.number("range_max", s.range_max, Range::any());
    if (!(s.range_min < s.range_max))
        m.fail(m.has("range_max") ? "range_max" : "range_min", "range_max must exceed range_min");
    // The lag is given one way or the other; either replaces what a lower layer (the
    // configured plant under a scenario) gave.
    if (m.has("rise_time_s") && m.has("time_constant_s"))
        m.fail("time_constant_s",
               "give either rise_time_s (the 10-90 % rise) or time_constant_s (tau = rise / ln 9), "
               "not both");
    if (m.has("time_constant_s")) {
        s.time_constant_s = m.number("time_constant_s", Range::non_negative());
        s.rise_time_s = 0.0;
    }
    if (m.has("rise_time_s")) {
        s.rise_time_s = m.number("rise_time_s", Range::non_negative());
        s.time_constant_s = 0.0;
    }
    s.update_period_s = m.number("update_period_s", s.update_period_s, Range::non_negative());
    s.noise_std = m.number("noise_std", s.noise_std, Range::non_negative());
    s.slow_noise_std = m.number("slow_noise_std", s.slow_noise_std, Range::non_negative());
    s.slow_noise_time_s = m.number("slow_noise_time_s", s.slow_noise_time_s, Range::positive());
    s.speed_gain = m.number("speed_gain", s.speed_gain, Range::non_negative());
    s.bias = m.number("bias", s.bias, Range::any());
    s.gain_error = m.number("gain_error", s.gain_error, Range::closed(-0.5, 0.5));
    s.quantum = m.number("quantum", s.quantum, Range::non_negative());
    if (s.quantum > s.range_max - s.range_min)
        m.fail("quantum", "a quantum of " + fmt(s.quantum) + " exceeds the instrument's span (" +
                              fmt(s.range_max - s.range_min) + ")");
    s.hold_s = m.number("hold_s", s.hold_s, Range::non_negative());
    m.finish();
}

void read_channel_overrides(YamlMap& sensors, plant::PlantConfig& p) {
    for (std::size_t i = 0; i < plant::channel_count; ++i) {
        const std::string name(plant::channel_name(static_cast<plant::Channel>(i)));
        if (auto c = sensors.optional_map(name)) read_sensor_overrides(*c, p.sensors.channels[i]);
    }
    for (std::size_t i = 0; i < plant::temperature_count; ++i) {
        const std::string name(plant::temperature_name(i));
        auto c = sensors.optional_map(name);
        if (!c) continue;
        if (!p.sensors.temperatures[i]) {
            std::string why = "the plant has no " + name;
            why += " transmitter: the configuration's daq.inputs.";
            why += name;
            why += " is not configured";
            sensors.fail(name, why);
        }
        read_sensor_overrides(*c, *p.sensors.temperatures[i]);
    }
}

void read_plant_overrides(YamlMap m, plant::PlantConfig& p) {
    if (auto pipe = m.optional_map("pipe")) read_pipe(*pipe, p.pipe);
    p.reaches = static_cast<int>(m.integer("reaches", p.reaches, 2, 100000));
    if (auto f = m.optional_map("friction")) read_friction(*f, p.friction);
    if (auto u = m.optional_map("upstream")) read_upstream(*u, p.upstream);
    if (auto d = m.optional_map("downstream")) read_downstream(*d, p.downstream);
    p.leak_opening_s = m.number("leak_opening_s", p.leak_opening_s, Range::non_negative());

    if (m.has("valve_emitter_coeff")) {
        const double c = m.number("valve_emitter_coeff", Range::non_negative());
        for (auto& v : p.valves)
            v.emitter_coeff = c;
    }
    if (auto valves = m.optional_map("valves")) {
        for (const std::string& name : valves->keys()) {
            plant::ValveSpec* spec = nullptr;
            for (auto& v : p.valves)
                if (v.name == name) spec = &v;
            if (!spec) valves->fail(name, "no valve named '" + name + "' in valves:");
            YamlMap vm = valves->map(name);
            spec->emitter_coeff =
                vm.number("emitter_coeff", spec->emitter_coeff, Range::non_negative());
            vm.finish();
        }
        valves->finish();
    }

    p.fluid_temperature_c =
        m.number("fluid_temperature_c", p.fluid_temperature_c,
                 Range::closed(plant::min_water_temperature_c, plant::max_water_temperature_c));
    if (auto s = m.optional_map("sensors")) {
        read_channel_overrides(*s, p);
        p.sensors.saturation_low_ma =
            s->number("saturation_low_ma", p.sensors.saturation_low_ma, Range::closed(0.0, 30.0));
        p.sensors.saturation_high_ma =
            s->number("saturation_high_ma", p.sensors.saturation_high_ma, Range::closed(0.0, 30.0));
        if (!(p.sensors.saturation_low_ma < p.sensors.saturation_high_ma))
            s->fail("saturation_high_ma", "must exceed saturation_low_ma");
        s->finish();
    }
    if (auto f = m.optional_map("faults")) {
        plant::FaultDefaults& d = p.sensors.faults;
        d.open_loop_ma = f->number("open_loop_ma", d.open_loop_ma, Range::closed(0.0, 3.6));
        d.short_ma = f->number("short_ma", d.short_ma, Range::closed(21.0, 50.0));
        d.spike_amplitude = f->number("spike_amplitude", d.spike_amplitude, Range::positive());
        d.spike_width_s = f->number("spike_width_s", d.spike_width_s, Range::positive());
        d.spike_interval_s = f->number("spike_interval_s", d.spike_interval_s, Range::positive());
        d.drift_rate = f->number("drift_rate", d.drift_rate, Range::any());
        f->finish();
    }
    if (auto n = m.optional_map("numerics")) {
        p.numerics.friction_table_points = static_cast<int>(
            n->integer("friction_table_points", p.numerics.friction_table_points, 2, 10'000'000));
        p.numerics.friction_table_max_velocity_ms =
            n->number("friction_table_max_velocity_ms", p.numerics.friction_table_max_velocity_ms,
                      Range::positive());
        n->finish();
    }
    m.finish();
}

plant::PlantConfig base_plant_config(const Config& c) {
    plant::PlantConfig p;
    const core::PipeParameters& pipe = c.engine.pipe;
    p.pipe.length_m = pipe.length_m;
    p.pipe.diameter_m = pipe.diameter_m;
    p.pipe.wall_thickness_m = pipe.wall_thickness_m;
    p.pipe.wall_modulus_pa = pipe.wall_modulus_pa;
    p.pipe.density_kgm3 = pipe.density_kgm3;
    p.pipe.bulk_modulus_pa = pipe.bulk_modulus_pa;
    p.pipe.gravity_ms2 = pipe.gravity_ms2;
    p.pipe.kinematic_viscosity_m2s = pipe.kinematic_viscosity_m2s;
    p.pipe.wave_speed_ms = pipe.wave_speed_ms;
    const double default_coeff = plant::ValveSpec{}.emitter_coeff;
    for (const ValveConfig& v : c.valves)
        p.valves.push_back({v.name, v.position_m, v.opening_time_s, default_coeff});
    // The instruments span what the DAQ scales, and the encoding is the DAQ's own.
    for (std::size_t i = 0; i < plant::channel_count; ++i) {
        const DaqInputConfig& in = c.daq.inputs[i];
        p.sensors.channels[i].range_min = in.at_4ma;
        p.sensors.channels[i].range_max = in.at_20ma;
        p.sensors.daq.volts_per_ma[i] = in.volts_per_ma;
        p.sensors.daq.offset_v[i] = in.offset_v;
    }
    // The temperature transmitters the DAQ has inputs for, spanning them.
    for (std::size_t i = 0; i < plant::temperature_count; ++i) {
        const std::optional<DaqInputConfig>& in = c.daq.temperature_inputs[i];
        if (!in) continue;
        plant::SensorSpec t = plant::temperature_transmitter();
        t.range_min = in->at_4ma;
        t.range_max = in->at_20ma;
        p.sensors.temperatures[i] = t;
        p.sensors.daq.temperature_volts_per_ma[i] = in->volts_per_ma;
        p.sensors.daq.temperature_offset_v[i] = in->offset_v;
    }
    p.sensors.daq.ai_min_v = c.daq.ai_span.min_v;
    p.sensors.daq.ai_max_v = c.daq.ai_span.max_v;
    p.sensors.daq.bits = c.daq.board.bits;
    return p;
}

std::optional<plant::PlantConfig> load_plant_section(std::optional<YamlMap> section,
                                                     const Config& config) {
    if (!section) return std::nullopt;
    plant::PlantConfig p = base_plant_config(config);
    read_plant_overrides(*section, p);
    // The plant's own model checks it (the grid, the friction table, ...): the sim driver's, when
    // the program has it (daq_drivers.hpp).
    for (const auto& reader : daq_driver_readers()) {
        if (!reader.check_plant) continue;
        const auto failure = reader.check_plant(p);
        if (!failure) continue;
        // Locate "plant.a.b" in the section, as deep as the file has it.
        const std::string prefix = "plant.";
        if (failure->key.rfind(prefix, 0) != 0)
            section->fail_here(failure->key + ": " + failure->message);
        YamlMap m = *section;
        std::string rest = failure->key.substr(prefix.size());
        for (std::size_t dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
            const std::string head = rest.substr(0, dot);
            if (!m.node()[head].IsMap()) break;
            m = m.map(head);
            rest = rest.substr(dot + 1);
        }
        throw ConfigError(m.location_of(rest), failure->key, failure->message);
    }
    return p;
}

}  // namespace leakd::common
