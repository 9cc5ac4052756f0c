#pragma once
// Friction factor as a function of the flow: the paper's scalar f, and laws that follow the
// local Reynolds number (Swamee–Jain with a roughness, or a power law f = c·Re^−n).

#include <algorithm>
#include <cmath>

namespace leakd::core {

/// Darcy friction factor of Swamee & Jain (1976), for turbulent flow (Re > ~4000).
inline double swamee_jain(double reynolds, double roughness_m, double diameter_m) {
    const double re = std::max(reynolds, 1.0);
    const double x = std::log10(roughness_m / (3.7 * diameter_m) + 5.74 / std::pow(re, 0.9));
    return 0.25 / (x * x);
}

/// The roughness for which Swamee–Jain gives f at Re; negative when f is below the smooth-pipe
/// value (the inverse of the formula: 1/√f = −2·log10(ε/(3.7D) + 5.74/Re^0.9)).
inline double swamee_jain_roughness(double f, double reynolds, double diameter_m) {
    const double x = -0.5 / std::sqrt(f);
    return 3.7 * diameter_m * (std::pow(10.0, x) - 5.74 / std::pow(std::max(reynolds, 1.0), 0.9));
}

/// f(Q): evaluated per node in the observer, so each reach sees its own flow.
/// A plain value type: copied into the real-time path, evaluated without allocation.
struct FrictionLaw {
    enum class Kind { constant, swamee_jain, power };
    Kind kind = Kind::constant;
    double f = 0.0;            ///< constant: the friction factor
    double roughness_m = 0.0;  ///< swamee_jain: absolute roughness
    double c = 0.0;            ///< power: f = c·Re^−n
    double n = 0.0;
    double diameter_m = 0.0;         ///< to form Re = |Q|·D/(A·ν) = 4|Q|/(π·D·ν)
    double reynolds_per_flow = 0.0;  ///< D/(A·ν), s/m³
    double scale = 1.0;  ///< swamee_jain, power: multiplies the law (its anchored level)
    /// swamee_jain, power: the law's exponent learnt beyond its shape, a factor
    /// (Re/exponent_re)^−exponent_shift (docs/algorithm.md, "The law's exponent").
    double exponent_shift = 0.0;
    double exponent_re = 1.0;

    static FrictionLaw constant_f(double value) {
        FrictionLaw law;
        law.f = value;
        return law;
    }

    [[nodiscard]] double reynolds(double q) const { return std::abs(q) * reynolds_per_flow; }
    [[nodiscard]] double shift(double q) const {
        return exponent_shift == 0.0
                   ? 1.0
                   : std::pow(std::max(reynolds(q), 1.0) / exponent_re, -exponent_shift);
    }

    /// The friction factor at flow q (m³/s).
    [[nodiscard]] double operator()(double q) const {
        switch (kind) {
            case Kind::constant:
                return f;
            case Kind::swamee_jain:
                return scale * swamee_jain(reynolds(q), roughness_m, diameter_m) * shift(q);
            case Kind::power:
                return scale * c * std::pow(std::max(reynolds(q), 1.0), -n) * shift(q);
        }
        return f;
    }

    /// A law of the given shape through the point (q, f_at_q): Swamee–Jain with the roughness
    /// that passes through it (scaled when even a smooth pipe has more friction), or the power
    /// law f = c·Re^−n with the given n. `reynolds_per_flow` = D/(A·ν).
    static FrictionLaw anchored(Kind kind, double f_at_q, double q, double diameter_m,
                                double reynolds_per_flow, double exponent) {
        FrictionLaw law;
        law.kind = kind;
        law.diameter_m = diameter_m;
        law.reynolds_per_flow = reynolds_per_flow;
        const double re = std::abs(q) * reynolds_per_flow;
        switch (kind) {
            case Kind::constant:
                law.f = f_at_q;
                break;
            case Kind::swamee_jain:
                law.roughness_m = std::max(0.0, swamee_jain_roughness(f_at_q, re, diameter_m));
                law.scale = f_at_q / swamee_jain(re, law.roughness_m, diameter_m);
                break;
            case Kind::power:
                law.n = exponent;
                law.c = f_at_q * std::pow(std::max(re, 1.0), exponent);
                break;
        }
        return law;
    }
};

}  // namespace leakd::core
