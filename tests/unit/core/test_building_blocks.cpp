#include <cmath>
#include <random>
#include <vector>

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

// docs/algorithm.md, "Spikes": a noisy signal that stops varying is stuck after stuck_samples;
// a signal without noise (a simulation, a reservoir's head) repeats itself by nature: constant
// from its first sample, or settling after a ramp, it is never stuck.
int first_stuck(SignalValidator& v, const std::vector<double>& values) {
    for (std::size_t i = 0; i < values.size(); ++i)
        if (v.check(values[i], ChannelStatus::ok) == ChannelStatus::stuck)
            return static_cast<int>(i);
    return -1;
}

TEST(SignalValidator, ANoisySignalThatStopsIsStuckASignalWithoutNoiseNever) {
    SignalCheckParams p;
    p.stuck_samples = 85;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.003);
    std::vector<double> noisy;
    for (int k = 0; k < 2000; ++k)
        noisy.push_back(5.0 + noise(rng));
    noisy.insert(noisy.end(), 200, noisy.back());
    SignalValidator a(p);
    // The 85th identical value (the last live one, index 1999, and 84 repeats of it).
    EXPECT_EQ(first_stuck(a, noisy), 1999 + 84);
    // Constant from the first sample, for an hour.
    SignalValidator b(p);
    EXPECT_EQ(first_stuck(b, std::vector<double>(30000, 5.0)), -1);
    // Constant, a ramp of 300 samples on a DAQ's grid (a leak opening in a simulation), constant
    // again. Before the ramp the learnt chance of a repeat made the limit outgrow the run; that
    // run ended in a change, live, and after the ramp the limit is at least twice it.
    std::vector<double> ramp(5000, 5.0);
    for (int k = 1; k <= 300; ++k)
        ramp.push_back(5.0 - 1e-4 * std::floor(0.5 * k));
    ramp.insert(ramp.end(), 20000, ramp.back());
    SignalValidator c(p);
    EXPECT_EQ(first_stuck(c, ramp), -1);
    // It has shown a live run of 4999 repeats: a stuck run must be twice as long.
    EXPECT_GE(c.stuck_limit(), 2 * 5000);
    EXPECT_EQ(a.stuck_limit(), 85);
}

// docs/algorithm.md, "Spikes": a simulation without noise, steady for only 200 samples, then a
// water hammer that dies away over thousands of samples to its last digit (1e-6) and stays
// there. Its changes were many per sample (the learnt chance of a repeat is small) and its one
// live run was short, so the run after it outgrew the limit: stuck. Its last changes died away
// to far below its own RMS change: it has settled, and is never stuck. A noisy signal that
// freezes, and one that freezes just after a transient, still are.
std::vector<double> settling(int steady, int transient, int after) {
    std::vector<double> v(static_cast<std::size_t>(steady), 2.0);
    for (int k = 0; k < transient; ++k) {
        const double x = 2.0 - 0.2 + 0.5 * std::exp(-k / 400.0) * std::cos(0.7 * k);
        v.push_back(std::round(x * 1e6) / 1e6);
    }
    v.insert(v.end(), static_cast<std::size_t>(after), v.back());
    return v;
}

TEST(SignalValidator, ASignalWithoutNoiseSettledAfterATransientIsNotStuck) {
    SignalCheckParams p;
    p.stuck_samples = 85;
    const std::vector<double> v = settling(200, 8000, 30000);
    // It settles to its last digit: 0.5·e^(−k/400) < 5e-7 beyond k ≈ 5 500.
    ASSERT_EQ(v[200 + 7999], v[200 + 6500]);
    SignalValidator a(p);
    EXPECT_EQ(first_stuck(a, v), -1);
    EXPECT_TRUE(a.settled());
    // Without the rule (settle_fraction 0) it was stuck soon after it settled.
    p.settle_fraction = 0.0;
    SignalValidator b(p);
    const int stuck = first_stuck(b, v);
    EXPECT_GT(stuck, 200 + 5000);
    EXPECT_LT(stuck, 200 + 8000 + 500);
    // A noisy signal that freezes right after such a transient: its last changes were its
    // noise's, so it is stuck after stuck_samples.
    p.settle_fraction = 0.1;
    std::vector<double> noisy = settling(200, 3000, 0);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 0.003);
    for (auto& x : noisy)
        x += noise(rng);
    noisy.insert(noisy.end(), 500, noisy.back());
    SignalValidator c(p);
    EXPECT_EQ(first_stuck(c, noisy), 200 + 3000 - 1 + 84);
    EXPECT_FALSE(c.settled());
}
