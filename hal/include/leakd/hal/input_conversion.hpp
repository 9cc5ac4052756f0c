#pragma once
// The measured signals' path after the board's converter: volts → mA (the I→V converter) →
// NAMUR NE 43 class → engineering units over the sensor's 4–20 mA range, into the
// leakd::core::Sample the engine steps on. Allocation-free per cycle.

#include <array>
#include <limits>

#include "leakd/common/daq_config.hpp"
#include "leakd/core/sample.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::hal {

/// One converted read: the engine's sample (with per-channel status) and the loop currents.
struct ConvertedInput {
    core::Sample sample;
    /// Loop current per signal (Channel order); NaN when the driver gave engineering values
    /// (replay) or the read failed.
    std::array<double, input_count> ma{};
};

class InputConversion {
  public:
    explicit InputConversion(const common::DaqConfig& config);

    /// volts → mA → value with the NAMUR class. For `in.engineering` frames (replay) the
    /// values are taken as they are (status not_finite for NaN). The sample's time is
    /// `in.t_s` when the driver knows it, else `t_s`.
    void convert(const InputFrame& in, double t_s, ConvertedInput& out) const noexcept;
    /// A failed read: every channel daq_error, values and currents NaN.
    static void mark_failed(double t_s, ConvertedInput& out) noexcept;

    /// The single steps, for the tests and for SimDaq's inverse path.
    [[nodiscard]] double volts_to_ma(core::Channel c, double volts) const noexcept;
    [[nodiscard]] double ma_to_volts(core::Channel c, double ma) const noexcept;
    [[nodiscard]] double ma_to_value(core::Channel c, double ma) const noexcept;
    [[nodiscard]] double value_to_ma(core::Channel c, double value) const noexcept;

  private:
    std::array<common::DaqInputConfig, input_count> inputs_;
    common::NamurThresholds namur_;
};

}  // namespace leakd::hal
