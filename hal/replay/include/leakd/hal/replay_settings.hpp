#pragma once
// The replay driver's own keys of `daq:` (docs/configuration.md): `daq.replay`, the recording
// to play.

#include <string>

#include "leakd/config/daq_drivers.hpp"

namespace leakd::hal {

struct ReplaySettings {
    static constexpr const char* driver = "replay";

    /// The recording (docs/recording.md "The contract"), resolved relative to the config; leaksim's
    /// --input overrides it.
    std::string input;
};

/// The reader of `daq.replay`, with the comedi_test board's size (8 AI, 8 AO) as the default.
[[nodiscard]] common::DaqDriverReader replay_settings_reader();

}  // namespace leakd::hal
