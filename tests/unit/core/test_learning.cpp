// Beyond the paper: leak-free learning, the anchored friction law and steady-state isolation.

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/core/friction_law.hpp"
#include "leakd/core/leak_free_learner.hpp"
#include "leakd/core/steadiness_detector.hpp"
#include "leakd/core/steady_state_isolator.hpp"

using namespace leakd;
using core::FrictionLaw;

namespace {

constexpr double D = 0.0635;
const double A = 3.14159265358979323846 * D * D / 4;
const double re_per_q = D / (A * 1e-6);

/// A learner with a long memory behind a 1 s delay line, valid after 1 s of data, at 10 Hz.
core::LearnerParams slow_learner_params() {
    return {.time_constant_s = 1000.0, .delay_s = 1.0, .sample_period_s = 0.1, .min_s = 1.0};
}

/// A detector that has judged every block it saw steady (constant signals).
struct SteadyFeed {
    core::SteadinessDetector det{{.sample_period_s = 0.1, .block_s = 0.5}};
    std::uint64_t block = 0;
    core::LearnerInput in(double q_in, double q_out, double h_in, double h_out, double f,
                          double phi) {
        block = det.block();
        det.add({q_in, q_out, h_in, h_out});
        return {q_in, q_out, h_in, h_out, f, phi, 0.0, block, 0.0};
    }
};

TEST(LeakFreeLearner, LearnsThroughItsDelayLine) {
    core::LeakFreeLearner l({10.0, 1.0, 0.1, 10.0});  // τ = 10 s, delay 1 s = 10 samples
    SteadyFeed f;
    for (int k = 0; k < 10; ++k)
        l.add(f.in(0.005 + 1e-6, 0.005, 5.0, 2.0, 0.02, -1e-11), f.det);
    EXPECT_EQ(l.state().seconds, 0.0);  // nothing has come through yet
    l.add(f.in(0.005 + 1e-6, 0.005, 5.0, 2.0, 0.02, -1e-11), f.det);
    EXPECT_NEAR(l.state().seconds, 0.1, 1e-12);
    for (int k = 0; k < 200; ++k)
        l.add(f.in(0.005 + 1e-6, 0.005, 5.0, 2.0, 0.02, -1e-11), f.det);
    const auto s = l.state();
    EXPECT_TRUE(s.valid);
    EXPECT_NEAR(s.flow_offset, 1e-6, 1e-15);
    EXPECT_NEAR(s.friction, 0.02, 1e-15);
    EXPECT_NEAR(s.flow, 0.0050005, 1e-15);
    EXPECT_NEAR(s.head_drop, 3.0, 1e-12);
    EXPECT_NEAR(s.phi_mean, -1e-11, 1e-20);
    EXPECT_NEAR(s.phi_std, 0.0, 1e-20);
}

TEST(LeakFreeLearner, StartsAsAPlainMeanThenForgets) {
    core::LeakFreeLearner l({1.0, 0.0, 0.1, 1.0});  // τ = 10 samples, no delay
    SteadyFeed f;
    l.add(f.in(0, 0, 0, 0, 1.0, 0), f.det);
    l.add(f.in(0, 0, 0, 0, 3.0, 0), f.det);
    EXPECT_NEAR(l.state().friction, 2.0, 1e-15);  // plain mean of the first samples
    for (int k = 0; k < 200; ++k)
        l.add(f.in(0, 0, 0, 0, 5.0, 0), f.det);
    EXPECT_NEAR(l.state().friction, 5.0, 1e-6);  // the old values are forgotten
    l.clear();
    EXPECT_FALSE(l.state().valid);
}

TEST(AnchoredLaw, PassesThroughItsAnchorAndRecoversTheRoughness) {
    const double q = 0.0049;
    const double f = core::swamee_jain(q * re_per_q, 4.4e-5, D);
    const auto law = FrictionLaw::anchored(FrictionLaw::Kind::swamee_jain, f, q, D, re_per_q, 0);
    EXPECT_NEAR(law(q), f, 1e-15);
    EXPECT_NEAR(law.roughness_m, 4.4e-5, 1e-9);
    EXPECT_NEAR(law.scale, 1.0, 1e-9);
    // It follows the flow as the true law does.
    for (double x : {0.0040, 0.0046, 0.0055})
        EXPECT_NEAR(law(x), core::swamee_jain(x * re_per_q, 4.4e-5, D), 1e-9);
    // Below the smooth-pipe value: smooth shape, scaled to pass through the anchor.
    const double f_smooth = core::swamee_jain(q * re_per_q, 0.0, D);
    const auto low =
        FrictionLaw::anchored(FrictionLaw::Kind::swamee_jain, 0.95 * f_smooth, q, D, re_per_q, 0);
    EXPECT_EQ(low.roughness_m, 0.0);
    EXPECT_NEAR(low(q), 0.95 * f_smooth, 1e-15);
    // The power law: f = c·Re^−n through the anchor, with the given n.
    const auto pw = FrictionLaw::anchored(FrictionLaw::Kind::power, 0.021, q, D, re_per_q, 0.25);
    EXPECT_NEAR(pw(q), 0.021, 1e-15);
    EXPECT_NEAR(pw(2 * q), 0.021 * std::pow(2.0, -0.25), 1e-12);
}

struct Profile {
    double q_in, q_out, h_in, h_out;
};

/// The exact steady state of a pipe leaking at z with friction law `law` on both parts.
Profile leaking(const FrictionLaw& law, double z, double q_in, double leak, double h_in) {
    const double k = 1.0 / (2 * 9.81 * D * A * A);
    const double q_out = q_in - leak;
    const double drop = k * (z * law(q_in) * q_in * q_in + (85.0 - z) * law(q_out) * q_out * q_out);
    return {q_in, q_out, h_in, h_in - drop};
}

core::SteadyIsolatorParams isolator_params() {
    return {85.0, 1.0 / (2 * 9.81 * D * A * A), 0.118, 10.0};
}

/// The isolator fed as the engine feeds it: each sample with its steadiness block, each block's
/// decision when the detector makes it. Block 5 s = 42 samples, hold-off 10 s = 2 blocks.
struct Isolation {
    core::SteadinessDetector det{{.sample_period_s = 0.118}};
    core::SteadyStateIsolator iso{isolator_params()};
    double t_s = 0.0;
    void add(double q_in, double q_out, double h_in, double h_out) {
        const std::uint64_t b = det.block();
        const bool decided = det.add({q_in, q_out, h_in, h_out});
        iso.add(q_in, q_out, h_in, h_out, b, t_s);
        t_s += 0.118;
        if (decided) iso.decide(det.decided_block(), det.decided_steady());
    }
    /// The detector learns the noise of the signals before the alarm.
    void warm(const Profile& p, int samples) {
        for (int k = 0; k < samples; ++k)
            det.add({p.q_in, p.q_out, p.h_in, p.h_out});
    }
};

/// The prototype's pipe's law: Swamee–Jain with 0.044 mm roughness.
FrictionLaw swamee_jain_law() {
    FrictionLaw law;
    law.kind = FrictionLaw::Kind::swamee_jain;
    law.roughness_m = 4.4e-5;
    law.diameter_m = D;
    law.reynolds_per_flow = re_per_q;
    return law;
}

TEST(SteadyStateIsolator, ExactOnTheSteadyStateOfAFlowDependentLaw) {
    const FrictionLaw law = swamee_jain_law();
    for (double z = 5.0; z <= 80.0; z += 2.5) {
        Isolation i;
        const Profile p = leaking(law, z, 0.0049, 1e-4, 4.8);
        i.warm(p, 840);
        i.iso.start(law, 0.0, 0.0, 0.0);
        for (int k = 0; k < 500; ++k)
            i.add(p.q_in, p.q_out, p.h_in, p.h_out);
        EXPECT_NEAR(i.iso.position(), z, 1e-6) << "z = " << z;
        EXPECT_NEAR(i.iso.leak_flow(), 1e-4, 1e-15);
    }
}

TEST(SteadyStateIsolator, OperatingPointChangesAndOffsetsAreHandled) {
    const FrictionLaw law = swamee_jain_law();
    Isolation i;
    const double offset = 4.6e-6;  // the meters disagree by 0.1 % of the flow
    const Profile a = leaking(law, 31.0, 0.0049, 1e-4, 4.8);
    const Profile b = leaking(law, 31.0, 0.0053, 1.05e-4, 5.6);  // the pump sped up
    i.warm({a.q_in + offset / 2, a.q_out - offset / 2, a.h_in, a.h_out}, 20 * 42);  // blocks 0–19
    i.iso.start(law, offset, 0.0, 0.0);
    for (int k = 0; k < 10 * 42; ++k)  // blocks 20–29
        i.add(a.q_in + offset / 2, a.q_out - offset / 2, a.h_in, a.h_out);
    // The change (block 30) is a transient: the blocks on both sides of it are left out, then
    // the 2 blocks of the hold-off.
    for (int k = 0; k < 42; ++k) {
        const double x = k / 42.0;
        i.add(a.q_in + offset / 2, a.q_out - offset / 2, a.h_in + x * (b.h_in - a.h_in),
              a.h_out + x * (b.h_out - a.h_out));
    }
    for (int k = 0; k < 12 * 42; ++k)  // blocks 31–42
        i.add(b.q_in + offset / 2, b.q_out - offset / 2, b.h_in, b.h_out);
    EXPECT_NEAR(i.iso.position(), 31.0, 1e-6);
    EXPECT_NEAR(i.iso.leak_flow(), 1.05e-4, 1e-12);  // the current segment's
    // Steady: blocks 20–28 (29 ends in the change) and 34–41 (31 starts after it, 32–33 are
    // held off, 42 is not decided yet): 17 blocks of 42 samples.
    EXPECT_EQ(i.iso.samples(), 17u * 42u);
    EXPECT_EQ(i.iso.segment_samples(), 8u * 42u);
}

TEST(SteadyStateIsolator, TheOffsetsSlopeInTheFlowIsSplitBetweenTheMetersAsTheLeakMovesTheirFlows) {
    const FrictionLaw law = swamee_jain_law();
    // Meters that differ by δ(Q) = δ0 + b·(Q − Q̄), half of it each (the bench's span error,
    // docs/algorithm.md "The meters' offset and the flow"): each reads its true flow plus
    // δ0/2 + b/2 of its reading's change from its leak-free reading Q̄ ± δ0/2, solved for the
    // reading.
    const double b = 0.126, d0 = 9e-5, q_bar = 0.0049;
    auto read_in = [&](double q) { return (q + d0 / 2 - b / 2 * (q_bar + d0 / 2)) / (1 - b / 2); };
    auto read_out = [&](double q) { return (q - d0 / 2 + b / 2 * (q_bar - d0 / 2)) / (1 + b / 2); };
    EXPECT_NEAR(read_in(q_bar) - read_out(q_bar), d0, 1e-18);  // leak-free: δ0 at Q̄
    const Profile p = leaking(law, 31.0, 0.00495, 1e-4, 4.8);
    auto run = [&](bool split) {
        Isolation i;
        i.warm({read_in(p.q_in), read_out(p.q_out), p.h_in, p.h_out}, 840);
        i.iso.start(law, d0, 0.0, 0.0);
        if (split) i.iso.set_offset_slope(b, q_bar);
        for (int k = 0; k < 500; ++k)
            i.add(read_in(p.q_in), read_out(p.q_out), p.h_in, p.h_out);
        return std::pair{i.iso.position(), i.iso.leak_flow()};
    };
    const auto [z, leak] = run(true);
    EXPECT_NEAR(z, 31.0, 1e-6);
    EXPECT_NEAR(leak, 1e-4, 1e-12);
    // With δ frozen at Q̄, each flow's change is read as it is metered: the balance is
    // (Qin − Q̄)/(1 − b/2) − (Qout − Q̄)/(1 + b/2) = 5e-5/0.937 + 5e-5/1.063 here, and the
    // flows' errors, of opposite sign, put the position metres off.
    const auto [z0, leak0] = run(false);
    EXPECT_NEAR(leak0, 5e-5 / (1 - b / 2) + 5e-5 / (1 + b / 2), 1e-12);
    EXPECT_GT(std::abs(z0 - 31.0), 1.0) << z0;
}

TEST(SteadyStateIsolator, FlowNoiseDoesNotPullThePositionTowardsTheMiddle) {
    // White flow noise of 30 % of the leak flow per sample and meter, one long steady segment.
    // A least-squares fit of the raw samples converges to (z·a² + Z·σ²)/(a² + 2σ²) with
    // σ/a = 0.3 (errors in variables): 75 m → 70.0 m, 10 m → 15.0 m. The segment's means carry
    // the noise of a mean only.
    FrictionLaw law = FrictionLaw::constant_f(0.021);
    for (const double z : {10.0, 75.0}) {
        Isolation i;
        const Profile p = leaking(law, z, 0.0049, 1e-4, 4.8);
        std::mt19937_64 rng(11);
        std::normal_distribution<double> noise(0.0, 3e-5);
        for (int k = 0; k < 840; ++k)
            i.det.add({p.q_in + noise(rng), p.q_out + noise(rng), p.h_in, p.h_out});
        i.iso.start(law, 0.0, 0.0, 0.0);
        for (int k = 0; k < 200000; ++k)
            i.add(p.q_in + noise(rng), p.q_out + noise(rng), p.h_in, p.h_out);
        // Noise alone is never a transient: (nearly) every sample is used.
        EXPECT_GT(i.iso.samples(), 199000u);
        // The noise of the mean: 85 m·σ/(Q_L·√n) ≈ 0.06 m per meter; 4σ.
        EXPECT_NEAR(i.iso.position(), z, 0.3) << "z = " << z;
    }
}

/// The interval's tests: a 1e-4 m³/s leak at 40 m under f = 0.021, flows with 2e-6 m³/s of
/// white noise, the detector warmed on them.
struct NoisyLeak {
    FrictionLaw law = FrictionLaw::constant_f(0.021);
    Profile p = leaking(law, 40.0, 0.0049, 1e-4, 4.8);
    std::mt19937_64 rng{3};
    std::normal_distribution<double> noise{0.0, 2e-6};
    Isolation i;
    NoisyLeak() {
        for (int k = 0; k < 840; ++k)
            i.det.add({p.q_in + noise(rng), p.q_out + noise(rng), p.h_in, p.h_out});
    }
    void add() { i.add(p.q_in + noise(rng), p.q_out + noise(rng), p.h_in, p.h_out); }
    /// The law's part of the interval for a relative level uncertainty `rel`: |dz/ds|·rel with
    /// dz/ds = −S_ah/S_aa = −ΔH/a at one steady state.
    [[nodiscard]] double law_part(double rel) const {
        const double k = 1.0 / (2 * 9.81 * D * A * A);
        return (p.h_in - p.h_out) / (k * 0.021 * (p.q_in * p.q_in - p.q_out * p.q_out)) * rel;
    }
};

TEST(SteadyStateIsolator, ConfidenceIntervalShrinksWithData) {
    NoisyLeak n;
    Isolation& i = n.i;
    i.iso.start(n.law, 0.0, 1e-4, 0.0);  // f̄ known to 0.01 %
    double ci_start = 0, ci_short = 0, ci_long = 0;
    for (int k = 0; k < 20000; ++k) {
        n.add();
        if (k == 200) ci_start = i.iso.ci95();
        if (k == 1999) ci_short = i.iso.ci95();
    }
    auto& iso = i.iso;
    ci_long = iso.ci95();
    // Before two batches (10 s each here) the interval is the whole pipe, never narrower.
    EXPECT_GE(ci_start, 85.0);
    EXPECT_LT(ci_short, ci_start);
    EXPECT_LT(ci_long, ci_short);
    EXPECT_LT(std::abs(iso.position() - 40.0), ci_long);
    // The law's part alone is |dz/ds|·σ_s with dz/ds = −S_ah/S_aa = −ΔH/a (one steady state):
    // about 0.2 m for 0.01 % here (docs/algorithm.md "Sensitivities": 0.1 % of friction moves z by
    // ≈ 2 m).
    const double law_part = n.law_part(1e-4);
    EXPECT_NEAR(law_part, 0.2, 0.05);
    EXPECT_GE(ci_long, 1.96 * law_part * 0.999);
    EXPECT_LE(ci_long, 1.96 * law_part * 1.1);
}

TEST(SteadyStateIsolator, TheOffsetsPartCountsAnErrorInEitherMeter) {
    // A leak's exact steady state, no noise, the offset known to σ_δ = 1e-5 m³/s (10 % of the
    // leak) and nothing else uncertain: the half-width is 1.96·√(((Z − z)³ + z³)/(3Z))·σ_δ/Q_L.
    const FrictionLaw law = swamee_jain_law();
    const double leak = 1e-4, sd = 1e-5;
    for (const double z : {10.0, 42.5, 75.0}) {
        const Profile p = leaking(law, z, 0.0049, leak, 4.8);
        // Where a meter's error e moves the position: read by the isolator as it is.
        auto position = [&](double e_in, double e_out) {
            Isolation i;
            i.warm(p, 840);
            i.iso.start(law, 0.0, 0.0, sd);
            for (int k = 0; k < 500; ++k)
                i.add(p.q_in + e_in, p.q_out - e_out, p.h_in, p.h_out);
            return std::pair{i.iso.position(), i.iso.ci95()};
        };
        const auto [z0, ci] = position(0.0, 0.0);
        ASSERT_NEAR(z0, z, 1e-6);
        const double rms = std::sqrt((std::pow(85.0 - z, 3) + std::pow(z, 3)) / (3.0 * 85.0));
        EXPECT_NEAR(ci, 1.96 * rms * sd / leak, 1e-6) << "z = " << z;
        // The same error all in the inlet meter, all in the outlet's, or shared: the RMS
        // displacement over a uniform share, from the isolator itself, is the formula's (to the
        // second order in e/Q_L, 10 % here).
        double sum = 0.0;
        const int shares = 21;
        for (int j = 0; j < shares; ++j) {
            const double alpha = j / (shares - 1.0);
            const double dz = position(alpha * sd, (1.0 - alpha) * sd).first - z;
            sum += dz * dz / shares;
        }
        EXPECT_NEAR(std::sqrt(sum), rms * sd / leak, 0.15 * rms * sd / leak) << "z = " << z;
        // At mid-pipe the even split is not moved by an error shared evenly, but one in either
        // meter alone moves it by about Z/2·e/Q_L: the interval is not 0 there.
        if (z == 42.5) {
            EXPECT_GT(ci, 4.0);
            EXPECT_NEAR(position(sd, 0.0).first - z, -42.5 * sd / leak, 0.6);
            EXPECT_NEAR(position(0.0, sd).first - z, 42.5 * sd / leak, 0.6);
        }
    }
}

TEST(SteadyStateIsolator, TheLevelsPartIsStudentsTForTheDegreesOfFreedomBehindIt) {
    // The same data as above; the level's variance now rests on 2 degrees of freedom (a few
    // batches of leak-free data), so its 95 % quantile is t(2) = 4.303, not 1.96.
    NoisyLeak n;
    Isolation& i = n.i;
    i.iso.start(n.law, 0.0, 1e-4, 0.0);
    i.iso.set_uncertainty_dof(2.0, std::numeric_limits<double>::infinity());
    for (int k = 0; k < 20000; ++k)
        n.add();
    const double law_part = n.law_part(1e-4);
    EXPECT_GE(i.iso.ci95(), 4.303 * law_part * 0.999);
    EXPECT_LE(i.iso.ci95(), 4.303 * law_part * 1.1);
    // Halfway between 2 and 3 degrees of freedom: halfway between t(2) and t(3) = 3.182.
    i.iso.set_uncertainty_dof(2.5, std::numeric_limits<double>::infinity());
    EXPECT_GE(i.iso.ci95(), 0.5 * (4.303 + 3.182) * law_part * 0.999);
    EXPECT_LE(i.iso.ci95(), 0.5 * (4.303 + 3.182) * law_part * 1.1);
    // A restart forgets them.
    i.iso.start(n.law, 0.0, 1e-4, 0.0);
    for (int k = 0; k < 20000; ++k)
        n.add();
    EXPECT_LE(i.iso.ci95(), 1.96 * law_part * 1.1);
}

/// A leak at 40 m whose pipe's friction level drifts by `beta` per second after the alarm
/// (the water warming), with head noise of 1 mm; the isolator's slope prior as given (none
/// when prior_var < 0). Returns the isolator after 20 000 samples (2 360 s).
core::SteadyStateIsolator drifting_isolation(double beta, double prior_beta, double prior_var,
                                             unsigned seed = 7, double prior_var_wide = 0.0) {
    FrictionLaw law = FrictionLaw::constant_f(0.021);
    Isolation i;
    const Profile p = leaking(law, 40.0, 0.0049, 1e-4, 4.8);
    const double drop = p.h_in - p.h_out;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> q_noise(0.0, 2e-6), h_noise(0.0, 1e-3);
    for (int k = 0; k < 840; ++k)
        i.det.add({p.q_in + q_noise(rng), p.q_out + q_noise(rng), p.h_in + h_noise(rng),
                   p.h_out + h_noise(rng)});
    i.iso.start(law, 0.0, 0.0, 0.0);
    if (prior_var >= 0.0) i.iso.set_slope_prior(0.0, prior_beta, prior_var, prior_var_wide);
    for (int k = 0; k < 20000; ++k) {
        const double level = 1.0 + beta * i.t_s;
        i.add(p.q_in + q_noise(rng), p.q_out + q_noise(rng), p.h_in + h_noise(rng),
              p.h_in - level * drop + h_noise(rng));
    }
    return i.iso;
}

TEST(SteadyStateIsolator, AFittedSlopeFollowsTheLevelsDriftAfterTheAlarm) {
    // The level rises by 1e-6/s (0.36 %/h, the friction of water warming by about 1.3 °C/h).
    // Held at its value at the alarm, the level is off by β·τ̄ = 1e-6 · 1 180 s on average over
    // the data, and z by that times ΔH/a ≈ 2 000 m (the law's part of
    // ConfidenceIntervalShrinksWithData: 0.2 m per 1e-4): about 2.4 m. Fitted jointly with z
    // (docs/algorithm.md "The level's slope after the alarm"), the slope is the data's.
    const double beta = 1e-6;
    const core::SteadyStateIsolator held = drifting_isolation(beta, 0.0, -1.0);
    EXPECT_NEAR(held.position() - 40.0, 2.4, 0.3);
    EXPECT_EQ(held.slope(), 0.0);
    // A weak prior (mean 0, standard deviation 10β): the data decide.
    const core::SteadyStateIsolator fitted = drifting_isolation(beta, 0.0, 1e-10);
    EXPECT_NEAR(fitted.position(), 40.0, 0.1);
    EXPECT_NEAR(fitted.slope(), beta, 0.05 * beta);
    EXPECT_LT(std::abs(fitted.position() - 40.0), fitted.ci95());
    // An exact prior (variance 0) is the slope in use, and the position is exact but for noise.
    const core::SteadyStateIsolator known = drifting_isolation(beta, beta, 0.0);
    EXPECT_EQ(known.slope(), beta);
    EXPECT_NEAR(known.position(), 40.0, 0.05);
    // A prior far from the truth and sure of itself holds its slope: the prior weighs by
    // σ²/V0 against the data.
    const core::SteadyStateIsolator wrong = drifting_isolation(beta, 0.0, 1e-20);
    EXPECT_NEAR(wrong.slope(), 0.0, 0.05 * beta);
    EXPECT_NEAR(wrong.position() - 40.0, 2.4, 0.3);
    // On a stable pipe the fitted slope is noise: within 4 of its standard deviations
    // (σ_z of 1 mm on 85 samples over a ≈ 1.5e-3 m, over 236 batches and 2 360 s: ~1e-7/s).
    const core::SteadyStateIsolator stable = drifting_isolation(0.0, 0.0, 1e-10);
    EXPECT_NEAR(stable.position(), 40.0, 0.1);
    EXPECT_LT(std::abs(stable.slope()), 0.1 * beta);
}

TEST(SteadyStateIsolator, TheIntervalReachesTheSlopesTheLeakFreeDataCannotExclude) {
    // (A5) The learnt slope's models are sure there is none (variance 1e-20), and the level
    // rises by 1e-6/s: held by that prior, z is 2.4 m off (as above) and its interval, of the
    // noise alone, misses the truth. The leak-free data could not exclude slopes of 1e-5/s
    // (variance 1e-10): the interval then reaches the position fitted with those, 40 m, and
    // that fit's own interval, while the position itself stays the sure prior's.
    const double beta = 1e-6;
    const core::SteadyStateIsolator sure = drifting_isolation(beta, 0.0, 1e-20);
    ASSERT_NEAR(sure.position() - 40.0, 2.4, 0.3);
    EXPECT_LT(sure.ci95(), sure.position() - 40.0);
    const core::SteadyStateIsolator wide = drifting_isolation(beta, 0.0, 1e-20, 7, 1e-10);
    const core::SteadyStateIsolator fitted = drifting_isolation(beta, 0.0, 1e-10);
    EXPECT_EQ(wide.position(), sure.position());
    EXPECT_EQ(wide.slope(), sure.slope());
    EXPECT_GE(wide.ci95(), std::abs(wide.position() - fitted.position()) + fitted.ci95() - 1e-9);
    EXPECT_LT(std::abs(wide.position() - 40.0), wide.ci95());
    // A wide variance no larger than the prior's changes nothing.
    const core::SteadyStateIsolator same = drifting_isolation(beta, 0.0, 1e-10, 7, 1e-11);
    EXPECT_EQ(same.ci95(), fitted.ci95());
}

TEST(SteadyStateIsolator, SlowNoiseWidensTheFittedInterval) {
    // Heads with a slow wander (AR(1), time constant 60 s, 3 mm: twice the leak's head
    // signal) besides white noise, and a weak slope prior: the batch residuals are correlated,
    // the fitted slope follows part of the wander, and the batches' variance alone covered the
    // truth in 16 of these 40 seeds. With the residuals' correlation (A4) it covers 34 (32 with
    // ρ's small-sample bias corrected as about a mean, not about the fit's two parameters);
    // with the true ρ of the batches (0.85) 36 or more: ρ estimated from 47 detrended
    // residuals is still low (docs/algorithm.md says so).
    FrictionLaw law = FrictionLaw::constant_f(0.021);
    const Profile p = leaking(law, 40.0, 0.0049, 1e-4, 4.8);
    const double phi = std::exp(-0.118 / 60.0);
    int covered = 0;
    for (unsigned seed = 1; seed <= 40; ++seed) {
        Isolation i;
        std::mt19937_64 rng(seed);
        std::normal_distribution<double> q_noise(0.0, 2e-6), h_noise(0.0, 1e-3), w(0.0, 1.0);
        double slow = 0.0;
        auto add = [&](bool warm) {
            slow = phi * slow + std::sqrt(1.0 - phi * phi) * 3e-3 * w(rng);
            const std::array<double, 4> m{p.q_in + q_noise(rng), p.q_out + q_noise(rng),
                                          p.h_in + h_noise(rng), p.h_out + slow + h_noise(rng)};
            if (warm)
                i.det.add(m);
            else
                i.add(m[0], m[1], m[2], m[3]);
        };
        for (int k = 0; k < 2000; ++k)
            add(true);
        i.iso.start(law, 0.0, 0.0, 0.0);
        i.iso.set_slope_prior(0.0, 0.0, 1e-10);
        for (int k = 0; k < 6000; ++k)
            add(false);
        if (std::abs(i.iso.position() - 40.0) <= i.iso.ci95()) ++covered;
    }
    EXPECT_GE(covered, 34);
}

TEST(LeakFreeLearner, TheOffsetsDriftingFilterIsFedAndCountsItsDegreesOfFreedom) {
    // Batches of 1 s (10 samples) of steady data with Qin − Qout = 1e-6 plus noise: once the
    // offset's filter has batches, δ's variance and time are its own, and its degrees of
    // freedom are those of the lag-2 changes behind R, 2·(batches − 2)/3.
    core::LearnerParams lp = slow_learner_params();
    lp.level_batch_s = 1.0;
    core::LeakFreeLearner l(lp);
    SteadyFeed f;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 1e-7);
    core::LearntState s;
    for (int k = 0; k < 1000; ++k) {  // 100 s through a 1 s delay line
        auto in = f.in(0.005 + 1e-6 + noise(rng), 0.005, 5.0, 2.0, 0.02, -1e-11);
        in.t_s = 0.1 * k;
        l.add(in, f.det);
    }
    s = l.state();
    EXPECT_GT(s.flow_offset_time_s, 90.0);  // the filter's last batch, near the end
    EXPECT_NEAR(s.flow_offset, 1e-6, 3e-8);
    // About 98 batches of 1 s: 2·96/3 = 64 degrees of freedom (the steadiness detector's
    // warm-up and the delay line take a few seconds).
    EXPECT_GT(s.offset_dof, 55.0);
    EXPECT_LT(s.offset_dof, 66.0);
    EXPECT_GE(s.level_dof, 1.0);
}

