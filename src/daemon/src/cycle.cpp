#include "leakd/daemon/cycle.hpp"

#include <algorithm>
#include <string_view>

namespace leakd::daemon {

Cycle::Cycle(const common::Config& config, hal::Daq& daq)
    : daq_(daq),
      period_s_(config.engine.sample_period_s),
      engine_(config.engine),
      conversion_(config.daq),
      outputs_(config.daq),
      valves_(outputs_, period_s_),
      max_failures_(config.daq.max_consecutive_failures) {
    out_frame_ = outputs_.safe();
}

void Cycle::run(std::uint64_t period, CommandPort& commands, Snapshot& s) noexcept {
    // Whether this cycle owns the DAQ: it may park it on the way, and then stops touching it,
    // but what the driver said until then is still this cycle's to hand on.
    const bool owned = !parked_;
    s.cycle = period;
    s.t_s = static_cast<double>(period) * period_s_;

    read_inputs(s);
    s.sample = converted_.sample;
    s.ma = converted_.ma;
    s.t_s = s.sample.t_s;
    s.estimate = engine_.step(s.sample);

    apply_commands(commands, s);
    write_outputs(s);

    if (owned) ended_ = ended_ || input_error_ || daq_.exhausted();
    s.safe_reason = safe_;
    s.daq_parked = parked_;
    s.end_of_input = ended_;
    s.input_error = input_error_;
    s.daq_failures = failures_total_;
    if (owned) copy_daq_state();
    s.daq_counters = counters_;
    s.daq_error_text = error_text_;
}

void Cycle::copy_daq_state() noexcept {
    counters_ = daq_.counters();
    const std::string_view e = daq_.error_text();
    const std::size_t n = std::min(e.size(), error_text_.size() - 1);
    std::copy_n(e.data(), n, error_text_.data());
    error_text_[n] = '\0';
}

void Cycle::read_inputs(Snapshot& s) noexcept {
    s.read_status = hal::IoStatus::ok;
    s.daq_error = 0;
    if (parked_) {
        hal::InputConversion::mark_failed(s.t_s, converted_);
        s.read_status = hal::IoStatus::device_lost;
        return;
    }
    // The driver retries a failed transfer within the call (daq.read_retries); the limit on
    // failed cycles is counted here, once.
    const hal::IoResult r = daq_.read(in_frame_);
    s.read_status = r.status;
    s.daq_error = r.error;
    if (r.ok()) {
        consecutive_failures_ = 0;
        conversion_.convert(in_frame_, s.t_s, converted_);
        return;
    }
    hal::InputConversion::mark_failed(s.t_s, converted_);
    if (r.status == hal::IoStatus::bad_input) {
        // Replay: the recording is corrupt here; the run ends (the error text says where).
        input_error_ = true;
        return;
    }
    count_failure(r.status);
}

void Cycle::count_failure(hal::IoStatus status) noexcept {
    ++failures_total_;
    if (status == hal::IoStatus::device_lost)
        enter_safe(SafeReason::device_lost);
    else if (++consecutive_failures_ >= max_failures_)
        enter_safe(SafeReason::daq_failures);
}

void Cycle::apply_commands(CommandPort& commands, Snapshot& s) noexcept {
    RtCommand c;
    while (commands.next(c)) {
        RtResult r;
        if (c.kind == RtCommandKind::valve) {
            r = valves_.apply(c, engine_.state(), engine_.leak_latched(), safe_, s.cycle, s.t_s);
        } else {
            r.token = c.token;
            r.kind = c.kind;
            r.cycle = s.cycle;
            r.t_s = s.t_s;
            r.safe_reason = safe_;
            const bool had_alarm = engine_.leak_latched();
            const bool acked = s.estimate.acknowledged;
            r.ok = c.kind == RtCommandKind::ack ? engine_.acknowledge() : engine_.rearm();
            if (!r.ok)
                r.refusal = !had_alarm ? RtRefusal::no_alarm
                            : acked    ? RtRefusal::already_acknowledged
                                       : RtRefusal::no_alarm;
        }
        commands.done(r);
    }
    valves_.expire(s.cycle);
    if (safe_ != SafeReason::none) valves_.go_safe();
    valves_.report(s);
}

void Cycle::write_outputs(Snapshot& s) noexcept {
    s.write_status = hal::IoStatus::ok;
    if (parked_) return;
    outputs_.fill(out_frame_, valves_.percent());
    const hal::IoResult r = daq_.write(out_frame_);
    s.write_status = r.status;
    if (r.ok()) return;
    if (s.daq_error == 0) s.daq_error = r.error;
    // A failed write counts like a failed read (the outputs cannot be trusted either), once
    // per cycle.
    if (s.read_status == hal::IoStatus::ok) count_failure(r.status);
}

void Cycle::enter_safe(SafeReason why) noexcept {
    safe_ = why;
    valves_.go_safe();
    if ((why == SafeReason::daq_failures || why == SafeReason::device_lost) && !parked_) {
        // Best effort, then the device is left to whoever reopens it.
        (void)daq_.write(outputs_.safe());
        parked_ = true;
    }
}

void Cycle::resume() noexcept {
    parked_ = false;
    if (safe_ == SafeReason::daq_failures || safe_ == SafeReason::device_lost) {
        safe_ = SafeReason::none;
        consecutive_failures_ = 0;
    }
}

}  // namespace leakd::daemon
