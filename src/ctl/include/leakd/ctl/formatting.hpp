#pragma once
// What leakctl shows a person: the status as a table, a watch line per second, and one line
// per event. Flows in L/s (what operators read on the prototype's meters), heads in m.

#include <string>

#include "leakd/protocol/protocol.hpp"

namespace leakd::ctl {

/// The `status` reply's result as a readable table (several lines, newline-terminated).
std::string status_table(const protocol::json& status);
/// One line from an `estimate` event: time, state, flows, heads, Φ against a, friction.
std::string watch_line(const protocol::json& estimate);
/// One line for an alarm, isolation, state, fault, valve, log or dropped message; empty for
/// messages that are not shown.
std::string event_line(const protocol::json& event);

}  // namespace leakd::ctl
