#include <cmath>

#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/engine.hpp"

using namespace leakd;
using core::EngineState;

namespace {

struct Rig {
    core::EngineConfig cfg = [] {
        auto c = test::prototype_engine(2);
        c.startup_s = 10.0;
        c.fault_recovery_s = 5.0;
        c.isolation_settle_s = 5.0;
        c.isolation_window = 50;
        return c;
    }();
    core::Engine engine{cfg};
    double f = 0.019;
    double q = test::dw_flow(cfg.pipe, f, 5.0, 2.0);
    int k = 0;

    core::Estimate feed(double q_in, double q_out, int n, int bad_channel = -1,
                        core::ChannelStatus why = core::ChannelStatus::open_loop) {
        core::Estimate e;
        for (int i = 0; i < n; ++i, ++k) {
            auto s = test::steady_sample(k * cfg.sample_period_s, q_in, q_out, 5.0, 2.0);
            if (bad_channel >= 0) s.status[static_cast<std::size_t>(bad_channel)] = why;
            e = engine.step(s);
        }
        return e;
    }
};

TEST(Engine, StartsThenMonitors) {
    Rig r;
    auto e = r.feed(r.q, r.q, 1);
    EXPECT_EQ(e.state, EngineState::starting);
    EXPECT_FALSE(e.events & core::event::state_changed);
    e = r.feed(r.q, r.q, 83);  // 10 s = 85 samples at 0.11794 s: the 85th ends STARTING
    EXPECT_EQ(e.state, EngineState::starting);
    e = r.feed(r.q, r.q, 1);
    EXPECT_EQ(e.state, EngineState::monitoring);
    EXPECT_TRUE(e.events & core::event::state_changed);
}

TEST(Engine, LeakGoesThroughLeakToIsolated) {
    Rig r;
    r.feed(r.q, r.q, 200);
    auto e = r.feed(r.q + 6e-5, r.q - 4e-5, 1);
    int guard = 0;
    while (!(e.events & core::event::alarm) && guard++ < 2000)
        e = r.feed(r.q + 6e-5, r.q - 4e-5, 1);
    ASSERT_EQ(e.state, EngineState::leak);
    EXPECT_TRUE(std::isfinite(e.friction_frozen));
    EXPECT_DOUBLE_EQ(e.friction, e.friction_frozen);
    EXPECT_TRUE(std::isnan(e.position_mean_m));  // settling
    while (!(e.events & core::event::isolated) && guard++ < 4000)
        e = r.feed(r.q + 6e-5, r.q - 4e-5, 1);
    EXPECT_EQ(e.state, EngineState::isolated);
    EXPECT_TRUE(std::isfinite(e.position_mean_m));
    EXPECT_TRUE(std::isfinite(e.position_real_m));
    EXPECT_GT(e.leak_flow_m3s, 0.0);
}

TEST(Engine, FailedChannelMeansFaultAndNoAlarm) {
    Rig r;
    r.feed(r.q, r.q, 200);
    // A leak's data, but h_out has failed: no decision may come from it. The first
    // max_gap_samples are bridged, the next is a fault.
    auto e = r.feed(r.q + 6e-5, r.q - 4e-5, r.cfg.max_gap_samples, 3);
    EXPECT_EQ(e.state, EngineState::monitoring);
    EXPECT_TRUE(e.events & core::event::gap_bridged);
    EXPECT_EQ(e.events & core::event::alarm, 0u);
    e = r.feed(r.q + 6e-5, r.q - 4e-5, 1, 3);
    EXPECT_EQ(e.state, EngineState::fault);
    EXPECT_FALSE(e.events & core::event::gap_bridged);
    EXPECT_TRUE(e.events & core::event::fault_begin);
    EXPECT_EQ(e.fault_mask, 1u << 3);
    EXPECT_EQ(e.status[3], core::ChannelStatus::open_loop);
    for (int i = 0; i < 2000; ++i) {
        e = r.feed(r.q + 6e-5, r.q - 4e-5, 1, 3);
        ASSERT_EQ(e.events & core::event::alarm, 0u);
        ASSERT_EQ(e.state, EngineState::fault);
    }
    // Good again: warm-up (STARTING), then MONITORING.
    e = r.feed(r.q, r.q, 1);
    EXPECT_TRUE(e.events & core::event::fault_end);
    EXPECT_EQ(e.state, EngineState::starting);
    e = r.feed(r.q, r.q, 60);
    EXPECT_EQ(e.state, EngineState::monitoring);
}

TEST(Engine, AFailedReadIsBridgedWithTheLastGoodValues) {
    Rig r;
    r.feed(r.q, r.q, 200);
    ASSERT_EQ(
        r.engine.step(test::steady_sample(r.k++ * r.cfg.sample_period_s, r.q, r.q, 5.0, 2.0)).state,
        EngineState::monitoring);
    // One read failed: every channel marked, the values garbage.
    auto s = test::steady_sample(r.k++ * r.cfg.sample_period_s, 0.0, 0.0, 0.0, 0.0);
    s.status.fill(core::ChannelStatus::daq_error);
    auto e = r.engine.step(s);
    EXPECT_EQ(e.state, EngineState::monitoring);
    EXPECT_TRUE(e.events & core::event::gap_bridged);
    EXPECT_FALSE(e.events & core::event::fault_begin);
    EXPECT_EQ(e.fault_mask, 0x0fu);  // reported as it is
    EXPECT_EQ(e.status[0], core::ChannelStatus::daq_error);
    // The observer saw the held values, not the zeros: the residuals stay near zero.
    EXPECT_NEAR(e.r_in_m3s, 0.0, 1e-5);
    EXPECT_NEAR(e.h_out_m, 2.0, 1e-3);
    e = r.feed(r.q, r.q, 1);
    EXPECT_EQ(e.state, EngineState::monitoring);
    EXPECT_FALSE(e.events & core::event::fault_end);
}

TEST(Engine, AGapIsBridgedWithTheMedianOfTheLastGoodValues) {
    // A spike's rising edge passes as good (one step within the band), then the spike fails
    // the checks for a whole gap: the gap holds the median of the last five good values (q),
    // not the edge, so the filtered flow does not climb towards the edge. Holding the edge
    // for 12 samples, (31) with α = 0.95 would end about half-way to it (1 − 0.95¹³ = 0.49).
    const Rig base;
    auto cfg = base.cfg;
    cfg.max_gap_samples = 12;
    core::Engine engine(cfg);
    const double q = base.q, dt = cfg.sample_period_s;
    int k = 0;
    core::Estimate e;
    for (; k < 200; ++k)
        e = engine.step(test::steady_sample(k * dt, q, q, 5.0, 2.0));
    ASSERT_EQ(e.state, EngineState::monitoring);
    const double edge = q * 1.02;
    e = engine.step(test::steady_sample(k++ * dt, q, edge, 5.0, 2.0));
    ASSERT_EQ(e.status[1], core::ChannelStatus::ok);
    for (int i = 0; i < cfg.max_gap_samples; ++i) {
        auto s = test::steady_sample(k++ * dt, q, q, 5.0, 2.0);
        s.status[1] = core::ChannelStatus::daq_error;
        e = engine.step(s);
        ASSERT_TRUE(e.events & core::event::gap_bridged);
    }
    EXPECT_NEAR(e.q_out_m3s, q, 0.1 * (edge - q));
}

TEST(Engine, OneReadInFiftyFailingNeverStopsTheDetector) {
    Rig r;
    r.feed(r.q, r.q, 200);
    for (int i = 0; i < 2000; ++i) {
        auto s = test::steady_sample(r.k++ * r.cfg.sample_period_s, r.q, r.q, 5.0, 2.0);
        if (i % 50 == 49) s.status.fill(core::ChannelStatus::daq_error);
        const auto e = r.engine.step(s);
        ASSERT_EQ(e.state, EngineState::monitoring) << "sample " << i;
    }
    // And a leak is still found.
    auto e = r.feed(r.q + 6e-5, r.q - 4e-5, 300);
    EXPECT_TRUE(e.state == EngineState::leak || e.state == EngineState::isolated);
}

TEST(Engine, WithoutBridgingEveryFailedSampleIsAFault) {
    Rig r;
    r.cfg.max_gap_samples = 0;
    core::Engine engine{r.cfg};
    core::Estimate e;
    for (int k = 0; k < 200; ++k)
        e = engine.step(test::steady_sample(k * r.cfg.sample_period_s, r.q, r.q, 5.0, 2.0));
    ASSERT_EQ(e.state, EngineState::monitoring);
    auto s = test::steady_sample(200 * r.cfg.sample_period_s, r.q, r.q, 5.0, 2.0);
    s.status[1] = core::ChannelStatus::daq_error;
    e = engine.step(s);
    EXPECT_EQ(e.state, EngineState::fault);
    EXPECT_TRUE(e.events & core::event::fault_begin);
}

TEST(Engine, AlarmRaisedBeforeAFaultIsKept) {
    Rig r;
    r.feed(r.q, r.q, 200);
    auto e = r.feed(r.q + 6e-5, r.q - 4e-5, 300);
    ASSERT_TRUE(e.state == EngineState::leak || e.state == EngineState::isolated);
    const double t_alarm = e.alarm_t_s;
    e = r.feed(r.q + 6e-5, r.q - 4e-5, 10, 0, core::ChannelStatus::daq_error);
    EXPECT_EQ(e.state, EngineState::fault);
    EXPECT_DOUBLE_EQ(e.alarm_t_s, t_alarm);
    e = r.feed(r.q + 6e-5, r.q - 4e-5, 1);
    EXPECT_TRUE(e.state == EngineState::leak || e.state == EngineState::isolated);
    EXPECT_DOUBLE_EQ(e.alarm_t_s, t_alarm);
}

TEST(Engine, AckKeepsTheAlarmRearmClearsIt) {
    Rig r;
    EXPECT_FALSE(r.engine.acknowledge());
    EXPECT_FALSE(r.engine.rearm());
    r.feed(r.q, r.q, 200);
    auto e = r.feed(r.q + 6e-5, r.q - 4e-5, 300);
    ASSERT_TRUE(r.engine.leak_latched());
    EXPECT_TRUE(r.engine.acknowledge());
    EXPECT_FALSE(r.engine.acknowledge());  // once
    e = r.feed(r.q + 6e-5, r.q - 4e-5, 1);
    EXPECT_TRUE(e.acknowledged);
    EXPECT_TRUE(e.events & core::event::acknowledged);
    EXPECT_NE(e.state, EngineState::monitoring);
    // The leak is repaired, then the operator re-arms.
    r.feed(r.q, r.q, 100);
    EXPECT_TRUE(r.engine.rearm());
    e = r.feed(r.q, r.q, 1);
    EXPECT_TRUE(e.events & core::event::rearmed);
    EXPECT_EQ(e.state, EngineState::starting);
    EXPECT_TRUE(std::isnan(e.friction_frozen));
    e = r.feed(r.q, r.q, 100);
    EXPECT_EQ(e.state, EngineState::monitoring);
    EXPECT_FALSE(e.acknowledged);
}

TEST(Engine, ImplausibleValuesAreFaultsToo) {
    Rig r;
    r.cfg.checks[0].max = 0.0065;
    core::Engine engine(r.cfg);
    auto s = test::steady_sample(0, 0.01, r.q, 5.0, 2.0);
    auto e = engine.step(s);
    EXPECT_EQ(e.state, EngineState::fault);
    EXPECT_EQ(e.status[0], core::ChannelStatus::out_of_range);
    s.q_in_m3s = std::nan("");
    EXPECT_EQ(engine.step(s).status[0], core::ChannelStatus::not_finite);
}

TEST(Engine, SwameeJainInitialFriction) {
    auto cfg = test::prototype_engine(2);
    cfg.initial_friction = core::InitialFriction::swamee_jain;
    cfg.roughness_m = 4.5e-5;
    core::Engine engine(cfg);
    // Re = 4Q/(πDν) = 92 234 (the paper's figure), f(SJ, ε = 0.045 mm) ≈ 0.0214.
    const double re = 4 * 0.0046 / (3.14159265358979 * 0.0635 * 1e-6);
    EXPECT_NEAR(re, 92234, 1);
    const double f_sj = core::swamee_jain(re, 4.5e-5, 0.0635);
    EXPECT_NEAR(f_sj, 0.0214, 0.0004);
    // Heads consistent with that friction: the first adaptation step keeps it.
    const double h_out = 5.0 - test::dw_drop(cfg.pipe, f_sj, 85.0, 0.0046);
    const auto e = engine.step(test::steady_sample(0, 0.0046, 0.0046, 5.0, h_out));
    EXPECT_NEAR(e.friction, f_sj, 1e-12);
}

TEST(Engine, RejectsAnInvalidConfiguration) {
    auto cfg = test::prototype_engine(2);
    cfg.threshold = 1e-9;
    EXPECT_THROW(core::Engine{cfg}, core::ParameterError);
    cfg = test::prototype_engine(2);
    cfg.correlation_lambda = 1.0;
    EXPECT_THROW(core::Engine{cfg}, core::ParameterError);
}

}  // namespace
