#pragma once
// Closed-form solutions of the characteristic equations meeting a boundary or a leak.
// Notation (docs/algorithm.md (5)–(6)): along C+ arriving at a node, Q = Cp − Ca·H; along C−,
// Q = Cn + Ca·H, with Cp, Cn formed from the previous step at the neighbouring nodes.

#include <cmath>

namespace leakd::plant::detail {

/// Root of α·Q|Q| + β·Q − c = 0 (α ≥ 0, β > 0) in the numerically stable form; the sign of Q
/// follows c. It covers a pump (α = Ca·a2, β = 1 − Ca·a1·s), an outlet loss or an orifice
/// (α = Ca·K, β = 1).
inline double signed_quadratic_root(double alpha, double beta, double c) noexcept {
    return 2.0 * c / (beta + std::sqrt(beta * beta + 4.0 * alpha * std::abs(c)));
}

/// Upstream pump, C− from node 1: Q = Cn + Ca·H0 with H0 = Hs + s²·H0r + s·a1·Q − a2·Q|Q|.
struct PumpSolution {
    double q = 0.0;
    double h = 0.0;
};
inline PumpSolution solve_pump(double cn, double ca, double suction_head, double shutoff_head,
                               double a1, double a2, double speed) noexcept {
    const double static_head = suction_head + speed * speed * shutoff_head;
    const double q = signed_quadratic_root(ca * a2, 1.0 - ca * a1 * speed, cn + ca * static_head);
    return {q, (q - cn) / ca};
}

/// Downstream loss into a constant head, C+ from node N−1: Q = Cp − Ca·H, H = Ht + K·Q|Q|.
inline double solve_outlet_flow(double cp, double ca, double tank_head, double k) noexcept {
    return signed_quadratic_root(ca * k, 1.0, cp - ca * tank_head);
}

/// A leak at an interior node: Q_up = Cp − Ca·H, Q_down = Cn + Ca·H, Q_up − Q_down = C·√H.
/// With y = √H: 2Ca·y² + C·y − (Cp − Cn) = 0. A node whose head would be ≤ 0 draws no flow.
struct LeakSolution {
    double h = 0.0;
    double q_leak = 0.0;
};
inline LeakSolution solve_leak_node(double cp, double cn, double ca, double c) noexcept {
    const double d = cp - cn;
    if (d <= 0.0 || c <= 0.0) return {d / (2.0 * ca), 0.0};
    const double y = 2.0 * d / (c + std::sqrt(c * c + 8.0 * ca * d));
    return {y * y, c * y};
}

}  // namespace leakd::plant::detail
