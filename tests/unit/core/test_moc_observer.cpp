#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/moc_observer.hpp"

using leakd::core::derive_pipe;
using leakd::core::FrictionLaw;
using leakd::core::MocObserver;

namespace {

class SteadyConvergence : public testing::TestWithParam<int> {};

TEST_P(SteadyConvergence, ConvergesToDarcyWeisbachFlow) {
    const int n = GetParam();
    const auto pipe = leakd::test::prototype_pipe();
    const auto d = derive_pipe(pipe, n, 85.0 / (n * 360.3543));
    MocObserver obs(d);
    const double f = 0.0214;
    const double h_in = 5.2, h_out = 2.1;
    const double expected = leakd::test::dw_flow(pipe, f, h_in, h_out);
    // Start far from it: the steady state of a 20 % different friction and other heads.
    obs.initialise_steady(4.0, 2.5, FrictionLaw::constant_f(0.8 * f));
    // Friction damps the pipe's oscillation; a few hundred wave periods is ample.
    const int steps = 4000 * n;
    for (int k = 0; k < steps; ++k)
        obs.step(h_in, h_out, f);
    EXPECT_NEAR(obs.q_in() / expected, 1.0, 1e-9) << "N = " << n;
    EXPECT_NEAR(obs.q_out() / expected, 1.0, 1e-9) << "N = " << n;
    for (double q : obs.flows())
        EXPECT_NEAR(q / expected, 1.0, 1e-9);
    // Heads linear between the ends in steady state.
    for (int i = 0; i <= n; ++i) {
        const double x = static_cast<double>(i) / n;
        EXPECT_NEAR(obs.heads()[i], h_in + (h_out - h_in) * x, 1e-8);
    }
}

INSTANTIATE_TEST_SUITE_P(Reaches, SteadyConvergence, testing::Values(2, 3, 10, 100));

TEST(MocObserver, SteadyInitialStateIsAFixedPoint) {
    // docs/algorithm.md "Discretisation": the discrete scheme is exactly Darcy–Weisbach on every
    // reach: no steady-state error.
    for (int n : {2, 3, 10, 100}) {
        const auto pipe = leakd::test::prototype_pipe();
        MocObserver obs(derive_pipe(pipe, n, 85.0 / (n * 360.3543)));
        obs.initialise_steady(5.0, 1.9, FrictionLaw::constant_f(0.021));
        const double q0 = obs.q_in();
        EXPECT_NEAR(q0, leakd::test::dw_flow(pipe, 0.021, 5.0, 1.9), 1e-15);
        for (int k = 0; k < 50; ++k)
            obs.step(5.0, 1.9, 0.021);
        for (double q : obs.flows())
            EXPECT_NEAR(q, q0, 1e-16);
    }
}

TEST(MocObserver, InterleavedSubGridsCarryNoRipple) {
    // docs/algorithm.md "Discretisation": with both sub-grids initialised alike the estimate has no
    // period-2Δt ripple.
    const auto pipe = leakd::test::prototype_pipe();
    MocObserver obs(derive_pipe(pipe, 2, 0.11794));
    obs.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    std::vector<double> q;
    for (int k = 0; k < 20; ++k) {
        obs.step(5.0, 2.0, 0.021);
        q.push_back(obs.q_in());
    }
    for (std::size_t k = 2; k < q.size(); ++k)
        EXPECT_NEAR(q[k], q[k - 1], 1e-16);
}

TEST(MocObserver, ScalarAndConstantLawStepsAgree) {
    const auto pipe = leakd::test::prototype_pipe();
    const auto d = derive_pipe(pipe, 10, 85.0 / (10 * 360.3543));
    MocObserver a(d), b(d);
    a.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.02));
    b.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.02));
    for (int k = 0; k < 100; ++k) {
        const double hin = 5.0 + 0.3 * std::sin(0.1 * k);
        a.step(hin, 2.0, 0.021);
        b.step(hin, 2.0, FrictionLaw::constant_f(0.021));
    }
    for (int i = 0; i <= 10; ++i)
        EXPECT_DOUBLE_EQ(a.flows()[i], b.flows()[i]);
}

