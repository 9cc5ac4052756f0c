// The heads' resolution (ResolutionEstimator): the step of a rounded signal, its noise before
// the rounding and the bias the rounding leaves in a mean.

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "leakd/core/resolution_estimator.hpp"

using leakd::core::ResolutionEstimator;

namespace {

double rounded(double v, double q) {
    return q * std::round(v / q);
}

TEST(ResolutionEstimator, ARoundedSignalShowsItsStepAndItsNoise) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 3e-3);
    ResolutionEstimator r(5000.0);
    for (int k = 0; k < 20000; ++k)
        r.add(rounded(7.31 + n(rng), 0.01));
    EXPECT_NEAR(r.step(), 0.01, 1e-12);
    // With σ below q/2 and the true value at a level, most readings are that level: the moments
    // see less noise than there is (Sheppard's q²/12 holds over the true value's offsets, not at
    // one), so σ comes out low and b high: the conservative side, never the other.
    EXPECT_LT(r.noise(), 3e-3);
    EXPECT_GT(r.noise(), 0.5e-3);
    // b = (q/π)·exp(−2π²σ²/q²) = 5.39e-4 m for σ/q = 0.3 (hand-derived)
    const double b =
        0.01 / std::numbers::pi * std::exp(-2.0 * std::numbers::pi * std::numbers::pi * 0.09);
    EXPECT_NEAR(b, 5.39e-4, 1e-6);
    EXPECT_GE(r.mean_bias(), b);
    EXPECT_LE(r.mean_bias(), 0.01 / std::sqrt(6.0));
}

TEST(ResolutionEstimator, WithoutNoiseTheBiasIsTheSawtoothsAllItsHarmonicsCounted) {
    // harmonics(r) = √(Σ exp(−4π²k²r²)/k²). r = 0: √(π²/6). r = 0.1, by hand, a = 0.394784:
    // e^−a = 0.673825, e^−4a/4 = 0.051538, e^−9a/9 = 0.003182, e^−16a/16 = 0.000113 (the rest
    // below 2e-7): √0.728658 = 0.853615, against the first harmonic's e^−a/2 = 0.820869. At
    // r = 0.2 the first harmonic is all but 0.11 % of it.
    EXPECT_NEAR(ResolutionEstimator::harmonics(0.0), std::numbers::pi / std::sqrt(6.0), 1e-4);
    EXPECT_NEAR(ResolutionEstimator::harmonics(0.1), 0.853615, 2e-6);
    const double first = std::exp(-2.0 * std::numbers::pi * std::numbers::pi * 0.04);
    EXPECT_NEAR(ResolutionEstimator::harmonics(0.2), first, 1.2e-3 * first);
    EXPECT_GT(ResolutionEstimator::harmonics(0.2), first);
    EXPECT_DOUBLE_EQ(ResolutionEstimator::harmonics(1.5),
                     std::exp(-2.0 * std::numbers::pi * std::numbers::pi * 2.25));
    // A signal without noise read over the true values across one step: its mean's error is
    // the rounding's own, a sawtooth, RMS q/√12 over the true value, and the bias's amplitude
    // √2 times that, q/√6 (the first harmonic alone, q/π, fell 22 % short).
    ResolutionEstimator r(5000.0);
    const double q = 0.01;
    double ss = 0.0;
    constexpr int offsets = 200;
    for (int j = 0; j < offsets; ++j) {
        const double truth = 7.3 + q * (j + 0.5) / offsets;
        for (int k = 0; k < 100; ++k)
            r.add(rounded(truth, q));
        ss += std::pow(rounded(truth, q) - truth, 2);
    }
    const double rms = std::sqrt(ss / offsets);
    EXPECT_NEAR(rms, q / std::sqrt(12.0), 1e-5);
    EXPECT_NEAR(r.mean_bias() / std::numbers::sqrt2, rms, 0.03 * rms);
}

TEST(ResolutionEstimator, TheBiasBoundsTheMeansErrorOverTheTrueValue) {
    // The mean of 20 000 rounded readings is off by at most about b, whatever the true value.
    std::mt19937_64 rng(2);
    std::normal_distribution<double> n(0.0, 3e-3);
    double worst = 0.0;
    ResolutionEstimator r(5000.0);
    for (int j = 0; j < 20; ++j) {
        const double truth = 7.3 + 0.0005 * j;  // across one step
        double sum = 0.0;
        for (int k = 0; k < 20000; ++k) {
            const double v = rounded(truth + n(rng), 0.01);
            r.add(v);
            sum += v;
        }
        worst = std::max(worst, std::abs(sum / 20000.0 - truth));
    }
    // Conservative, within a factor of a few (over these offsets σ is seen better).
    EXPECT_LT(worst, r.mean_bias() + 4e-5);  // + the mean's own noise, 2e-5 std
    EXPECT_GT(worst, 0.25 * r.mean_bias());
}

TEST(ResolutionEstimator, AContinuousOrDitheredSignalHasNoBias) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0.0, 3e-3);
    ResolutionEstimator fine(5000.0), dithered(5000.0);
    for (int k = 0; k < 20000; ++k) {
        const double v = 7.31 + n(rng);
        fine.add(v);
        dithered.add(rounded(v, 0.003));  // σ = q: exp(−2π²) ≈ 3e-9
    }
    EXPECT_LT(fine.mean_bias(), 1e-12);
    EXPECT_LT(dithered.mean_bias(), 1e-9);
}

TEST(ResolutionEstimator, ReadingsThroughMilliampsAreNotSteps) {
    // A rounded head converted to 4–20 mA and back differs from itself in the last bits.
    ResolutionEstimator r(5000.0);
    for (int k = 0; k < 1000; ++k) {
        const double h = k % 200 < 100 ? 7.30 : 7.31;
        const double ma = 4.0 + 16.0 * h / 50.0;
        r.add((ma - 4.0) / 16.0 * 50.0 * (1.0 + (k % 3) * 1e-15));
    }
    EXPECT_NEAR(r.step(), 0.01, 1e-9);
    // Held for 100 readings between the steps (no noise): σ ≈ 0 and the bias is nearly the
    // sawtooth's, q/√6.
    EXPECT_NEAR(r.mean_bias(), 0.01 / std::sqrt(6.0), 4e-4);
}

TEST(ResolutionEstimator, NothingBeforeEnoughSteps) {
    ResolutionEstimator r(5000.0);
    EXPECT_EQ(r.mean_bias(), 0.0);
    r.add(1.0);
    r.add(1.01);
    EXPECT_EQ(r.mean_bias(), 0.0);
}

}  // namespace
