// The real-time loop's cycle on the FakeDaq: snapshots, commands and their results, the safe
// outputs after K failures or missed deadlines, the DAQ handed over for reopening, the ring.

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "daemon_test_support.hpp"
#include "leakd/config/config.hpp"
#include "leakd/daemon/rt_loop.hpp"

using namespace leakd;
using daemon::RtCommand;
using daemon::RtCommandKind;
using daemon::RtLoop;
using daemon::RtRefusal;
using daemon::SafeReason;
using daemon::Snapshot;

namespace {

common::Config prototype() {
    auto c = common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    c.engine.startup_s = 5.0;
    c.engine.isolation_settle_s = 2.0;
    c.engine.isolation_window = 20;
    // The fake's meters agree exactly: a 1 % default threshold is conservative for it, and its
    // leak comes before the learnt threshold would engage.
    c.engine.threshold_default_leak_fraction = 0.01;
    return c;
}

struct Rig {
    common::Config cfg = prototype();
    test::FakeDaq daq{cfg};
    daemon::RtLoopOptions opts;
    std::unique_ptr<RtLoop> loop;
    Snapshot last;
    std::uint64_t snapshots = 0;

    static daemon::RtLoopOptions simulated() {
        daemon::RtLoopOptions o;
        o.simulated_clock = true;
        return o;
    }
    explicit Rig(daemon::RtLoopOptions o = simulated()) : opts(o) {
        loop = std::make_unique<RtLoop>(cfg, daq, opts);
        loop->begin();
    }
    /// Runs n cycles, draining the snapshots as the supervisor does.
    void run(int n) {
        for (int i = 0; i < n; ++i) {
            ASSERT_TRUE(loop->cycle());
            Snapshot s;
            while (loop->pop_snapshot(s)) {
                last = s;
                ++snapshots;
            }
        }
    }
    void run_until(core::EngineState st, int limit = 5000) {
        for (int i = 0; i < limit && last.estimate.state != st; ++i)
            run(1);
        ASSERT_EQ(last.estimate.state, st);
    }
    daemon::RtResult command(RtCommand c) {
        c.token = ++token;
        EXPECT_TRUE(loop->post(c));
        run(1);
        daemon::RtResult r;
        EXPECT_TRUE(loop->pop_result(r));
        EXPECT_EQ(r.token, c.token);
        return r;
    }
    static RtCommand valve(double percent, std::uint64_t cycles = 100000) {
        RtCommand c;
        c.kind = RtCommandKind::valve;
        c.output = 0;
        c.open_percent = percent;
        c.duration_cycles = cycles;
        return c;
    }
    static RtCommand simple(RtCommandKind k) {
        RtCommand c;
        c.kind = k;
        return c;
    }
    std::uint64_t token = 0;
};

TEST(RtLoop, EveryCycleGivesASnapshotAndTheEngineWarmsUp) {
    Rig r;
    r.run(10);
    EXPECT_EQ(r.snapshots, 10u);
    EXPECT_EQ(r.last.cycle, 9u);
    EXPECT_NEAR(r.last.t_s, 9 * r.cfg.engine.sample_period_s, 1e-9);
    EXPECT_EQ(r.last.estimate.state, core::EngineState::starting);
    for (double ma : r.last.ma) {
        EXPECT_GT(ma, 4.0);
        EXPECT_LT(ma, 20.0);
    }
    EXPECT_NEAR(r.last.sample.h_in_m, 5.0, 0.01);
    EXPECT_EQ(r.loop->heartbeat(), 10u);
    r.run_until(core::EngineState::monitoring);
    EXPECT_EQ(r.last.safe_reason, SafeReason::none);
    EXPECT_EQ(r.daq.writes.load(), r.daq.reads.load());  // read, step, write every cycle
}

TEST(RtLoop, AValveTestOpensIsWrittenAndClosesByItself) {
    Rig r;
    r.run_until(core::EngineState::monitoring);
    const auto res = r.command(Rig::valve(100.0, 20));
    ASSERT_TRUE(res.ok) << static_cast<int>(res.refusal);
    EXPECT_NEAR(r.daq.percent(0), 100.0, 1e-6);
    EXPECT_EQ(r.last.valve_change[0], daemon::ValveChange::command);
    EXPECT_NEAR(r.last.valve_expires_t_s[0], res.expires_t_s, 1e-9);
    r.run(19);  // open for 20 cycles in all, the command's own included
    EXPECT_NEAR(r.daq.percent(0), 100.0, 1e-6);
    r.run(1);
    EXPECT_NEAR(r.daq.percent(0), 0.0, 1e-6);
    EXPECT_EQ(r.last.valve_change[0], daemon::ValveChange::expired);
}

TEST(RtLoop, AlarmAckRearmAndTheRulesOfValveTests) {
    Rig r;
    EXPECT_EQ(r.command(Rig::valve(100.0)).refusal, RtRefusal::starting);
    r.run_until(core::EngineState::monitoring);
    EXPECT_EQ(r.command(Rig::simple(RtCommandKind::ack)).refusal, RtRefusal::no_alarm);
    ASSERT_TRUE(r.command(Rig::valve(100.0)).ok);  // the fake's leak follows the first valve
    r.run_until(core::EngineState::leak);
    // While the alarm is raised, no test valve may open; closing is fine.
    EXPECT_EQ(r.command(Rig::valve(50.0)).refusal, RtRefusal::alarm_active);
    EXPECT_TRUE(r.command(Rig::simple(RtCommandKind::ack)).ok);
    r.run(1);
    EXPECT_TRUE(r.last.estimate.acknowledged);
    EXPECT_EQ(r.command(Rig::simple(RtCommandKind::ack)).refusal, RtRefusal::already_acknowledged);
    EXPECT_TRUE(r.command(Rig::valve(0.0)).ok);
    EXPECT_NEAR(r.daq.percent(0), 0.0, 1e-6);
    EXPECT_TRUE(r.command(Rig::simple(RtCommandKind::rearm)).ok);
    r.run(1);
    EXPECT_EQ(r.last.estimate.state, core::EngineState::starting);
    r.run_until(core::EngineState::monitoring);
}

TEST(RtLoop, KConsecutiveFailuresGoSafeAndHandTheDaqOver) {
    Rig r;
    r.run_until(core::EngineState::monitoring);
    ASSERT_TRUE(r.command(Rig::valve(100.0)).ok);
    const int k = r.cfg.daq.max_consecutive_failures;
    r.daq.fail_reads = k - 1;
    r.run(k - 1);
    EXPECT_EQ(r.last.safe_reason, SafeReason::none);  // K-1 failures: not yet
    EXPECT_NEAR(r.daq.percent(0), 100.0, 1e-6);
    r.run(2);  // one good read resets the count
    EXPECT_EQ(r.last.safe_reason, SafeReason::none);
    r.daq.fail_reads = k + 5;
    r.run(k);
    EXPECT_EQ(r.last.safe_reason, SafeReason::daq_failures);
    EXPECT_TRUE(r.last.daq_parked);
    EXPECT_TRUE(r.loop->daq_parked());
    EXPECT_NEAR(r.daq.percent(0), r.daq.safe_percent(0), 1e-6);
    EXPECT_EQ(r.last.valve_change[0], daemon::ValveChange::safe);
    EXPECT_EQ(r.last.estimate.state, core::EngineState::fault);
    // Parked: the loop no longer touches the board, and refuses to open valves.
    const auto reads = r.daq.reads.load();
    r.run(5);
    EXPECT_EQ(r.daq.reads.load(), reads);
    EXPECT_EQ(r.command(Rig::valve(100.0)).refusal, RtRefusal::outputs_safe);
    // The supervisor reopens it and hands it back.
    r.daq.fail_reads = 0;
    ASSERT_TRUE(r.daq.reopen());
    r.loop->unpark();
    r.run(1);
    EXPECT_EQ(r.last.safe_reason, SafeReason::none);
    EXPECT_FALSE(r.last.daq_parked);
    EXPECT_GT(r.daq.reads.load(), reads);
}

TEST(RtLoop, ALostDeviceGoesSafeAtOnce) {
    Rig r;
    r.run_until(core::EngineState::monitoring);
    r.daq.lost = true;
    r.run(1);
    EXPECT_EQ(r.last.safe_reason, SafeReason::device_lost);
    EXPECT_TRUE(r.loop->daq_parked());
    EXPECT_EQ(r.last.read_status, hal::IoStatus::device_lost);
}

TEST(RtLoop, MissedDeadlinesSkipWholePeriodsAndKOfThemGoSafe) {
    daemon::RtLoopOptions o;
    o.time_scale = 100.0;  // a 1.18 ms period
    Rig r(o);
    r.run(3);
    // A shared test machine may miss a 1.18 ms deadline now and then: count from here.
    const auto misses_before = r.last.deadline_misses;
    const auto cycle_before = r.last.cycle;
    const int k = r.cfg.daemon.rt.max_consecutive_misses;
    r.daq.slow_read_ns = 4'000'000;  // every cycle overruns by more than two periods
    r.run(k + 1);
    EXPECT_GE(r.last.deadline_misses - misses_before, static_cast<std::uint64_t>(k));
    EXPECT_GE(r.last.skipped_periods, 2u);
    EXPECT_EQ(r.last.safe_reason, SafeReason::deadline_misses);
    // The cycle index counts the skipped periods: time stays the plant's.
    EXPECT_GE(r.last.cycle - cycle_before, 3u * static_cast<std::uint64_t>(k));
    r.daq.slow_read_ns = 0;
    for (int i = 0; i < 100 && r.last.safe_reason != SafeReason::none; ++i)
        r.run(1);
    EXPECT_EQ(r.last.safe_reason, SafeReason::none);  // an on-time cycle ends it
}

TEST(RtLoop, TheSimulatedClockWaitsForTheSupervisorInsteadOfDropping) {
    daemon::RtLoopOptions o;
    o.ring_capacity = 16;
    o.simulated_clock = true;
    common::Config cfg = prototype();
    test::FakeDaq daq(cfg);
    RtLoop loop(cfg, daq, o);
    std::thread rt([&] { loop.run(); });
    std::uint64_t expected = 0;
    Snapshot s;
    while (expected < 2000) {
        if (!loop.pop_snapshot(s)) {
            std::this_thread::yield();
            continue;
        }
        ASSERT_EQ(s.cycle, expected);  // none missing, in order
        ++expected;
        if (expected % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    loop.stop();
    while (!loop.finished())
        (void)loop.pop_snapshot(s);
    rt.join();
    EXPECT_EQ(s.snapshots_dropped, 0u);
    EXPECT_TRUE(loop.finished());
}

TEST(RtLoop, TheRealClockDropsSnapshotsRatherThanWait) {
    daemon::RtLoopOptions o;
    o.ring_capacity = 8;
    o.time_scale = 100.0;
    common::Config cfg = prototype();
    test::FakeDaq daq(cfg);
    RtLoop loop(cfg, daq, o);
    loop.begin();
    for (int i = 0; i < 20; ++i)
        ASSERT_TRUE(loop.cycle());  // nobody drains the ring
    EXPECT_EQ(loop.heartbeat(), 20u);
    Snapshot s, last;
    int n = 0;
    while (loop.pop_snapshot(s)) {
        last = s;
        ++n;
    }
    EXPECT_EQ(n, 8);
    // The drop count travels in later snapshots.
    ASSERT_TRUE(loop.cycle());
    ASSERT_TRUE(loop.pop_snapshot(s));
    EXPECT_EQ(s.snapshots_dropped, 12u);
}

}  // namespace
