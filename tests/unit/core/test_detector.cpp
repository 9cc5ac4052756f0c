#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/cross_correlation_detector.hpp"
#include "leakd/core/engine.hpp"

using namespace leakd;

namespace {

TEST(CrossCorrelation, FollowsEquations15And16) {
    // λ = 0.5, m = 1. k=0: φ0 = 0.5·(2·−1) = −1, φ1 = 0 (no r_out(−1)) → Φ = −1.
    // k=1: φ0 = 0.5·−1 + 0.5·(3·−2) = −3.5; φ1 = 0.5·0 + 0.5·(3·−1) = −1.5 → Φ = −5.
    core::CrossCorrelationDetector det(0.5, 1);
    EXPECT_DOUBLE_EQ(det.update(2.0, -1.0), -1.0);
    EXPECT_DOUBLE_EQ(det.update(3.0, -2.0), -5.0);
    EXPECT_DOUBLE_EQ(det.phi(0), -3.5);
    EXPECT_DOUBLE_EQ(det.phi(1), -1.5);
}

TEST(CrossCorrelation, NegativeForALeakPositiveForACommonModeError) {
    core::CrossCorrelationDetector leak(0.99, 10), common(0.99, 10);
    for (int k = 0; k < 5000; ++k) {
        leak.update(6e-5, -4e-5);     // r_in > 0, r_out < 0: a leak
        common.update(3e-5, 2.5e-5);  // same sign: friction mismatch or an O.P. transient
    }
    EXPECT_LT(leak.value(), 0.0);
    EXPECT_GT(common.value(), 0.0);
    EXPECT_NEAR(leak.value(), 11 * 6e-5 * -4e-5, 1e-18);  // converged: (m+1)·r_in·r_out
}

TEST(Detector, AlarmOnTheFirstSampleBelowTheThreshold) {
    auto cfg = test::prototype_engine(2);
    cfg.startup_s = 10.0;
    cfg.filter_alpha = 0.0;  // the residual step reaches Φ unfiltered
    core::Engine engine(cfg);
    const double f = 0.019;  // the datasheet value: no adaptation transient
    const double q = test::dw_flow(cfg.pipe, f, 5.0, 2.0);
    for (int k = 0; k < 200; ++k) {
        const auto e = engine.step(test::steady_sample(k * 0.118, q, q, 5.0, 2.0));
        ASSERT_EQ(e.events & core::event::alarm, 0u);
    }
    // A leak: inlet flow up, outlet flow down, heads unchanged.
    int alarm_at = -1;
    int first_below = -1;
    for (int k = 200; k < 2000; ++k) {
        const auto e = engine.step(test::steady_sample(k * 0.118, q + 6e-5, q - 4e-5, 5.0, 2.0));
        if (first_below < 0 && e.phi < cfg.threshold) first_below = k;
        if (e.events & core::event::alarm) {
            alarm_at = k;
            EXPECT_EQ(e.state, core::EngineState::leak);
            EXPECT_LT(e.phi_at_alarm, cfg.threshold);
            break;
        }
    }
    ASSERT_GT(first_below, 200);
    EXPECT_EQ(alarm_at, first_below);
}

}  // namespace
