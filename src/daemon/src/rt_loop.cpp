#include "leakd/daemon/rt_loop.hpp"

#include <cmath>
#include <ctime>

namespace leakd::daemon {
namespace {

std::int64_t wall_period_ns(double period_s, const RtLoopOptions& o) {
    const double scale = o.time_scale > 0.0 ? o.time_scale : 1.0;
    const auto ns = static_cast<std::int64_t>(std::llround(period_s / scale * 1e9));
    return ns < 1000 ? 1000 : ns;
}

}  // namespace

RtLoop::RtLoop(const common::Config& config, hal::Daq& daq, RtLoopOptions options)
    : daq_(daq),
      options_(options),
      period_s_(config.engine.sample_period_s),
      engine_(config.engine),
      conversion_(config.daq),
      outputs_(config.daq),
      valves_(outputs_, period_s_),
      clock_(wall_period_ns(period_s_, options), options.simulated_clock),
      wake_hist_(config.daemon.rt.histogram_bins),
      cycle_hist_(config.daemon.rt.histogram_bins),
      ring_(options.ring_capacity),
      commands_(options.command_capacity),
      results_(options.command_capacity),
      max_failures_(config.daq.max_consecutive_failures),
      max_misses_(config.daemon.rt.max_consecutive_misses) {
    out_frame_ = outputs_.safe();
}

void RtLoop::run() noexcept {
    begin();
    while (!stop_.load(std::memory_order_acquire)) {
        if (!cycle()) break;
    }
    // Leaving the loop: the outputs to their safe values, while the loop still owns the DAQ.
    if (!parked_.load(std::memory_order_acquire)) (void)daq_.write(outputs_.safe());
    finished_.store(true, std::memory_order_release);
}

bool RtLoop::cycle() noexcept {
    // 1. the absolute deadline
    const std::int64_t latency = clock_.wait();
    const std::int64_t woke = CycleClock::now_ns();

    Snapshot& s = snap_;
    s.cycle = period_index_;
    s.t_s = static_cast<double>(period_index_) * period_s_;
    s.wake_latency_ns = latency;
    s.cycle_time_ns = last_cycle_ns_;
    s.skipped_periods = skipped_;

    // 2. read and convert; 3. the engine
    read_inputs(s);
    s.sample = converted_.sample;
    s.ma = converted_.ma;
    s.t_s = s.sample.t_s;
    s.estimate = engine_.step(s.sample);

    // 4. commands and their safety rules; 5. the outputs
    apply_commands(s);
    write_outputs(s);

    s.safe_reason = safe_;
    s.daq_parked = parked_.load(std::memory_order_relaxed);
    s.end_of_input = input_error_ || daq_.exhausted();
    s.input_error = input_error_;
    s.deadline_misses = misses_total_;
    s.skipped_total = skipped_total_;
    s.daq_failures = failures_total_;
    s.snapshots_dropped = dropped_total_;

    // The cycle's work ends here: a simulated clock's wait for the ring is not part of it.
    const std::int64_t done = CycleClock::now_ns();
    last_cycle_ns_ = done - woke;

    // 6. the snapshot
    publish(s);

    // 7. histograms, heartbeat; then the next deadline, skipping whole periods on a miss
    wake_hist_.record(latency);
    cycle_hist_.record(last_cycle_ns_);
    heartbeat_.store(heartbeat_.load(std::memory_order_relaxed) + 1, std::memory_order_release);

    skipped_ = clock_.advance();
    period_index_ += 1 + skipped_;
    period_now_.store(period_index_, std::memory_order_release);
    if (skipped_ > 0) {
        ++misses_total_;
        skipped_total_ += skipped_;
        if (++consecutive_misses_ >= max_misses_ && safe_ == SafeReason::none)
            enter_safe(SafeReason::deadline_misses);
    } else {
        consecutive_misses_ = 0;
        if (safe_ == SafeReason::deadline_misses) safe_ = SafeReason::none;
    }
    return !s.end_of_input;
}

void RtLoop::read_inputs(Snapshot& s) noexcept {
    s.read_status = hal::IoStatus::ok;
    s.daq_error = 0;
    if (options_.wait_for_reopen && parked_.load(std::memory_order_acquire)) {
        // Not real time: wait for the supervisor's reopen attempt that is due (see
        // reopen_tried), as the real clock's cycles would wait for their deadlines; a
        // successful one makes this cycle read.
        const timespec pause{0, 200'000};
        while (period_index_ >= parked_until_.load(std::memory_order_acquire) &&
               parked_.load(std::memory_order_acquire) && !stop_.load(std::memory_order_acquire))
            nanosleep(&pause, nullptr);
    }
    if (parked_.load(std::memory_order_acquire)) {
        hal::InputConversion::mark_failed(s.t_s, converted_);
        s.read_status = hal::IoStatus::device_lost;
        unread_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    if (safe_ == SafeReason::daq_failures || safe_ == SafeReason::device_lost) {
        // The supervisor reopened the DAQ (it unparked it): start afresh.
        safe_ = SafeReason::none;
        consecutive_failures_ = 0;
    }
    // The driver retries a failed transfer itself (daq.read_retries).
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
        // Replay: the recording is corrupt here; the loop ends (last_error() says where).
        input_error_ = true;
        return;
    }
    ++failures_total_;
    if (r.status == hal::IoStatus::device_lost)
        enter_safe(SafeReason::device_lost);
    else if (++consecutive_failures_ >= max_failures_)
        enter_safe(SafeReason::daq_failures);
}

void RtLoop::apply_commands(Snapshot& s) noexcept {
    RtCommand c;
    while (commands_.pop(c)) {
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
        // Never full: the supervisor keeps at most command_capacity commands in flight.
        (void)results_.push(r);
    }
    valves_.expire(s.cycle);
    if (safe_ != SafeReason::none) valves_.go_safe();
    valves_.report(s);
}

void RtLoop::write_outputs(Snapshot& s) noexcept {
    s.write_status = hal::IoStatus::ok;
    if (parked_.load(std::memory_order_acquire)) return;
    outputs_.fill(out_frame_, valves_.percent());
    const hal::IoResult r = daq_.write(out_frame_);
    s.write_status = r.status;
    if (r.ok()) return;
    if (s.daq_error == 0) s.daq_error = r.error;
    // A failed write counts like a failed read: the outputs cannot be trusted either.
    if (s.read_status == hal::IoStatus::ok) {
        ++failures_total_;
        if (r.status == hal::IoStatus::device_lost)
            enter_safe(SafeReason::device_lost);
        else if (++consecutive_failures_ >= max_failures_)
            enter_safe(SafeReason::daq_failures);
    }
}

void RtLoop::publish(const Snapshot& s) noexcept {
    if (ring_.push(s)) return;
    if (!options_.simulated_clock) {
        ++dropped_total_;  // never wait on the real-time path
        return;
    }
    // Simulated clock: nothing is real-time, and the recording must see every cycle, so the
    // loop waits for the supervisor instead of dropping.
    const timespec pause{0, 200'000};
    while (!ring_.push(s)) {
        if (abandoned_.load(std::memory_order_acquire)) return;  // nobody drains any more
        nanosleep(&pause, nullptr);
    }
}

void RtLoop::enter_safe(SafeReason why) noexcept {
    safe_ = why;
    valves_.go_safe();
    if (why == SafeReason::daq_failures || why == SafeReason::device_lost) {
        // Best effort, then hand the device to the supervisor for reopening.
        (void)daq_.write(outputs_.safe());
        unread_.store(0, std::memory_order_relaxed);
        // The attempt that is due (a second after the last one), or one at once.
        if (parked_until_.load(std::memory_order_relaxed) <= period_index_)
            parked_until_.store(period_index_ + 1, std::memory_order_relaxed);
        parked_.store(true, std::memory_order_release);
    }
}

}  // namespace leakd::daemon
