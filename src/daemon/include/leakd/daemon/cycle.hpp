#pragma once
// One period of leakd's work, without a clock and without queues:
//   read → convert (NAMUR) → Engine::step → commands (with the valve safety rules) → write,
// and the snapshot of it. The failure policy is here too: `daq.max_consecutive_failures` failed
// cycles in a row, or a lost device, put the outputs safe and park the DAQ (the cycle no longer
// touches it until resume()). The real-time loop (RtLoop) adds the clock, the deadline policy
// and the queues to the supervisor; leaksim (sim::OfflineLoop) drives the very same cycle, so
// both stamp, decide and record alike (docs/recording.md).
//
// Ownership: whoever runs the cycle owns the DAQ while it is not parked; the driver's counters
// and its last error text reach anyone else only through the snapshot. While parked, the DAQ
// belongs to whoever reopens it (the supervisor), until resume().
// Real-time path: run() allocates nothing, takes no lock, logs nothing.

#include <array>
#include <cstdint>

#include "leakd/config/config.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/daemon/rt_command.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/daemon/valve_control.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace leakd::daemon {

/// Where a cycle's commands come from and where their results go: the supervisor's queues in
/// leakd, a scenario's script in leaksim. Called on the cycle's thread; must not block.
class CommandPort {
  public:
    /// The next command to apply in this cycle; false when there is none.
    virtual bool next(RtCommand& c) noexcept = 0;
    virtual void done(const RtResult& r) noexcept = 0;

  protected:
    ~CommandPort() = default;
};

class Cycle {
  public:
    /// Builds the engine and the conversions; the DAQ must be configured and active before
    /// the first run(). Throws (ParameterError) on a configuration the engine refuses.
    Cycle(const common::Config& config, hal::Daq& daq);
    Cycle(const Cycle&) = delete;
    Cycle& operator=(const Cycle&) = delete;

    /// The work of period `period` (plant time period · T, or a replayed sample's own time)
    /// into `s`; the clock's fields of `s` (latencies, skipped periods, misses, drops) are the
    /// caller's.
    void run(std::uint64_t period, CommandPort& commands, Snapshot& s) noexcept;

    /// A policy of the caller's (deadline misses): the outputs to their safe values.
    void enter_safe(SafeReason why) noexcept;
    /// Ends a safe state of the caller's reason (the others end by themselves).
    void leave_safe(SafeReason why) noexcept {
        if (safe_ == why) safe_ = SafeReason::none;
    }
    /// The parked DAQ has been reopened (and activated): the cycle reads it again, its
    /// failures counted afresh.
    void resume() noexcept;

    [[nodiscard]] bool parked() const noexcept { return parked_; }
    [[nodiscard]] SafeReason safe_reason() const noexcept { return safe_; }
    /// A replay has ended (its last sample read, or a corrupt row).
    [[nodiscard]] bool ended() const noexcept { return ended_; }
    [[nodiscard]] double period_s() const noexcept { return period_s_; }
    [[nodiscard]] const hal::ValveOutputs& outputs() const noexcept { return outputs_; }
    [[nodiscard]] const core::Engine& engine() const noexcept { return engine_; }
    [[nodiscard]] core::Engine& engine() noexcept { return engine_; }
    /// The last converted input (the engine's sample and the loop currents).
    [[nodiscard]] const hal::ConvertedInput& input() const noexcept { return converted_; }

  private:
    void read_inputs(Snapshot& s) noexcept;
    void apply_commands(CommandPort& commands, Snapshot& s) noexcept;
    void write_outputs(Snapshot& s) noexcept;
    void count_failure(hal::IoStatus status) noexcept;
    void copy_daq_state() noexcept;

    hal::Daq& daq_;
    double period_s_;
    core::Engine engine_;
    hal::InputConversion conversion_;
    hal::ValveOutputs outputs_;
    ValveControl valves_;
    int max_failures_;

    int consecutive_failures_ = 0;
    std::uint64_t failures_total_ = 0;
    SafeReason safe_ = SafeReason::none;
    bool parked_ = false;
    bool input_error_ = false;
    bool ended_ = false;
    hal::InputFrame in_frame_;
    hal::ConvertedInput converted_;
    hal::OutputFrame out_frame_;
    hal::DaqCounters counters_;
    std::array<char, Snapshot::error_text_size> error_text_{};
};

}  // namespace leakd::daemon