TEST(MocObserver, FlowDependentLawSteadyStateMatchesItsFixedPoint) {
    const auto pipe = leakd::test::prototype_pipe();
    const auto d = derive_pipe(pipe, 10, 85.0 / (10 * 360.3543));
    FrictionLaw law;
    law.kind = FrictionLaw::Kind::swamee_jain;
    law.roughness_m = 4.5e-5;
    law.diameter_m = pipe.diameter_m;
    law.reynolds_per_flow = pipe.diameter_m / (d.area_m2 * pipe.kinematic_viscosity_m2s);
    MocObserver obs(d);
    const double q = obs.steady_flow(5.0, 2.0, law);
    // The steady flow satisfies Darcy–Weisbach with the friction at that flow.
    EXPECT_NEAR(leakd::test::dw_drop(pipe, law(q), 85.0, q), 3.0, 1e-12);
    obs.initialise_steady(5.0, 2.0, law);
    for (int k = 0; k < 100; ++k)
        obs.step(5.0, 2.0, law);
    for (double x : obs.flows())
        EXPECT_NEAR(x / q, 1.0, 1e-12);
}

TEST(MocObserver, RegressorsGiveTheBoundaryFlowsOfTheNextStep) {
    // (21)–(22): Q0(k) = α_in − f·β_in and QN(k) = α_out − f·β_out.
    const auto pipe = leakd::test::prototype_pipe();
    MocObserver obs(derive_pipe(pipe, 3, 85.0 / (3 * 360.3543)));
    obs.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.02));
    for (int k = 0; k < 7; ++k)
        obs.step(5.0 + 0.1 * k, 2.0 - 0.05 * k, 0.02);
    const auto r = obs.regressors(5.9, 1.5);
    obs.step(5.9, 1.5, 0.023);
    EXPECT_NEAR(obs.q_in(), r.alpha_in - 0.023 * r.beta_in, 1e-16);
    EXPECT_NEAR(obs.q_out(), r.alpha_out - 0.023 * r.beta_out, 1e-16);
}

}  // namespace

namespace {

// Sub-steps (docs/algorithm.md, "The grid"): a sample period of M model steps, the end heads
// interpolated linearly between samples, against the same grid fed every model step.
class MocObserverSubSteps : public testing::TestWithParam<int> {};

TEST_P(MocObserverSubSteps, FollowTheGridFedEveryStep) {
    const int n = GetParam();
    const auto pipe = leakd::test::prototype_pipe();
    const double dt = 85.0 / (n * 360.35341);
    const auto fine = derive_pipe(pipe, n, dt);
    const auto coarse = derive_pipe(pipe, n, 4 * dt);
    ASSERT_EQ(fine.substeps, 1);
    ASSERT_EQ(coarse.substeps, 4);
    MocObserver a(fine), b(coarse);
    a.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    b.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    // A pump's slow swing: 0.3 m at 20 s period, much slower than 4·dt = 0.47 s.
    const auto h_in = [](double t) {
        return 5.0 + 0.3 * std::sin(2.0 * std::numbers::pi * t / 20.0);
    };
    double worst = 0.0, swing = 0.0;
    const double q0 = a.q_in();
    for (int k = 1; k <= 4 * 500; ++k) {
        a.step(h_in(k * dt), 2.0, 0.021);
        if (k % 4 == 0) {
            b.prepare(h_in(k * dt), 2.0, 0.021);
            b.step(h_in(k * dt), 2.0, 0.021);
            worst = std::max(worst, std::abs(a.q_in() - b.q_in()));
            swing = std::max(swing, std::abs(a.q_in() - q0));
        }
    }
    ASSERT_GT(swing, 1e-4);
    // Linear interpolation of a sinusoid over 4 steps: (ωT)²/8 ≈ 0.3 % of the swing.
    EXPECT_LT(worst, 0.01 * swing) << worst << " of " << swing;
}

INSTANTIATE_TEST_SUITE_P(Reaches, MocObserverSubSteps, testing::Values(2, 4, 10));

TEST(MocObserverSubStepsSteady, SteadyHeadsStayAFixedPointAndOneStepPrepareIsNothing) {
    const auto pipe = leakd::test::prototype_pipe();
    const double dt = 85.0 / (2 * 360.35341);
    MocObserver b(derive_pipe(pipe, 2, 3 * dt));
    ASSERT_EQ(b.substeps(), 3);
    b.initialise_steady(5.0, 1.9, FrictionLaw::constant_f(0.021));
    const double q0 = b.q_in();
    for (int k = 0; k < 50; ++k) {
        b.prepare(5.0, 1.9, 0.021);
        b.step(5.0, 1.9, 0.021);
    }
    for (double q : b.flows())
        EXPECT_NEAR(q, q0, 1e-16);
    MocObserver a(derive_pipe(pipe, 2, dt));
    a.initialise_steady(5.0, 1.9, FrictionLaw::constant_f(0.021));
    const std::vector<double> before(a.flows().begin(), a.flows().end());
    a.prepare(6.0, 1.0, 0.021);  // M = 1: the state does not move
    for (std::size_t i = 0; i < before.size(); ++i)
        EXPECT_EQ(a.flows()[i], before[i]);
}

}  // namespace

