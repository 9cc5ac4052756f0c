// The instrument models of issue 12 part 5 (src/plant/src/instrument.hpp, docs/plant.md §5):
// a resolution (quantum), a sample-and-hold, first-order damping given by its time constant,
// and large noise levels, against hand-derived values.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "instrument.hpp"
#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

using detail::Instrument;

/// A pressure transmitter without noise or lag: the reading is the signal.
SensorSpec bare() {
    SensorSpec s = pressure_transmitter();
    s.noise_std = s.slow_noise_std = 0.0;
    s.rise_time_s = 0.0;
    return s;
}

double reading(const SensorSpec& spec, double value) {
    const SensorsSpec common;
    Instrument in(spec, common, Channel::h_in, {}, 1, 1e-3);
    in.start(value, 0.8);
    return in.measured();
}

/// validate() refuses c, naming `key` with a message containing `text`.
void expect_refused(const PlantConfig& c, const std::string& key, const std::string& text) {
    try {
        validate(c);
        FAIL() << "expected a PlantError";
    } catch (const PlantError& e) {
        EXPECT_EQ(e.key(), key);
        EXPECT_NE(e.message().find(text), std::string::npos);
    }
}

TEST(InstrumentQuantum, RoundsToTheNearestMultiple) {
    SensorSpec s = bare();
    s.quantum = 0.102;  // the real bench's head steps
    // 1.0/0.102 = 9.80 → 10 steps; 0.0511/0.102 = 0.501 → 1; 0.0509/0.102 = 0.499 → 0;
    // 3.0/0.102 = 29.41 → 29; −0.06/0.102 = −0.588 → −1.
    EXPECT_DOUBLE_EQ(reading(s, 1.0), 10 * 0.102);
    EXPECT_DOUBLE_EQ(reading(s, 0.0511), 0.102);
    EXPECT_DOUBLE_EQ(reading(s, 0.0509), 0.0);
    EXPECT_DOUBLE_EQ(reading(s, 3.0), 29 * 0.102);
    EXPECT_DOUBLE_EQ(reading(s, -0.06), -0.102);
    // Halves go away from zero (an exact binary quantum makes them exact).
    s.quantum = 0.25;
    EXPECT_EQ(reading(s, 0.125), 0.25);
    EXPECT_EQ(reading(s, -0.125), -0.25);
    EXPECT_EQ(reading(s, 0.3749), 0.25);
    // After the bias: 1.0 + 0.04 = 1.04 → 4 quanta of 0.25 = 1.0; + 0.09 → 1.09 → 1.0 too.
    s.bias = 0.04;
    EXPECT_EQ(reading(s, 1.0), 1.0);
    s.bias = 0.14;
    EXPECT_EQ(reading(s, 1.0), 1.25);
    // 0 = none: the reading is the signal.
    s = bare();
    EXPECT_EQ(reading(s, 1.23456789), 1.23456789);
}

TEST(InstrumentQuantum, TheEncodedCurrentCarriesTheQuantisedValue) {
    SensorSpec s = bare();
    s.quantum = 0.5;
    const SensorsSpec common;
    Instrument in(s, common, Channel::h_in, {}, 1, 1e-3);
    in.start(3.3, 0.8);  // → 3.5 m → 4 + 16·3.5/7 = 12 mA
    const double lsb_ma = 20.0 / 65535.0 / 0.25;
    EXPECT_NEAR(in.encode().current_ma, 12.0, 0.5 * lsb_ma + 1e-12);
}

