#pragma once
// systemd as a snapshot sink: READY=1 after the first cycle, a STATUS= line every
// daemon.status_period_s, WATCHDOG=1 on the tick while the real-time heartbeat advances
// (SystemdNotifier decides).

#include "leakd/daemon/rt_loop.hpp"
#include "leakd/daemon/snapshot_sink.hpp"
#include "leakd/daemon/systemd_notifier.hpp"

namespace leakd::daemon {

class SystemdSink final : public SnapshotSink {
  public:
    /// `config`: the supervisor's running configuration (the status period applies at once
    /// after a reload).
    SystemdSink(SystemdNotifier& notifier, const RtLoop& loop, const hal::Daq& daq,
                const common::Config& config);

    void on_snapshot(const Snapshot& s) override;
    void tick(double wall_s) override;

  private:
    SystemdNotifier& notifier_;
    const RtLoop& loop_;
    const hal::Daq& daq_;
    const common::Config& config_;
    Snapshot latest_{};
    bool ready_sent_ = false;
    double last_status_s_ = 0.0;
};

}  // namespace leakd::daemon
