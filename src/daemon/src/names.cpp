// The names of the daemon's enums, as the protocol, the recording and the log spell them.

#include "leakd/daemon/rt_command.hpp"
#include "leakd/daemon/snapshot.hpp"

namespace leakd::daemon {

std::string_view safe_reason_name(SafeReason r) {
    switch (r) {
        case SafeReason::none:
            return "none";
        case SafeReason::daq_failures:
            return "daq_failures";
        case SafeReason::device_lost:
            return "device_lost";
        case SafeReason::deadline_misses:
            return "deadline_misses";
        case SafeReason::shutdown:
            return "shutdown";
    }
    return "unknown";
}

std::string_view valve_change_name(ValveChange c) {
    switch (c) {
        case ValveChange::none:
            return "none";
        case ValveChange::command:
            return "command";
        case ValveChange::expired:
            return "expired";
        case ValveChange::safe:
            return "safe";
    }
    return "unknown";
}

std::string_view refusal_text(RtRefusal r) {
    switch (r) {
        case RtRefusal::none:
            return "";
        case RtRefusal::outputs_safe:
            return "the outputs are held at their safe values";
        case RtRefusal::alarm_active:
            return "a leak alarm is active: no valve may be opened until it is re-armed "
                   "(closing is allowed)";
        case RtRefusal::starting:
            return "the detector is warming up (STARTING): a leak opened now would be taken "
                   "into the friction estimate; wait for MONITORING";
        case RtRefusal::fault:
            return "a signal has failed (FAULT): the detector could not see the test";
        case RtRefusal::no_alarm:
            return "there is no leak alarm";
        case RtRefusal::already_acknowledged:
            return "the alarm is acknowledged already";
        case RtRefusal::no_output:
            return "no such output";
    }
    return "refused";
}

}  // namespace leakd::daemon
