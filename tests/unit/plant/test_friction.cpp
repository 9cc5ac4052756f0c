// The plant's friction law: Swamee–Jain through the table, laminar and transition.

#include <cmath>

#include <gtest/gtest.h>

#include "friction_table.hpp"
#include "grid.hpp"
#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

TEST(Friction, TableMatchesSwameeJainInTheTurbulentRange) {
    const PlantConfig c = test::prototype_config();
    const detail::Grid g = detail::make_grid(c);
    const detail::FrictionTable table(c.friction, g, c.numerics);
    const double a = test::area(c);
    double worst = 0.0;
    for (int k = 0; k < 440; ++k) {  // Re from 5000 to 4e5, 1 % apart
        const double re = 5000.0 * std::pow(1.01, k);
        const double q = re * a * c.pipe.kinematic_viscosity_m2s / c.pipe.diameter_m;
        const double f = table.factor(q);
        const double x = std::log10(c.friction.roughness_m / (3.7 * c.pipe.diameter_m) +
                                    5.74 / std::pow(re, 0.9));
        EXPECT_NEAR(f, 0.25 / (x * x), 1e-12 * f);
        const double rel = std::abs(table.term(q) / (f * q * q) - 1.0);
        worst = std::max(worst, rel);
        EXPECT_NEAR(table.term(-q), -table.term(q), 0.0);
    }
    // Linear interpolation of f·Q² (≈ Q^1.8): relative error ≈ 0.18·(step/Q)², i.e.
    // 1.7e-7/v² with v in m/s: 3e-5 at Re 5000, 1e-7 at the prototype's 1.45 m/s.
    EXPECT_LT(worst, 5e-5);
    const double q = 0.0046;
    EXPECT_NEAR(table.term(q) / (table.factor(q) * q * q), 1.0, 2e-7);
    // Beyond the table the law is evaluated directly.
    const double big = 10.0 * a;
    EXPECT_NEAR(table.term(big), table.factor(big) * big * big, 1e-15);
}

TEST(Friction, LaminarAndTransition) {
    EXPECT_NEAR(detail::darcy_friction(1000.0, 4.4e-5, 0.0635), 0.064, 1e-12);
    const double f2000 = detail::darcy_friction(2000.0, 4.4e-5, 0.0635);
    const double f4000 = detail::darcy_friction(4000.0, 4.4e-5, 0.0635);
    EXPECT_NEAR(f2000, 0.032, 1e-12);
    EXPECT_NEAR(detail::darcy_friction(3000.0, 4.4e-5, 0.0635), 0.5 * (f2000 + f4000), 1e-12);
}

TEST(Friction, PrototypeValue) {
    Scenario s;
    s.pump = {{0.0, 0.8}};
    const Plant p(test::prototype_config(), s);
    EXPECT_NEAR(p.friction_factor(0.0046), 0.0214, 0.0001);
}

TEST(Friction, ConstantModel) {
    PlantConfig c = test::tsnet_config();
    const detail::Grid g = detail::make_grid(c);
    const detail::FrictionTable table(c.friction, g, c.numerics);
    EXPECT_DOUBLE_EQ(table.factor(0.003), 0.021);
    EXPECT_DOUBLE_EQ(table.term(-0.003), -0.021 * 0.003 * 0.003);
}

}  // namespace
}  // namespace leakd::plant
