#pragma once
// leakd's cycle (daemon::Cycle: read → convert → Engine::step → commands with the valve safety
// rules → write, the failure policy) driven without a clock and without a socket, for leaksim:
// one sample period per call, stamped as leakd stamps it (t = cycle · T), so that an offline
// run records, alarms and isolates exactly as the daemon on the same data. What the supervisor
// does around the loop is done here too: the scenario's valve commands are posted as an
// operator's, and a parked DAQ is reopened once a second of plant time.

#include <cstdint>
#include <string_view>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/daemon/cycle.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/input_conversion.hpp"

namespace leakd::sim {

class OfflineLoop final : private daemon::CommandPort {
  public:
    enum class Result { ok, exhausted, bad_input };

    /// Configures and activates `daq` (throws hal::DaqError, core::ParameterError).
    OfflineLoop(const common::Config& config, hal::Daq& daq);
    ~OfflineLoop();
    OfflineLoop(const OfflineLoop&) = delete;
    OfflineLoop& operator=(const OfflineLoop&) = delete;

    /// One cycle. A failed read gives a sample whose channels are all daq_error (the engine
    /// goes to FAULT); `exhausted` when a replay has no more rows; `bad_input` when a recording
    /// is corrupt (snapshot().daq_error_message() says where).
    Result cycle();

    /// Opens (or closes) a valve as an operator's command applied in the next cycle, under the
    /// daemon's safety rules (an opening is refused while warming up, in FAULT, while an alarm
    /// is raised or the outputs are safe) and held until the run ends. False when no output
    /// drives the valve.
    bool set_valve(std::string_view name, double open_percent);
    /// The plant time the next cycle() is stamped with.
    [[nodiscard]] double next_t_s() const;

    [[nodiscard]] const core::Estimate& estimate() const { return snapshot_.estimate; }
    [[nodiscard]] const hal::ConvertedInput& input() const { return cycle_.input(); }
    /// The last cycle whole, as leakd's supervisor would receive it.
    [[nodiscard]] const daemon::Snapshot& snapshot() const { return snapshot_; }
    [[nodiscard]] core::Engine& engine() { return cycle_.engine(); }
    [[nodiscard]] hal::Daq& daq() { return daq_; }
    [[nodiscard]] long cycles() const { return cycles_; }

  private:
    bool next(daemon::RtCommand& c) noexcept override;
    void done(const daemon::RtResult& r) noexcept override { (void)r; }
    void reopen_when_due();

    hal::Daq& daq_;
    daemon::Cycle cycle_;
    std::vector<daemon::RtCommand> pending_;
    std::size_t next_pending_ = 0;
    daemon::Snapshot snapshot_;
    long cycles_ = 0;
    std::uint64_t unread_ = 0;  ///< cycles run while parked, for Daq::cycles_unread
    std::uint64_t next_reopen_ = 0;
};

}  // namespace leakd::sim
