// Checks of a PlantConfig that need no scenario: the grid, friction, boundaries, valves,
// instruments and DAQ encoding. The Plant constructor runs them; the configuration loader too.

#include <cmath>
#include <string>

#include "friction_table.hpp"
#include "grid.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/plant/water.hpp"

namespace leakd::plant {
namespace {

void finite(double v, const std::string& key) {
    if (!std::isfinite(v)) throw PlantError(key, "must be a finite number");
}
void non_negative(double v, const std::string& key) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw PlantError(key, "must be a finite number >= 0");
}
void positive(double v, const std::string& key) {
    if (!(v > 0.0) || !std::isfinite(v)) throw PlantError(key, "must be a positive finite number");
}

void check_sensor(const SensorSpec& x, const std::string& key) {
    finite(x.range_min, key + ".range_min");
    finite(x.range_max, key + ".range_max");
    if (!(x.range_min < x.range_max)) throw PlantError(key + ".range_max", "must exceed range_min");
    non_negative(x.rise_time_s, key + ".rise_time_s");
    non_negative(x.time_constant_s, key + ".time_constant_s");
    if (x.rise_time_s > 0.0 && x.time_constant_s > 0.0)
        throw PlantError(key + ".time_constant_s",
                         "give either rise_time_s or time_constant_s (t_r = tau * ln 9), not both");
    non_negative(x.update_period_s, key + ".update_period_s");
    non_negative(x.noise_std, key + ".noise_std");
    non_negative(x.slow_noise_std, key + ".slow_noise_std");
    positive(x.slow_noise_time_s, key + ".slow_noise_time_s");
    non_negative(x.speed_gain, key + ".speed_gain");
    finite(x.bias, key + ".bias");
    if (!(std::abs(x.gain_error) <= 0.5))
        throw PlantError(key + ".gain_error",
                         "must be within -0.5 to 0.5 (a span error of at most 50 %)");
    non_negative(x.quantum, key + ".quantum");
    if (x.quantum > x.range_max - x.range_min)
        throw PlantError(key + ".quantum", "exceeds the instrument's span");
    non_negative(x.hold_s, key + ".hold_s");
}

}  // namespace

void validate(const PlantConfig& c) {
    const detail::Grid g = detail::make_grid(c);
    (void)detail::FrictionTable(c.friction, g, c.numerics);

    if (c.upstream.kind == UpstreamSpec::Kind::pump) {
        const PumpSpec& p = c.upstream.pump;
        finite(p.suction_head_m, "plant.upstream.suction_head_m");
        positive(p.shutoff_head_m, "plant.upstream.shutoff_head_m");
        finite(p.linear_coeff, "plant.upstream.linear_coeff");
        non_negative(p.quadratic_coeff, "plant.upstream.quadratic_coeff");
        non_negative(p.acceleration_time_s, "plant.upstream.acceleration_time_s");
    } else {
        finite(c.upstream.head_m, "plant.upstream.head_m");
    }
    const DownstreamSpec& d = c.downstream;
    finite(d.tank_head_m, "plant.downstream.tank_head_m");
    non_negative(d.loss_coeff, "plant.downstream.loss_coeff");
    finite(d.flow_m3s, "plant.downstream.flow_m3s");
    finite(d.downstream_head_m, "plant.downstream.downstream_head_m");
    if (d.kind == DownstreamSpec::Kind::valve) {
        non_negative(d.flow_m3s, "plant.downstream.flow_m3s");
        non_negative(d.closure.t_s, "plant.downstream.closure.t_s");
        non_negative(d.closure.duration_s, "plant.downstream.closure.duration_s");
        positive(d.closure.exponent, "plant.downstream.closure.exponent");
    }
    non_negative(c.leak_opening_s, "plant.leak_opening_s");

    for (std::size_t i = 0; i < c.valves.size(); ++i) {
        const ValveSpec& v = c.valves[i];
        const std::string key = "plant.valves." + v.name;
        if (v.name.empty()) throw PlantError("valves[" + std::to_string(i) + "].name", "is empty");
        if (!(v.position_m >= 0.0 && v.position_m <= c.pipe.length_m))
            throw PlantError(
                "valves[" + std::to_string(i) + "].position_m",
                "lies outside the pipe (0 to " + std::to_string(c.pipe.length_m) + " m)");
        non_negative(v.stroke_time_s, "valves[" + std::to_string(i) + "].opening_time_s");
        non_negative(v.emitter_coeff, key + ".emitter_coeff");
    }

    const SensorsSpec& s = c.sensors;
    for (std::size_t i = 0; i < channel_count; ++i) {
        const std::string name(channel_name(static_cast<Channel>(i)));
        check_sensor(s.channels[i], "plant.sensors." + name);
        positive(s.daq.volts_per_ma[i], "daq.inputs." + name + ".volts_per_ma");
        finite(s.daq.offset_v[i], "daq.inputs." + name + ".offset_v");
    }
    for (std::size_t i = 0; i < temperature_count; ++i) {
        if (!s.temperatures[i]) continue;
        const std::string name(temperature_name(i));
        check_sensor(*s.temperatures[i], "plant.sensors." + name);
        positive(s.daq.temperature_volts_per_ma[i], "daq.inputs." + name + ".volts_per_ma");
        finite(s.daq.temperature_offset_v[i], "daq.inputs." + name + ".offset_v");
    }
    if (!(c.fluid_temperature_c >= min_water_temperature_c &&
          c.fluid_temperature_c <= max_water_temperature_c))
        throw PlantError("plant.fluid_temperature_c", "must lie in [0, 100] °C (liquid water)");
    if (!(s.saturation_low_ma < s.saturation_high_ma))
        throw PlantError("plant.sensors.saturation_high_ma", "must exceed saturation_low_ma");
    if (!(s.daq.ai_min_v < s.daq.ai_max_v)) throw PlantError("daq.ai", "the AI span is empty");
    if (s.daq.bits < 1 || s.daq.bits > 31) throw PlantError("daq.board.bits", "must be in [1, 31]");
    const FaultDefaults& f = s.faults;
    non_negative(f.open_loop_ma, "plant.faults.open_loop_ma");
    non_negative(f.short_ma, "plant.faults.short_ma");
    positive(f.spike_amplitude, "plant.faults.spike_amplitude");
    positive(f.spike_width_s, "plant.faults.spike_width_s");
    positive(f.spike_interval_s, "plant.faults.spike_interval_s");
    finite(f.drift_rate, "plant.faults.drift_rate");
}

}  // namespace leakd::plant
