// Issue 3 §3: the accuracy floors, on SimDaq and the simulated clock, several seeds each.

#include <cmath>

#include <gtest/gtest.h>

#include "hil_support.hpp"
#include "leakd/plant/plant.hpp"
#include "leakd/scenario/scenario.hpp"

using namespace leakd;

namespace {

class Experiment1 : public testing::TestWithParam<int> {};

TEST_P(Experiment1, DetectsIsolatesAndSizesTheLeakOfThePaper) {
    const common::Config config = test::sim_config();
    // The engine's friction estimate just before the operating-point change (200 s) and just
    // before the leak (600 s), averaged over 40 s of MONITORING.
    double before = 0, after = 0;
    int n_before = 0, n_after = 0;
    const sim::RunSummary s = test::run(config, "config/scenarios/experiment1.yaml", GetParam(),
                                        [&](const core::Estimate& e) {
                                            if (e.state != core::EngineState::monitoring) return;
                                            if (e.t_s >= 160 && e.t_s < 199)
                                                before += e.friction, ++n_before;
                                            if (e.t_s >= 560 && e.t_s < 599)
                                                after += e.friction, ++n_after;
                                        });
    ASSERT_TRUE(s.truth);
    EXPECT_EQ(s.false_alarms, 0) << "an alarm before the leak";
    ASSERT_TRUE(s.detection_delay_s) << "the leak was not detected";
    EXPECT_LE(*s.detection_delay_s, 60.0);
    ASSERT_TRUE(s.position_error_m) << "the leak was not isolated";
    EXPECT_LE(std::abs(*s.position_error_m), 1.7) << "2 % of Z";
    ASSERT_TRUE(s.leak_flow_error_pct);
    EXPECT_LE(std::abs(*s.leak_flow_error_pct), 5.0);
    EXPECT_EQ(s.final_state, core::EngineState::isolated);

    // The plant's own mean friction at those times.
    plant::Scenario scn = test::scenario(config, "config/scenarios/experiment1.yaml");
    scn.seed = static_cast<std::uint64_t>(GetParam());
    plant::Plant p(*scn.plant, scn);
    p.advance(199.0);
    const double plant_before = p.truth().mean_friction;
    p.advance(400.0);
    const double plant_after = p.truth().mean_friction;
    ASSERT_GT(n_before, 100);
    ASSERT_GT(n_after, 100);
    EXPECT_NEAR(before / n_before / plant_before, 1.0, 0.02);
    EXPECT_NEAR(after / n_after / plant_after, 1.0, 0.02);
    EXPECT_LT(plant_after, plant_before);  // the faster flow has the lower friction
}

INSTANTIATE_TEST_SUITE_P(Seeds, Experiment1, testing::Values(1, 2, 3));

TEST(FaultOnHOut, FaultNoAlarmThenMonitoringResumes) {
    const common::Config config = test::sim_config();
    bool saw_fault = false, resumed = false;
    double fault_end = 0;
    const sim::RunSummary s = test::run(
        config, "config/scenarios/fault-h-out-open-loop.yaml", 1, [&](const core::Estimate& e) {
            if (e.state == core::EngineState::fault) {
                saw_fault = true;
                EXPECT_NE(e.status[3], core::ChannelStatus::ok);
                fault_end = e.t_s;
            }
            if (saw_fault && e.state == core::EngineState::monitoring) resumed = true;
        });
    EXPECT_TRUE(saw_fault);
    EXPECT_TRUE(resumed) << "monitoring did not resume after the fault ended at " << fault_end;
    EXPECT_TRUE(s.alarm_times_s.empty()) << "a leak alarm from a failed channel";
    ASSERT_FALSE(s.faults.empty());
    EXPECT_NE(s.faults.front().find("h_out open_loop"), std::string::npos) << s.faults.front();
}

TEST(LeaksAlongThePipe, EachDetectedAndIsolatedWithin2_5m) {
    const common::Config config = test::sim_config();
    const auto results = test::sweep(config, "config/scenarios/experiment1.yaml", 2,
                                     {10.0, 20.0, 42.0, 64.5, 75.0}, "2%");
    for (const auto& r : results) {
        SCOPED_TRACE("position " + std::to_string(r.c.position_m) + " seed " +
                     std::to_string(r.c.seed));
        EXPECT_EQ(r.summary.false_alarms, 0);
        ASSERT_TRUE(r.summary.detection_delay_s);
        ASSERT_TRUE(r.summary.position_error_m);
        EXPECT_LE(std::abs(*r.summary.position_error_m), 2.5);
    }
}

// Sample periods the prototype's pipe does not fit (docs/algorithm.md, "The grid"): with
// `reaches: auto` the detector takes model sub-steps (0.2 s: N = 13, M = 11; 0.5 s: N = 8,
// M = 17; 1 s: N = 4, M = 17) and still finds and places 2 % leaks, the plant on its own grid.
class OtherSamplePeriods : public testing::TestWithParam<double> {};

TEST_P(OtherSamplePeriods, TwoPercentLeaksFoundAndPlaced) {
    const double period = GetParam();
    const common::Config config = test::sim_config(
        {"detector.sample_period_s=" + std::to_string(period), "detector.reaches=auto"});
    ASSERT_GT(core::validate(config.engine).substeps, 1);
    const auto results =
        test::sweep(config, "config/scenarios/experiment1.yaml", 2, {10.0, 42.0, 75.0}, "2%");
    for (const auto& r : results) {
        SCOPED_TRACE("position " + std::to_string(r.c.position_m) + " seed " +
                     std::to_string(r.c.seed));
        EXPECT_EQ(r.summary.false_alarms, 0);
        ASSERT_TRUE(r.summary.detection_delay_s);
        EXPECT_LE(*r.summary.detection_delay_s, 60.0);
        ASSERT_TRUE(r.summary.position_error_m);
        EXPECT_LE(std::abs(*r.summary.position_error_m), 2.0);
    }
}

INSTANTIATE_TEST_SUITE_P(Grid, OtherSamplePeriods, testing::Values(0.2, 0.5, 1.0));

TEST(ThePaperScheme, IsStillAvailableAndDetectsExperiment1) {
    // The reference: no learning, one frozen friction factor, isolation by (17).
    const common::Config config = test::sim_config(
        {"detector.learning.enabled=false", "detector.learning.adaptive_threshold=false",
         "detector.friction_law.model=scalar", "detector.isolation.method=exact"});
    const sim::RunSummary s = test::run(config, "config/scenarios/experiment1.yaml", 1);
    EXPECT_EQ(s.false_alarms, 0);
    ASSERT_TRUE(s.detection_delay_s);
    EXPECT_NEAR(*s.detection_delay_s, 24.0, 3.0);  // the paper's 24 s
    ASSERT_TRUE(s.position_error_m);
    // docs/algorithm.md "Sensitivities": one frozen friction factor is biased on this plant (1–3
    // m).
    EXPECT_GT(*s.position_error_m, 0.5);
    EXPECT_LT(*s.position_error_m, 4.0);
}

}  // namespace
