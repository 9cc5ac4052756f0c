#include "leakd/daemon/event_publisher.hpp"

namespace leakd::daemon {
namespace {

using protocol::bit;
using protocol::json;
using protocol::Topic;

std::string state_reason(const Snapshot& s, core::EngineState previous) {
    const auto& e = s.estimate;
    if (e.events & core::event::rearmed) return "rearmed by the operator: warm-up again";
    if (e.events & core::event::alarm) return "leak alarm";
    if (e.events & core::event::isolated) return "leak isolated";
    if (e.state == core::EngineState::fault) {
        std::string why = "failed signal:";
        for (std::size_t i = 0; i < core::channel_count; ++i)
            if (e.status[i] != core::ChannelStatus::ok) {
                why += ' ';
                why += core::channel_name(static_cast<core::Channel>(i));
                why += ' ';
                why += core::status_name(e.status[i]);
            }
        return why;
    }
    if (previous == core::EngineState::fault) return "signals good again";
    if (previous == core::EngineState::starting && e.state == core::EngineState::monitoring)
        return "warm-up done";
    return "";
}

}  // namespace

std::string outputs_name(SafeReason r) {
    return r == SafeReason::none ? "normal" : "safe: " + std::string(safe_reason_name(r));
}

EventPublisher::EventPublisher(std::vector<std::string> valves) : valves_(std::move(valves)) {}

void EventPublisher::events(const Snapshot& s, std::vector<Event>& out) {
    const auto& e = s.estimate;
    auto emit = [&](protocol::TopicMask topics, const json& body) {
        out.push_back({topics, protocol::encode_body(body), s.t_s});
    };
    if (first_) {
        first_ = false;
        state_ = e.state;
        emit(bit(Topic::state), protocol::state_event(e.state, e.state, "started"));
    }
    if (e.events & core::event::alarm) emit(bit(Topic::alarm), protocol::alarm_event(e));
    if (e.events & core::event::isolated)
        emit(bit(Topic::alarm) | bit(Topic::isolation), protocol::isolation_event(e));
    if (e.events & core::event::acknowledged)
        emit(bit(Topic::alarm), protocol::acknowledged_event(e));
    if (e.events & core::event::rearmed) emit(bit(Topic::alarm), protocol::rearmed_event(e));

    for (std::size_t i = 0; i < core::channel_count; ++i) {
        if (e.status[i] == status_[i]) continue;
        const auto name = core::channel_name(static_cast<core::Channel>(i));
        const bool active = e.status[i] != core::ChannelStatus::ok;
        emit(bit(Topic::fault),
             protocol::fault_event(name, core::status_name(active ? e.status[i] : status_[i]),
                                   active));
        status_[i] = e.status[i];
    }
    if (s.safe_reason != safe_) {
        const bool active = s.safe_reason != SafeReason::none;
        emit(
            bit(Topic::fault),
            protocol::fault_event("daq", safe_reason_name(active ? s.safe_reason : safe_), active));
        safe_ = s.safe_reason;
    }
    if (e.state != state_) {
        emit(bit(Topic::state), protocol::state_event(e.state, state_, state_reason(s, state_)));
        state_ = e.state;
    }
    for (std::size_t i = 0; i < s.valve_count && i < valves_.size(); ++i) {
        if (s.valve_change[i] == ValveChange::none) continue;
        emit(bit(Topic::valve),
             protocol::valve_event(valves_[i], s.valve_percent[i], s.valve_expires_t_s[i],
                                   valve_change_name(s.valve_change[i])));
    }
}

json EventPublisher::estimate(const Snapshot& s) const {
    json m = protocol::estimate_event(s.estimate);
    json raw = json::object();
    for (std::size_t i = 0; i < core::channel_count; ++i) {
        const auto c = static_cast<core::Channel>(i);
        const std::string name(core::channel_name(c));
        const bool flow = c == core::Channel::q_in || c == core::Channel::q_out;
        raw[name + (flow ? "_m3s" : "_m")] = protocol::number(s.sample.value(c));
        raw[name + "_ma"] = protocol::number(s.ma[i]);
    }
    m["raw"] = std::move(raw);
    json valves = json::object();
    for (std::size_t i = 0; i < s.valve_count && i < valves_.size(); ++i)
        valves[valves_[i]] = protocol::number(s.valve_percent[i]);
    m["valves"] = std::move(valves);
    m["outputs"] = outputs_name(s.safe_reason);
    return m;
}

}  // namespace leakd::daemon
