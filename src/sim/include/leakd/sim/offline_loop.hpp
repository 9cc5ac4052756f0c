#pragma once
// leakd's cycle without its clock and its socket, for leaksim: read → convert → Engine::step →
// valve set points → write, one sample period per cycle. The same Daq drivers and conversion
// chain as the daemon, so an offline run sees exactly what the daemon would.

#include <array>
#include <string_view>

#include "leakd/config/config.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace leakd::sim {

class OfflineLoop {
  public:
    enum class Result { ok, exhausted, bad_input };

    /// Configures and activates `daq` (throws hal::DaqError, core::ParameterError).
    OfflineLoop(const common::Config& config, hal::Daq& daq);
    ~OfflineLoop();
    OfflineLoop(const OfflineLoop&) = delete;
    OfflineLoop& operator=(const OfflineLoop&) = delete;

    /// One cycle. A failed read gives a sample whose channels are all daq_error (the engine
    /// goes to FAULT); `exhausted` when a replay has no more rows; `bad_input` when a recording
    /// is corrupt (daq().last_error() says where).
    Result cycle();

    /// Sets a valve's opening (%), written with the next cycle. False when no output drives it.
    bool set_valve(std::string_view name, double open_percent);

    [[nodiscard]] const core::Estimate& estimate() const { return estimate_; }
    [[nodiscard]] const hal::ConvertedInput& input() const { return input_; }
    [[nodiscard]] core::Engine& engine() { return engine_; }
    [[nodiscard]] hal::Daq& daq() { return daq_; }
    [[nodiscard]] long cycles() const { return cycles_; }

  private:
    const common::Config& config_;
    hal::Daq& daq_;
    core::Engine engine_;
    hal::InputConversion conversion_;
    hal::ValveOutputs outputs_;
    hal::InputFrame frame_{};
    hal::ConvertedInput input_{};
    hal::OutputFrame out_{};
    std::array<double, hal::max_outputs> percent_{};
    core::Estimate estimate_{};
    long cycles_ = 0;
};

}  // namespace leakd::sim
