#include <cmath>

#include <gtest/gtest.h>

#include "leakd/core/fading_filter.hpp"
#include "leakd/core/position_map.hpp"
#include "leakd/core/running_window.hpp"
#include "leakd/core/signal_validator.hpp"

using namespace leakd::core;

TEST(FadingFilter, Equation31) {
    FadingFilter f(0.75);
    EXPECT_DOUBLE_EQ(f.update(4.0), 4.0);  // primed with the first sample
    EXPECT_DOUBLE_EQ(f.update(8.0), 0.75 * 4.0 + 0.25 * 8.0);
    EXPECT_DOUBLE_EQ(f.update(0.0), 0.75 * 5.0);
}

TEST(RunningWindow, MeanAndSpreadOfTheLastN) {
    RunningWindow w(4);
    for (double v : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0})
        w.push(v);
    EXPECT_TRUE(w.full());
    EXPECT_DOUBLE_EQ(w.mean(), 4.5);                  // 3, 4, 5, 6
    EXPECT_NEAR(w.stddev(), std::sqrt(1.25), 1e-12);  // population
    EXPECT_DOUBLE_EQ(w.oldest(0), 3.0);
    EXPECT_DOUBLE_EQ(w.oldest(3), 6.0);
    w.clear();
    EXPECT_EQ(w.size(), 0u);
    EXPECT_DOUBLE_EQ(w.mean(), 0.0);
}

TEST(RunningWindow, NoDriftOverManyLaps) {
    RunningWindow w(7);
    for (long i = 0; i < 1000000; ++i)
        w.push(20.0 + 1e-3 * static_cast<double>((i * 7919) % 13));
    double s = 0;
    for (std::size_t i = 0; i < 7; ++i)
        s += w.oldest(i);
    EXPECT_NEAR(w.mean(), s / 7, 1e-12);
}

TEST(PositionMap, PiecewiseLinearBothWays) {
    PositionMap m({{0.0, 0.0}, {16.15, 20.0}, {32.45, 42.0}, {48.75, 64.5}, {64.5, 85.0}});
    EXPECT_DOUBLE_EQ(m.to_real(20.0), 16.15);
    EXPECT_DOUBLE_EQ(m.to_real(10.0), 8.075);
    EXPECT_NEAR(m.to_real(31.0), 16.15 + 11.0 * 16.3 / 22.0, 1e-12);
    EXPECT_NEAR(m.to_equivalent(m.to_real(53.3)), 53.3, 1e-12);
    EXPECT_DOUBLE_EQ(PositionMap().to_real(12.5), 12.5);
    EXPECT_THROW(PositionMap({{0.0, 0.0}, {10.0, 5.0}, {9.0, 6.0}}), std::invalid_argument);
    EXPECT_THROW(PositionMap({{0.0, 0.0}}), std::invalid_argument);
}

TEST(SignalValidator, StuckSpikeRange) {
    SignalCheckParams p;
    p.min = 0.0;
    p.max = 10.0;
    p.max_step = 1.0;
    p.spike_samples = 3;
    p.stuck_samples = 4;
    SignalValidator v(p);
    EXPECT_EQ(v.check(5.0, ChannelStatus::ok), ChannelStatus::ok);
    EXPECT_EQ(v.check(5.1, ChannelStatus::ok), ChannelStatus::ok);
    EXPECT_EQ(v.check(9.0, ChannelStatus::ok), ChannelStatus::spike);  // jump of 3.9
    EXPECT_EQ(v.check(5.2, ChannelStatus::ok), ChannelStatus::ok);     // back: it was a spike
    EXPECT_EQ(v.check(11.0, ChannelStatus::ok), ChannelStatus::out_of_range);
    EXPECT_EQ(v.check(5.3, ChannelStatus::short_circuit), ChannelStatus::short_circuit);
    // A persistent jump is a new level after spike_samples.
    EXPECT_EQ(v.check(8.0, ChannelStatus::ok), ChannelStatus::spike);
    EXPECT_EQ(v.check(8.1, ChannelStatus::ok), ChannelStatus::spike);
    EXPECT_EQ(v.check(8.2, ChannelStatus::ok), ChannelStatus::ok);
    // Four identical values: stuck.
    EXPECT_EQ(v.check(8.3, ChannelStatus::ok), ChannelStatus::ok);
    EXPECT_EQ(v.check(8.3, ChannelStatus::ok), ChannelStatus::ok);
    EXPECT_EQ(v.check(8.3, ChannelStatus::ok), ChannelStatus::ok);
    EXPECT_EQ(v.check(8.3, ChannelStatus::ok), ChannelStatus::stuck);
    EXPECT_EQ(v.check(8.31, ChannelStatus::ok), ChannelStatus::ok);
}
