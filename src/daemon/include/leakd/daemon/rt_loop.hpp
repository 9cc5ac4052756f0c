#pragma once
// The real-time loop of docs/architecture.md: the clock and the queues around one Cycle
// (read → convert → step → commands → write → snapshot, daemon/cycle.hpp):
//   sleep to the absolute deadline → Cycle::run (commands from the supervisor's queue) → push
//   the snapshot → histograms, heartbeat → the deadline policy (missed deadlines go safe).
// Nothing on that path allocates, locks, logs or makes a system call but the DAQ's, the sleep
// and the clock read (vDSO): tests/unit/daemon/test_rt_allocation.cpp and
// test_rt_syscalls.cpp prove it. Everything here is built before the loop starts.
//
// The supervisor is the single producer of commands and the single consumer of snapshots and
// results; the loop is the other end of each queue. The DAQ is the loop's while it is not
// parked, the supervisor's (to reopen it) while it is: the parked flag hands it over.

#include <atomic>
#include <cstdint>
#include <memory>

#include <boost/lockfree/spsc_queue.hpp>

#include "leakd/config/config.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/daemon/cycle.hpp"
#include "leakd/daemon/cycle_clock.hpp"
#include "leakd/daemon/latency_histogram.hpp"
#include "leakd/daemon/rt_command.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace leakd::daemon {

struct RtLoopOptions {
    bool simulated_clock = false;
    double time_scale = 1.0;           ///< real clock: the loop runs this many times faster
    std::size_t ring_capacity = 8192;  ///< snapshots in flight to the supervisor
    std::size_t command_capacity = 64;
    /// Simulated clock with a supervisor: a parked cycle waits for the reopen attempt that is
    /// due (reopen_tried). Off for tests that drive cycles alone.
    bool wait_for_reopen = false;
};

class RtLoop final : private CommandPort {
  public:
    /// Builds the engine, the conversions and the queues; the DAQ must be configured and
    /// active. Throws (ParameterError, DaqError) on a configuration the engine refuses.
    RtLoop(const common::Config& config, hal::Daq& daq, RtLoopOptions options);
    RtLoop(const RtLoop&) = delete;
    RtLoop& operator=(const RtLoop&) = delete;

    // ---- real-time thread ----
    /// Runs cycles until stop() (or the end of a replay); on return the outputs are safe.
    void run() noexcept;
    /// Takes the first deadline (run() does it; tests that drive cycles call it).
    void begin() noexcept { clock_.start(); }
    /// One cycle, sleep included. Returns false when the loop must end (end of input).
    bool cycle() noexcept;

    // ---- supervisor thread ----
    /// Ends the loop after its current cycle (the supervisor keeps draining until finished()).
    void stop() noexcept { stop_.store(true, std::memory_order_release); }
    /// Ends it without anyone draining the ring any more (error paths, destruction).
    void abandon() noexcept {
        abandoned_.store(true, std::memory_order_release);
        stop();
    }
    /// False when the queue is full (the supervisor keeps at most `command_capacity` in
    /// flight, so this does not happen in practice).
    bool post(const RtCommand& c) noexcept { return commands_.push(c); }
    bool pop_result(RtResult& r) noexcept { return results_.pop(r); }
    bool pop_snapshot(Snapshot& s) noexcept { return ring_.pop(s); }
    [[nodiscard]] std::uint64_t heartbeat() const noexcept {
        return heartbeat_.load(std::memory_order_acquire);
    }
    /// The period the loop has reached (skipped ones included): its own plant time, ahead of
    /// the snapshots the supervisor has drained (with the simulated clock by up to the ring).
    [[nodiscard]] std::uint64_t period_index() const noexcept {
        return period_now_.load(std::memory_order_acquire);
    }
    [[nodiscard]] bool finished() const noexcept {
        return finished_.load(std::memory_order_acquire);
    }
    /// The DAQ is parked: the loop no longer touches it; the supervisor may reopen it and
    /// then call unpark().
    [[nodiscard]] bool daq_parked() const noexcept {
        return parked_.load(std::memory_order_acquire);
    }
    void unpark() noexcept { parked_.store(false, std::memory_order_release); }
    /// The supervisor tried to reopen the parked DAQ; the next attempt is due at `next_period`.
    /// With the simulated clock a parked cycle costs nothing, and the loop would otherwise run
    /// the whole ring ahead between two attempts: it waits at `next_period` for the attempt.
    void reopen_tried(std::uint64_t next_period) noexcept {
        parked_until_.store(next_period, std::memory_order_release);
    }
    /// The simulated loop waits for an attempt now (however the two sides' counts raced).
    [[nodiscard]] bool waiting_for_reopen() const noexcept {
        return options_.wait_for_reopen && daq_parked() &&
               period_index() >= parked_until_.load(std::memory_order_acquire);
    }
    /// The cycles run without reading the parked DAQ since the last call (or since it was
    /// parked), for Daq::cycles_unread.
    std::uint64_t take_unread_cycles() noexcept {
        return unread_.exchange(0, std::memory_order_acq_rel);
    }

    [[nodiscard]] const LatencyHistogram& wake_latency() const noexcept { return wake_hist_; }
    [[nodiscard]] const LatencyHistogram& cycle_time() const noexcept { return cycle_hist_; }
    [[nodiscard]] const hal::ValveOutputs& outputs() const noexcept { return cycle_.outputs(); }
    [[nodiscard]] const core::Engine& engine_for_setup() const noexcept { return cycle_.engine(); }
    [[nodiscard]] std::size_t command_capacity() const noexcept {
        return options_.command_capacity;
    }
    [[nodiscard]] double period_s() const noexcept { return period_s_; }
    [[nodiscard]] const RtLoopOptions& options() const noexcept { return options_; }

  private:
    // CommandPort: the supervisor's queues.
    bool next(RtCommand& c) noexcept override { return commands_.pop(c); }
    // Never full: the supervisor keeps at most command_capacity commands in flight.
    void done(const RtResult& r) noexcept override { (void)results_.push(r); }

    void wait_while_parked() noexcept;
    void publish(const Snapshot& s) noexcept;

    RtLoopOptions options_;
    double period_s_;
    Cycle cycle_;
    CycleClock clock_;
    LatencyHistogram wake_hist_, cycle_hist_;

    boost::lockfree::spsc_queue<Snapshot> ring_;
    boost::lockfree::spsc_queue<RtCommand> commands_;
    boost::lockfree::spsc_queue<RtResult> results_;

    std::atomic<bool> stop_{false};
    std::atomic<bool> abandoned_{false};
    std::atomic<bool> finished_{false};
    std::atomic<bool> parked_{false};
    std::atomic<std::uint64_t> unread_{0};  ///< cycles while parked, not yet taken
    std::atomic<std::uint64_t> heartbeat_{0};
    std::atomic<std::uint64_t> period_now_{0};
    std::atomic<std::uint64_t> parked_until_{0};  ///< simulated clock: parked cycles run to here

    // Loop state (real-time thread only).
    hal::Daq& daq_;
    int max_misses_;
    std::uint64_t period_index_ = 0;
    int consecutive_misses_ = 0;
    std::uint32_t skipped_ = 0;
    std::int64_t last_cycle_ns_ = 0;
    std::uint64_t misses_total_ = 0, skipped_total_ = 0, dropped_total_ = 0;
    Snapshot snap_;
};

}  // namespace leakd::daemon
