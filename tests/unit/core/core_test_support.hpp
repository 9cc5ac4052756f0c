#pragma once
// Test fixtures for the core: the prototype's parameters (docs/algorithm.md "The prototype", as
// test data) and exact steady-state signals built from Darcy–Weisbach.

#include <cmath>
#include <numbers>

#include "leakd/core/engine_config.hpp"
#include "leakd/core/pipe_parameters.hpp"
#include "leakd/core/sample.hpp"

namespace leakd::test {

inline core::PipeParameters prototype_pipe() {
    core::PipeParameters p;
    p.length_m = 85.0;
    p.diameter_m = 0.0635;
    p.wall_thickness_m = 0.00635;
    p.wall_modulus_pa = 1.38e9;
    p.density_kgm3 = 1000.0;
    p.bulk_modulus_pa = 2.2e9;
    p.gravity_ms2 = 9.81;
    p.kinematic_viscosity_m2s = 1.0e-6;
    return p;
}

/// A pipe with a given wave speed, so that Δt = Z/(N·b) is whatever the test needs.
inline core::PipeParameters pipe_with_wave_speed(double b) {
    core::PipeParameters p = prototype_pipe();
    p.wave_speed_ms = b;
    return p;
}

inline core::EngineConfig prototype_engine(int reaches = 2) {
    core::EngineConfig c;
    c.pipe = prototype_pipe();
    c.reaches = reaches;
    c.sample_period_s = core::derive_pipe(c.pipe, reaches, 1.0, 1e9).model_dt_s;
    c.position_map = {{0.0, 0.0}, {16.15, 20.0}, {32.45, 42.0}, {48.75, 64.5}, {64.5, 85.0}};
    c.friction.zeta = 0.05;
    c.friction.min_flow_m3s = 5e-4;
    c.friction.f_min = 0.005;
    c.friction.f_max = 0.1;
    return c;
}

/// k of ΔH = k·f·L·Q|Q| (Darcy–Weisbach per metre and unit friction).
inline double dw_factor(const core::PipeParameters& p) {
    const double a = std::numbers::pi * p.diameter_m * p.diameter_m / 4.0;
    return 1.0 / (2.0 * p.gravity_ms2 * p.diameter_m * a * a);
}

/// Head drop over `length` for flow q and friction f.
inline double dw_drop(const core::PipeParameters& p, double f, double length, double q) {
    return dw_factor(p) * f * length * q * std::abs(q);
}

/// Leak-free steady flow for the given end heads.
inline double dw_flow(const core::PipeParameters& p, double f, double h_in, double h_out) {
    return std::sqrt((h_in - h_out) / (dw_factor(p) * f * p.length_m));
}

inline core::Sample steady_sample(double t, double q_in, double q_out, double h_in, double h_out) {
    core::Sample s;
    s.t_s = t;
    s.q_in_m3s = q_in;
    s.q_out_m3s = q_out;
    s.h_in_m = h_in;
    s.h_out_m = h_out;
    return s;
}

}  // namespace leakd::test
