#include <cmath>

#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "leakd/core/leak_locator.hpp"

using leakd::core::IsolationMethod;
using leakd::core::LeakLocator;

namespace {

struct SteadyLeak {
    double q_in, q_out, q_hat;
};

/// Exact piecewise steady profile: Hin − Hout = k·f·(z·Qin² + (Z−z)·Qout²); the leak-free
/// observer with the same heads and friction carries Q̂ = sqrt((Hin − Hout)/(k·f·Z)).
SteadyLeak steady_leak(double z, double q_in, double leak) {
    const auto pipe = leakd::test::prototype_pipe();
    const double f = 0.021, h_in = 5.5;
    const double q_out = q_in - leak;
    const double h_out = h_in - leakd::test::dw_drop(pipe, f, z, q_in) -
                         leakd::test::dw_drop(pipe, f, pipe.length_m - z, q_out);
    return {q_in, q_out, leakd::test::dw_flow(pipe, f, h_in, h_out)};
}

double locate(const SteadyLeak& s, IsolationMethod m) {
    LeakLocator loc(85.0, 0.995, 0);
    for (int k = 0; k < 20000; ++k)
        loc.update(s.q_in - s.q_hat, s.q_out - s.q_hat, s.q_hat, s.q_hat);
    return loc.position(m);
}

TEST(LeakLocator, ExactFormulaRecoversThePositionFrom5To80m) {
    for (double z = 5.0; z <= 80.0; z += 2.5) {
        const SteadyLeak s = steady_leak(z, 0.0049, 1.0e-4);
        EXPECT_NEAR(locate(s, IsolationMethod::exact), z, 1e-6) << "z_L = " << z;
    }
}

TEST(LeakLocator, LinearisedFormulaIsBiasedAsDocumented) {
    // First order in ε = Q_L/Qin: z_lin − z ≈ Z·x(1−x)·ε/2 with x = z/Z (docs/algorithm.md);
    // 0.21 m at mid-pipe for a 2 % leak. The remainder is of order Z·ε².
    for (double eps : {0.01, 0.02, 0.04}) {
        for (double z = 5.0; z <= 80.0; z += 5.0) {
            const SteadyLeak s = steady_leak(z, 0.0049, eps * 0.0049);
            const double x = z / 85.0;
            const double bias = 85.0 * x * (1 - x) * eps / 2;
            const double lin = locate(s, IsolationMethod::linearised);
            EXPECT_NEAR(lin - z, bias, 85.0 * eps * eps) << "z = " << z << ", eps = " << eps;
            EXPECT_GT(lin, z);  // biased towards the middle from the inlet side
            // The sign-free variant equals the linearised one when the signs are right.
            EXPECT_NEAR(locate(s, IsolationMethod::sign_free), lin, 1e-9);
        }
    }
    const SteadyLeak mid = steady_leak(42.5, 0.0049, 0.02 * 0.0049);
    EXPECT_LT(locate(mid, IsolationMethod::linearised) - 42.5, 0.25);
}

TEST(LeakLocator, UndefinedWithoutResiduals) {
    LeakLocator loc(85.0, 0.9, 0);
    loc.update(0.0, 0.0, 0.0046, 0.0046);
    EXPECT_TRUE(std::isnan(loc.position(IsolationMethod::exact)));
    EXPECT_TRUE(std::isnan(loc.position(IsolationMethod::linearised)));
    EXPECT_TRUE(std::isnan(loc.position(IsolationMethod::sign_free)));
}

TEST(LeakLocator, AutocorrelationFollowsEquation19) {
    // φ(k) = μ·φ(k−1) + (1−μ)·r(k)², from φ = 0: after r = 2, 3: 0.5·(0.5·4) + 0.5·9 = 5.5.
    LeakLocator loc(85.0, 0.5, 0);
    loc.update(2.0, -1.0, 0.0, 0.0);
    loc.update(3.0, -1.0, 0.0, 0.0);
    EXPECT_DOUBLE_EQ(loc.big_phi_in(), 5.5);
    EXPECT_DOUBLE_EQ(loc.big_phi_out(), 0.75);
    EXPECT_DOUBLE_EQ(loc.r_in_bar(), 2.5);  // starts at the first value, then (19)-style mean
}

}  // namespace
