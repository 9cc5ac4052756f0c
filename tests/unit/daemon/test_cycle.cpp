// daemon::Cycle alone (no clock, no queues, no socket: what leaksim links): the stamps, the
// failure policy counted once, and the driver's counters and last error handed on in the
// snapshot rather than read from the driver by another thread.

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/daemon/cycle.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/scenario/scenario.hpp"

using namespace leakd;
using testing::HasSubstr;

namespace {

struct NoCommands final : daemon::CommandPort {
    bool next(daemon::RtCommand&) noexcept override { return false; }
    void done(const daemon::RtResult&) noexcept override {}
};

struct Rig {
    common::Config cfg;
    std::unique_ptr<hal::SimDaq> daq;
    std::unique_ptr<daemon::Cycle> cycle;
    NoCommands none;
    daemon::Snapshot s;
    std::uint64_t period = 0;

    explicit Rig(const std::vector<std::string>& overrides) {
        cfg = common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml",
                                  overrides);
        auto scenario = common::load_scenario(
            std::string(LEAKD_SOURCE_DIR) + "/config/scenarios/operator-valve-test.yaml", cfg);
        daq = std::make_unique<hal::SimDaq>(cfg.daq,
                                            cfg.plant ? *cfg.plant : common::configured_plant(cfg),
                                            scenario, cfg.engine.sample_period_s);
        cycle = std::make_unique<daemon::Cycle>(cfg, *daq);
        daq->configure();
        daq->activate(cycle->outputs().safe());
    }
    void run(int n) {
        for (int i = 0; i < n; ++i)
            cycle->run(period++, none, s);
    }
};

TEST(Cycle, TheKthPeriodIsStampedKTimesThePeriod) {
    Rig r({});
    r.run(1);
    EXPECT_EQ(r.s.cycle, 0u);
    EXPECT_EQ(r.s.t_s, 0.0);
    r.run(9);
    EXPECT_EQ(r.s.cycle, 9u);
    EXPECT_DOUBLE_EQ(r.s.t_s, 9.0 * r.cfg.engine.sample_period_s);
}

TEST(Cycle, TheDriversCountersAndLastErrorTravelInTheSnapshot) {
    // Every 20th read fails, from the 10th on.
    Rig r({"daq.sim.faults={error_every_n: 20, error_burst: 1, errors_from_cycle: 10}"});
    r.run(5);
    EXPECT_EQ(r.s.daq_counters.reads, 5u);
    EXPECT_EQ(r.s.daq_counters.read_failures, 0u);
    EXPECT_EQ(r.s.daq_error_message(), "");
    r.run(30);
    EXPECT_EQ(r.s.daq_counters.reads, 35u);
    EXPECT_EQ(r.s.daq_counters.read_failures, 1u);
    EXPECT_EQ(r.s.daq_counters.writes, r.daq->counters().writes);
    EXPECT_THAT(std::string(r.s.daq_error_message()), HasSubstr("injected read error at cycle 29"));
    EXPECT_EQ(r.s.daq_failures, 1u);
    EXPECT_EQ(r.s.safe_reason, daemon::SafeReason::none);
}

TEST(Cycle, ConsecutiveFailuresAreCountedOnceAndReportedAsSuch) {
    // Bursts of 3 failed reads with a limit of 3: daq_failures (not a lost device), parked.
    Rig r({"daq.failures={max_consecutive: 3}",
           "daq.sim.faults={error_every_n: 100, error_burst: 3, errors_from_cycle: 0}"});
    r.run(97);
    EXPECT_EQ(r.s.safe_reason, daemon::SafeReason::none);
    r.run(2);
    EXPECT_EQ(r.s.safe_reason, daemon::SafeReason::none);  // two in a row: not yet
    r.run(1);
    EXPECT_EQ(r.s.safe_reason, daemon::SafeReason::daq_failures);
    EXPECT_EQ(r.s.read_status, hal::IoStatus::failed);
    EXPECT_TRUE(r.s.daq_parked);
    EXPECT_TRUE(r.cycle->parked());
    // Parked: not read; the counters stay as the last cycle that owned the DAQ left them.
    const auto reads = r.s.daq_counters.reads;
    r.run(3);
    EXPECT_EQ(r.s.daq_counters.reads, reads);
    EXPECT_EQ(r.s.read_status, hal::IoStatus::device_lost);
    // Reopened by its other owner: read again, the reopen counted in the next snapshot.
    ASSERT_TRUE(r.daq->reopen());
    r.daq->activate(r.cycle->outputs().safe());
    r.cycle->resume();
    r.run(1);
    EXPECT_EQ(r.s.safe_reason, daemon::SafeReason::none);
    EXPECT_EQ(r.s.daq_counters.reopens, 1u);
}

}  // namespace
