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

common::Config long_line() {
    return common::load_config(std::string(LEAKD_SOURCE_DIR) +
                               "/config/examples/long-line-sim.yaml");
}

/// 3 seeds of 1 % and 2 % leaks at 1, 5 and 9 km of `scenario`: each found within 180 s and 90 s,
/// none before its onset, every interval covering its leak, and each group's mean |error| within
/// the leak's bound (m).
void expect_found_and_covered(const std::string& scenario, double bound_1pct_m,
                              double bound_2pct_m) {
    const auto results = test::sweep(long_line(), scenario, 3, {1000.0, 5000.0, 9000.0}, "1%,2%");
    for (const auto& g : test::groups(results)) {
        SCOPED_TRACE(g.leak + " at " + std::to_string(g.position_m) + " m");
        EXPECT_EQ(g.false_alarms(), 0);
        EXPECT_EQ(g.detected(), static_cast<int>(g.runs.size()));
        EXPECT_LE(g.max_delay(), g.leak == "2%" ? 90.0 : 180.0);
        EXPECT_LE(g.mean_abs_error(), g.leak == "2%" ? bound_2pct_m : bound_1pct_m);
        EXPECT_EQ(g.covered(), g.isolated());
    }
}

TEST(LongLine, OneAndTwoPercentLeaksWithinOnePercentOfTheLength) {
    const core::DerivedPipe d = core::validate(long_line().engine);
    EXPECT_EQ(d.reaches, 25);
    EXPECT_EQ(d.substeps, 3);
    expect_found_and_covered("config/examples/scenarios/long-line.yaml", 100.0, 100.0);
}

TEST(LongLine, ScadaInstrumentsAndCoolingWaterAreFoundAndCovered) {
    expect_found_and_covered("config/examples/scenarios/long-line-instruments.yaml", 300.0, 150.0);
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
