// The friction level as a drifting quantity (DriftingLevelFilter): the memory it learns.

#include <cmath>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include "leakd/core/drifting_level_filter.hpp"

using leakd::core::DriftingLevelFilter;

namespace {

constexpr double dt = 0.118;

TEST(DriftingLevelFilter, OneBatchGivesItsMean) {
    DriftingLevelFilter f({.batch_s = 1.18, .time_constant_s = 3600}, dt);
    for (int k = 0; k < 10; ++k)
        f.add(k * dt, k < 5 ? 1.0 : 3.0);
    ASSERT_TRUE(f.valid());
    EXPECT_DOUBLE_EQ(f.level(), 2.0);
}

TEST(DriftingLevelFilter, AStableLevelKeepsALongMemoryAndReportsItsVariance) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 1e-3);
    DriftingLevelFilter f({.batch_s = 60.0, .time_constant_s = 3600}, dt);
    double sum = 0.0;
    const int per_batch = 508;  // 60 s / 0.118 s
    const int batches = 120;
    for (int b = 0; b < batches; ++b) {
        const double y = 1.0 + n(rng);  // one independent value per batch
        sum += y;
        for (int k = 0; k < per_batch; ++k)
            f.add((b * per_batch + k) * dt, y);
    }
    // No drift in the data: a long memory (16 batches or more; the likelihood is flat there).
    EXPECT_TRUE(f.memory_batches() == 0.0 || f.memory_batches() >= 16.0) << f.memory_batches();
    EXPECT_NEAR(f.noise(), 1e-6, 3e-7);  // R = (1e-3)²
    // The level is near the plain mean, and its standard deviation is no smaller than the plain
    // mean's, R/n, nor larger than a 16-batch memory's.
    const double sd = std::sqrt(f.variance(f.last_time()));
    EXPECT_GE(sd, 0.9 * 1e-3 / std::sqrt(batches));
    EXPECT_LE(sd, 1e-3 / std::sqrt(8.0));
    EXPECT_LT(std::abs(f.level() - sum / batches), 3.0 * sd);
}

TEST(DriftingLevelFilter, ADriftIsFollowedWithAShorterMemory) {
    std::mt19937_64 rng(2);
    std::normal_distribution<double> n(0.0, 1e-4);
    DriftingLevelFilter f({.batch_s = 60.0, .time_constant_s = 3600}, dt);
    const int per_batch = 508;
    // −0.3 % per hour, 10 times the batch noise over ten minutes.
    double truth = 1.0, sum = 0.0;
    const int batches = 90;
    for (int b = 0; b < batches; ++b) {
        truth = 1.0 - 0.003 * b / 60.0;
        const double y = truth + n(rng);
        sum += y;
        for (int k = 0; k < per_batch; ++k)
            f.add((b * per_batch + k) * dt, y);
    }
    EXPECT_GT(f.memory_batches(), 0.0);
    EXPECT_LE(f.memory_batches(), 32.0);
    // The plain mean lags by half the span, 0.22 %; the filter by a few of its memory's steps.
    const double plain = sum / batches - truth;
    EXPECT_NEAR(plain, 0.00223, 1e-4);
    EXPECT_LT(std::abs(f.level() - truth), 0.15 * plain);
    EXPECT_LT(std::abs(f.level() - truth), 3.0 * std::sqrt(f.variance(f.last_time())) + 5e-5);
}

// A ramp fed for `batches` batches of 60 s with noise `noise` per batch; the filter's forecast
// is checked `ahead` batches later against the ramp's continuation.
struct Ramp {
    double slope_per_batch, noise;
    int batches;
};

DriftingLevelFilter fed(const Ramp& r, bool trend, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, r.noise);
    DriftingLevelFilter f({.batch_s = 60.0, .time_constant_s = 3600, .trend = trend}, dt);
    const int per_batch = 508;
    for (int b = 0; b < r.batches; ++b) {
        const double y = 1.0 + r.slope_per_batch * b + n(rng);
        for (int k = 0; k < per_batch; ++k)
            f.add((b * per_batch + k) * dt, y);
    }
    return f;
}

TEST(DriftingLevelFilter, ARampIsSeenAsATrendAndItsForecastCoversTheContinuation) {
    // −0.28 % of f per degC at +2 degC/h (config/scenarios/instruments/warming.yaml): 9.3e-5
    // per batch, against 1e-4 of batch noise; an hour of data.
    const Ramp r{-9.3e-5, 1e-4, 60};
    const DriftingLevelFilter f = fed(r, true, 3);
    EXPECT_GT(f.trend_weight(), 0.9);
    EXPECT_LT(f.memory_batches(), 0.0);  // a trend model is the likeliest
    const double slope_per_batch = f.forecast().slope * 60.0;
    EXPECT_NEAR(slope_per_batch, r.slope_per_batch, 0.3 * std::abs(r.slope_per_batch));
    // Ten batches on (the leak's isolation window), the truth is within 2 standard deviations
    // of the frozen level: the interval widens with the slope.
    const double ahead_s = 600.0;
    const double truth = 1.0 + r.slope_per_batch * (r.batches - 1 + 10);
    const double t = f.last_time() + ahead_s;
    EXPECT_LT(std::abs(f.level() - truth), 2.0 * std::sqrt(f.forecast().frozen_variance(ahead_s)));
    // Extrapolated, the level is nearer still, and within its own interval.
    const double extrapolated = std::abs(f.forecast().mean(ahead_s) - truth);
    EXPECT_LT(extrapolated, 0.3 * std::abs(f.level() - truth));
    EXPECT_LT(extrapolated, 2.0 * std::sqrt(f.variance(t)));
    // Without the trend models, the random walks' growth misses it.
    const DriftingLevelFilter g = fed(r, false, 3);
    EXPECT_EQ(g.trend_weight(), 0.0);
    EXPECT_GT(std::abs(g.level() - truth), 3.0 * std::sqrt(g.variance(t)));
}

