#pragma once
// Everything the simulated plant needs, as plain values in SI units: the pipe as the plant sees
// it, its boundaries, leak valves, friction law, sensor models and the DAQ's encoding. Loaded
// from the `plant:` section of the configuration (src/config/src/plant_config.cpp); the member
// initialisers are the prototype's values (docs/plant.md says how each was chosen) so that a
// configuration need only state what differs.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace leakd::plant {

/// The four measured signals, in the order of leakd::core::Channel (the plant does not include
/// the core: it is the independent model that checks it).
enum class Channel : std::uint8_t { q_in = 0, q_out = 1, h_in = 2, h_out = 3 };
inline constexpr std::size_t channel_count = 4;
/// The optional water-temperature transmitters, t_in then t_out.
inline constexpr std::size_t temperature_count = 2;

inline constexpr std::string_view channel_name(Channel c) {
    constexpr std::array<std::string_view, channel_count> names{"q_in", "q_out", "h_in", "h_out"};
    return names[static_cast<std::size_t>(c)];
}
/// "t_in" (index 0) or "t_out" (index 1), as in `daq.inputs` and `plant.sensors`.
inline constexpr std::string_view temperature_name(std::size_t i) {
    constexpr std::array<std::string_view, temperature_count> names{"t_in", "t_out"};
    return names[i];
}

/// The pipe between the sensor pairs, straight and horizontal (equivalent length).
struct PipeSpec {
    double length_m = 85.0;                 ///< Z, equivalent length between the sensors
    double diameter_m = 0.0635;             ///< D, inner diameter
    double wall_thickness_m = 0.00635;      ///< e
    double wall_modulus_pa = 1.38e9;        ///< E
    double density_kgm3 = 1000.0;           ///< ρ
    double bulk_modulus_pa = 2.2e9;         ///< K of the water
    double gravity_ms2 = 9.81;              ///< g
    double kinematic_viscosity_m2s = 1e-6;  ///< ν
    std::optional<double> wave_speed_ms;    ///< b; absent: from the above by docs/algorithm.md (3)
};

/// Quasi-steady friction, evaluated on every reach from its own flow.
struct FrictionSpec {
    enum class Model : std::uint8_t { constant, swamee_jain };
    Model model = Model::swamee_jain;
    double f = 0.021;             ///< constant: the Darcy friction factor
    double roughness_m = 4.4e-5;  ///< swamee_jain: absolute roughness ε (f = 0.0214 at 4.6 L/s)
};

/// Centrifugal pump on a variable-frequency drive. Head curve at relative speed s by the
/// affinity laws: H_pump(Q, s) = s²·H0 + s·a1·Q − a2·Q|Q|, added to the suction head.
struct PumpSpec {
    double suction_head_m = 1.383;      ///< head at the pump's suction (supply tank level)
    double shutoff_head_m = 9.0;        ///< H0: head rise at zero flow and full speed
    double linear_coeff = 0.0;          ///< a1, s/m²
    double quadratic_coeff = 1.3525e5;  ///< a2, s²/m⁵ (includes the loss up to the inlet sensors)
    double acceleration_time_s = 50.0;  ///< VFD ramp: time from 0 to full speed
};

struct UpstreamSpec {
    enum class Kind : std::uint8_t { pump, reservoir };
    Kind kind = Kind::pump;
    PumpSpec pump;
    double head_m = 5.0;  ///< reservoir: constant head at the inlet sensors
};

/// How a downstream valve closes (textbook water-hammer cases).
struct ClosureSpec {
    enum class Law : std::uint8_t {
        none,         ///< the valve stays as it is
        linear_flow,  ///< the flow is prescribed, falling linearly to 0 (TSNet's end valve)
        orifice,      ///< Q = Cv·τ(t)·√(H − H_d), τ = (1 − (t − t_s)/duration)^exponent
    };
    Law law = Law::none;
    double t_s = 0.0;         ///< closure starts
    double duration_s = 0.0;  ///< 0 = instantaneous
    double exponent = 1.0;    ///< orifice law only
};

