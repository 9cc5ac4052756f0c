// Textbook water hammer (Joukowsky, Michaud) and the steady state with a leak against its
// algebraic solution: the plant's method of characteristics and its boundaries.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

struct Hammer {
    double initial_head = 0.0;
    double first_step_rise = 0.0;  ///< at the valve, the first step after the closure starts
    double max_rise = 0.0;         ///< over [t_c, t_c + window)
    double v0 = 0.0;
};

/// Closes the outlet valve at t = 1 s over `duration` s and watches the head at the valve.
Hammer run_closure(PlantConfig c, ClosureSpec::Law law, double duration, double window) {
    c.downstream.closure = {law, 1.0, duration, 1.0};
    Plant p(c, Scenario{});
    Hammer h;
    h.v0 = c.downstream.flow_m3s / test::area(c);
    p.advance(1.0 - 0.5 * p.step_s());
    h.initial_head = p.truth().h_out_m;
    p.advance(p.step_s());  // the first step at t >= 1 s
    h.first_step_rise = p.truth().h_out_m - h.initial_head;
    h.max_rise = h.first_step_rise;
    while (p.time_s() < 1.0 + window) {
        p.advance(p.step_s());
        h.max_rise = std::max(h.max_rise, p.truth().h_out_m - h.initial_head);
    }
    return h;
}

TEST(Hydraulics, JoukowskyInstantClosureFrictionless) {
    PlantConfig c = test::tsnet_config();
    c.friction.f = 0.0;
    const double two_l_over_a = 2.0 * c.pipe.length_m / *c.pipe.wave_speed_ms;
    const Hammer h = run_closure(c, ClosureSpec::Law::linear_flow, 0.0, 0.99 * two_l_over_a);
    const double joukowsky = *c.pipe.wave_speed_ms * h.v0 / c.pipe.gravity_ms2;
    EXPECT_NEAR(h.first_step_rise, joukowsky, 0.01 * joukowsky);
    EXPECT_NEAR(h.max_rise, joukowsky, 0.01 * joukowsky);
}

TEST(Hydraulics, JoukowskyInstantClosureWithFriction) {
    // With friction the head keeps rising after the front (line packing), so only the jump at
    // the closure itself is Joukowsky's.
    const PlantConfig c = test::tsnet_config();
    const Hammer h = run_closure(c, ClosureSpec::Law::linear_flow, 0.0, 0.01);
    const double joukowsky = *c.pipe.wave_speed_ms * h.v0 / c.pipe.gravity_ms2;
    EXPECT_NEAR(h.first_step_rise, joukowsky, 0.01 * joukowsky);
}

TEST(Hydraulics, JoukowskyInstantOrificeClosure) {
    const PlantConfig c = test::tsnet_config();
    const Hammer h = run_closure(c, ClosureSpec::Law::orifice, 0.0, 0.01);
    const double joukowsky = *c.pipe.wave_speed_ms * h.v0 / c.pipe.gravity_ms2;
    EXPECT_NEAR(h.first_step_rise, joukowsky, 0.01 * joukowsky);
}

/// Michaud's rise 2·L·V0/(g·t_c) of a closure slower than 2L/a is frictionless: with
/// friction the head also recovers the steady loss along the pipe (line packing), a few metres
/// here, so slow closures are tested without friction and the TSNet case (t_c = 1 s, where it
/// is 5 % of the rise) with it.
double michaud_error(double tc, double f) {
    PlantConfig c = test::tsnet_config();
    c.friction.f = f;
    const double two_l_over_a = 2.0 * c.pipe.length_m / *c.pipe.wave_speed_ms;
    EXPECT_GT(tc, two_l_over_a);
    const Hammer h = run_closure(c, ClosureSpec::Law::linear_flow, tc, tc + two_l_over_a);
    const double michaud = 2.0 * c.pipe.length_m * h.v0 / (c.pipe.gravity_ms2 * tc);
    return (h.max_rise - michaud) / michaud;
}

class Michaud : public testing::TestWithParam<double> {};

TEST_P(Michaud, SlowClosureRiseWithoutFriction) {
    EXPECT_NEAR(michaud_error(GetParam(), 0.0), 0.0, 0.10);
}

INSTANTIATE_TEST_SUITE_P(ClosureTimes, Michaud, testing::Values(1.0, 2.0, 4.0, 8.0));

TEST(Hydraulics, MichaudWithTheTsNetFriction) {
    EXPECT_NEAR(michaud_error(1.0, 0.021), 0.0, 0.10);
}

// --- steady state with a leak ------------------------------------------------------------

/// Swamee–Jain written out again, independently of the plant's table.
double swamee_jain(double q, const PlantConfig& c) {
    const double re =
        std::abs(q) * c.pipe.diameter_m / (test::area(c) * c.pipe.kinematic_viscosity_m2s);
    const double x =
        std::log10(c.friction.roughness_m / (3.7 * c.pipe.diameter_m) + 5.74 / std::pow(re, 0.9));
    return 0.25 / (x * x);
}

