#pragma once
// sd_notify for a Type=notify service with WatchdogSec: READY=1 once the hardware is
// configured and the first cycle ran, STATUS= lines, WATCHDOG=1 only while the real-time
// heartbeat advances (so the watchdog judges the loop, not the supervisor), STOPPING=1.
// Without NOTIFY_SOCKET every call does nothing.

#include <cstdint>
#include <string>

namespace leakd::daemon {

class SystemdNotifier {
  public:
    SystemdNotifier();

    [[nodiscard]] bool enabled() const { return enabled_; }
    /// Half of WatchdogSec (systemd's advice), or 0 when the watchdog is off.
    [[nodiscard]] double watchdog_interval_s() const { return watchdog_interval_s_; }

    void ready(const std::string& status);
    void status(const std::string& status);
    void stopping(const std::string& status);
    /// Sends WATCHDOG=1 when the interval has passed and `heartbeat` moved since the last
    /// ping. Returns true when it pinged.
    bool watchdog(double now_s, std::uint64_t heartbeat);

    [[nodiscard]] std::uint64_t pings() const { return pings_; }
    [[nodiscard]] std::uint64_t withheld() const { return withheld_; }

  private:
    void send(const std::string& text);
    bool enabled_ = false;
    double watchdog_interval_s_ = 0.0;
    double last_ping_s_ = -1e300;
    std::uint64_t last_heartbeat_ = 0;
    bool have_heartbeat_ = false;
    std::uint64_t pings_ = 0, withheld_ = 0;
};

}  // namespace leakd::daemon
