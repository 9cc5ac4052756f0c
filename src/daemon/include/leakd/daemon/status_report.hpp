#pragma once
// The `status` reply (docs/protocol.md "status") and systemd's STATUS= line, from the latest
// snapshot and the loop's counters and histograms.

#include <cstdint>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/daemon/recorder.hpp"
#include "leakd/daemon/rt_loop.hpp"
#include "leakd/daemon/rt_thread.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/daemon/systemd_notifier.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::daemon {

struct StatusSources {
    const common::Config& config;
    const Snapshot* latest = nullptr;  ///< nullptr before the first cycle
    const RtLoop& loop;
    const RtSetup* rt = nullptr;
    const hal::Daq& daq;
    const Recorder& recorder;
    const SystemdNotifier& notifier;
    std::vector<std::string> valves;  ///< output names in output order
    std::size_t clients = 0;
    std::uint64_t clients_served = 0;
    std::uint64_t messages_dropped = 0;
    double uptime_s = 0.0;
    std::string socket_path;
};

protocol::json status_report(const StatusSources& s, bool with_histograms);
/// "MONITORING, 1234 cycles, worst wake-up latency 42 us" (and why the outputs are safe).
std::string systemd_status(const Snapshot* latest, const RtLoop& loop);

}  // namespace leakd::daemon