struct DownstreamSpec {
    enum class Kind : std::uint8_t {
        outlet,  ///< into a tank through a loss: H = tank_head + K·Q|Q| (the prototype)
        demand,  ///< a fixed flow drawn at the outlet sensors
        valve,   ///< a valve discharging to downstream_head_m, with a closure law
    };
    Kind kind = Kind::outlet;
    double tank_head_m = 0.3;        ///< outlet: the tank's head (K = 0 makes it a reservoir)
    double loss_coeff = 4.2533e4;    ///< outlet: K, s²/m⁵
    double flow_m3s = 0.0046;        ///< demand: the flow; valve: its flow before the closure
    double downstream_head_m = 0.0;  ///< valve: head it discharges against
    ClosureSpec closure;             ///< valve only
};

/// A leak-test valve on the pipe (V-1..V-3 on the prototype).
struct ValveSpec {
    std::string name;
    double position_m = 0.0;        ///< equivalent-length position (the nearest node is used)
    double stroke_time_s = 30.0;    ///< actuator: full stroke, 0 → 100 %
    double emitter_coeff = 5.0e-5;  ///< C at 100 % opening, m^2.5/s: Q_L = C·opening·√H
};

/// One instrument: what it measures and how it errs. Noise levels are those at full pump
/// speed; at speed s they are scaled by (1 + speed_gain·s)/(1 + speed_gain). The chain, in
/// order (docs/plant.md §5): lag, refresh, noise, bias, faults, quantum, hold, 4–20 mA, DAQ.
struct SensorSpec {
    double range_min = 0.0;        ///< SI value at 4 mA
    double range_max = 1.0;        ///< SI value at 20 mA
    double rise_time_s = 0.0;      ///< 10–90 % rise of a first-order lag; 0 = none
    double update_period_s = 0.0;  ///< the output is refreshed this often; 0 = every plant step
    double noise_std = 0.0;        ///< white noise, SI units
    double slow_noise_std = 0.0;   ///< low-frequency (first-order Gauss–Markov) noise, SI units
    double slow_noise_time_s = 30.0;  ///< its correlation time
    double speed_gain = 1.0;          ///< how the noise grows with pump speed (see above)
    double bias = 0.0;                ///< constant offset, SI units
    /// Span (gain) error: the reading is (1 + gain_error) times the value, before the bias, as a
    /// meter calibrated a few per cent off. Two meters with different span errors differ by a
    /// fraction of the flow, not by a constant (tests/data/whut-bench).
    double gain_error = 0.0;
    /// τ of the first-order lag, the alternative to rise_time_s (t_r = τ·ln 9): a damped
    /// meter. 0 = none; at most one of the two is non-zero.
    double time_constant_s = 0.0;
    double quantum = 0.0;  ///< the reading is rounded to a multiple of this, SI units; 0 = none
    /// Sample-and-hold: the output is sampled (not averaged) every hold_s and held in between,
    /// as a SCADA or DAQ polling slower than leakd reads; 0 = none.
    double hold_s = 0.0;
};

/// The analog input chain, as the DAQ sees it: loop current through an I→V converter
/// (volts = offset_v + volts_per_ma·mA) into the board's AI range, quantised to 2^bits − 1
/// steps over it (Comedi's convention). The loader copies these from the `daq:` section so the
/// plant and the HAL agree.
struct DaqEncodingSpec {
    std::array<double, channel_count> volts_per_ma{0.25, 0.25, 0.25, 0.25};  ///< 250 Ω shunts
    std::array<double, channel_count> offset_v{0.0, 0.0, 0.0, 0.0};
    /// The same for the temperature inputs t_in, t_out (used when they are present).
    std::array<double, temperature_count> temperature_volts_per_ma{0.25, 0.25};
    std::array<double, temperature_count> temperature_offset_v{0.0, 0.0};
    double ai_min_v = -10.0;
    double ai_max_v = 10.0;
    int bits = 16;
};

