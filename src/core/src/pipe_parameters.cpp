#include "leakd/core/pipe_parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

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
                        double period_tolerance) {
    require_positive(pipe.length_m, "pipe.length_m");
    require_positive(pipe.diameter_m, "pipe.diameter_m");
    require_positive(pipe.gravity_ms2, "pipe.gravity_ms2");
    require_positive(pipe.kinematic_viscosity_m2s, "pipe.kinematic_viscosity_m2s");
    require_positive(sample_period_s, "detector.sample_period_s");
    if (reaches < 2) {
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
    d.reaches = reaches;
    d.reach_length_m = pipe.length_m / reaches;
    d.model_dt_s = pipe.length_m / (reaches * d.wave_speed_ms);  // (30)
    d.sample_period_s = sample_period_s;
    d.courant = d.wave_speed_ms * sample_period_s / d.reach_length_m;  // (4)
    d.ca = pipe.gravity_ms2 * d.area_m2 / d.wave_speed_ms;
    d.gravity_ms2 = pipe.gravity_ms2;
    d.kinematic_viscosity_m2s = pipe.kinematic_viscosity_m2s;
    d.friction_term_s_per_m3 = d.model_dt_s / (2.0 * pipe.diameter_m * d.area_m2);

    const double mismatch = std::abs(sample_period_s - d.model_dt_s) / d.model_dt_s;
    if (mismatch > period_tolerance) {
        std::ostringstream msg;
        msg.precision(6);
        msg << sample_period_s << " s differs from Z/(N*b) = " << d.model_dt_s
            << " s (Z = " << pipe.length_m << " m, N = " << reaches << ", b = " << d.wave_speed_ms
            << " m/s) by " << mismatch * 100.0 << " %, more than the " << period_tolerance * 100.0
            << " % allowed (Courant " << d.courant << ");";
        const long fit = std::lround(pipe.length_m / (d.wave_speed_ms * sample_period_s));
        const double fit_dt =
            fit >= 1 ? pipe.length_m / (static_cast<double>(fit) * d.wave_speed_ms) : 0.0;
        if (fit >= 2 && std::abs(sample_period_s - fit_dt) / fit_dt <= period_tolerance) {
            msg << " reaches: " << fit << " would fit (Z/(N*b) = " << fit_dt << " s)";
        } else {
            msg << " no N fits this period; N = " << std::max(2L, fit) << " needs a period of "
                << pipe.length_m / (static_cast<double>(std::max(2L, fit)) * d.wave_speed_ms)
                << " s";
        }
        throw ParameterError("detector.sample_period_s", msg.str());
    }
    return d;
}

}  // namespace leakd::core
