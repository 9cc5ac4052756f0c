#pragma once
// The plant's fine grid: N reaches of Δz = Z/N, time step Δz/b (Courant number 1), and the
// constants of the characteristic equations (docs/algorithm.md (2)–(6)).

#include "leakd/plant/plant_config.hpp"

namespace leakd::plant::detail {

struct Grid {
    int reaches = 0;             ///< N
    double length_m = 0.0;       ///< Z
    double diameter_m = 0.0;     ///< D
    double area_m2 = 0.0;        ///< A = πD²/4
    double wave_speed_ms = 0.0;  ///< b
    double gravity_ms2 = 0.0;
    double dz_m = 0.0;  ///< Δz
    double dt_s = 0.0;  ///< Δz/b
    double ca = 0.0;    ///< Ca = gA/b
    double kf = 0.0;    ///< Δt/(2DA): f·kf·Q|Q| is the friction term RΔt·Q|Q| of (5)–(6)
    double reynolds_per_flow = 0.0;        ///< D/(A·ν)
    double kinematic_viscosity_m2s = 0.0;  ///< ν, the configured one
};

/// Wave speed of a thin-walled elastic pipe, docs/algorithm.md (3).
double thin_wall_wave_speed(const PipeSpec& pipe);

/// Validates the pipe and N and derives the grid; throws PlantError naming the key.
Grid make_grid(const PlantConfig& config);

}  // namespace leakd::plant::detail
