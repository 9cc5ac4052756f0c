// N = 2: the explicit recurrences (32)–(34) equal the paper's state-space form (35),
// x(k+1) = A⁻¹[B x(k) + C(x(k), f) + D u(k+1) + E u(k)], solved with Eigen.

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/moc_observer.hpp"

namespace {

TEST(StateSpace35, ExplicitRecurrencesEqualTheMatrixForm) {
    const auto pipe = leakd::test::prototype_pipe();
    const auto d = leakd::core::derive_pipe(pipe, 2, 0.118);
    const double ca = d.ca;

    Eigen::Matrix4d A, B;
    Eigen::Matrix<double, 4, 2> D, E;
    A << 1, 0, 0, 0, 0, 1, ca, 0, 0, 1, -ca, 0, 0, 0, 0, 1;
    B << 0, 1, -ca, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 1, ca, 0;
    D << ca, 0, 0, 0, 0, 0, 0, -ca;
    E << 0, 0, ca, 0, 0, -ca, 0, 0;
    const Eigen::Matrix4d a_inv = A.inverse();

    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> flow(-0.008, 0.008), head(-1.0, 7.0), fr(0.01, 0.05);
    double worst = 0.0;
    for (int trial = 0; trial < 1000; ++trial) {
        const double f = fr(rng);
        const double rdt = f * d.friction_term_s_per_m3;                // RΔt
        Eigen::Vector4d x(flow(rng), flow(rng), head(rng), flow(rng));  // [Q0, Q1, H1, Q2]
        const Eigen::Vector2d u_k(head(rng), head(rng));
        const Eigen::Vector2d u_k1(head(rng), head(rng));
        auto sq = [](double q) { return q * std::abs(q); };
        const Eigen::Vector4d c(-rdt * sq(x(1)), -rdt * sq(x(0)), -rdt * sq(x(3)), -rdt * sq(x(1)));
        const Eigen::Vector4d expected = a_inv * (B * x + c + D * u_k1 + E * u_k);

        leakd::core::MocObserver obs(d);
        const double flows[] = {x(0), x(1), x(3)};
        const double heads[] = {u_k(0), x(2), u_k(1)};
        obs.set_state(flows, heads);
        obs.step(u_k1(0), u_k1(1), f);
        const Eigen::Vector4d got(obs.flows()[0], obs.flows()[1], obs.heads()[1], obs.flows()[2]);
        // Flows are O(1e-2), heads O(1): compare each component on its own scale.
        for (int i = 0; i < 4; ++i) {
            const double err = std::abs(got(i) - expected(i));
            worst = std::max(worst, err);
            EXPECT_LE(err, 1e-12) << "trial " << trial << " component " << i;
        }
        EXPECT_DOUBLE_EQ(obs.heads()[0], u_k1(0));
        EXPECT_DOUBLE_EQ(obs.heads()[2], u_k1(1));
    }
    RecordProperty("worst_abs_error", std::to_string(worst));
}

}  // namespace