TEST(InstrumentQuantum, NoisyHeadsOnThePlantAreMultiples) {
    PlantConfig c = test::prototype_config();
    c.sensors.channels[2].quantum = c.sensors.channels[3].quantum = 0.01;
    c.sensors.channels[0].quantum = 1e-5;
    Scenario sc;
    sc.pump = {{0.0, 0.8}};
    Plant p(c, sc);
    int changes = 0;
    double last = 0.0;
    for (int i = 0; i < 200; ++i) {
        p.advance(0.118);
        const SensorFrame f = p.sensors();
        for (int ch : {2, 3}) {
            const double n = f.measured[static_cast<std::size_t>(ch)] / 0.01;
            EXPECT_NEAR(n, std::round(n), 1e-9) << f.measured[static_cast<std::size_t>(ch)];
        }
        const double nq = f.measured[0] / 1e-5;
        EXPECT_NEAR(nq, std::round(nq), 1e-6);
        if (i > 0 && f.measured[2] != last) ++changes;
        last = f.measured[2];
    }
    // 3 mm white noise on 1 cm steps: the reading still moves now and then.
    EXPECT_GT(changes, 10);
}

TEST(InstrumentHold, SamplesEveryHoldPeriodAndHoldsInBetween) {
    SensorSpec s = bare();
    s.hold_s = 0.354;
    const SensorsSpec common;
    const double dt = 1e-3;
    Instrument in(s, common, Channel::h_in, {}, 1, dt);
    in.start(0.0, 0.8);
    int changes = 0;
    double last = 0.0;
    for (int k = 1; k <= 2000; ++k) {
        const double t = k * dt;
        in.step(t, t, 0.8);  // a ramp, x = t
        // The value the ramp had at the last sample, k·0.354 s (the step at 354·n): a sample,
        // not the period's mean (which would be 0.177 s lower).
        const double sampled = (k / 354) * 354 * dt;
        EXPECT_NEAR(in.measured(), sampled, 1e-12) << "t = " << t;
        if (in.measured() != last) ++changes;
        last = in.measured();
    }
    EXPECT_EQ(changes, 5);  // at 0.354, 0.708, 1.062, 1.416, 1.770 s
}

TEST(InstrumentHold, HoldsTheFaultCurrentToo) {
    SensorSpec s = bare();
    s.hold_s = 0.5;
    const SensorsSpec common;
    FaultEvent f;
    f.t_s = 0.2;
    f.channel = Channel::h_in;
    f.kind = FaultKind::open_loop;
    Instrument in(s, common, Channel::h_in, {f}, 1, 1e-3);
    in.start(2.0, 0.8);
    for (int k = 1; k <= 400; ++k)
        in.step(k * 1e-3, 2.0, 0.8);
    // The instrument has failed at 0.2 s; the poll at 0.5 s has not seen it yet.
    EXPECT_EQ(in.fault(), FaultKind::open_loop);
    EXPECT_GT(in.encode().current_ma, 3.8);
    for (int k = 401; k <= 600; ++k)
        in.step(k * 1e-3, 2.0, 0.8);
    EXPECT_LT(in.encode().current_ma, 3.6);
}

TEST(InstrumentHold, Hold3AtLeakdsPeriodChangesEveryThirdRead) {
    PlantConfig c = test::prototype_config();
    for (auto& ch : c.sensors.channels)
        ch.hold_s = 0.354;  // "hold 3": 3 × 0.118 s
    Scenario sc;
    sc.pump = {{0.0, 0.8}, {10.0, 0.86}};
    for (std::size_t ch = 0; ch < channel_count; ++ch) {
        std::vector<int> changed_at;
        Plant q(c, sc);
        double last = q.sensors().measured[ch];
        for (int j = 1; j <= 300; ++j) {
            q.advance(0.118);
            const double m = q.sensors().measured[ch];
            if (m != last) changed_at.push_back(j);
            last = m;
        }
        ASSERT_GE(changed_at.size(), 95u) << ch;  // noise: every sample is new
        for (std::size_t i = 1; i < changed_at.size(); ++i)
            EXPECT_EQ(changed_at[i] - changed_at[i - 1], 3)
                << "channel " << ch << " read " << changed_at[i];
    }
}

