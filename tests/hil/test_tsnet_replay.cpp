// TSNet's leak trace (tests/data/tsnet/README.md: an independent simulator, no sensor noise)
// replayed as it is, at its own rate of 216 samples per second: the detector's grid follows the
// rate (detector.reaches: auto), and the signals, steady for one second, then ringing after the
// leak's opening until they settle to their last printed digit, are no stuck sensors
// (docs/algorithm.md, "Spikes"). Before the settling rule all but the reservoir's head were
// called stuck within 30 s. Resampled to the prototype's own period instead (docs/recording.md,
// "Another sample period"), the same trace plays through the replay driver as leakd's would.

#include <exception>
#include <string>

#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/core/estimate.hpp"
#include "leakd/hal/replay_daq.hpp"
#include "leakd/hal/replay_settings.hpp"
#include "leakd/sim/scenario_run.hpp"

using namespace leakd;

namespace {

std::string source(const std::string& relative) {
    return std::string(LEAKD_SOURCE_DIR) + "/" + relative;
}

TEST(TsNetReplay, ALeakTraceWithoutNoiseAtItsOwnRateHasNoStuckSensor) {
    const common::Config config =
        common::load_config(source("config/prototype-sim.yaml"),
                            {"detector.sample_period_s=0.0046296296", "detector.reaches=auto"});
    const sim::RunSummary s = sim::run_replay(
        config, source("tests/data/tsnet/leak-at-20m-emitter.csv"), sim::RunOptions{});
    EXPECT_EQ(s.samples, 12960);
    EXPECT_TRUE(s.faults.empty()) << s.faults.front();
    EXPECT_NE(s.final_state, core::EngineState::fault);
}

/// The replay driver as leakd's registry builds it from `daq.replay` (the tests link the
/// drivers' settings only).
hal::ReplayDaq replay_daq(const common::Config& c) {
    const auto& r = c.daq.settings<hal::ReplaySettings>();
    return {r.input, c.engine.sample_period_s, r.resample, r.max_gap_s};
}

TEST(TsNetReplay, ResampledToTheConfiguredPeriodItPlaysOnThatGrid) {
    const std::string trace = source("tests/data/tsnet/leak-at-20m-emitter.csv");
    const common::Config refused = common::load_config(
        source("config/prototype-sim.yaml"), {"daq.driver=replay", "daq.replay.input=" + trace});
    try {
        hal::ReplayDaq daq = replay_daq(refused);
        sim::run_replay(refused, daq, sim::RunOptions{});
        ADD_FAILURE() << "a trace at 1/216 s was played at 0.118 s without resampling";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("--resample"), std::string::npos) << e.what();
    }
    const common::Config config = common::load_config(
        source("config/prototype-sim.yaml"),
        {"daq.driver=replay", "daq.replay.input=" + trace, "daq.replay.resample=true"});
    hal::ReplayDaq daq = replay_daq(config);
    const sim::RunSummary s = sim::run_replay(config, daq, sim::RunOptions{});
    // 60 s at 0.118 s: grid points 0 … 508 (59.944 s; the last row is at 59.995 s).
    EXPECT_EQ(s.samples, 509);
    EXPECT_EQ(s.missing_samples.value_or(-1), 0);
    EXPECT_TRUE(s.faults.empty()) << s.faults.front();
    EXPECT_NE(s.final_state, core::EngineState::fault);
    // The same from the path alone (leaksim tune --input), as daq.replay says.
    const sim::RunSummary by_path = sim::run_replay(config, trace, sim::RunOptions{});
    EXPECT_EQ(by_path.samples, 509);
    EXPECT_THROW(sim::run_replay(refused, trace, sim::RunOptions{}), std::exception);
}

}  // namespace
