#pragma once
// The simulated pipeline: an independent fine-grid method-of-characteristics model of the pipe
// (docs/algorithm.md (1)–(2); docs/plant.md) with its pump or reservoir, outlet, leaks, leak valves
// and instruments. It shares no code with the observer in src/core: it is what checks it.
//
//   Plant plant(config, scenario);       // allocates everything, may throw PlantError
//   plant.advance(0.118);                // real-time safe: whole fine steps, no allocation
//   SensorFrame s = plant.sensors();     // what the instruments output now
//   const Truth& t = plant.truth();      // noise-free values and the leaks, for scoring
//
// Times are plant time from 0; the state starts in the steady state of the first pump speed
// (or the configured boundaries) with no leak open.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "leakd/plant/plant_config.hpp"
#include "leakd/plant/scenario.hpp"
#include "leakd/plant/water.hpp"

namespace leakd::plant {

/// A configuration or scenario the plant cannot simulate; `key` names the value at fault
/// (dotted path as in the YAML, e.g. "plant.reaches" or "leaks[1].valve").
class PlantError : public std::invalid_argument {
  public:
    PlantError(std::string key, const std::string& message);
    [[nodiscard]] const std::string& key() const { return key_; }
    [[nodiscard]] const std::string& message() const { return message_; }

  private:
    std::string key_;
    std::string message_;
};

/// Checks a configuration without a scenario (grid, friction, boundaries, valves, instruments,
/// DAQ encoding). Throws PlantError. The constructor runs it too.
void validate(const PlantConfig& config);

/// What the instruments output now, in Channel order (q_in, q_out, h_in, h_out).
struct SensorFrame {
    double t_s = 0.0;
    std::array<double, channel_count> current_ma{};    ///< loop current as the DAQ represents it
    std::array<double, channel_count> measured{};      ///< the instrument's reading, SI units,
                                                       ///< before 4–20 mA encoding
    std::array<double, channel_count> volts{};         ///< across the shunt, quantised
    std::array<std::int32_t, channel_count> counts{};  ///< ADC code, 0 .. 2^bits − 1
    /// The optional water-temperature transmitters (t_in, t_out), when the plant has them
    /// (`temperatures` true): reading in °C and loop current as the DAQ represents it.
    bool temperatures = false;
    std::array<double, temperature_count> temperature_measured_c{};
    std::array<double, temperature_count> temperature_current_ma{};
};

/// One leak of the scenario as the plant produced it (LeakEvent order).
struct LeakTruth {
    double requested_position_m = 0.0;  ///< from the scenario (the valve's position for valves)
    double position_m = 0.0;            ///< the node actually used
    std::size_t node = 0;
    double start_s = 0.0;  ///< the opening starts
    bool started = false;
    int valve = -1;                 ///< index of the valve it opens, or −1
    double opening = 0.0;           ///< 0..1 now
    double coefficient = 0.0;       ///< C at full opening, m^2.5/s (known once started)
    double nominal_flow_m3s = 0.0;  ///< C·√H under the head just before it opened
    double full_flow_m3s = 0.0;     ///< C·√H under the head now
    double flow_m3s = 0.0;          ///< the flow now
    double friction_before = 0.0;   ///< Truth::mean_friction just before it opened
};

/// Noise-free state of the plant, for tests and for scoring.
struct Truth {
    double t_s = 0.0;
    double q_in_m3s = 0.0;   ///< flow at the inlet sensors (node 0)
    double q_out_m3s = 0.0;  ///< flow at the outlet sensors (node N)
    double h_in_m = 0.0;
    double h_out_m = 0.0;
    double leak_flow_m3s = 0.0;  ///< total outflow through leaks and leak valves
    double pump_speed = 0.0;     ///< the drive's actual (ramped) speed; 0 without a pump
    double mean_friction = 0.0;  ///< flow-weighted mean f over the pipe: Σ f·|Q| / Σ |Q|
    /// The water's temperature now, °C (the scenario's profile, or fluid_temperature_c), and
    /// the kinematic viscosity the friction uses (the configured one without a profile).
    double temperature_c = 0.0;
    double kinematic_viscosity_m2s = 0.0;
    std::vector<LeakTruth> leaks;  ///< one per scenario leak
    /// Per scenario pump set point: mean_friction just before it took effect (the first: the
    /// initial state's; NaN until reached). With the leaks' friction_before this scores the
    /// detector's friction before and after an operating-point change.
    std::vector<double> friction_before_set_point;
    std::vector<double> valve_opening;             ///< per configured valve, 0..1
    std::vector<double> valve_flow_m3s;            ///< per configured valve
    std::array<FaultKind, channel_count> fault{};  ///< active sensor fault per channel
};

class Plant {
  public:
    /// Builds the grid, the friction table and the instruments and sets the initial steady
    /// state. Uses scenario.plant instead of `config` when it is set. Throws PlantError.
    Plant(const PlantConfig& config, const Scenario& scenario);
    ~Plant();
    Plant(Plant&&) noexcept;
    Plant& operator=(Plant&&) noexcept;
    Plant(const Plant&) = delete;
    Plant& operator=(const Plant&) = delete;

    /// Advances by dt_s, in whole fine steps: plant time becomes the last multiple of the fine
    /// step not after the requested time (the remainder is carried to the next call).
    /// Real-time safe: no allocation, no lock, no I/O.
    void advance(double dt_s) noexcept;
    /// The same up to an absolute time: every fine step not after t_s (nothing when t_s is
    /// not ahead). Later advance() calls count from t_s.
    void advance_to(double t_s) noexcept;

    [[nodiscard]] double time_s() const noexcept;
    [[nodiscard]] SensorFrame sensors() const noexcept;
    [[nodiscard]] const Truth& truth() const noexcept;

    /// Sets a valve's position set point (0–100 %), as the analog output would; the actuator
    /// moves towards it at 100 % per stroke time. Out-of-range values are clamped, a bad index
    /// is ignored.
    void command_valve(std::size_t valve, double open_percent) noexcept;
    [[nodiscard]] std::optional<std::size_t> valve_index(std::string_view name) const;
    [[nodiscard]] std::size_t valve_count() const noexcept;

    // The grid, for tests and plots.
    [[nodiscard]] int reaches() const noexcept;
    [[nodiscard]] double step_s() const noexcept;                  ///< fine time step Δz/b
    [[nodiscard]] double reach_length_m() const noexcept;          ///< Δz
    [[nodiscard]] double wave_speed_ms() const noexcept;           ///< b
    [[nodiscard]] std::span<const double> heads() const noexcept;  ///< H at nodes 0..N
    /// Flow at nodes 0..N on the upstream side of each node (they differ across a leak).
    [[nodiscard]] std::span<const double> flows() const noexcept;
    /// The plant's friction law, f(Q), as used on every reach (at the viscosity now).
    [[nodiscard]] double friction_factor(double q_m3s) const noexcept;
    /// The friction term f(Q)·Q|Q| as the characteristics use it (the table), for tests.
    [[nodiscard]] double friction_term(double q_m3s) const noexcept;
    [[nodiscard]] const PlantConfig& config() const noexcept;

  private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace leakd::plant
