#pragma once
// Commands from the supervisor to the real-time loop and their results, through lock-free
// SPSC queues: plain structs, so that neither side allocates.

#include <cstdint>
#include <limits>
#include <string_view>

#include "leakd/daemon/snapshot.hpp"

namespace leakd::daemon {

enum class RtCommandKind : std::uint8_t { valve, ack, rearm };

struct RtCommand {
    std::uint64_t token = 0;  ///< the supervisor's, echoed in the result
    RtCommandKind kind = RtCommandKind::valve;
    bool all_outputs = false;           ///< valve: every output (closing only)
    std::uint8_t output = 0;            ///< valve: index in the OutputFrame
    double open_percent = 0.0;          ///< valve: 0..100
    std::uint64_t duration_cycles = 0;  ///< valve, opening: cycles until it closes by itself
};

/// Why the loop refused a command (the supervisor turns it into the reply's text).
enum class RtRefusal : std::uint8_t {
    none = 0,
    outputs_safe,  ///< the outputs are held safe (see safe_reason)
    alarm_active,  ///< opening a test valve while a leak alarm is raised
    starting,      ///< opening during the warm-up
    fault,         ///< opening while a signal has failed
    no_alarm,      ///< ack/rearm without an alarm
    already_acknowledged,
    no_output,  ///< the output index is not configured
};
std::string_view refusal_text(RtRefusal r);

struct RtResult {
    std::uint64_t token = 0;
    RtCommandKind kind = RtCommandKind::valve;
    bool ok = false;
    RtRefusal refusal = RtRefusal::none;
    SafeReason safe_reason = SafeReason::none;
    std::uint64_t cycle = 0;  ///< when it was applied
    double t_s = 0.0;
    double expires_t_s = std::numeric_limits<double>::quiet_NaN();  ///< valve, opening
};

}  // namespace leakd::daemon
