#pragma once
// Friction factor as a function of the flow: the paper's scalar f, and laws that follow the
// local Reynolds number (Swamee–Jain with a roughness, or a power law f = c·Re^−n).

#include <cmath>

namespace leakd::core {

/// Darcy friction factor of Swamee & Jain (1976), for turbulent flow (Re > ~4000).
inline double swamee_jain(double reynolds, double roughness_m, double diameter_m) {
    const double re = std::max(reynolds, 1.0);
    const double x = std::log10(roughness_m / (3.7 * diameter_m) + 5.74 / std::pow(re, 0.9));
    return 0.25 / (x * x);
}

/// f(Q): evaluated per node in the observer, so each reach sees its own flow.
/// A plain value type: copied into the real-time path, evaluated without allocation.
struct FrictionLaw {
    enum class Kind { constant, swamee_jain, power };
    Kind kind = Kind::constant;
    double f = 0.0;             ///< constant: the friction factor
    double roughness_m = 0.0;   ///< swamee_jain: absolute roughness
    double c = 0.0;             ///< power: f = c·Re^−n
    double n = 0.0;
    double diameter_m = 0.0;    ///< to form Re = |Q|·D/(A·ν) = 4|Q|/(π·D·ν)
    double reynolds_per_flow = 0.0;  ///< D/(A·ν), s/m³

    static FrictionLaw constant_f(double value) {
        FrictionLaw law;
        law.f = value;
        return law;
    }

    [[nodiscard]] double reynolds(double q) const { return std::abs(q) * reynolds_per_flow; }

    /// The friction factor at flow q (m³/s).
    [[nodiscard]] double operator()(double q) const {
        switch (kind) {
            case Kind::constant:
                return f;
            case Kind::swamee_jain:
                return swamee_jain(reynolds(q), roughness_m, diameter_m);
            case Kind::power:
                return c * std::pow(std::max(reynolds(q), 1.0), -n);
        }
        return f;
    }
};

}  // namespace leakd::core
