// The instruments (src/plant/src/instrument.hpp): lag, refresh period, noise, 4–20 mA encoding,
// quantisation and every fault's signature in the loop current.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "instrument.hpp"
#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

using detail::Instrument;

constexpr double dt = 1e-4;

SensorSpec quiet_pressure() {
    SensorSpec s = pressure_transmitter();
    s.noise_std = s.slow_noise_std = 0.0;
    return s;
}

/// Runs an instrument on a signal for `seconds` and returns its readings, one per step.
template <class Signal>
std::vector<double> run(Instrument& in, double seconds, Signal&& signal, double t0 = 0.0) {
    std::vector<double> out;
    const long n = std::lround(seconds / dt);
    for (long k = 1; k <= n; ++k) {
        const double t = t0 + static_cast<double>(k) * dt;
        in.step(t, signal(t), 0.8);
        out.push_back(in.measured());
    }
    return out;
}

TEST(Instruments, PressureRiseTimeIs60ms) {
    const SensorsSpec common;
    Instrument in(quiet_pressure(), common, Channel::h_in, {}, 1, dt);
    in.start(0.0, 0.8);
    const auto y = run(in, 0.5, [](double) { return 1.0; });
    double t10 = -1.0;
    double t90 = -1.0;
    for (std::size_t k = 0; k < y.size(); ++k) {
        const double t = static_cast<double>(k + 1) * dt;
        if (t10 < 0.0 && y[k] >= 0.1) t10 = t;
        if (t90 < 0.0 && y[k] >= 0.9) t90 = t;
    }
    EXPECT_NEAR(t90 - t10, 0.060, 0.001);
    EXPECT_NEAR(y.back(), 1.0, 1e-6);
}

TEST(Instruments, FlowUpdatedEvery50msWithThePeriodsMean) {
    SensorSpec spec = flow_meter();
    spec.noise_std = spec.slow_noise_std = 0.0;
    const SensorsSpec common;
    Instrument in(spec, common, Channel::q_in, {}, 1, dt);
    in.start(0.0, 0.8);
    const auto y = run(in, 0.3, [](double t) { return t; });  // a ramp
    int changes = 0;
    for (std::size_t k = 1; k < y.size(); ++k) {
        if (y[k] == y[k - 1]) continue;
        ++changes;
        const double t = static_cast<double>(k + 1) * dt;
        EXPECT_NEAR(std::fmod(t + 1e-7, 0.05), 0.0, 1e-6) << "updated at " << t;
        EXPECT_NEAR(y[k], t - 0.025 + 0.5 * dt, 1e-9);  // the mean of the ramp over (t−50 ms, t]
    }
    EXPECT_EQ(changes, 6);  // at 0.05, 0.10, ..., 0.30 s
}

TEST(Instruments, NoiseGrowsWithPumpSpeed) {
    SensorSpec spec = quiet_pressure();
    spec.noise_std = 0.01;
    spec.speed_gain = 1.0;
    const SensorsSpec common;
    auto stddev = [&](double speed) {
        Instrument in(spec, common, Channel::h_in, {}, 5, dt);
        in.start(3.0, speed);
        double s = 0.0;
        double s2 = 0.0;
        const int n = 20000;
        for (int k = 1; k <= n; ++k) {
            in.step(k * dt, 3.0, speed);
            const double e = in.measured() - 3.0;
            s += e;
            s2 += e * e;
        }
        return std::sqrt(s2 / n - (s / n) * (s / n));
    };
    EXPECT_NEAR(stddev(1.0), 0.01, 0.0005);  // the configured level is full speed's
    EXPECT_NEAR(stddev(0.5), 0.01 * 1.5 / 2.0, 0.0005);
}

