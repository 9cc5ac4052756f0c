#include "leakd/daemon/valve_control.hpp"

#include <cmath>

namespace leakd::daemon {

ValveControl::ValveControl(const hal::ValveOutputs& outputs, double period_s)
    : outputs_(outputs), period_s_(period_s) {
    for (std::size_t i = 0; i < outputs_.count(); ++i)
        percent_[i] = outputs_.safe_percent(i);
}

void ValveControl::set(std::size_t i, double percent, ValveChange why) noexcept {
    // A command is reported even when it repeats the set point; anything else when it changes it.
    if (why == ValveChange::command || percent_[i] != percent) change_[i] = why;
    percent_[i] = percent;
}

RtResult ValveControl::apply(const RtCommand& c, core::EngineState state, bool alarm_latched,
                             SafeReason safe, std::uint64_t cycle, double t_s) noexcept {
    RtResult r;
    r.token = c.token;
    r.kind = c.kind;
    r.cycle = cycle;
    r.t_s = t_s;
    r.safe_reason = safe;
    const bool opening = c.open_percent > 0.0;
    if (!c.all_outputs && c.output >= outputs_.count()) {
        r.refusal = RtRefusal::no_output;
        return r;
    }
    if (opening) {
        if (c.all_outputs)
            r.refusal = RtRefusal::no_output;
        else if (safe != SafeReason::none)
            r.refusal = RtRefusal::outputs_safe;
        else if (alarm_latched)
            r.refusal = RtRefusal::alarm_active;
        else if (state == core::EngineState::starting)
            r.refusal = RtRefusal::starting;
        else if (state == core::EngineState::fault)
            r.refusal = RtRefusal::fault;
        if (r.refusal != RtRefusal::none) return r;
        const std::uint64_t d = c.duration_cycles < 1 ? 1 : c.duration_cycles;
        set(c.output, c.open_percent, ValveChange::command);
        expires_cycle_[c.output] = cycle + d;
        r.expires_t_s = t_s + static_cast<double>(d) * period_s_;
        r.ok = true;
        return r;
    }
    // Closing: always accepted, also while the outputs are safe (it changes nothing then).
    const std::size_t first = c.all_outputs ? 0 : c.output;
    const std::size_t last = c.all_outputs ? outputs_.count() : c.output + 1;
    for (std::size_t i = first; i < last; ++i) {
        expires_cycle_[i] = 0;
        if (safe == SafeReason::none) set(i, c.open_percent, ValveChange::command);
    }
    r.ok = true;
    return r;
}

void ValveControl::expire(std::uint64_t cycle) noexcept {
    for (std::size_t i = 0; i < outputs_.count(); ++i) {
        if (expires_cycle_[i] != 0 && cycle >= expires_cycle_[i]) {
            expires_cycle_[i] = 0;
            set(i, 0.0, ValveChange::expired);
        }
    }
}

void ValveControl::go_safe() noexcept {
    for (std::size_t i = 0; i < outputs_.count(); ++i) {
        expires_cycle_[i] = 0;
        if (percent_[i] != outputs_.safe_percent(i))
            set(i, outputs_.safe_percent(i), ValveChange::safe);
    }
}

void ValveControl::report(Snapshot& s) noexcept {
    s.valve_count = static_cast<std::uint8_t>(outputs_.count());
    for (std::size_t i = 0; i < hal::max_outputs; ++i) {
        s.valve_percent[i] = i < outputs_.count() ? percent_[i] : Snapshot::none;
        s.valve_expires_t_s[i] =
            expires_cycle_[i] <= s.cycle
                ? Snapshot::none
                : s.t_s + static_cast<double>(expires_cycle_[i] - s.cycle) * period_s_;
        s.valve_change[i] = change_[i];
        change_[i] = ValveChange::none;
    }
}

}  // namespace leakd::daemon
