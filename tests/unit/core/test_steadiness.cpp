// Steady or transient, from statistics (SteadinessDetector), the viscosity of water, and what
// the engine makes of them: the threshold that follows the flow, the position kept in the pipe.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/cross_correlation_detector.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/core/signal_validator.hpp"
#include "leakd/core/steadiness_detector.hpp"
#include "leakd/core/water_viscosity.hpp"

using namespace leakd;

namespace {

core::SteadinessParams params() {
    return {.sample_period_s = 0.118, .block_s = 5.0, .sigmas = 5.0, .holdoff_s = 10.0};
}

/// Feeds n samples of v(k) to every signal; counts the steady decisions.
template <typename F>
int feed(core::SteadinessDetector& d, int n, F v, int* decided = nullptr) {
    int steady = 0;
    for (int k = 0; k < n; ++k) {
        const double x = v(k);
        if (d.add({x, x, x, x})) {
            if (decided) ++*decided;
            if (d.decided_steady()) ++steady;
        }
    }
    return steady;
}

TEST(SteadinessDetector, QuantisedHeldAndColouredNoiseIsSteady) {
    // Noise 10 times the prototype's head noise, quantised to 0.01 m, held for 3 samples, with
    // a slow (60 s) component: after the warm-up (8 changes) every block is steady.
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n(0.0, 1.0);
    double slow = 0.0, held = 0.0;
    const double rho = std::exp(-0.118 / 60.0);
    auto signal = [&](int k) {
        slow = rho * slow + std::sqrt(1 - rho * rho) * n(rng);
        if (k % 3 == 0) held = std::round((5.0 + 0.03 * n(rng) + 0.002 * slow) / 0.01) * 0.01;
        return held;
    };
    core::SteadinessDetector d(params());
    int decided = 0;
    const int steady = feed(d, 42 * 400, signal, &decided);
    EXPECT_EQ(decided, 399);
    EXPECT_GE(steady, 399 - 8 - 4);  // the warm-up, and a rare 5σ excursion at most
    // The spread of a 42-sample block mean's change: √2·σ/√n_eff with held samples
    // (n_eff = 14): 0.03·√2/√14 ≈ 0.0113 m.
    EXPECT_NEAR(d.spread(2), 0.0113, 0.003);
}

TEST(SteadinessDetector, AnOperatingPointChangeIsATransientWithItsHoldOff) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 0.003);
    core::SteadinessDetector d(params());
    feed(d, 42 * 20, [&](int) { return 5.0 + n(rng); });  // blocks 0–19
    EXPECT_TRUE(d.steady(17));
    // A 0.5 m rise over 3 s inside block 20, then steady again.
    feed(d, 42 * 12,
         [&](int k) { return 5.0 + 0.5 * std::clamp((k - 10) / 25.0, 0.0, 1.0) + n(rng); });
    // Two changes beyond the noise: into block 20 (it rises within it) and into 21 (20's mean
    // is only part-way up).
    EXPECT_EQ(d.transients(), 2u);
    EXPECT_TRUE(d.steady(18));
    EXPECT_FALSE(d.steady(19));  // ends in the change
    EXPECT_FALSE(d.steady(20));  // holds it
    EXPECT_FALSE(d.steady(21));  // the change into it
    EXPECT_FALSE(d.steady(22));  // hold-off after the last transient (21): 10 s = 2 blocks
    EXPECT_FALSE(d.steady(23));
    EXPECT_TRUE(d.steady(24));
    EXPECT_TRUE(d.steady(30));
}

TEST(SteadinessDetector, ALastingRiseOfTheNoiseIsLearntNotATransientForEver) {
    std::mt19937_64 rng(9);
    std::normal_distribution<double> n(0.0, 1.0);
    core::SteadinessDetector d(params());
    feed(d, 42 * 40, [&](int) { return 5.0 + 0.003 * n(rng); });
    const int steady = feed(d, 42 * 400, [&](int) { return 5.0 + 0.03 * n(rng); });
    EXPECT_GT(steady, 300);  // of 400: the spread has followed the noise up
    EXPECT_NEAR(d.spread(0), 0.03 * std::sqrt(2.0 / 42.0), 0.002);
}

TEST(SteadinessDetector, AFaultInterruptsTheBlocks) {
    core::SteadinessDetector d(params());
    feed(d, 42 * 12, [](int k) { return 1.0 + 1e-3 * std::sin(k); });
    const auto open = d.block();
    d.interrupt();
    EXPECT_EQ(d.block(), open + 1);
    feed(d, 42 * 3, [](int k) { return 1.0 + 1e-3 * std::sin(k); });
    EXPECT_FALSE(d.steady(open));      // abandoned
    EXPECT_FALSE(d.steady(open + 1));  // no change into it is known
    EXPECT_TRUE(d.steady(open + 2));
}

