// Issue 13's long pipeline: 10 km of DN300 steel sampled at 1 s
// (config/examples/long-line-sim.yaml: the detector on an automatic grid with model sub-steps, N =
// 25 and M = 3; the plant on its own 200 reaches). 1 % and 2 % leaks along the line, an hour after
// the start: every one found and placed within 1 % of Z (100 m) on average over the seeds, no false
// alarm in the hour before. The same line with a SCADA's instruments and cooling water, a variant
// the detector was not tuned on (config/examples/scenarios/long-line-instruments.yaml): every leak
// found and covered by its interval, within 3 % of Z for 1 % leaks and 1.5 % for 2 %, and six
// leak-free hours without an alarm.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "hil_support.hpp"
#include "leakd/config/config.hpp"
#include "leakd/core/engine_config.hpp"

using namespace leakd;

namespace {

TEST(LongLine, OneAndTwoPercentLeaksWithinOnePercentOfTheLength) {
    const common::Config config =
        common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/examples/long-line-sim.yaml");
    const core::DerivedPipe d = core::validate(config.engine);
    EXPECT_EQ(d.reaches, 25);
    EXPECT_EQ(d.substeps, 3);
    const auto results = test::sweep(config, "config/examples/scenarios/long-line.yaml", 3,
                                     {1000.0, 5000.0, 9000.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.max_delay(), g.leak == "2%" ? 90.0 : 180.0);
        EXPECT_LE(g.mean_abs_error(), 100.0);
        EXPECT_EQ(g.covered(), g.isolated());
    }
}

common::Config long_line() {
    return common::load_config(std::string(LEAKD_SOURCE_DIR) +
                               "/config/examples/long-line-sim.yaml");
}

TEST(LongLine, ScadaInstrumentsAndCoolingWaterAreFoundAndCovered) {
    const auto results =
        test::sweep(long_line(), "config/examples/scenarios/long-line-instruments.yaml", 3,
                    {1000.0, 5000.0, 9000.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.max_delay(), g.leak == "2%" ? 90.0 : 180.0);
        EXPECT_LE(g.mean_abs_error(), g.leak == "2%" ? 150.0 : 300.0);
        EXPECT_EQ(g.covered(), g.isolated());
    }
}

// Six leak-free hours of those instruments, the water cooling and warming again: no alarm, and
// the learnt threshold (far less negative than the default, Φ of a 10 % leak) within 10 minutes.
TEST(LongLine, ScadaInstrumentsRaiseNoAlarmInSixLeakFreeHours) {
    double first = 0.0, engaged = -1.0;
    const sim::RunSummary s =
        test::run(long_line(), "config/examples/scenarios/long-line-instruments-leak-free-6h.yaml",
                  1, [&](const core::Estimate& e) {
                      if (first == 0.0) first = e.threshold;
                      if (engaged < 0 && e.state == core::EngineState::monitoring &&
                          e.threshold > 0.01 * first)
                          engaged = e.t_s;
                  });
    EXPECT_LT(first, 0.0);
    EXPECT_TRUE(s.alarm_times_s.empty())
        << "first false alarm at " << s.alarm_times_s.front() << " s";
    EXPECT_GT(engaged, 0.0) << "the learnt threshold never engaged";
    EXPECT_LE(engaged, 600.0);
}

}  // namespace
