#pragma once
// `leaksim run` and `leaksim replay`: the detector on the simulated plant (through SimDaq and
// the conversion chain, as in the daemon) or on a recording (through ReplayDaq).

#include <functional>
#include <string>

#include "leakd/config/config.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/plant/scenario.hpp"
#include "leakd/sim/run_summary.hpp"

namespace leakd::sim {

struct RunOptions {
    std::string record_path;  ///< --record: the recording CSV (empty: none)
    std::string events_path;  ///< --events: NDJSON of the events (empty: none)
    /// Called about once per simulated minute with the fraction done (progress bars).
    std::function<void(double)> progress;
    /// Called with every estimate (tune collects Φ with it).
    std::function<void(const core::Estimate&)> on_estimate;
    /// A replay: the samples it will have, for `progress` (0: unknown, no progress).
    long expected_samples = 0;
    /// A replay: stop after this many cycles (0: when the Daq is exhausted), for a driver that
    /// never runs out (leaksim replay --driver comedi or sim).
    long max_cycles = 0;
};

/// Runs the detector against the plant for the scenario's duration, applying its valve
/// commands as an operator would, and scores the result against the plant's truth.
RunSummary run_scenario(const common::Config& config, const plant::Scenario& scenario,
                        const RunOptions& options);

/// Runs the detector on a recording (docs/recording.md), resampled or not and with the longest
/// gap as `daq.replay` says. Throws common::RecordingError (with the line and column) when the
/// file is bad.
RunSummary run_replay(const common::Config& config, const std::string& input_csv,
                      const RunOptions& options);

/// The same on any Daq that delivers a recording's samples (ReplayDaq, or imposed data held in
/// memory): the loop of `leaksim replay`, until the Daq is exhausted.
RunSummary run_replay(const common::Config& config, hal::Daq& daq, const RunOptions& options);

/// The leak the plant produced, for scoring: the first that started (a scenario leak or a
/// valve opened by a command); nullopt when none did.
std::optional<LeakTruthSummary> leak_truth(const plant::Plant& plant,
                                           const plant::Scenario& scenario);

}  // namespace leakd::sim
