#include "leakd/daemon/cycle_clock.hpp"

#include <cerrno>

namespace leakd::daemon {

void CycleClock::start() noexcept {
    deadline_ns_ = now_ns() + period_ns_;
}

std::int64_t CycleClock::wait() noexcept {
    if (simulated_) return 0;
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline_ns_ / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(deadline_ns_ % 1'000'000'000);
    // EINTR: a signal reached this thread (they are blocked here; be robust anyway).
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    return now_ns() - deadline_ns_;
}

std::uint32_t CycleClock::advance() noexcept {
    deadline_ns_ += period_ns_;
    if (simulated_) return 0;
    const std::int64_t late = now_ns() - deadline_ns_;
    if (late <= 0) return 0;
    // The work ended past the next deadline: skip to the first deadline still ahead.
    const std::int64_t skip = late / period_ns_ + 1;
    deadline_ns_ += skip * period_ns_;
    return static_cast<std::uint32_t>(skip);
}

}  // namespace leakd::daemon
