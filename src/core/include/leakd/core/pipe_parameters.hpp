#pragma once
// Physical description of the pipe (docs/algorithm.md (1)–(3), "The prototype") and the values
// derived from it ((4), (30)).

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace leakd::core {

/// The pipe as configured: every value in SI units.
struct PipeParameters {
    double length_m = 0.0;          ///< Z, the equivalent straight length between the sensors
    double diameter_m = 0.0;        ///< D, inner diameter
    double wall_thickness_m = 0.0;  ///< e
    double wall_modulus_pa = 0.0;   ///< E
    double density_kgm3 = 0.0;      ///< ρ
    double bulk_modulus_pa = 0.0;   ///< K of the fluid
    double gravity_ms2 = 0.0;       ///< g
    double kinematic_viscosity_m2s = 0.0;  ///< ν (for the Reynolds number)
    std::optional<double> wave_speed_ms;   ///< b; when absent it is computed with (3)
};

/// Values derived from the pipe, the number of reaches N and the sampling period.
struct DerivedPipe {
    double length_m = 0.0;
    double diameter_m = 0.0;
    double area_m2 = 0.0;        ///< A = πD²/4
    double wave_speed_ms = 0.0;  ///< b
    bool wave_speed_computed = false;
    int reaches = 0;               ///< N
    double reach_length_m = 0.0;   ///< Δz = Z/N
    double model_dt_s = 0.0;       ///< Δt = Z/(N·b), eq. (30): the model's own time step
    double sample_period_s = 0.0;  ///< the configured sampling period
    /// M: model steps per sample (docs/algorithm.md, "The grid"); 1 is the paper's grid.
    int substeps = 1;
    /// Z·M/(N·T): the wave speed the grid has in real time, b within the period tolerance.
    double effective_wave_speed_ms = 0.0;
    double courant = 0.0;  ///< b·(sample period)/(M·Δz), eq. (4) per model step
    double ca = 0.0;       ///< Ca = gA/b
    double gravity_ms2 = 0.0;
    double kinematic_viscosity_m2s = 0.0;
    /// Δt/(2DA): multiplied by f it gives RΔt of (5)–(6), R = f/(2DA).
    double friction_term_s_per_m3 = 0.0;
};

/// A parameter that cannot describe a real pipe or a consistent discretisation.
/// `key` is the configuration key at fault (dotted path, e.g. "detector.sample_period_s").
class ParameterError : public std::invalid_argument {
  public:
    ParameterError(std::string key, const std::string& message)
        : std::invalid_argument(key + ": " + message), key_(std::move(key)), message_(message) {}
    [[nodiscard]] const std::string& key() const { return key_; }
    [[nodiscard]] const std::string& message() const { return message_; }

  private:
    std::string key_;
    std::string message_;
};

/// Wave speed in a thin-walled elastic pipe, eq. (3).
double wave_speed_thin_wall(const PipeParameters& pipe);

/// `reaches` for a grid chosen by derive_pipe (`detector.reaches: auto`).
inline constexpr int auto_reaches = 0;

/// Validates the pipe and derives A, b, Δt, Ca and R's factor, and the grid: N reaches (given,
/// or with auto_reaches the N of the fewest sub-steps that fits) and M = round(T·N·b/Z) model
/// steps of Z/(N·b) per sample period T, at most `max_substeps`. Throws ParameterError naming
/// the offending value when a value is not positive, when T differs from M·Z/(N·b) by more
/// than `period_tolerance` (relative), or when N < 2. The message names both periods and the
/// grids that would fit.
DerivedPipe derive_pipe(const PipeParameters& pipe, int reaches, double sample_period_s,
                        double period_tolerance = 0.01, int max_substeps = 64);

}  // namespace leakd::core
