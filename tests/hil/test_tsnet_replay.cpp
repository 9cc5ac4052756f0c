// TSNet's leak trace (tests/data/tsnet/README.md: an independent simulator, no sensor noise)
// replayed as it is, at its own rate of 216 samples per second: the detector's grid follows the
// rate (detector.reaches: auto), and the signals, steady for one second, then ringing after the
// leak's opening until they settle to their last printed digit, are no stuck sensors
// (docs/algorithm.md, "Spikes"). Before the settling rule all but the reservoir's head were
// called stuck within 30 s.

#include <string>

#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/core/estimate.hpp"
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

}  // namespace
