#include "leakd/sim/event_log.hpp"

#include <stdexcept>

#include "leakd/protocol/protocol.hpp"

namespace leakd::sim {

EventLog::EventLog(const std::string& path) : path_(path) {
    if (path.empty()) return;
    out_.open(path, std::ios::out | std::ios::trunc);
    if (!out_) throw std::runtime_error(path + ": cannot open the events file for writing");
    enabled_ = true;
}

void EventLog::write(const std::string& line) {
    out_ << line;
    if (!out_) throw std::runtime_error(path_ + ": cannot write the events file");
}

void EventLog::add(const core::Estimate& e) {
    if (!enabled_) return;
    namespace p = leakd::protocol;
    if (e.events & core::event::state_changed) {
        write(p::encode_message(p::state_event(e.state, previous_, "engine"), seq_++, e.t_s));
        previous_ = e.state;
    }
    if (e.events & core::event::alarm) write(p::encode_message(p::alarm_event(e), seq_++, e.t_s));
    if (e.events & core::event::isolated)
        write(p::encode_message(p::isolation_event(e), seq_++, e.t_s));
    if (e.events & core::event::acknowledged)
        write(p::encode_message(p::acknowledged_event(e), seq_++, e.t_s));
    if (e.events & core::event::rearmed)
        write(p::encode_message(p::rearmed_event(e), seq_++, e.t_s));
    if (e.fault_mask != fault_mask_) {
        for (std::size_t i = 0; i < core::channel_count; ++i) {
            const bool was = fault_mask_ & (1u << i);
            const bool is = e.fault_mask & (1u << i);
            if (was == is) continue;
            const auto ch = core::channel_name(static_cast<core::Channel>(i));
            write(p::encode_message(
                p::fault_event(ch, is ? core::status_name(e.status[i]) : "ok", is), seq_++, e.t_s));
        }
        fault_mask_ = e.fault_mask;
    }
}

}  // namespace leakd::sim
