// Issue 13's long pipeline: 10 km of DN300 steel sampled at 1 s
// (config/examples/long-line-sim.yaml: the detector on an automatic grid with model sub-steps, N =
// 25 and M = 3; the plant on its own 200 reaches). 1 % and 2 % leaks along the line, an hour after
// the start: every one found and placed within 1 % of Z (100 m) on average over the seeds, no false
// alarm in the hour before.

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

}  // namespace
