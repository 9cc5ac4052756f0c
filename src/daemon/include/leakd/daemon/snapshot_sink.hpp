#pragma once
// Where the supervisor hands every snapshot of the real-time loop: the recording, the journal,
// the socket's events, systemd. Each output is one SnapshotSink, registered in one list
// (Supervisor::Supervisor); a new output (a SCADA protocol, say) is one more class and one
// more line there (docs/architecture.md "Adding an output"). Sinks run on the supervisor
// thread, in the order of the list, never on the real-time path: they may allocate, log and
// write.

#include "leakd/config/config.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::daemon {

class SnapshotSink {
  public:
    SnapshotSink() = default;
    virtual ~SnapshotSink() = default;
    SnapshotSink(const SnapshotSink&) = delete;
    SnapshotSink& operator=(const SnapshotSink&) = delete;

    /// Before the first snapshot (Supervisor::open): sockets bound, threads started; throws
    /// std::runtime_error naming what failed.
    virtual void open() {}
    /// Every cycle's snapshot, in cycle order, none skipped (the ring may have dropped some
    /// on the real clock: Snapshot::snapshots_dropped counts them).
    virtual void on_snapshot(const Snapshot& s) = 0;
    /// The supervisor's tick (a fraction of a period), after the snapshots are drained;
    /// `wall_s` is monotonic wall time: flushing, periodic reports.
    virtual void tick(double /*wall_s*/) {}
    /// SIGHUP: files are closed and opened again (logrotate), before the configuration is
    /// re-read.
    virtual void reopen() {}
    /// A reload applied: `config` is the running configuration with what changed at once.
    virtual void reconfigure(const common::Config& /*config*/) {}
    /// Shutdown, after the last snapshot.
    virtual void close() {}
    /// Adds the sink's own part to the status reply (docs/protocol.md "status"), if any.
    virtual void report(protocol::json& /*status*/) const {}
};

}  // namespace leakd::daemon