TEST(InstrumentDamping, StepResponseAtTauIs63Percent) {
    SensorSpec s = bare();
    s.time_constant_s = 2.0;
    const SensorsSpec common;
    const double dt = 1e-3;
    Instrument in(s, common, Channel::q_in, {}, 1, dt);
    in.start(0.0, 0.8);
    std::vector<double> y;
    for (int k = 1; k <= 10000; ++k) {
        in.step(k * dt, 1.0, 0.8);
        y.push_back(in.measured());
    }
    // Exact discretisation: y(t) = 1 − e^(−t/τ) at every step.
    EXPECT_NEAR(y[1999], 1.0 - std::exp(-1.0), 1e-9);  // t = τ: 63.2 %
    EXPECT_NEAR(y[1999], 0.632120558828558, 1e-9);
    EXPECT_NEAR(y[3999], 1.0 - std::exp(-2.0), 1e-9);
    EXPECT_NEAR(y[9999], 1.0 - std::exp(-5.0), 1e-9);
    // The same lag as rise_time_s = τ·ln 9.
    SensorSpec r = bare();
    r.rise_time_s = 2.0 * std::log(9.0);
    Instrument in2(r, common, Channel::q_in, {}, 1, dt);
    in2.start(0.0, 0.8);
    for (int k = 1; k <= 2000; ++k)
        in2.step(k * dt, 1.0, 0.8);
    EXPECT_NEAR(in2.measured(), y[1999], 1e-12);
}

TEST(InstrumentDamping, DampedFlowMetersFromHalfASecondToFive) {
    // With the meters' 50 ms measuring period the reading at t is the mean of the lag over
    // (t − 50 ms, t]: 1 − (τ/0.05)·e^(−t/τ)·(e^(0.05/τ) − 1).
    const SensorsSpec common;
    const double dt = 1e-3;
    for (double tau : {0.5, 2.0, 5.0}) {
        SensorSpec s = flow_meter();
        s.noise_std = s.slow_noise_std = 0.0;
        s.time_constant_s = tau;
        Instrument in(s, common, Channel::q_in, {}, 1, dt);
        in.start(0.0, 0.8);
        const long n = std::lround(tau / dt);
        for (long k = 1; k <= n; ++k)
            in.step(static_cast<double>(k) * dt, 1.0, 0.8);
        // The discrete mean over the period's 50 samples, k = n − 49 … n.
        double mean = 0.0;
        for (long k = n - 49; k <= n; ++k)
            mean += 1.0 - std::exp(-static_cast<double>(k) * dt / tau);
        mean /= 50.0;
        EXPECT_NEAR(in.measured(), mean, 1e-9) << tau;
        // ≈ 1 − e^(−(τ − 0.0245 s)/τ): 63.2 % centred 24.5 ms before τ.
        EXPECT_NEAR(in.measured(), 1.0 - std::exp(-(tau - 0.0245) / tau), 3e-4) << tau;
    }
}

TEST(InstrumentDamping, ADampedMeterOnThePlantLagsThenSettles) {
    for (double tau : {0.5, 2.0, 5.0}) {
        PlantConfig c = test::prototype_config();
        test::silence(c);
        c.sensors.channels[0].time_constant_s = tau;
        Scenario sc;
        sc.pump = {{0.0, 0.80}, {5.0, 0.86}};  // the flow rises over the VFD's 3 s ramp
        Plant p(c, sc);
        EXPECT_DOUBLE_EQ(p.sensors().measured[0], p.truth().q_in_m3s);  // settled at start
        p.advance_to(8.0);
        const double lag = p.truth().q_in_m3s - p.sensors().measured[0];
        EXPECT_GT(lag, 0.0) << tau;  // behind the rising flow
        p.advance_to(8.0 + 20.0 * tau + 30.0);
        EXPECT_NEAR(p.sensors().measured[0], p.truth().q_in_m3s, 1e-9) << tau;
        // The undamped meter, q_out, has no such lag.
        EXPECT_NEAR(p.sensors().measured[1], p.truth().q_out_m3s, 1e-9);
    }
    // Longer damping, longer lag.
    auto lag_at_8s = [](double tau) {
        PlantConfig c = test::prototype_config();
        test::silence(c);
        c.sensors.channels[0].time_constant_s = tau;
        Scenario sc;
        sc.pump = {{0.0, 0.80}, {5.0, 0.86}};
        Plant p(c, sc);
        p.advance_to(8.0);
        return p.truth().q_in_m3s - p.sensors().measured[0];
    };
    EXPECT_LT(lag_at_8s(0.5), lag_at_8s(2.0));
    EXPECT_LT(lag_at_8s(2.0), lag_at_8s(5.0));
}

