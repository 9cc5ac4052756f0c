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
    /// Play a file of another sample period on the configured Δt's grid, each sample the latest
    /// row at or before it (docs/recording.md, "Another sample period"); false: such a file is
    /// refused. leaksim's --resample sets it.
    bool resample = false;
    /// A jump of the file's time beyond this stops the replay with the line (two recordings
    /// joined, or a corrupt time): shorter gaps are replayed as missing samples, one per Δt.
    double max_gap_s = 3600.0;
};

/// The reader of `daq.replay`, with the comedi_test board's size (8 AI, 8 AO) as the default.
[[nodiscard]] common::DaqDriverReader replay_settings_reader();

}  // namespace leakd::hal