/// Darcy–Weisbach head loss over a length.
double loss(double q, double length, const PlantConfig& c) {
    const double v = q / test::area(c);
    return swamee_jain(q, c) * length / c.pipe.diameter_m * v * v / (2.0 * c.pipe.gravity_ms2);
}

struct Algebraic {
    double q1, q2, h_in, h_leak, h_out;
};

/// Pump → pipe to z_L → leak C·√H → pipe to Z → outlet loss into the tank, solved by nested
/// bisection: for an inlet flow q1 the heads follow down the pipe, and q1 is right when the
/// outlet head matches the outlet law.
Algebraic solve(const PlantConfig& c, double speed, double z_leak, double coeff) {
    const PumpSpec& pu = c.upstream.pump;
    const DownstreamSpec& d = c.downstream;
    auto walk = [&](double q1) {
        Algebraic a{};
        a.q1 = q1;
        a.h_in = pu.suction_head_m + speed * speed * pu.shutoff_head_m +
                 speed * pu.linear_coeff * q1 - pu.quadratic_coeff * q1 * q1;
        a.h_leak = a.h_in - loss(q1, z_leak, c);
        a.q2 = q1 - coeff * std::sqrt(std::max(a.h_leak, 0.0));
        a.h_out = a.h_leak - loss(a.q2, c.pipe.length_m - z_leak, c);
        return a;
    };
    double lo = 1e-4;
    double hi = 0.02;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        const Algebraic a = walk(mid);
        const double mismatch = a.h_out - (d.tank_head_m + d.loss_coeff * a.q2 * a.q2);
        (mismatch > 0.0 ? lo : hi) = mid;
    }
    return walk(0.5 * (lo + hi));
}

class LeakSteadyState : public testing::TestWithParam<double> {};

TEST_P(LeakSteadyState, MatchesTheAlgebraicSolution) {
    const PlantConfig c = test::prototype_config();
    Scenario s;
    s.pump = {{0.0, 0.86}};
    LeakEvent e;
    e.t_s = 1.0;
    e.position_m = GetParam();
    e.emitter_coeff = 1.0e-4;  // about 4 % of the flow: a clear split of the two parts
    e.opening_s = 5.0;
    s.leaks.push_back(e);
    Plant p(c, s);
    p.advance(300.0);  // the pump and the outlet damp the transient within a minute

    const auto& t = p.truth();
    const Algebraic a = solve(c, 0.86, t.leaks[0].position_m, 1.0e-4);
    const double h_leak = p.heads()[t.leaks[0].node];
    EXPECT_NEAR(t.q_in_m3s, a.q1, 1e-6 * a.q1);
    EXPECT_NEAR(t.q_out_m3s, a.q2, 1e-6 * a.q2);
    EXPECT_NEAR(t.h_in_m, a.h_in, 1e-6 * a.h_in);
    EXPECT_NEAR(h_leak, a.h_leak, 1e-6 * a.h_leak);
    EXPECT_NEAR(t.h_out_m, a.h_out, 1e-6 * a.h_out);
    EXPECT_NEAR(t.leak_flow_m3s, a.q1 - a.q2, 1e-6 * (a.q1 - a.q2));
    // And the leak is a real split: the two parts differ by the leak.
    EXPECT_GT(a.q1 - a.q2, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Positions, LeakSteadyState, testing::Values(10.0, 20.0, 42.0, 75.0));

TEST(Hydraulics, LeakFreeSteadyStateHoldsStill) {
    // The initial state is the discrete scheme's exact steady state: nothing moves.
    const PlantConfig c = test::prototype_config();
    Scenario s;
    s.pump = {{0.0, 0.8}};
    Plant p(c, s);
    const double q0 = p.truth().q_in_m3s;
    const double h0 = p.truth().h_in_m;
    p.advance(60.0);
    EXPECT_NEAR(p.truth().q_in_m3s, q0, 1e-12);
    EXPECT_NEAR(p.truth().q_out_m3s, q0, 1e-12);
    EXPECT_NEAR(p.truth().h_in_m, h0, 1e-9);
}

TEST(Hydraulics, ReservoirToDemandSteadyState) {
    PlantConfig c = test::tsnet_config();
    c.downstream.kind = DownstreamSpec::Kind::demand;
    c.downstream.flow_m3s = 0.004;
    Plant p(c, Scenario{});
    p.advance(5.0);
    const double expected =
        5.0 - 0.021 * 85.0 / 0.0635 * std::pow(0.004 / test::area(c), 2) / (2 * 9.8);
    EXPECT_NEAR(p.truth().h_out_m, expected, 1e-9);
    EXPECT_NEAR(p.truth().q_in_m3s, 0.004, 1e-12);
}

}  // namespace
}  // namespace leakd::plant
