#pragma once
// The comedi driver's registry entry (driver_registry.hpp): ComediDaq on `daq:`'s board.

#include "leakd/hal/driver_registry.hpp"

namespace leakd::hal {

[[nodiscard]] Driver comedi_driver();

}  // namespace leakd::hal