/// What a failed instrument does unless a fault entry says otherwise.
struct FaultDefaults {
    double open_loop_ma = 0.0;     ///< a broken loop carries no current (< 3.6 mA, NAMUR NE 43)
    double short_ma = 25.0;        ///< a shorted loop: the supply's current limit (> 21 mA)
    double spike_amplitude = 0.5;  ///< fraction of the span
    double spike_width_s = 0.1;
    double spike_interval_s = 5.0;  ///< mean interval between spikes (Poisson)
    double drift_rate = 1e-3;       ///< fraction of the span per second
};

/// The prototype's instruments (paper: 0–6 L/s electromagnetic, 50 ms measuring period;
/// 0–7 m pressure, 60 ms rise time). Noise levels: docs/plant.md.
inline SensorSpec flow_meter() {
    return {.range_min = 0.0,
            .range_max = 0.006,
            .rise_time_s = 0.0,
            .update_period_s = 0.05,
            .noise_std = 1.0e-5,
            .slow_noise_std = 5.0e-7,
            .slow_noise_time_s = 60.0,
            .speed_gain = 1.0,
            .bias = 0.0};
}
inline SensorSpec pressure_transmitter() {
    return {.range_min = 0.0,
            .range_max = 7.0,
            .rise_time_s = 0.06,
            .update_period_s = 0.0,
            .noise_std = 3.0e-3,
            .slow_noise_std = 2.0e-4,
            .slow_noise_time_s = 60.0,
            .speed_gain = 1.0,
            .bias = 0.0};
}

/// A water-temperature transmitter (Pt100 in a thermowell, 4–20 mA): the range is the DAQ
/// input's (it replaces the 0–50 °C below), τ = 10 s, refreshed every 0.5 s, white 0.02 °C and slow
/// 0.01 °C (60 s) noise independent of the pump (docs/plant.md §6).
inline SensorSpec temperature_transmitter() {
    return {.range_min = 0.0,
            .range_max = 50.0,
            .rise_time_s = 0.0,
            .update_period_s = 0.5,
            .noise_std = 0.02,
            .slow_noise_std = 0.01,
            .slow_noise_time_s = 60.0,
            .speed_gain = 0.0,
            .bias = 0.0,
            .time_constant_s = 10.0,
            .quantum = 0.0,
            .hold_s = 0.0};
}

struct SensorsSpec {
    /// In Channel order. Defaults: electromagnetic flow meters 0–6 L/s refreshed every 50 ms,
    /// pressure transmitters 0–7 m with a 60 ms rise time (paper).
    std::array<SensorSpec, channel_count> channels{{
        flow_meter(),
        flow_meter(),
        pressure_transmitter(),
        pressure_transmitter(),
    }};
    /// The optional water-temperature transmitters t_in, t_out (°C): present when the
    /// configuration's `daq:` defines the input (the loader sets them, ranges from the input).
    std::array<std::optional<SensorSpec>, temperature_count> temperatures{};
    double saturation_low_ma = 3.8;  ///< a transmitter's output is clipped to these (NE 43)
    double saturation_high_ma = 20.5;
    DaqEncodingSpec daq;
    FaultDefaults faults;
};

/// Numerical settings that do not change the physics beyond their stated accuracy.
struct NumericsSpec {
    /// f·Q|Q| is tabulated in the flow up to this velocity (linear interpolation; relative
    /// error ≈ 0.18·(step/Q)², 1e-7 at the prototype's 1.45 m/s); beyond it, evaluated directly.
    int friction_table_points = 8192;
    double friction_table_max_velocity_ms = 8.0;
};

struct PlantConfig {
    PipeSpec pipe;
    int reaches = 68;  ///< fine grid: Δz = Z/N, time step Δz/b
    FrictionSpec friction;
    UpstreamSpec upstream;
    DownstreamSpec downstream;
    std::vector<ValveSpec> valves;  ///< from the `valves:` section, coefficients from `plant:`
    double leak_opening_s = 30.0;   ///< default opening ramp of a leak given by position
    SensorsSpec sensors;
    NumericsSpec numerics;
    /// The water's true temperature, °C, when the scenario gives no `temperature:` profile:
    /// what the temperature transmitters measure (the viscosity stays the pipe's configured one).
    double fluid_temperature_c = 20.0;
};

}  // namespace leakd::plant
