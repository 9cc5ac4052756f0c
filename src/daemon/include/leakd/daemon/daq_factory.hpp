#pragma once
// leakd's DAQ: the driver named by daq.driver, built but not yet configured.

#include <memory>

#include "leakd/config/config.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::daemon {

/// Throws ConfigError for a driver that lacks its input (scenario, recording).
std::unique_ptr<hal::Daq> make_daq(const common::Config& config);

}  // namespace leakd::daemon