TEST(LeakFreeLearner, TheOffsetFollowsTheFlowAlongALineThroughTwoOperatingPoints) {
    // docs/algorithm.md, "The meters' offset and the flow": Qin − Qout = δ1 + b·(Q − Q1) with
    // b = 0.1, 50 s at Q1 then 50 s at Q2 = Q1 + 3e-4, noise on the difference only (Q has
    // none). At one flow b is its prior's, 0 ± b_max; through two, the line's.
    core::LearnerParams lp = slow_learner_params();
    lp.level_batch_s = 1.0;
    lp.offset_flow_slope_max = 0.2;
    core::LeakFreeLearner l(lp);
    SteadyFeed f;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 1e-7);
    const double q1 = 0.0046, q2 = 0.0049, b = 0.1, d1 = 1e-5;
    const auto feed = [&](double q, int k) {
        const double d = d1 + b * (q - q1) + noise(rng);
        auto in = f.in(q + d / 2, q - d / 2, 5.0, 2.0, 0.02, -1e-11);
        in.t_s = 0.1 * k;
        l.add(in, f.det);
    };
    int k = 0;
    for (; k < 500; ++k)
        feed(q1, k);
    core::LearntState s = l.state();
    EXPECT_NEAR(s.flow_offset, d1, 1e-8);
    EXPECT_DOUBLE_EQ(s.flow_offset_slope, 0.0);
    EXPECT_NEAR(s.flow_offset_slope_var, 0.2 * 0.2, 1e-12);
    // 3e-4 away: the mean's uncertainty and b_max·ΔQ = 6e-5 m³/s.
    EXPECT_NEAR(s.offset_std_at(q1 + 3e-4), std::hypot(s.flow_offset_std, 6e-5), 1e-12);
    for (; k < 1000; ++k)
        feed(q2, k);
    s = l.state();
    // b from the line. δ's drifting filter takes the change at the step for a drift, so R,
    // and with it var(b), is above the noise's alone: b's standard deviation is about 0.011,
    // and the prior (0 ± 0.2) pulls b by var(b)/b_max² ≈ 0.3 %.
    EXPECT_NEAR(s.flow_offset_slope, b, 0.001);
    EXPECT_LT(s.flow_offset_slope_var, 2e-4);
    EXPECT_GT(s.flow_offset_slope_var, 0.0);
    EXPECT_NEAR(s.offset_at(q1), d1, 1e-7);  // 0.3 % of the 3e-5 m³/s between them
    EXPECT_NEAR(s.offset_at(q2), d1 + b * (q2 - q1), 1e-7);
}