TEST(Instruments, SlowNoiseIsSlow) {
    SensorSpec spec = quiet_pressure();
    spec.slow_noise_std = 0.01;
    spec.slow_noise_time_s = 30.0;
    const SensorsSpec common;
    Instrument in(spec, common, Channel::h_in, {}, 3, 0.01);
    in.start(0.0, 1.0);
    std::vector<double> y;
    for (int k = 1; k <= 200000; ++k) {  // 2000 s
        in.step(k * 0.01, 0.0, 1.0);
        y.push_back(in.measured());
    }
    double s2 = 0.0;
    double lag = 0.0;
    const std::size_t d = 100;  // 1 s
    for (std::size_t k = 0; k + d < y.size(); ++k) {
        s2 += y[k] * y[k];
        lag += y[k] * y[k + d];
    }
    EXPECT_NEAR(std::sqrt(s2 / static_cast<double>(y.size() - d)), 0.01, 0.004);
    EXPECT_GT(lag / s2, 0.9);  // exp(−1/30) ≈ 0.97
}

TEST(Instruments, BiasShiftsTheReading) {
    SensorSpec spec = quiet_pressure();
    spec.bias = 0.02;
    const SensorsSpec common;
    Instrument in(spec, common, Channel::h_in, {}, 1, dt);
    in.start(3.0, 0.8);
    EXPECT_DOUBLE_EQ(in.measured(), 3.02);
}

TEST(Instruments, EncodingAndQuantisation) {
    const SensorsSpec common;
    Instrument in(quiet_pressure(), common, Channel::h_in, {}, 1, dt);
    const double lsb_ma = 20.0 / 65535.0 / 0.25;  // ±10 V over 2^16 − 1 codes, 250 Ω
    for (double h : {0.0, 1.234567, 3.5, 6.9999}) {
        in.start(h, 0.8);
        const auto e = in.encode();
        const double exact = 4.0 + 16.0 * h / 7.0;
        EXPECT_NEAR(e.current_ma, exact, 0.5 * lsb_ma + 1e-12) << h;
        // On the converter's grid: volts = −10 + counts·lsb, mA = volts / 0.25 V/mA.
        EXPECT_NEAR(e.volts, -10.0 + e.counts * (20.0 / 65535.0), 1e-12);
        EXPECT_NEAR(e.current_ma, e.volts / 0.25, 1e-12);
    }
    // A transmitter clips its output at NAMUR's 3.8 and 20.5 mA.
    in.start(-1.0, 0.8);
    EXPECT_NEAR(in.encode().current_ma, 3.8, lsb_ma);
    in.start(9.0, 0.8);
    EXPECT_NEAR(in.encode().current_ma, 20.5, lsb_ma);
}

/// An instrument with one fault from 1 s for 1 s, read on a constant signal at 2 m.
struct FaultRun {
    std::vector<double> t, measured, ma;
    std::vector<FaultKind> kind;
};
FaultRun with_fault(FaultEvent f, SensorSpec spec = quiet_pressure()) {
    f.t_s = 1.0;
    f.duration_s = 1.0;
    f.channel = Channel::h_out;
    const SensorsSpec common;
    Instrument in(spec, common, Channel::h_out, {f}, 1, 1e-3);
    in.start(2.0, 0.8);
    FaultRun r;
    for (int k = 1; k <= 3000; ++k) {
        const double t = k * 1e-3;
        in.step(t, 2.0 + 0.1 * t, 0.8);  // a slowly rising head
        r.t.push_back(t);
        r.measured.push_back(in.measured());
        r.ma.push_back(in.encode().current_ma);
        r.kind.push_back(in.fault());
    }
    return r;
}
double at(const std::vector<double>& v, double t) {
    return v[static_cast<std::size_t>(std::lround(t / 1e-3)) - 1];
}

TEST(InstrumentFaults, OpenLoopReadsBelowNamur) {
    FaultEvent f;
    f.kind = FaultKind::open_loop;
    const FaultRun r = with_fault(f);
    EXPECT_GT(at(r.ma, 0.9), 3.8);
    EXPECT_LT(at(r.ma, 1.5), 3.6);
    EXPECT_NEAR(at(r.ma, 1.5), 0.0, 0.01);
    EXPECT_EQ(r.kind[1500], FaultKind::open_loop);
    EXPECT_GT(at(r.ma, 2.5), 3.8);  // good again after its duration
    EXPECT_EQ(r.kind[2500], FaultKind::none);
}

