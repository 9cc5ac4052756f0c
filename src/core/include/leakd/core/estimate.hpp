#pragma once
// What the engine reports for every sample.

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include "leakd/core/sample.hpp"

namespace leakd::core {

enum class EngineState : std::uint8_t { starting, monitoring, leak, isolated, fault };

/// STARTING, MONITORING, LEAK, ISOLATED, FAULT (the names of the contracts).
std::string_view state_name(EngineState s);

/// Things that happened at this sample (bit flags).
namespace event {
inline constexpr std::uint32_t state_changed = 1u << 0;
inline constexpr std::uint32_t alarm = 1u << 1;         ///< leak alarm raised
inline constexpr std::uint32_t isolated = 1u << 2;      ///< position settled (window full)
inline constexpr std::uint32_t fault_begin = 1u << 3;   ///< a channel failed
inline constexpr std::uint32_t fault_end = 1u << 4;     ///< all channels good again
inline constexpr std::uint32_t fault_change = 1u << 5;  ///< the set of failed channels changed
inline constexpr std::uint32_t acknowledged = 1u << 6;
inline constexpr std::uint32_t rearmed = 1u << 7;
inline constexpr std::uint32_t gap_bridged = 1u << 8;  ///< a failed sample held over, no fault
}  // namespace event

struct Estimate {
    static constexpr double none = std::numeric_limits<double>::quiet_NaN();

    double t_s = 0.0;
    std::uint64_t sample_index = 0;

    // filtered measurements (31)
    double q_in_m3s = none, q_out_m3s = none, h_in_m = none, h_out_m = none;
    // observer outputs (13) and residuals (14)
    double q_in_hat_m3s = none, q_out_hat_m3s = none;
    double r_in_m3s = none, r_out_m3s = none;
    // detection (16)
    double phi = none;        ///< Φ(k), (m³/s)²
    double threshold = none;  ///< a
    // friction
    double friction = none;         ///< in use by the observer (f̂, or frozen)
    double friction_in = none;      ///< (26), NaN when guarded
    double friction_out = none;     ///< (27)
    double friction_frozen = none;  ///< (29), after the alarm
    /// After the alarm: the friction law's exponent in use beyond its shape's (0: the shape's),
    /// and the data's, used or not, with its standard error (docs/algorithm.md, "The law's
    /// exponent"; none without an operating-point change).
    double friction_exponent_shift = none;
    double friction_exponent_learnt = none;
    double friction_exponent_learnt_std = none;
    /// ... and the exponent's standard uncertainty the interval counts (docs/algorithm.md,
    /// "The exponent's uncertainty"; 0 with the paper's scalar f).
    double friction_exponent_std = none;
    // alarm and isolation
    EngineState state = EngineState::starting;
    std::uint32_t events = 0;
    bool acknowledged = false;
    double alarm_t_s = none;
    double phi_at_alarm = none;
    double position_m = none;       ///< this sample's position estimate (equivalent length)
    double position_mean_m = none;  ///< mean over the isolation window
    double position_std_m = none;
    double position_real_m = none;  ///< position_mean_m on the real pipe
    double position_ci95_m = none;  ///< steady_state isolation: 95 % half-width
    /// The equations place the leak outside the pipe beyond their uncertainty: no position is
    /// reported (position_mean_m is NaN); check the instruments.
    bool position_outside = false;
    double position_unclamped_m = none;   ///< the solution as computed, inside the pipe or not
    double leak_flow_m3s = none;          ///< (20)
    double leak_flow_balance_m3s = none;  ///< window mean of Qin − Qout
    double flow_offset_m3s = none;        ///< learnt differential offset of the meters (frozen)
    double phi_std = none;                ///< learnt spread of Φ in leak-free operation
    /// MONITORING: the balance guard holds the leak-free learning (the meters' balance stepped
    /// beyond what its learnt noise explains: docs/algorithm.md, "A step in the balance").
    bool learning_held = false;
    std::array<ChannelStatus, channel_count> status{};
    std::uint8_t fault_mask = 0;  ///< bit i: channel i failed
};

}  // namespace leakd::core