TEST(LeakFreeLearner, WithoutAPriorTheOffsetIsOneNumber) {
    core::LeakFreeLearner l(slow_learner_params());  // offset_flow_slope_max = 0
    SteadyFeed f;
    for (int k = 0; k < 1000; ++k) {
        const double q = k < 500 ? 0.0046 : 0.0049;
        const double d = 1e-5 + 0.1 * (q - 0.0046);
        l.add(f.in(q + d / 2, q - d / 2, 5.0, 2.0, 0.02, -1e-11), f.det);
    }
    const auto s = l.state();
    EXPECT_EQ(s.flow_offset_slope, 0.0);
    EXPECT_EQ(s.flow_offset_slope_var, 0.0);
    EXPECT_EQ(s.offset_at(0.01), s.flow_offset);
}

/// docs/algorithm.md, "The law's exponent": a pipe whose friction does not follow the flow
/// (f = 0.0214 at every flow, TSNet's model), learnt through the Swamee–Jain shape anchored at
/// the first operating point: 50 s at 4.6 L/s, then 50 s at 4.9 L/s, 0.1 mm of head noise.
core::LearntState constant_friction_learnt(double resolved_sigmas, bool second_point) {
    core::LearnerParams lp = slow_learner_params();
    lp.level_batch_s = 1.0;
    lp.law = FrictionLaw::Kind::swamee_jain;
    lp.diameter_m = D;
    lp.reynolds_per_flow = re_per_q;
    lp.shape_time_constant_s = 1.0;
    lp.k_s2_m5 = 1.0 / (2.0 * 9.81 * D * A * A);
    lp.length_m = 85.0;
    lp.exponent_resolved_sigmas = resolved_sigmas;
    lp.exponent_prior_std = 0.12;
    core::LeakFreeLearner l(lp);
    SteadyFeed f;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, 1e-4);
    for (int k = 0; k < 1000; ++k) {
        const double q = second_point && k >= 500 ? 0.0049 : 0.0046;
        const double drop = lp.k_s2_m5 * lp.length_m * 0.0214 * q * q;
        auto in = f.in(q, q, 5.0 + noise(rng), 5.0 - drop, 0.0214, -1e-11);
        in.t_s = 0.1 * k;
        l.add(in, f.det);
    }
    return l.state();
}

