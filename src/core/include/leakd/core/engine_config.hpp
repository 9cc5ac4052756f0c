#pragma once
// Everything the engine needs, as plain values (loaded from YAML by src/common).

#include <array>
#include <vector>

#include "leakd/core/friction_estimator.hpp"
#include "leakd/core/friction_law.hpp"
#include "leakd/core/leak_locator.hpp"
#include "leakd/core/pipe_parameters.hpp"
#include "leakd/core/position_map.hpp"
#include "leakd/core/signal_validator.hpp"

namespace leakd::core {

enum class InitialFriction { datasheet, swamee_jain };

struct EngineConfig {
    PipeParameters pipe;
    int reaches = 2;                 ///< N
    double sample_period_s = 0.118;  ///< must match Z/(N·b) within 1 %
    std::vector<PositionPair> position_map;  ///< (real, equivalent) pairs

    double filter_alpha = 0.95;  ///< α of (31)

    // detection (15)–(16)
    double correlation_lambda = 0.99;  ///< λ
    int correlation_shifts = 10;       ///< m
    double threshold = -6e-9;          ///< a, (m³/s)², negative

    // isolation (17)–(19)
    IsolationMethod isolation_method = IsolationMethod::exact;
    double isolation_mu = 0.995;     ///< μ
    int isolation_shifts = 0;        ///< autocorrelation shifts averaged in (18)
    double isolation_settle_s = 60;  ///< wait after the alarm before estimating
    int isolation_window = 300;      ///< samples of the mean/spread window; full = ISOLATED

    // magnitude (20)
    int magnitude_window = 200;  ///< n_w

    // friction (21)–(29)
    InitialFriction initial_friction = InitialFriction::datasheet;
    double friction_datasheet = 0.019;  ///< f0
    double roughness_m = 0.0;           ///< for the Swamee–Jain initial value
    FrictionEstimatorParams friction;   ///< ζ, guards
    int freeze_window = 170;            ///< W
    int freeze_offset = 127;            ///< ω0

    // states
    double startup_s = 60.0;         ///< STARTING: observer and filters warm up, no alarm
    double fault_recovery_s = 30.0;  ///< after a fault clears: warm-up before decisions resume

    std::array<SignalCheckParams, channel_count> checks{};  ///< per channel, Channel order
};

/// Throws ParameterError when a value is out of its range; derive_pipe's checks included.
/// Returns the derived pipe so that callers can print it.
DerivedPipe validate(const EngineConfig& config);

}  // namespace leakd::core