TEST(InstrumentFaults, ShortReadsAboveNamur) {
    FaultEvent f;
    f.kind = FaultKind::short_circuit;
    f.current_ma = 23.0;
    const FaultRun r = with_fault(f);
    EXPECT_NEAR(at(r.ma, 1.5), 23.0, 0.01);
    EXPECT_GT(at(r.ma, 1.5), 21.0);
    EXPECT_LT(at(r.ma, 2.5), 20.5);
}

TEST(InstrumentFaults, StuckHoldsTheValue) {
    FaultEvent f;
    f.kind = FaultKind::stuck;
    const FaultRun r = with_fault(f);
    const double held = at(r.measured, 1.0);
    EXPECT_DOUBLE_EQ(at(r.measured, 1.5), held);
    EXPECT_DOUBLE_EQ(at(r.ma, 1.999), at(r.ma, 1.2));
    EXPECT_NEAR(at(r.measured, 2.5), 2.25, 5e-3);  // follows the signal again (27 ms behind)
}

TEST(InstrumentFaults, SpikesAreShortLargeExcursions) {
    FaultEvent f;
    f.kind = FaultKind::spike;
    f.amplitude = 1.5;
    f.width_s = 0.02;
    f.interval_s = 0.1;
    const FaultRun r = with_fault(f);
    int spiky = 0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
        const double dev = std::abs(r.measured[k] - (2.0 + 0.1 * r.t[k]));
        if (r.t[k] < 1.0 || r.t[k] >= 2.0) {
            EXPECT_LT(dev, 0.01) << r.t[k];
        } else if (dev > 1.4) {
            ++spiky;
        }
    }
    // About a fifth of the second (width 20 ms, one every 100 ms) and never all of it.
    EXPECT_GT(spiky, 50);
    EXPECT_LT(spiky, 500);
}

TEST(InstrumentFaults, DriftIsAGrowingBias) {
    FaultEvent f;
    f.kind = FaultKind::drift;
    f.rate = 0.2;  // m/s
    const FaultRun r = with_fault(f);
    const double truth_15 = 2.0 + 0.1 * 1.5;
    EXPECT_NEAR(at(r.measured, 1.5) - truth_15, 0.1, 0.01);
    const double truth_19 = 2.0 + 0.1 * 1.9;
    EXPECT_NEAR(at(r.measured, 1.9) - truth_19, 0.18, 0.01);
    EXPECT_NEAR(at(r.measured, 2.5), 2.25, 5e-3);
}

TEST(InstrumentFaults, ThePlantReportsActiveFaults) {
    Scenario s;
    s.pump = {{0.0, 0.8}};
    s.faults.push_back(
        {.t_s = 2.0, .duration_s = 3.0, .channel = Channel::h_out, .kind = FaultKind::open_loop});
    Plant p(test::prototype_config(), s);
    p.advance(1.0);
    EXPECT_EQ(p.truth().fault[3], FaultKind::none);
    EXPECT_GT(p.sensors().current_ma[3], 3.8);
    p.advance(2.0);
    EXPECT_EQ(p.truth().fault[3], FaultKind::open_loop);
    EXPECT_LT(p.sensors().current_ma[3], 3.6);
    EXPECT_GT(p.sensors().current_ma[2], 3.8);  // the other channels are unaffected
    p.advance(3.0);
    EXPECT_EQ(p.truth().fault[3], FaultKind::none);
    EXPECT_GT(p.sensors().current_ma[3], 3.8);
    EXPECT_EQ(fault_kind_name(FaultKind::short_circuit), "short");
}

TEST(InstrumentFaults, AFaultDoesNotChangeAnyNoise) {
    auto run = [](bool fault) {
        Scenario s;
        s.pump = {{0.0, 0.8}};
        if (fault)
            s.faults.push_back({.t_s = 1.0,
                                .duration_s = 2.0,
                                .channel = Channel::q_in,
                                .kind = FaultKind::spike});
        Plant p(test::prototype_config(), s);
        p.advance(5.0);
        return p.sensors().measured;
    };
    EXPECT_EQ(run(false), run(true));
}

}  // namespace
}  // namespace leakd::plant