TEST(LeakFreeLearner, TheLawsExponentIsLearntAcrossOperatingPoints) {
    // The anchored shape's own exponent between the two flows, by hand: Swamee–Jain through
    // (4.6 L/s, 0.0214) falls by this much per unit of ln Re.
    const auto shape =
        FrictionLaw::anchored(FrictionLaw::Kind::swamee_jain, 0.0214, 0.0046, D, re_per_q, 0);
    const double n_shape = -std::log(shape(0.0049) / shape(0.0046)) / std::log(0.0049 / 0.0046);
    ASSERT_GT(n_shape, 0.05);
    const core::LearntState s = constant_friction_learnt(10.0, true);
    // The data say n = 0: the shift is −n_shape, to the noise (batches of 1 s of 0.1 mm on a
    // drop of 1.9 m: about 2e-5 of the level each, over one step of 0.065 in ln Re).
    EXPECT_NEAR(s.exponent_shift, -n_shape, 0.005);
    EXPECT_GT(s.exponent_learnt_std, 0.0);
    EXPECT_LT(s.exponent_learnt_std, 0.005);
    // So the law is the pipe's at both flows, where the shape alone is off by n_shape·0.065.
    EXPECT_NEAR(s.law(0.0049) / 0.0214, 1.0, 2e-4);
    EXPECT_NEAR(s.law(0.0046) / 0.0214, 1.0, 5e-4);
    const core::LearntState kept = constant_friction_learnt(0.0, true);
    EXPECT_EQ(kept.exponent_shift, 0.0);
    EXPECT_GT(std::abs(kept.law(0.0046) / kept.law(0.0049) - 1.0), 0.5 * n_shape * 0.065);
    // At one flow the data say nothing of the exponent: the shape's is kept.
    EXPECT_EQ(constant_friction_learnt(10.0, false).exponent_shift, 0.0);
}

