#pragma once
// The replay driver's registry entry (driver_registry.hpp): ReplayDaq on `daq.replay.input`
// (or leaksim's --input).

#include "leakd/hal/driver_registry.hpp"

namespace leakd::hal {

[[nodiscard]] Driver replay_driver();

}  // namespace leakd::hal