TEST(DriftingLevelFilter, AStableLevelGivesTheTrendLittleWeightAndNoSlope) {
    const Ramp r{0.0, 1e-4, 120};
    const DriftingLevelFilter f = fed(r, true, 4);
    EXPECT_LT(f.trend_weight(), 0.6);
    // The slope is within its uncertainty, and the forecast's variance grows from its start.
    EXPECT_LT(std::abs(f.forecast().slope), 2.0 * std::sqrt(f.forecast().c2) + 1e-12);
    EXPECT_GT(f.variance(f.last_time() + 600.0), f.variance(f.last_time()));
    EXPECT_NEAR(f.level(), 1.0, 3.0 * std::sqrt(f.variance(f.last_time())));
}

TEST(DriftingLevelFilter, TheForecastIsTheModelsAverage) {
    // Two batches: no innovation scored yet, equal weights; the random walks sit at the two
    // batches' mean and the trends at the second batch with the slope through both.
    DriftingLevelFilter f({.batch_s = 1.18, .time_constant_s = 3600, .trend = true}, dt);
    for (int k = 0; k < 20; ++k)
        f.add(k * dt, k < 10 ? 1.0 : 2.0);
    const double rw = DriftingLevelFilter::memories.size();
    const double tr = DriftingLevelFilter::trend_memories.size();
    const double w_rw = rw / (rw + tr), w_tr = tr / (rw + tr);
    EXPECT_NEAR(f.level(), w_rw * 1.5 + w_tr * 2.0, 1e-12);
    EXPECT_NEAR(f.trend_weight(), w_tr, 1e-12);
    EXPECT_NEAR(f.forecast().slope, w_tr * 1.0 / 1.18, 1e-9);
}

TEST(DriftingLevelFilter, AShortRunClosesItsBatchOnlyWhenHalfFull) {
    DriftingLevelFilter f({.batch_s = 1.18, .time_constant_s = 3600}, dt);
    for (int k = 0; k < 4; ++k)
        f.add(k * dt, 1.0);
    f.interrupt();  // 4 of 10: dropped
    EXPECT_FALSE(f.valid());
    for (int k = 0; k < 6; ++k)
        f.add(k * dt, 2.0);
    f.interrupt();  // 6 of 10: a batch
    ASSERT_TRUE(f.valid());
    EXPECT_DOUBLE_EQ(f.level(), 2.0);
}

TEST(DriftingLevelFilter, TheSlopeResolutionIsThatOfALineThroughTheBatches) {
    // Batches of 1 s (10 samples of 0.1 s) valued 0, 0, d, d, 0, 0, …: every change two
    // batches apart is ±d, so R = d²/2. The batch times are 1 s apart and, with a memory far
    // longer than the data, S_tt = Σ(t_b − t̄)² = n(n² − 1)/12 s²: a straight line's slope
    // fitted to n batches has variance R/S_tt.
    DriftingLevelFilter f({.batch_s = 1.0, .time_constant_s = 1e12}, 0.1);
    const double d = 1e-3;
    const int n = 12;
    for (int b = 0; b < n; ++b)
        for (int k = 0; k < 10; ++k)
            f.add(0.1 * (10 * b + k), (b / 2) % 2 == 0 ? 0.0 : d);
    ASSERT_EQ(f.batches(), static_cast<std::size_t>(n));
    EXPECT_NEAR(f.noise(), 0.5 * d * d, 1e-12);
    const double stt = n * (n * n - 1) / 12.0;
    EXPECT_NEAR(f.forecast().slope_resolution, 0.5 * d * d / stt, 1e-6 * 0.5 * d * d / stt);
    // One batch says nothing of a slope.
    DriftingLevelFilter one({.batch_s = 1.0, .time_constant_s = 1e12}, 0.1);
    for (int k = 0; k < 10; ++k)
        one.add(0.1 * k, 1.0);
    EXPECT_TRUE(std::isinf(one.forecast().slope_resolution));
}

TEST(DriftingLevelFilter, TheModelsCovariancesFollowTheNoiseAsItIsLearnt) {
    // The first two batches agree exactly, so the R they give is 0; the next forty scatter
    // by ±1e-3 about the level (R = 1e-6 from their changes two batches apart). Every model's
    // covariance is a multiple of R (its process noise is), so the level's variance is that of
    // about forty batches of R, not the first two batches' nothing: at least R/42 (the plain
    // mean's). Covariances built on the R of their time kept the first one's 0, and c0 was
    // little more than the models' disagreement (3.6e-8 < R/42 = 4.6e-8).
    DriftingLevelFilter f({.batch_s = 1.0, .time_constant_s = 1e12}, 0.1);
    auto batch = [&](int b, double y) {
        for (int k = 0; k < 10; ++k)
            f.add(0.1 * (10 * b + k), y);
    };
    batch(0, 1.0);
    batch(1, 1.0);
    for (int b = 2; b < 42; ++b)
        batch(b, 1.0 + ((b / 2) % 2 == 0 ? 1e-3 : -1e-3));
    ASSERT_EQ(f.batches(), 42u);
    EXPECT_NEAR(f.noise(), 2e-6, 0.3e-6);  // changes two batches apart of ±2e-3: R = 2e-6
    EXPECT_GE(f.forecast().c0, f.noise() / 42.0);
    EXPECT_GE(f.forecast().c2, 0.0);
}

}  // namespace
