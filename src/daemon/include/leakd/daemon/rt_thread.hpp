#pragma once
// The real-time thread: SCHED_FIFO at the configured priority, memory locked, stack
// prefaulted, optional CPU affinity (as cactus-rt's Thread and cyclictest set themselves up),
// then RtLoop::run(). Without the privilege it says so and runs with normal scheduling, or
// refuses when `daemon.rt.required` is set.

#include <string>
#include <thread>
#include <vector>

#include "leakd/config/daemon_config.hpp"
#include "leakd/daemon/rt_loop.hpp"

namespace leakd::daemon {

/// What the thread got; `problems` says what it did not, one line each.
struct RtSetup {
    bool fifo = false;
    int priority = 0;
    bool memory_locked = false;
    bool affinity = false;
    std::vector<int> cpus;
    std::vector<std::string> problems;
    bool refused = false;  ///< required and not had: the loop did not start
};

class RtThread {
  public:
    /// Starts the thread and waits until it has set itself up (or refused).
    /// `realtime` false (simulated clock): normal scheduling, nothing locked.
    RtThread(RtLoop& loop, const common::RtConfig& config, bool realtime);
    ~RtThread();
    RtThread(const RtThread&) = delete;
    RtThread& operator=(const RtThread&) = delete;

    [[nodiscard]] const RtSetup& setup() const { return setup_; }
    /// Stops the loop and joins the thread (idempotent).
    void join();

  private:
    RtLoop& loop_;
    RtSetup setup_;
    std::thread thread_;
};

/// mlockall(MCL_CURRENT | MCL_FUTURE); false and `error` set when refused.
bool lock_all_memory(std::string& error);
/// Touches `bytes` of the calling thread's stack so that its pages are resident.
void prefault_stack(std::size_t bytes) noexcept;

}  // namespace leakd::daemon
