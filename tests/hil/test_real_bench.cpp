// The WHUT bench configured (config/examples/whut-bench.yaml: 144 m of steel at 10 Hz, a grid
// with model sub-steps) replaying its three real leak-free recordings (tests/data/whut-bench):
// every recording replays to its end; the summary gives the learnt friction and meter offset and
// the samples the recorder missed. None raises an alarm or a fault (docs/accuracy.md §5, "The
// real bench configured").

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/core/engine_config.hpp"
#include "leakd/sim/scenario_run.hpp"

using namespace leakd;

namespace {

std::string source(const std::string& relative) {
    return std::string(LEAKD_SOURCE_DIR) + "/" + relative;
}

sim::RunSummary replay(const std::string& run) {
    const common::Config config = common::load_config(source("config/examples/whut-bench.yaml"));
    return sim::run_replay(config, source("tests/data/whut-bench/" + run), sim::RunOptions{});
}

TEST(RealBench, TheGridHasSubSteps) {
    const common::Config config = common::load_config(source("config/examples/whut-bench.yaml"));
    const core::DerivedPipe d = core::validate(config.engine);
    EXPECT_EQ(d.reaches, 20);
    EXPECT_EQ(d.substeps, 19);
}

TEST(RealBench, RunOneReplaysWithoutAlarmOrFault) {
    const sim::RunSummary s = replay("run1-1pump.csv");
    EXPECT_EQ(s.samples, 6549);  // 6 548 rows and the one sample the recorder missed
    ASSERT_TRUE(s.missing_samples);
    EXPECT_EQ(*s.missing_samples, 1);
    EXPECT_TRUE(s.alarm_times_s.empty()) << s.alarm_times_s.front();
    EXPECT_TRUE(s.faults.empty()) << s.faults.front();
    ASSERT_TRUE(s.friction);
    ASSERT_TRUE(s.flow_offset_m3s);
    // The meters differ by −3.6 % of 2.2e-4 m³/s (tests/data/whut-bench/README.md): the learnt
    // offset is of that sign and order.
    EXPECT_LT(*s.flow_offset_m3s, 0.0);
    EXPECT_GT(*s.flow_offset_m3s, -2e-5);
}

TEST(RealBench, RunsTwoAndFourReplayWithoutAlarmOrFault) {
    // Run 2's outlet-meter spikes (one at 300.7 s whose tail lasts 0.9 s) and run 4's burst of
    // three in 3 s (373–376 s) are bridged, not taken for new levels; run 4's threshold, learnt
    // from a minute of Φ, stays below what the offset's uncertainty explains.
    for (const char* run : {"run2-2pumps.csv", "run4-4pumps.csv"}) {
        SCOPED_TRACE(run);
        const sim::RunSummary s = replay(run);
        EXPECT_GT(s.samples, 6000);
        EXPECT_TRUE(s.alarm_times_s.empty()) << s.alarm_times_s.front();
        EXPECT_TRUE(s.faults.empty()) << s.faults.front();
        ASSERT_TRUE(s.friction && std::isfinite(*s.friction));
        ASSERT_TRUE(s.flow_offset_m3s && std::isfinite(*s.flow_offset_m3s));
        // Q_in above Q_out in both (tests/data/whut-bench/README.md): positive learnt offsets.
        EXPECT_GT(*s.flow_offset_m3s, 0.0);
        EXPECT_LT(*s.flow_offset_m3s, 3e-5);
    }
}

}  // namespace