TEST(SignalValidator, ASpikesTailBelowTheFixedStepIsASpikeAgainstTheLearntNoise) {
    core::SignalCheckParams p{.min = -0.0005, .max = 0.0065, .max_step = 0.001, .spike_samples = 5};
    p.spike_sigmas = 10.0;
    core::SignalValidator v(p);
    std::mt19937_64 rng(4);
    std::normal_distribution<double> n(0.0, 1e-5);
    for (int k = 0; k < 500; ++k)
        ASSERT_EQ(v.check(0.0048 + n(rng), core::ChannelStatus::ok), core::ChannelStatus::ok);
    EXPECT_NEAR(v.rms_step(), 1e-5 * std::sqrt(2.0), 3e-6);  // white: √2·σ
    // The bench's outlet meter: 4 times the flow (out of range), then its tail, 5e-4 above the
    // flow, far below max_step but 25 RMS steps: a spike; back to the flow: good.
    EXPECT_EQ(v.check(0.019, core::ChannelStatus::ok), core::ChannelStatus::out_of_range);
    EXPECT_EQ(v.check(0.0053, core::ChannelStatus::ok), core::ChannelStatus::spike);
    EXPECT_EQ(v.check(0.0048, core::ChannelStatus::ok), core::ChannelStatus::ok);
    // A pump speed step (one RMS step per sample) is none.
    for (int k = 0; k < 25; ++k)
        EXPECT_EQ(v.check(0.0048 + 1.4e-5 * k + n(rng), core::ChannelStatus::ok),
                  core::ChannelStatus::ok);
}

TEST(SignalValidator, ADecayingTailLongerThanThePersistenceIsNoNewLevel) {
    // The bench's outlet meter (run 4 at 373 s): a spike to 3 times the flow decaying by about
    // half each sample, 9 samples above the noise with spike_samples 5. Each suspect value moves
    // from the last by more than the spike band until it is back near the flow, so none is
    // taken for a new level, and the flow it comes back to is judged against the old one.
    core::SignalCheckParams p{
        .min = -0.0001, .max = 0.0018, .max_step = 0.0005, .spike_samples = 5};
    p.spike_sigmas = 10.0;
    core::SignalValidator v(p);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 1e-6);
    for (int k = 0; k < 500; ++k)
        ASSERT_EQ(v.check(0.000434 + n(rng), core::ChannelStatus::ok), core::ChannelStatus::ok);
    const double band = 10.0 * v.rms_step();
    int flagged = 0;
    for (double excess = 1.0e-3; excess > 2.0 * band; excess *= 0.53) {
        EXPECT_EQ(v.check(0.000434 + excess, core::ChannelStatus::ok), core::ChannelStatus::spike)
            << excess;
        ++flagged;
    }
    EXPECT_GT(flagged, p.spike_samples);
    EXPECT_EQ(v.check(0.000434 + n(rng), core::ChannelStatus::ok), core::ChannelStatus::ok);
    // A step to a new level that stays there is one after spike_samples, as before.
    for (int k = 1; k < p.spike_samples; ++k)
        EXPECT_EQ(v.check(0.000534 + n(rng), core::ChannelStatus::ok), core::ChannelStatus::spike);
    EXPECT_EQ(v.check(0.000534 + n(rng), core::ChannelStatus::ok), core::ChannelStatus::ok);
    EXPECT_EQ(v.check(0.000534 + n(rng), core::ChannelStatus::ok), core::ChannelStatus::ok);
}

TEST(SignalValidator, AQuantisedSignalIsNotStuckWhereItRepeatsItselfByNature) {
    core::SignalCheckParams p;
    p.stuck_samples = 85;
    core::SignalValidator v(p);
    // A live signal that repeats its last value 90 % of the time (0.01 m steps on 3 mm noise):
    // runs of 85 come a few times an hour; the limit becomes ln(1e-9)/ln(0.9) = 197.
    std::mt19937_64 rng(8);
    std::bernoulli_distribution change(0.1);
    double x = 5.0;
    for (int k = 0; k < 20000; ++k) {
        if (change(rng)) x = x == 5.0 ? 5.01 : 5.0;
        ASSERT_NE(v.check(x, core::ChannelStatus::ok), core::ChannelStatus::stuck) << k;
    }
    EXPECT_NEAR(v.stuck_limit(), 197, 30);
    // Really stuck: found after the learnt limit.
    int k = 0;
    while (v.check(x, core::ChannelStatus::ok) != core::ChannelStatus::stuck && k < 1000)
        ++k;
    EXPECT_LT(k, v.stuck_limit());
    // A signal that never repeats keeps the configured limit.
    core::SignalValidator live(p);
    for (int i = 0; i < 2000; ++i)
        live.check(5.0 + 1e-3 * i, core::ChannelStatus::ok);
    EXPECT_EQ(live.stuck_limit(), 85);
}