namespace {

// The sample's regressors with sub-steps (MocObserver::prepare_sample): the state at the
// estimated friction, interpolated between the two runs, is the state stepped with it directly,
// to second order in the change of f (the losses are quadratic in the flows that f moves): a
// 3 % change leaves 5e-7 of the flow.
TEST(MocObserverSubStepsSample, TheInterpolatedStateIsTheSteppedOne) {
    const auto pipe = leakd::test::prototype_pipe();
    const double dt = 85.0 / (10 * 360.35341);
    const auto d = derive_pipe(pipe, 10, 5 * dt);
    ASSERT_EQ(d.substeps, 5);
    MocObserver a(d), b(d);
    a.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    b.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    const leakd::core::FrictionRegressors r = a.prepare_sample(5.3, 1.9, 0.021);
    a.finish_sample(5.3, 1.9, 0.0216);
    b.prepare(5.3, 1.9, 0.0216);
    b.step(5.3, 1.9, 0.0216);
    for (std::size_t i = 0; i < a.flows().size(); ++i) {
        EXPECT_NEAR(a.flows()[i], b.flows()[i], 1e-6 * std::abs(b.flows()[i]));
        EXPECT_NEAR(a.heads()[i], b.heads()[i], 1e-6);
    }
    // And the regressors give its boundary flows: Q = α − f·β.
    EXPECT_NEAR(r.alpha_in - 0.0216 * r.beta_in, b.q_in(), 1e-6 * std::abs(b.q_in()));
    EXPECT_NEAR(r.alpha_out - 0.0216 * r.beta_out, b.q_out(), 1e-6 * std::abs(b.q_out()));
    EXPECT_GT(r.beta_in, 0.0);
    EXPECT_GT(r.beta_out, 0.0);
}

TEST(MocObserverSubStepsSample, OneStepPerSampleIsTheRegressorsAndTheStep) {
    const auto pipe = leakd::test::prototype_pipe();
    const auto d = derive_pipe(pipe, 2, 85.0 / (2 * 360.35341));
    MocObserver a(d), b(d);
    a.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    b.initialise_steady(5.0, 2.0, FrictionLaw::constant_f(0.021));
    const auto ra = a.prepare_sample(5.3, 1.9, 0.021);
    const auto rb = b.regressors(5.3, 1.9);
    EXPECT_EQ(ra.alpha_in, rb.alpha_in);
    EXPECT_EQ(ra.beta_out, rb.beta_out);
    a.finish_sample(5.3, 1.9, 0.0216);
    b.step(5.3, 1.9, 0.0216);
    for (std::size_t i = 0; i < a.flows().size(); ++i)
        EXPECT_EQ(a.flows()[i], b.flows()[i]);
}

}  // namespace