TEST(LeakFreeLearner, TheExponentsUncertaintyIsTheDatasWhereTheyTellItElseThePriors) {
    // docs/algorithm.md, "The exponent's uncertainty". Used, the data's exponent has its own
    // standard error (shrunk by 1 − var/Δn², here 1 − 1e-3: the same to 1e-3 of it).
    const core::LearntState used = constant_friction_learnt(10.0, true);
    ASSERT_NE(used.exponent_shift, 0.0);
    EXPECT_NEAR(used.exponent_std, used.exponent_learnt_std, 1e-3 * used.exponent_learnt_std);
    // Turned about the last batch's Reynolds number: 4.9 L/s.
    EXPECT_NEAR(used.exponent_pivot_re, re_per_q * 0.0049, 1e-9 * re_per_q * 0.0049);
    // Kept (k = 10⁶: learnt, never used), the shape is off by what the data showed: the root
    // mean square of their Δn (−n_shape) and its standard error, below the prior's 0.12.
    const auto shape =
        FrictionLaw::anchored(FrictionLaw::Kind::swamee_jain, 0.0214, 0.0046, D, re_per_q, 0);
    const double n_shape = -std::log(shape(0.0049) / shape(0.0046)) / std::log(0.0049 / 0.0046);
    const core::LearntState kept = constant_friction_learnt(1e6, true);
    ASSERT_EQ(kept.exponent_shift, 0.0);
    EXPECT_NEAR(kept.exponent_std, std::hypot(kept.exponent_learnt, kept.exponent_learnt_std),
                1e-12);
    EXPECT_NEAR(kept.exponent_std, n_shape, 0.005);
    // At one flow the data say nothing of it: the prior's.
    const core::LearntState one = constant_friction_learnt(10.0, false);
    EXPECT_TRUE(std::isnan(one.exponent_learnt));
    EXPECT_EQ(one.exponent_std, 0.12);
    EXPECT_NEAR(one.exponent_pivot_re, re_per_q * 0.0046, 1e-9 * re_per_q * 0.0046);
}

