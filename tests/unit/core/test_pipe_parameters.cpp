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

// The grid (docs/algorithm.md, "The grid"): M model steps of Z/(N·b) per sample period.
leakd::core::PipeParameters bench_pipe() {
    // tests/data/whut-bench/README.md: 144 m of 42 mm steel, b ≈ 1 380 m/s, sampled at 10 Hz.
    auto p = leakd::test::pipe_with_wave_speed(1380.0);
    p.length_m = 144.0;
    p.diameter_m = 0.042;
    return p;
}

TEST(PipeGrid, ThePrototypeKeepsOneStepPerSample) {
    const auto given = derive_pipe(leakd::test::prototype_pipe(), 2, 0.118);
    const auto chosen =
        derive_pipe(leakd::test::prototype_pipe(), leakd::core::auto_reaches, 0.118);
    EXPECT_EQ(given.substeps, 1);
    EXPECT_EQ(chosen.reaches, 2);
    EXPECT_EQ(chosen.substeps, 1);
    EXPECT_DOUBLE_EQ(chosen.model_dt_s, given.model_dt_s);
    // Z·M/(N·T) = 85/(2·0.118) = 360.1695 m/s against b = 360.3534 (−0.05 %).
    EXPECT_NEAR(chosen.effective_wave_speed_ms, 360.16949, 1e-5);
}

TEST(PipeGrid, TheBenchNeedsSubSteps) {
    // Z/(b·T) = 144/138 = 1.0435: N = 2 would need 0.052 s. The fewest sub-steps within 1 %:
    // M = 19, N = round(19·1.0435) = 20; 19·144/(20·1380) = 0.099130 s, −0.87 %.
    try {
        (void)derive_pipe(bench_pipe(), 2, 0.1);
        FAIL() << "expected a ParameterError";
    } catch (const ParameterError& e) {
        EXPECT_EQ(e.key(), "detector.sample_period_s");
        EXPECT_THAT(e.what(), HasSubstr("2*Z/(N*b) = 0.104348 s"));
        EXPECT_THAT(e.what(), HasSubstr("reaches: auto gives N = 20 with 19 sub-steps"));
    }
    const auto d = derive_pipe(bench_pipe(), leakd::core::auto_reaches, 0.1);
    EXPECT_EQ(d.reaches, 20);
    EXPECT_EQ(d.substeps, 19);
    EXPECT_NEAR(d.model_dt_s, 144.0 / (20 * 1380.0), 1e-15);
    EXPECT_NEAR(d.effective_wave_speed_ms, 144.0 * 19 / (20 * 0.1), 1e-9);  // 1368 m/s
    EXPECT_NEAR(d.courant, 1380.0 * 0.1 / (19 * 7.2), 1e-12);               // 1.0088
    EXPECT_DOUBLE_EQ(d.friction_term_s_per_m3, d.model_dt_s / (2 * 0.042 * d.area_m2));
    // A given N that fits with sub-steps: N = 20 → M = round(0.1·20·1380/144) = 19.
    EXPECT_EQ(derive_pipe(bench_pipe(), 20, 0.1).substeps, 19);
}

TEST(PipeGrid, ALongLineAtAScadaRate) {
    // 10 km at b = 1 200 m/s sampled at 1 s: Z/(b·T) = 8.33; M = 3, N = 25 exactly.
    auto p = leakd::test::pipe_with_wave_speed(1200.0);
    p.length_m = 10000.0;
    const auto d = derive_pipe(p, leakd::core::auto_reaches, 1.0);
    EXPECT_EQ(d.reaches, 25);
    EXPECT_EQ(d.substeps, 3);
    EXPECT_NEAR(d.effective_wave_speed_ms, 1200.0, 1e-9);
}

TEST(PipeGrid, NoGridWithinTheSubStepLimit) {
    try {
        (void)derive_pipe(bench_pipe(), leakd::core::auto_reaches, 0.1, 0.01, 10);
        FAIL() << "expected a ParameterError";
    } catch (const ParameterError& e) {
        EXPECT_THAT(e.what(), HasSubstr("no grid of at most 10 sub-steps fits 0.1 s"));
    }
}
