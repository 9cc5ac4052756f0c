#include "leakd/core/pipe_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace leakd::core {
namespace {

void require_positive(double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
        std::ostringstream msg;
        msg << "must be a positive finite number, got " << value;
        throw ParameterError(name, msg.str());
    }
}

}  // namespace

double wave_speed_thin_wall(const PipeParameters& pipe) {
    // (3): b = sqrt((K/ρ) / (1 + K·D/(E·e)))
    const double k_over_rho = pipe.bulk_modulus_pa / pipe.density_kgm3;
    const double wall = 1.0 + pipe.bulk_modulus_pa * pipe.diameter_m /
                                  (pipe.wall_modulus_pa * pipe.wall_thickness_m);
    return std::sqrt(k_over_rho / wall);
}

DerivedPipe derive_pipe(const PipeParameters& pipe, int reaches, double sample_period_s,
                        double period_tolerance, int max_substeps) {
    require_positive(pipe.length_m, "pipe.length_m");
    require_positive(pipe.diameter_m, "pipe.diameter_m");
    require_positive(pipe.gravity_ms2, "pipe.gravity_ms2");
    require_positive(pipe.kinematic_viscosity_m2s, "pipe.kinematic_viscosity_m2s");
    require_positive(sample_period_s, "detector.sample_period_s");
    if (reaches != auto_reaches && reaches < 2) {
        std::ostringstream msg;
        msg << "must be at least 2, got " << reaches;
        throw ParameterError("detector.reaches", msg.str());
    }

    DerivedPipe d;
    d.length_m = pipe.length_m;
    d.diameter_m = pipe.diameter_m;
    d.area_m2 = std::numbers::pi * pipe.diameter_m * pipe.diameter_m / 4.0;
    if (pipe.wave_speed_ms) {
        require_positive(*pipe.wave_speed_ms, "pipe.wave_speed_ms");
        d.wave_speed_ms = *pipe.wave_speed_ms;
    } else {
        require_positive(pipe.wall_thickness_m, "pipe.wall_thickness_m");
        require_positive(pipe.wall_modulus_pa, "pipe.wall_modulus_pa");
        require_positive(pipe.density_kgm3, "pipe.density_kgm3");
        require_positive(pipe.bulk_modulus_pa, "pipe.bulk_modulus_pa");
        if (pipe.wall_thickness_m * 2.0 >= pipe.diameter_m * 10.0) {
            // (3) holds for thin walls only; a wall thicker than 5 D is a typing error.
            std::ostringstream msg;
            msg << pipe.wall_thickness_m << " m is not a thin wall for a diameter of "
                << pipe.diameter_m << " m";
            throw ParameterError("pipe.wall_thickness_m", msg.str());
        }
        d.wave_speed_ms = wave_speed_thin_wall(pipe);
        d.wave_speed_computed = true;
    }
    // The grid: M model steps of Z/(N·b) per sample period T (docs/algorithm.md, "The grid").
    const double z = pipe.length_m, b = d.wave_speed_ms, t = sample_period_s;
    const auto mismatch = [&](long n, long m) {
        const double modelled = static_cast<double>(m) * z / (static_cast<double>(n) * b);
        return std::abs(t - modelled) / modelled;
    };
    const auto substeps_for = [&](long n) {
        return std::max(1L, std::lround(t * static_cast<double>(n) * b / z));
    };
    constexpr long max_reaches = 100000;
    // The fewest sub-steps whose N fits (N grows with M: the cost N·M does too).
    long auto_n = 0, auto_m = 0;
    for (long m = 1; m <= max_substeps && auto_n == 0; ++m) {
        const long n = std::max(2L, std::lround(static_cast<double>(m) * z / (b * t)));
        if (n <= max_reaches && mismatch(n, m) <= period_tolerance) {
            auto_n = n;
            auto_m = m;
        }
    }
    long n = reaches, m = 0;
    if (reaches == auto_reaches) {
        if (auto_n == 0) {
            std::ostringstream msg;
            msg.precision(6);
            msg << "reaches: auto: no grid of at most " << max_substeps << " sub-steps fits " << t
                << " s within " << period_tolerance * 100.0 << " % (Z = " << z << " m, b = " << b
                << " m/s)";
            throw ParameterError("detector.sample_period_s", msg.str());
        }
        n = auto_n;
        m = auto_m;
    } else {
        // One step per sample where it fits (the paper's grid), else the nearest M.
        m = mismatch(n, 1) <= period_tolerance ? 1 : substeps_for(n);
        if (m > max_substeps || mismatch(n, m) > period_tolerance) {
            const double modelled = static_cast<double>(m) * z / (static_cast<double>(n) * b);
            std::ostringstream msg;
            msg.precision(6);
            msg << t << " s differs from " << (m > 1 ? std::to_string(m) + "*" : "")
                << "Z/(N*b) = " << modelled << " s (Z = " << z << " m, N = " << n << ", b = " << b
                << " m/s" << (m > 1 ? ", " + std::to_string(m) + " sub-steps" : "") << ") by "
                << mismatch(n, m) * 100.0 << " %, more than the " << period_tolerance * 100.0
                << " % allowed (Courant " << b * t / (static_cast<double>(m) * z / n) << ");";
            const long fit = std::lround(z / (b * t));
            if (fit >= 2 && mismatch(fit, 1) <= period_tolerance) {
                msg << " reaches: " << fit << " would fit (Z/(N*b) = " << z / (fit * b) << " s)";
            } else {
                msg << " no N fits this period with one step per sample; N = " << std::max(2L, fit)
                    << " needs a period of " << z / (static_cast<double>(std::max(2L, fit)) * b)
                    << " s";
            }
            if (auto_n != 0)
                msg << "; reaches: auto gives N = " << auto_n << " with " << auto_m << " sub-steps";
            throw ParameterError("detector.sample_period_s", msg.str());
        }
    }
    d.reaches = static_cast<int>(n);
    d.substeps = static_cast<int>(m);
    d.reach_length_m = z / static_cast<double>(n);
    d.model_dt_s = z / (static_cast<double>(n) * b);  // (30)
    d.sample_period_s = sample_period_s;
    d.effective_wave_speed_ms = z * static_cast<double>(m) / (static_cast<double>(n) * t);
    d.courant = b * t / (static_cast<double>(m) * d.reach_length_m);  // (4)
    d.ca = pipe.gravity_ms2 * d.area_m2 / d.wave_speed_ms;
    d.gravity_ms2 = pipe.gravity_ms2;
    d.kinematic_viscosity_m2s = pipe.kinematic_viscosity_m2s;
    d.friction_term_s_per_m3 = d.model_dt_s / (2.0 * pipe.diameter_m * d.area_m2);
    return d;
}

}  // namespace leakd::core