/// docs/algorithm.md, "A step in the balance": 60 s of a steady balance with white noise on
/// the difference, then a step of `step` m³/s for `after_s`; the learner then.
core::LeakFreeLearner balance_stepped(double guard_sigmas, double step, double after_s) {
    core::LearnerParams lp = slow_learner_params();
    lp.guard_sigmas = guard_sigmas;
    lp.guard_window_s = 1.0;
    lp.guard_hold_s = 30.0;
    core::LeakFreeLearner l(lp);
    SteadyFeed f;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, 1e-7);
    const double q = 0.0046, d0 = 1e-5;
    const int n = static_cast<int>(std::lround((60.0 + after_s) / 0.1));
    for (int k = 0; k < n; ++k) {
        const double d = d0 + (k >= 600 ? step : 0.0) + noise(rng);
        auto in = f.in(q + d / 2, q - d / 2, 5.0, 2.0, 0.02, -1e-11);
        in.t_s = 0.1 * k;
        l.add(in, f.det);
    }
    return l;
}

core::LearntState after_a_balance_step(double guard_sigmas, double step, double after_s) {
    return balance_stepped(guard_sigmas, step, after_s).state();
}

TEST(LeakFreeLearner, TheBalanceIsMeasuredInItsSpreadsWithALossPositive) {
    // docs/algorithm.md, "The balance confirms the alarm". The 1 s window's spread is 2.2e-8
    // m³/s (ABalanceStepIsHeldFromTheStatisticsUntilItsHoldEnds): 3 s after a step of ±1e-6
    // (Qin − Qout up: a loss) the window is 43 of them off, its sign the step's; the spread
    // learnt from the minute before is a little wider (36 and 38 of it here).
    EXPECT_GT(balance_stepped(3.5, 1e-6, 3.0).balance_sigmas(), 30.0);
    EXPECT_LT(balance_stepped(3.5, -1e-6, 3.0).balance_sigmas(), -30.0);
    // Without a step, within the noise.
    EXPECT_LT(std::abs(balance_stepped(3.5, 0.0, 3.0).balance_sigmas()), 4.0);
    // Without the guard, or before it has twenty windows of spread, nothing.
    EXPECT_TRUE(std::isnan(balance_stepped(0.0, 1e-6, 3.0).balance_sigmas()));
    EXPECT_TRUE(std::isnan(balance_stepped(3.5, 0.0, -55.0).balance_sigmas()));
}

