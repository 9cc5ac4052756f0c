#include "leakd/daemon/systemd_notifier.hpp"

#include <cstdlib>

#include <systemd/sd-daemon.h>

namespace leakd::daemon {

SystemdNotifier::SystemdNotifier() {
    const char* s = std::getenv("NOTIFY_SOCKET");
    enabled_ = s != nullptr && *s != '\0';
    std::uint64_t usec = 0;
    // > 0 only when WATCHDOG_USEC is set (and WATCHDOG_PID, if set, is ours).
    if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
        watchdog_interval_s_ = static_cast<double>(usec) / 2e6;
}

void SystemdNotifier::send(const std::string& text) {
    if (enabled_) (void)sd_notify(0, text.c_str());
}

void SystemdNotifier::ready(const std::string& status) {
    send("READY=1\nSTATUS=" + status);
}

void SystemdNotifier::status(const std::string& status) {
    send("STATUS=" + status);
}

void SystemdNotifier::stopping(const std::string& status) {
    send("STOPPING=1\nSTATUS=" + status);
}

bool SystemdNotifier::watchdog(double now_s, std::uint64_t heartbeat) {
    if (!enabled_ || watchdog_interval_s_ <= 0.0) return false;
    if (now_s - last_ping_s_ < watchdog_interval_s_) return false;
    if (have_heartbeat_ && heartbeat == last_heartbeat_) {
        // The loop has not cycled since the last ping: let systemd's watchdog fire.
        ++withheld_;
        return false;
    }
    have_heartbeat_ = true;
    last_heartbeat_ = heartbeat;
    last_ping_s_ = now_s;
    send("WATCHDOG=1");
    ++pings_;
    return true;
}

}  // namespace leakd::daemon
