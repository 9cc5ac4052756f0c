#pragma once
// NAMUR NE 43 classification of a 4–20 mA loop current: a failed loop (open, short) is not a
// measurement; a current beyond the sensor's range but short of failure is saturated.

#include <cmath>

#include "leakd/config/daq_config.hpp"
#include "leakd/core/sample.hpp"

namespace leakd::hal {

/// open_loop below `open_loop_below_ma`, short_circuit above `short_above_ma`, ok within
/// [measure_min_ma, measure_max_ma], saturated in between; not_finite for NaN/infinity.
[[nodiscard]] inline core::ChannelStatus classify_namur(double ma,
                                                        const common::NamurThresholds& t) noexcept {
    if (!std::isfinite(ma)) return core::ChannelStatus::not_finite;
    if (ma < t.open_loop_below_ma) return core::ChannelStatus::open_loop;
    if (ma > t.short_above_ma) return core::ChannelStatus::short_circuit;
    if (ma < t.measure_min_ma || ma > t.measure_max_ma) return core::ChannelStatus::saturated;
    return core::ChannelStatus::ok;
}

}  // namespace leakd::hal