TEST(LeakFreeLearner, ABalanceStepIsHeldFromTheStatisticsUntilItsHoldEnds) {
    // The 1 s window's leak-free spread is σ·√(α/(2 − α)) = 2.2e-8 m³/s (α = 1 − e^−0.1, σ =
    // 1e-7): a step of 1e-6 is 45 of them. The steadiness detector calls the step a transient
    // for its 10 s hold-off; without the guard the 14 s of it after that, in about 70 s of
    // steady data, move δ by 2e-7; held, δ stays within the noise's 1e-7/√590.
    const core::LearntState off = after_a_balance_step(0.0, 1e-6, 25.0);
    EXPECT_FALSE(off.guarded);
    EXPECT_GT(off.flow_offset, 1e-5 + 1e-7);
    const core::LearntState held = after_a_balance_step(3.5, 1e-6, 25.0);
    EXPECT_TRUE(held.guarded);
    EXPECT_NEAR(held.flow_offset, 1e-5, 1e-8);
    // After guard_hold_s (30 s) the step is the meters': learnt from there on.
    const core::LearntState later = after_a_balance_step(3.5, 1e-6, 60.0);
    EXPECT_FALSE(later.guarded);
    EXPECT_GT(later.flow_offset, 1e-5 + 1e-7);
    // A step within the noise (1.5 spreads) is learnt as ever.
    const core::LearntState small = after_a_balance_step(3.5, 3.3e-8, 25.0);
    EXPECT_FALSE(small.guarded);
    EXPECT_NEAR(small.flow_offset, after_a_balance_step(0.0, 3.3e-8, 25.0).flow_offset, 1e-15);
}

/// 60 s of a steady balance (noise 1e-7 m³/s) with Φ = −1e-11, then 10 s of it moved by
/// `shift` (within the guard) with Φ = −1e-9, then 10 s as before: Φ's learnt spread.
double phi_std_after_an_excursion(bool confirms, double shift) {
    core::LearnerParams lp = slow_learner_params();
    lp.guard_sigmas = 3.5;
    lp.guard_window_s = 1.0;
    lp.balance_confirms_alarm = confirms;
    core::LeakFreeLearner l(lp);
    SteadyFeed f;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, 1e-7);
    const double q = 0.0046, d0 = 1e-5;
    for (int k = 0; k < 800; ++k) {
        const bool excursion = k >= 600 && k < 700;
        const double d = d0 + (excursion ? shift : 0.0) + noise(rng);
        auto in = f.in(q + d / 2, q - d / 2, 5.0, 2.0, 0.02, excursion ? -1e-9 : -1e-11);
        in.t_s = 0.1 * k;
        l.add(in, f.det);
    }
    EXPECT_FALSE(l.state().guarded);
    return l.state().phi_std;
}

TEST(LeakFreeLearner, WithTheBalanceConfirmingAPhiItContradictsIsNotLearnt) {
    // docs/algorithm.md, "The balance confirms the alarm". The balance 2 window spreads
    // (4.4e-8 m³/s) below its mean: that Φ could raise no alarm, and is not learnt; without
    // the check it is. 2 spreads above, it is learnt either way.
    const double below = phi_std_after_an_excursion(true, -4.4e-8);
    EXPECT_LT(below, 1e-11);
    EXPECT_GT(phi_std_after_an_excursion(false, -4.4e-8), 1e-10);
    EXPECT_GT(phi_std_after_an_excursion(true, 4.4e-8), 1e-10);
}

