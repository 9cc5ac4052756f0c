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
    : options_(options),
      period_s_(config.engine.sample_period_s),
      cycle_(config, daq),
      clock_(wall_period_ns(period_s_, options), options.simulated_clock),
      wake_hist_(config.daemon.rt.histogram_bins),
      cycle_hist_(config.daemon.rt.histogram_bins),
      ring_(options.ring_capacity),
      commands_(options.command_capacity),
      results_(options.command_capacity),
      daq_(daq),
      max_misses_(config.daemon.rt.max_consecutive_misses) {}

void RtLoop::run() noexcept {
    begin();
    while (!stop_.load(std::memory_order_acquire)) {
        if (!cycle()) break;
    }
    // Leaving the loop: the outputs to their safe values, while the loop still owns the DAQ.
    if (!parked_.load(std::memory_order_acquire)) (void)daq_.write(cycle_.outputs().safe());
    finished_.store(true, std::memory_order_release);
}

bool RtLoop::cycle() noexcept {
    // 1. the absolute deadline
    const std::int64_t latency = clock_.wait();
    const std::int64_t woke = CycleClock::now_ns();

    // The parked DAQ: the supervisor's until it unparks it (after a reopen).
    if (cycle_.parked()) {
        wait_while_parked();
        if (!parked_.load(std::memory_order_acquire))
            cycle_.resume();
        else
            unread_.fetch_add(1, std::memory_order_relaxed);
    }

    // 2.–5. read, convert, step, commands, write: the cycle
    Snapshot& s = snap_;
    const bool was_parked = cycle_.parked();
    cycle_.run(period_index_, *this, s);
    if (!was_parked && cycle_.parked()) {
        // Parked in this cycle: hand the device over for reopening. The attempt that is due
        // (a second after the last one), or one at once.
        unread_.store(0, std::memory_order_relaxed);
        if (parked_until_.load(std::memory_order_relaxed) <= period_index_)
            parked_until_.store(period_index_ + 1, std::memory_order_relaxed);
        parked_.store(true, std::memory_order_release);
    }
    s.wake_latency_ns = latency;
    s.cycle_time_ns = last_cycle_ns_;
    s.skipped_periods = skipped_;
    s.deadline_misses = misses_total_;
    s.skipped_total = skipped_total_;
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
        if (++consecutive_misses_ >= max_misses_ && cycle_.safe_reason() == SafeReason::none)
            cycle_.enter_safe(SafeReason::deadline_misses);
    } else {
        consecutive_misses_ = 0;
        cycle_.leave_safe(SafeReason::deadline_misses);
    }
    return !s.end_of_input;
}

void RtLoop::wait_while_parked() noexcept {
    if (!options_.wait_for_reopen) return;
    // Not real time: wait for the supervisor's reopen attempt that is due (see reopen_tried),
    // as the real clock's cycles would wait for their deadlines; a successful one makes this
    // cycle read.
    const timespec pause{0, 200'000};
    while (period_index_ >= parked_until_.load(std::memory_order_acquire) &&
           parked_.load(std::memory_order_acquire) && !stop_.load(std::memory_order_acquire))
        nanosleep(&pause, nullptr);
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

}  // namespace leakd::daemon
