#pragma once
// The sim driver's registry entry (driver_registry.hpp): SimDaq on the configured plant, playing
// `daq.sim.scenario` (or leakd's --scenario).

#include "leakd/hal/driver_registry.hpp"

namespace leakd::hal {

[[nodiscard]] Driver sim_driver();

}  // namespace leakd::hal