TEST(LeakFreeLearner, AHeldTransientsPhiIsNotLearntEither) {
    // The step is a transient for the steadiness detector's 10 s hold-off (a leak's opening is
    // one): held, its Φ is not learnt, from the crossing to the end of the hold; without the
    // guard Φ is learnt through it, 9 s more between 3 s and 12 s after the step.
    const double unguarded = after_a_balance_step(0.0, 1e-6, 12.0).phi_seconds -
                             after_a_balance_step(0.0, 1e-6, 3.0).phi_seconds;
    EXPECT_NEAR(unguarded, 9.0, 0.05);
    const core::LearntState early = after_a_balance_step(3.5, 1e-6, 3.0);
    const core::LearntState late = after_a_balance_step(3.5, 1e-6, 12.0);
    EXPECT_TRUE(early.guarded);
    EXPECT_TRUE(late.guarded);
    EXPECT_EQ(late.phi_seconds, early.phi_seconds);
    EXPECT_GT(late.phi_seconds, 50.0);  // the minute before the step is in
}

/// The prototype's engine learning from a short start: a 10 s delay line, 2 s steadiness blocks
/// (decided within it), 30 s of data before the offset and the threshold are learnt.
core::EngineConfig quick_learning_engine(double time_constant_s) {
    auto cfg = test::prototype_engine(2);
    cfg.startup_s = 10.0;
    cfg.learning = true;
    cfg.learning_time_constant_s = time_constant_s;
    cfg.learning_delay_s = 10.0;
    cfg.steadiness_block_s = 2.0;
    cfg.learning_min_s = 30.0;
    cfg.adaptive_threshold = true;
    cfg.threshold_min_s = 30.0;
    return cfg;
}

TEST(EngineLearning, AMeterOffsetIsLearntAndRaisesNoAlarm) {
    auto cfg = quick_learning_engine(30.0);
    cfg.threshold_floor_leak_fraction = 1e-4;  // −Φ ≥ 2.75·(Q·1e-4/2)²·4 ≈ 7e-13 or more
    core::Engine engine(cfg);
    const double q = test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    const double offset = 4.6e-6;  // 0.1 % of the flow: −Φ ≈ 2.75·δ² = 5.8e-11 without learning
    core::Estimate e;
    for (int k = 0; k < 5000; ++k) {
        const double w = 1e-9 * std::sin(0.3 * k);
        e = engine.step(
            test::steady_sample(k * cfg.sample_period_s, q + offset + w, q + w, 5.0, 2.0));
        ASSERT_EQ(e.events & core::event::alarm, 0u) << "at sample " << k;
    }
    EXPECT_NEAR(e.flow_offset_m3s, offset, 1e-9);
    EXPECT_NEAR(e.leak_flow_balance_m3s, 0.0, 1e-9);
}

// Meters whose difference moves with the flow (the real bench's: 12.6 % of a change of the
// flow) at an operating-point change: the difference moves by about 1 % of the flow, as a 1 %
// leak would. With b learnt (and its prior's uncertainty at a flow not yet seen widening the
// threshold until then) no alarm; with δ one number, an alarm.
core::Estimate through_a_step_with_bench_meters(double slope_max) {
    auto cfg = quick_learning_engine(600.0);
    cfg.learning_offset_flow_slope_max = slope_max;
    core::Engine engine(cfg);
    const double q1 = test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    core::Estimate e;
    for (int k = 0; k < 6000; ++k) {
        const bool after = k >= 2000;  // 236 s: the learnt threshold is in use
        const double h_in = after ? 5.5 : 5.0;
        const double q = test::dw_flow(cfg.pipe, 0.019, h_in, 2.0);
        const double d = 0.01 * q1 + 0.126 * (q - q1);
        const double w = 1e-3 * q1 * std::sin(0.7 * k);
        e = engine.step(
            test::steady_sample(k * cfg.sample_period_s, q + d / 2 + w, q - d / 2 - w, h_in, 2.0));
        if (e.events & core::event::alarm) return e;
    }
    return e;
}

TEST(EngineLearning, MetersWhoseDifferenceMovesWithTheFlowRaiseNoAlarmAtAnOperatingPointChange) {
    const core::Estimate learnt = through_a_step_with_bench_meters(0.2);
    EXPECT_EQ(learnt.state, core::EngineState::monitoring) << "alarm at " << learnt.t_s << " s";
    const core::Estimate one_number = through_a_step_with_bench_meters(0.0);
    EXPECT_EQ(one_number.state, core::EngineState::leak);
    EXPECT_GT(one_number.t_s, 236.0);  // at the change, not before
}

// docs/algorithm.md, "The alarm threshold": Φ is learnt only once what (16)'s memory holds of the
// residuals from before the offset was taken off, λ^n·|Φ₀|, is below the floor's Φ. With meters
// 5 % apart, Φ₀ is (5/0.39)² ≈ 164 floors: after the former three time constants its tail was
// still 8 floors, and Φ's learnt spread (so the threshold, mean − 20·spread) came from that tail.
TEST(EngineLearning, PhiIsLearntOnlyOnceTheLargeOffsetsTailHasFaded) {
    const auto cfg = quick_learning_engine(600.0);
    core::Engine engine(cfg);
    const double q = test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    const double offset = 0.05 * q;
    const double half = 0.5 * cfg.threshold_floor_leak_fraction * q;  // −(m+1)·(ρ_f·Q/2)²
    const double floor = static_cast<double>(cfg.correlation_shifts + 1) * half * half;
    core::Estimate e;
    for (int k = 0; k < 6000; ++k) {
        const double w = 2e-3 * q * std::sin(0.7 * k);  // fast noise: Φ's own spread is small
        e = engine.step(
            test::steady_sample(k * cfg.sample_period_s, q + offset + w, q - w, 5.0, 2.0));
        ASSERT_EQ(e.events & core::event::alarm, 0u) << "at sample " << k;
    }
    // 2.1 floors; with three time constants it was 15.6.
    EXPECT_LE(e.threshold, -floor * (1.0 - 1e-9));
    EXPECT_GT(e.threshold, -4.0 * floor);
}

}  // namespace