TEST(CrossCorrelationDetector, PhiCorrectedForAnOffsetIsPhiOfTheCorrectedResiduals) {
    // Residuals with a meter offset in them: Φ of the corrected residuals, computed directly,
    // equals Φ of the raw ones corrected afterwards (exact for a constant ε, once the first m
    // samples, where the shifts' sums start apart, are forgotten: λ^k).
    core::CrossCorrelationDetector raw(0.99, 10), corrected(0.99, 10);
    const double eps = 3e-5;
    std::mt19937_64 rng(2);
    std::normal_distribution<double> n(0.0, 1e-5);
    for (int k = 0; k < 3000; ++k) {
        const double a = 1.5e-5 + n(rng), b = -1.5e-5 + n(rng);
        raw.update(a, b);
        corrected.update(a - eps / 2, b + eps / 2);
        if (k >= 2000 && k % 200 == 7) {
            EXPECT_NEAR(core::CrossCorrelationDetector::offset_corrected(raw.moments(), eps),
                        corrected.value(), 1e-6 * std::abs(corrected.value()) + 1e-20)
                << "at sample " << k;
        }
    }
    // Constant residuals a, b long enough: (m + 1)·(a − ε/2)·(b + ε/2).
    core::CrossCorrelationDetector c(0.99, 10);
    for (int k = 0; k < 20000; ++k)
        c.update(2e-5, -1e-5);
    EXPECT_NEAR(core::CrossCorrelationDetector::offset_corrected(c.moments(), 2e-5),
                11.0 * (2e-5 - 1e-5) * (-1e-5 + 1e-5), 1e-20);
    EXPECT_NEAR(c.value(), 11.0 * 2e-5 * -1e-5, 1e-20);
}

TEST(WaterViscosity, MatchesReferenceValues) {
    // IAPWS (2008) values at 0.1 MPa: μ = 1.3059, 1.0016, 0.7972 mPa·s; ρ = 999.70, 998.21,
    // 995.65 kg/m³ at 10, 20, 30 °C. Vogel's equation is within 1 % here.
    EXPECT_NEAR(core::water_density(10.0), 999.70, 0.02);
    EXPECT_NEAR(core::water_density(20.0), 998.21, 0.02);
    EXPECT_NEAR(core::water_density(30.0), 995.65, 0.02);
    EXPECT_NEAR(core::water_dynamic_viscosity(10.0) / 1.3059e-3, 1.0, 0.01);
    EXPECT_NEAR(core::water_dynamic_viscosity(20.0) / 1.0016e-3, 1.0, 0.01);
    EXPECT_NEAR(core::water_dynamic_viscosity(30.0) / 0.7972e-3, 1.0, 0.01);
    EXPECT_NEAR(core::water_kinematic_viscosity(20.0), 1.0016e-3 / 998.21, 1e-8);
}

/// The prototype's engine learning quickly: 10 s warm-up, 12 s delay, 10 s of data, the
/// adaptive threshold after `threshold_min_s` of Φ, steady-state isolation.
core::EngineConfig quick_learning(double threshold_min_s) {
    auto cfg = test::prototype_engine(2);
    cfg.startup_s = 10.0;
    cfg.learning = true;
    cfg.learning_delay_s = 12.0;
    cfg.learning_min_s = 10.0;
    cfg.adaptive_threshold = true;
    cfg.threshold_min_s = threshold_min_s;
    cfg.isolation_method = core::IsolationMethod::steady_state;
    return cfg;
}

