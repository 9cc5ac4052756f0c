#pragma once
// The valve set points the real-time loop writes, with the safety rules of valve tests
// (docs/protocol.md, "Valve tests"):
//   - opening is refused while the outputs are held safe, while a leak alarm is raised (a
//     second opening would change the flows the isolation is estimating), during the warm-up
//     and while a signal has failed (the detector could not see the test);
//   - closing is always accepted;
//   - every opening has a duration, after which the valve closes by itself;
//   - when the outputs go safe, every test ends and every output takes its safe value.
// Real-time path: no allocation, no lock.

#include <array>
#include <cstdint>

#include "leakd/core/estimate.hpp"
#include "leakd/daemon/rt_command.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace leakd::daemon {

class ValveControl {
  public:
    ValveControl(const hal::ValveOutputs& outputs, double period_s);

    /// Applies a valve command at `cycle` given the engine's state; returns the result.
    RtResult apply(const RtCommand& c, core::EngineState state, bool alarm_latched, SafeReason safe,
                   std::uint64_t cycle, double t_s) noexcept;
    /// Ends the tests whose time is up (their valve closes); call once per cycle.
    void expire(std::uint64_t cycle) noexcept;
    /// Every output to its safe value, every test ended (once per change of reason).
    void go_safe() noexcept;

    /// The set points (percent open) to write, in output order.
    [[nodiscard]] const std::array<double, hal::max_outputs>& percent() const noexcept {
        return percent_;
    }
    [[nodiscard]] std::size_t count() const noexcept { return outputs_.count(); }

    /// Copies this cycle's set points, expiries and changes into `s`, then forgets the changes.
    void report(Snapshot& s) noexcept;

  private:
    void set(std::size_t i, double percent, ValveChange why) noexcept;

    const hal::ValveOutputs& outputs_;
    double period_s_;
    std::array<double, hal::max_outputs> percent_{};
    std::array<std::uint64_t, hal::max_outputs> expires_cycle_{};  ///< 0: no test running
    std::array<ValveChange, hal::max_outputs> change_{};
};

}  // namespace leakd::daemon
