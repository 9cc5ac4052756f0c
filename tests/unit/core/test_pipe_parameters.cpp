#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/pipe_parameters.hpp"

using leakd::core::derive_pipe;
using leakd::core::ParameterError;
using testing::HasSubstr;

TEST(PipeParameters, WaveSpeedOfThePrototypeFromEquation3) {
    // b = sqrt((K/ρ)/(1 + K·D/(E·e))) = sqrt(2.2e6 / (1 + 2.2e9·0.0635/(1.38e9·0.00635)))
    //   = sqrt(2.2e6 / 16.942029) = 360.35341 m/s (by hand).
    const auto d = derive_pipe(leakd::test::prototype_pipe(), 2, 0.118);
    EXPECT_NEAR(d.wave_speed_ms, 360.35341, 1e-5);
    EXPECT_TRUE(d.wave_speed_computed);
    EXPECT_NEAR(d.model_dt_s, 0.11793978, 1e-8);                 // 85/(2·b), (30)
    EXPECT_NEAR(d.area_m2, 3.16692174e-3, 1e-11);                // π·0.0635²/4
    EXPECT_NEAR(d.ca, 9.81 * 3.16692174e-3 / 360.35341, 1e-10);  // gA/b
    EXPECT_DOUBLE_EQ(d.reach_length_m, 42.5);
    EXPECT_NEAR(d.courant, 360.35341 * 0.118 / 42.5, 1e-7);
    EXPECT_DOUBLE_EQ(d.friction_term_s_per_m3, d.model_dt_s / (2 * 0.0635 * d.area_m2));
}

TEST(PipeParameters, ConfiguredWaveSpeedOverridesEquation3) {
    const auto d = derive_pipe(leakd::test::pipe_with_wave_speed(425.0), 2, 0.1);
    EXPECT_FALSE(d.wave_speed_computed);
    EXPECT_DOUBLE_EQ(d.wave_speed_ms, 425.0);
    EXPECT_DOUBLE_EQ(d.model_dt_s, 0.1);
}

TEST(PipeParameters, PeriodMismatchNamesBothPeriodsAndTheFittingN) {
    // Z/(N·b) with N = 4 is 0.05897 s; a 0.059 s period fits N = 4, not the configured N = 2.
    try {
        (void)derive_pipe(leakd::test::prototype_pipe(), 2, 0.059);
        FAIL() << "expected a ParameterError";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.key(), "detector.sample_period_s");
        EXPECT_THAT(e.what(), HasSubstr("0.059 s"));
        EXPECT_THAT(e.what(), HasSubstr("0.11794"));
        EXPECT_THAT(e.what(), HasSubstr("reaches: 4 would fit"));
    }
}

TEST(PipeParameters, PeriodThatNoNFitsSaysSo) {
    try {
        (void)derive_pipe(leakd::test::prototype_pipe(), 2, 0.09);
        FAIL() << "expected a ParameterError";
    } catch (const ParameterError& e) {
        EXPECT_THAT(e.what(), HasSubstr("no N fits"));
    }
}

TEST(PipeParameters, OnePercentToleranceIsTheEdge) {
    const double dt = 85.0 / (2 * 360.3543);
    EXPECT_NO_THROW((void)derive_pipe(leakd::test::prototype_pipe(), 2, dt * 1.0099));
    EXPECT_THROW((void)derive_pipe(leakd::test::prototype_pipe(), 2, dt * 1.0101), ParameterError);
}

TEST(PipeParameters, RejectsNonPositiveValuesAndTooFewReaches) {
    auto p = leakd::test::prototype_pipe();
    p.diameter_m = 0.0;
    EXPECT_THROW((void)derive_pipe(p, 2, 0.118), ParameterError);
    p = leakd::test::prototype_pipe();
    p.length_m = -1.0;
    EXPECT_THROW((void)derive_pipe(p, 2, 0.118), ParameterError);
    try {
        (void)derive_pipe(leakd::test::prototype_pipe(), 1, 0.236);
        FAIL();
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.key(), "detector.reaches");
    }
}
