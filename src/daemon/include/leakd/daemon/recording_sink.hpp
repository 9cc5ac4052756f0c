#pragma once
// The recording as a snapshot sink: every snapshot a row of the Recorder, flushed on the
// tick; a write failure (and the recovery from it) logged and reported to `on_failure`, the
// operator's `fault` event "recording" (detection goes on without the recording).

#include <functional>
#include <string>

#include "leakd/daemon/recorder.hpp"
#include "leakd/daemon/snapshot_sink.hpp"

namespace leakd::daemon {

class RecordingSink final : public SnapshotSink {
  public:
    /// `on_failure(true)` when writes start failing, `(false)` when they succeed again.
    RecordingSink(Recorder& recorder, std::function<void(bool failing)> on_failure);

    void on_snapshot(const Snapshot& s) override { recorder_.append(s); }
    void tick(double wall_s) override;
    void reopen() override { recorder_.reopen(); }
    void reconfigure(const common::Config& config) override {
        recorder_.reconfigure(config.recording);
    }
    void close() override;

  private:
    Recorder& recorder_;
    std::function<void(bool)> on_failure_;
    std::string reported_error_;
};

}  // namespace leakd::daemon
