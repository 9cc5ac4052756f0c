#include "leakd/daemon/systemd_sink.hpp"

#include <spdlog/spdlog.h>

#include "leakd/daemon/number_text.hpp"
#include "leakd/daemon/recorder.hpp"
#include "leakd/daemon/status_report.hpp"

namespace leakd::daemon {

SystemdSink::SystemdSink(SystemdNotifier& notifier, const RtLoop& loop, const hal::Daq& daq,
                         const common::Config& config)
    : notifier_(notifier), loop_(loop), daq_(daq), config_(config) {}

void SystemdSink::on_snapshot(const Snapshot& s) {
    latest_ = s;
    if (ready_sent_) return;
    ready_sent_ = true;
    last_status_s_ = monotonic_s();
    notifier_.ready(systemd_status(&latest_, loop_));
    spdlog::info("ready: the first cycle ran ({} driver, period {} s{})", daq_.driver(),
                 number_text(loop_.period_s()),
                 loop_.options().simulated_clock ? ", simulated clock" : "");
}

void SystemdSink::tick(double wall_s) {
    notifier_.watchdog(wall_s, loop_.heartbeat());
    if (ready_sent_ && wall_s - last_status_s_ >= config_.daemon.status_period_s) {
        last_status_s_ = wall_s;
        notifier_.status(systemd_status(&latest_, loop_));
    }
}

}  // namespace leakd::daemon
