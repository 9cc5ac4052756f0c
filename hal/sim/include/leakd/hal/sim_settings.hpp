#pragma once
// The sim driver's own keys of `daq:` (docs/configuration.md): `daq.sim`, the scenario the
// simulated plant plays and the faults injected into the transfers.

#include <cstdint>
#include <string>

#include "leakd/config/daq_drivers.hpp"

namespace leakd::hal {

struct SimSettings {
    static constexpr const char* driver = "sim";

    std::string scenario;  ///< scenario YAML (docs/configuration.md "Scenario files"), relative to
                           ///< the config
    // Read errors (IoStatus::failed) injected from cycle `errors_from_cycle` on: every
    // `error_every_n`-th read fails for `error_burst` consecutive reads (0 = no errors).
    std::int64_t error_every_n = 0;
    std::int64_t error_burst = 1;
    std::int64_t errors_from_cycle = 0;
    // The device vanishes (IoStatus::device_lost, reopen() refused) at cycle `lost_at_cycle`
    // for `lost_for_cycles` cycles (-1 = never).
    std::int64_t lost_at_cycle = -1;
    std::int64_t lost_for_cycles = 0;
    // An overrun storm: the reads `slow_from_cycle` … + `slow_cycles` − 1 each sleep
    // `slow_read_s` (wall-clock seconds) before they return, so that the loop overruns its
    // period on purpose (-1 = never).
    std::int64_t slow_from_cycle = -1;
    std::int64_t slow_cycles = 0;
    double slow_read_s = 0.0;
};

/// The reader of `daq.sim`, with the comedi_test board's size (8 AI, 8 AO) as the default, and
/// the plant's model as the check of the `plant:` section.
[[nodiscard]] common::DaqDriverReader sim_settings_reader();

}  // namespace leakd::hal
