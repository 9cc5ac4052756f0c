// Issue 4 §3 in reduced form (fewer seeds than the README's table): the targets of the improved
// detector, on the nominal plant and on plants it was not tuned to. Release build only (`long`).

#include <cmath>

#include <gtest/gtest.h>

#include "hil_support.hpp"

using namespace leakd;

namespace {

class Targets : public testing::TestWithParam<const char*> {};

TEST_P(Targets, TwoAndOnePercentLeaksAlongThePipe) {
    const common::Config config = test::sim_config();
    const auto results =
        test::sweep(config, GetParam(), 2, {10.0, 20.0, 42.0, 64.5, 75.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.max_abs_magnitude_error_pct(), 2.0);
        if (g.leak == "2%") {
            EXPECT_LE(g.mean_abs_error(), 0.43);
            EXPECT_LE(g.error_std(), 1.0);
            EXPECT_LE(g.max_delay(), 24.0);
        } else {
            EXPECT_LE(g.mean_abs_error(), 0.85);
            EXPECT_LE(g.max_delay(), 60.0);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Plants, Targets,
                         testing::Values("config/scenarios/experiment1.yaml",
                                         "config/scenarios/robustness/op-change-during-leak.yaml",
                                         "config/scenarios/robustness/meter-offset.yaml",
                                         "config/scenarios/robustness/noise-x0.5.yaml",
                                         "config/scenarios/robustness/roughness-0.01mm.yaml",
                                         "config/scenarios/robustness/roughness-0.1mm.yaml",
                                         "config/scenarios/robustness/pump-and-outlet.yaml",
                                         // three times the noise needs more data than
                                         // experiment 1's (docs/accuracy.md §3)
                                         "config/scenarios/robustness/noise-x3-long.yaml"));

TEST(LeakFreeDay, NoAlarmInADayOfOperatingPointChanges) {
    const common::Config config = test::sim_config();
    const sim::RunSummary s = test::run(config, "config/scenarios/leak-free-day.yaml", 1);
    EXPECT_TRUE(s.alarm_times_s.empty())
        << "first false alarm at " << s.alarm_times_s.front() << " s";
    EXPECT_EQ(s.final_state, core::EngineState::monitoring);
    EXPECT_GT(s.samples, 700000);
}

TEST(LeakFreeDay, NoAlarmWithThreeTimesTheNoise) {
    // The same detector configuration on a noisier plant: the adaptive threshold follows.
    const common::Config config = test::sim_config();
    plant::Scenario day = test::scenario(config, "config/scenarios/leak-free-day.yaml");
    const plant::Scenario noisy =
        test::scenario(config, "config/scenarios/robustness/noise-x3.yaml");
    day.plant = noisy.plant;
    sim::RunOptions o;
    const sim::RunSummary s = sim::run_scenario(config, day, o);
    EXPECT_TRUE(s.alarm_times_s.empty())
        << "first false alarm at " << s.alarm_times_s.front() << " s";
}

}  // namespace