TEST(InstrumentSpanError, ScalesTheValueBeforeTheBias) {
    SensorSpec s = bare();
    // (1 + 0.03)·2.0 = 2.06; with a bias of −0.01: 2.05; a −12.6 % span: 0.874·2.0 = 1.748.
    s.gain_error = 0.03;
    EXPECT_DOUBLE_EQ(reading(s, 2.0), 2.06);
    s.bias = -0.01;
    EXPECT_DOUBLE_EQ(reading(s, 2.0), 2.05);
    s.bias = 0.0;
    s.gain_error = -0.126;
    EXPECT_DOUBLE_EQ(reading(s, 2.0), 1.748);
    // Two meters that differ by their spans differ by a fraction of the flow: 3 % of each.
    s.gain_error = 0.03;
    EXPECT_NEAR(reading(s, 4.6e-3) - 4.6e-3, 1.38e-4, 1e-15);
    EXPECT_NEAR(reading(s, 4.9e-3) - 4.9e-3, 1.47e-4, 1e-15);
}

TEST(InstrumentSpanError, BeyondHalfTheSpanIsRefused) {
    PlantConfig c = test::prototype_config();
    c.sensors.channels[1].gain_error = 0.6;
    expect_refused(c, "plant.sensors.q_out.gain_error", "-0.5 to 0.5");
}

TEST(InstrumentDamping, BothLagsAreRefused) {
    PlantConfig c = test::prototype_config();
    c.sensors.channels[2].time_constant_s = 0.03;  // rise_time_s is 0.06 already
    expect_refused(c, "plant.sensors.h_in.time_constant_s", "not both");
}

TEST(InstrumentNoise, TenTimesTheHeadsAndFiveTimesTheFlowsAreAccepted) {
    PlantConfig c = test::prototype_config();
    for (std::size_t ch : {2u, 3u}) {
        c.sensors.channels[ch].noise_std *= 10.0;
        c.sensors.channels[ch].slow_noise_std *= 10.0;
    }
    for (std::size_t ch : {0u, 1u}) {
        c.sensors.channels[ch].noise_std *= 5.0;
        c.sensors.channels[ch].slow_noise_std *= 5.0;
    }
    EXPECT_NO_THROW(validate(c));
    Scenario sc;
    sc.pump = {{0.0, 1.0}};
    Plant p(c, sc);
    double s2 = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        p.advance(0.118);
        const double e = p.sensors().measured[2] - p.truth().h_in_m;
        s2 += e * e;
    }
    // 30 mm white and 2 mm slow at full speed, added after the lag: √(30² + 2²) mm.
    EXPECT_NEAR(std::sqrt(s2 / n), 0.030, 0.004);
}

TEST(InstrumentModels, NoneOfThemChangesAnotherChannelsNoise) {
    auto run = [](bool models) {
        PlantConfig c = test::prototype_config();
        if (models) {
            c.sensors.channels[2].quantum = 0.01;
            c.sensors.channels[2].hold_s = 0.354;
            c.sensors.channels[2].rise_time_s = 0.0;
            c.sensors.channels[2].time_constant_s = 1.0;
        }
        Scenario sc;
        sc.pump = {{0.0, 0.8}};
        Plant p(c, sc);
        p.advance(5.0);
        const SensorFrame f = p.sensors();
        return std::vector<double>{f.measured[0], f.measured[1], f.measured[3]};
    };
    EXPECT_EQ(run(false), run(true));
}

}  // namespace
}  // namespace leakd::plant