TEST(EngineThreshold, TheDefaultFollowsTheFlowUntilTheLearntOneEngages) {
    auto cfg = quick_learning(60.0);
    cfg.friction_law = core::FrictionLaw::Kind::swamee_jain;
    core::Engine engine(cfg);
    const double q = test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    core::Estimate e;
    int k = 0;
    for (; k < 200; ++k)
        e = engine.step(test::steady_sample(k * cfg.sample_period_s, q, q, 5.0, 2.0));
    // −(m+1)·(ρ·Q/2)², m = 10, ρ = 10 %: the filtered flow is the steady one.
    const double expected = -11.0 * std::pow(0.10 * q / 2, 2);
    EXPECT_NEAR(e.threshold / expected, 1.0, 1e-6);
    for (; k < 2000; ++k) {
        const double w = 1e-8 * std::sin(0.3 * k);
        e = engine.step(test::steady_sample(k * cfg.sample_period_s, q + w, q + w, 5.0, 2.0));
    }
    // Learnt: Φ's spread is tiny here, so the floor (0.39 % of the flow) rules.
    EXPECT_NEAR(e.threshold / (-11.0 * std::pow(0.0039 * q / 2, 2)), 1.0, 0.01);
    EXPECT_EQ(e.state, core::EngineState::monitoring);
}

TEST(EngineThreshold, TheOffsetsUncertaintyKeepsTheLearntThresholdBelowWhatItExplains) {
    // Noisy meters (σ = 1 % of the flow on each) and a short learning: Φ's own spread over
    // its first seconds is small, but the offset learnt from so little data may be off by
    // σ_δ, and an error e left on the residuals gives Φ ≈ −(m+1)·e²/4. The threshold stays at
    // or below that term's mean − k·std, −(m+1)·σ_δ²/4·(1 + √2·k).
    auto cfg = quick_learning(20.0);
    core::Engine engine(cfg);
    const double q = test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> n(0.0, 0.01 * q);
    core::Estimate e;
    bool engaged = false;
    for (int k = 0; k < 2500; ++k) {
        e = engine.step(
            test::steady_sample(k * cfg.sample_period_s, q + n(rng), q + n(rng), 5.0, 2.0));
        const core::LearntState l = engine.learnt();
        if (!l.phi_valid || l.phi_seconds < cfg.threshold_min_s) continue;
        engaged = true;
        const double bound =
            -11.0 * l.flow_offset_std * l.flow_offset_std / 4.0 * (1.0 + std::sqrt(2.0) * 20.0);
        ASSERT_GT(l.flow_offset_std, 0.0);
        EXPECT_LE(e.threshold, bound * (1.0 - 1e-9)) << k;
    }
    EXPECT_TRUE(engaged);
    EXPECT_EQ(e.state, core::EngineState::monitoring);
}

TEST(EnginePosition, ASolutionOutsideThePipeIsFlaggedNotReported) {
    // Heads that only a leak 150 m down an 85 m pipe would give: the position is not a number
    // but a flag (check the instruments), once the interval no longer reaches into the pipe.
    auto cfg = quick_learning(20.0);
    cfg.steady_batch_s = 10.0;
    cfg.isolation_settle_s = 10.0;
    cfg.isolation_window = 20;
    core::Engine engine(cfg);
    const double q = test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    const double k = test::dw_factor(cfg.pipe);  // drop = k·f·L·Q²
    core::Estimate e;
    int i = 0;
    for (; i < 2500; ++i) {  // the learnt threshold engages (not the 10 % default)
        const double w = 1e-8 * std::sin(0.3 * i);
        e = engine.step(test::steady_sample(i * cfg.sample_period_s, q + w, q + w, 5.0, 2.0));
    }
    ASSERT_EQ(e.state, core::EngineState::monitoring);
    ASSERT_GT(e.threshold, -11.0 * std::pow(0.01 * q / 2, 2));
    const double leak = 1e-4, z = 150.0, zl = cfg.pipe.length_m;
    const double q_out = q - leak;
    const double h_out = 5.0 - k * 0.019 * (z * q * q + (zl - z) * q_out * q_out);
    bool flagged = false;
    for (; i < 7500; ++i) {
        const double w = 1e-8 * std::sin(0.3 * i);
        e = engine.step(test::steady_sample(i * cfg.sample_period_s, q + w, q_out + w, 5.0, h_out));
        if (e.position_outside) flagged = true;
        if (std::isfinite(e.position_mean_m)) {
            EXPECT_GE(e.position_mean_m, 0.0);
            EXPECT_LE(e.position_mean_m, zl);
        }
    }
    EXPECT_TRUE(flagged);
    EXPECT_TRUE(e.position_outside);
    EXPECT_TRUE(std::isnan(e.position_mean_m));
    EXPECT_NEAR(e.position_unclamped_m, 150.0, 5.0);
}

}  // namespace
