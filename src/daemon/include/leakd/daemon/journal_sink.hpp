#pragma once
// The journal as a snapshot sink: what the socket tells, told to operators reading the log
// (spdlog: journald under systemd). Alarms, isolation results (or a solution outside the
// pipe), the outputs going safe and back, state changes, valve tests that ran out, a replay's
// bad input, the leak-free learning held by the balance guard and resumed.

#include <string>
#include <vector>

#include "leakd/daemon/snapshot_sink.hpp"

namespace leakd::daemon {

class JournalSink final : public SnapshotSink {
  public:
    /// `valves`: the output names in output order.
    JournalSink(const common::Config& config, std::vector<std::string> valves);

    void on_snapshot(const Snapshot& s) override;

  private:
    /// The DAQ's text for the snapshot's error: the loop's copy, carried in the snapshot (the
    /// driver belongs to the loop's thread).
    [[nodiscard]] static std::string daq_error_text(const Snapshot& s);

    double pipe_length_m_;
    double guard_hold_s_;  ///< detector.learning.balance_guard_hold_s
    std::vector<std::string> valves_;
    Snapshot previous_{};
    bool have_previous_ = false;
};

}  // namespace leakd::daemon
