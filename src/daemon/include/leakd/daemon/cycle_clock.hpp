#pragma once
// The loop's clock: absolute deadlines on CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME),
// as cyclictest and LinuxCNC keep them, so that a late wake-up never shifts the later
// deadlines; a cycle that overran its period skips whole periods (counted), never bunches
// them. Simulated: no sleep at all, time advances one period per cycle.

#include <cstdint>
#include <ctime>

namespace leakd::daemon {

class CycleClock {
  public:
    /// `period_ns` of wall time per cycle (the sample period divided by a time scale).
    CycleClock(std::int64_t period_ns, bool simulated) noexcept
        : period_ns_(period_ns), simulated_(simulated) {}

    /// Takes the first deadline one period from now.
    void start() noexcept;
    /// Sleeps until the deadline; returns the wake-up latency in ns (0 when simulated).
    std::int64_t wait() noexcept;
    /// After the cycle's work: moves to the next deadline. Returns the whole periods skipped
    /// because the work ended past it (0 when on time).
    std::uint32_t advance() noexcept;

    [[nodiscard]] static std::int64_t now_ns() noexcept {
        timespec ts{};
        clock_gettime(CLOCK_MONOTONIC, &ts);
        return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
    [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
    [[nodiscard]] bool simulated() const noexcept { return simulated_; }
    [[nodiscard]] std::int64_t deadline_ns() const noexcept { return deadline_ns_; }

  private:
    std::int64_t period_ns_;
    bool simulated_;
    std::int64_t deadline_ns_ = 0;
};

}  // namespace leakd::daemon
