#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/core/friction_estimator.hpp"
#include "leakd/core/moc_observer.hpp"

using namespace leakd;

namespace {

TEST(FrictionEstimator, RecoversAKnownFrictionExactlyFromSteadyData) {
    // (26)–(27) on an observer in the steady state of f: both estimators return f.
    const auto pipe = test::prototype_pipe();
    const auto d = core::derive_pipe(pipe, 2, 0.118);
    for (double f : {0.015, 0.0214, 0.03}) {
        core::MocObserver obs(d);
        obs.initialise_steady(5.0, 2.0, core::FrictionLaw::constant_f(f));
        const double q = test::dw_flow(pipe, f, 5.0, 2.0);
        core::FrictionEstimator est({0.0, 1e-4, 0.0, 1.0}, d.friction_term_s_per_m3);
        est.reset(0.019);
        est.update(obs.regressors(5.0, 2.0), q, q);
        EXPECT_NEAR(est.f_in(), f, 1e-12 * f);
        EXPECT_NEAR(est.f_out(), f, 1e-12 * f);
        EXPECT_NEAR(est.value(), f, 1e-12 * f);  // ζ = 0
    }
}

TEST(FrictionEstimator, AdaptiveLoopConvergesFromTheDatasheetValue) {
    // The engine starts at f0 = 0.019 and adapts on noise-free steady data of f = 0.0214.
    auto cfg = test::prototype_engine(2);
    cfg.startup_s = 5.0;
    core::Engine engine(cfg);
    const double f = 0.0214;
    const double q = test::dw_flow(cfg.pipe, f, 5.0, 1.9);
    core::Estimate e;
    for (int k = 0; k < 5000; ++k)
        e = engine.step(test::steady_sample(k * 0.118, q, q, 5.0, 1.9));
    EXPECT_NEAR(e.friction / f, 1.0, 1e-9);
    EXPECT_NEAR(e.q_in_hat_m3s / q, 1.0, 1e-9);
    EXPECT_EQ(e.state, core::EngineState::monitoring);
}

TEST(FrictionEstimator, GuardsSmallFlowAndClampsTheCombinedValue) {
    core::FrictionEstimator est({0.5, 1e-3, 0.005, 0.1}, 1.0);
    est.reset(0.02);
    // β = 1.0·q|q| = 1e-8 < 1e-6 (min flow 1e-3 squared): no estimate, f̂ kept.
    est.update({0.0, 1e-8, 0.0, 1e-8}, 0.0, 0.0);
    EXPECT_TRUE(std::isnan(est.f_in()));
    EXPECT_DOUBLE_EQ(est.value(), 0.02);
    // f_in = (1.0 − 0.5)/1.0 = 0.5 and f_out = (0.53 − 0.5)/1 = 0.03: both kept; their mean
    // 0.265 is clamped to f_max = 0.1 before (28).
    est.update({1.0, 1.0, 0.53, 1.0}, 0.5, 0.5);
    EXPECT_DOUBLE_EQ(est.f_in(), 0.5);
    EXPECT_NEAR(est.f_out(), 0.03, 1e-15);
    EXPECT_NEAR(est.value(), 0.5 * 0.02 + 0.5 * 0.1, 1e-15);  // (28)
    // A leak: f_in below range, f_out above; the mean is plausible and used as it is.
    est.update({1.0, 1.0, 1.0, 1.0}, 1.01, 0.96);  // f_in = −0.01, f_out = 0.04
    EXPECT_NEAR(est.value(), 0.5 * 0.06 + 0.5 * 0.015, 1e-15);
}

TEST(FrictionFreezer, WindowOf29AveragesExactlyTheSamplesItNames) {
    // f̂(j) = j; alarm at k_a = 999, W = 170, ω0 = 127:
    // mean of j = 999−127−170+1 = 703 … 999−127 = 872, i.e. 787.5.
    core::FrictionFreezer frz(170, 127);
    for (int j = 0; j <= 999; ++j)
        frz.push(static_cast<double>(j));
    EXPECT_DOUBLE_EQ(frz.freeze(), 787.5);
    // With ω0 = 0 and W = 1 it is f̂(k_a) itself.
    core::FrictionFreezer now(1, 0);
    for (int j = 0; j <= 10; ++j)
        now.push(j * 2.0);
    EXPECT_DOUBLE_EQ(now.freeze(), 20.0);
}

TEST(FrictionFreezer, ShortHistoryAveragesWhatExists) {
    core::FrictionFreezer frz(10, 5);
    for (int j = 0; j < 8; ++j)
        frz.push(static_cast<double>(j));  // k_a = 7
    // lags 5..14 wanted, lags 5, 6, 7 exist: values 2, 1, 0.
    EXPECT_DOUBLE_EQ(frz.freeze(), 1.0);
    core::FrictionFreezer tiny(10, 5);
    tiny.push(3.0);
    EXPECT_DOUBLE_EQ(tiny.freeze(), 3.0);
}

}  // namespace
