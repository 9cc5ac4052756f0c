#pragma once
// Everything the engine needs, as plain values (loaded from YAML by src/config).

#include <array>
#include <vector>

#include "leakd/core/friction_estimator.hpp"
#include "leakd/core/friction_law.hpp"
#include "leakd/core/leak_free_learner.hpp"
#include "leakd/core/leak_locator.hpp"
#include "leakd/core/pipe_parameters.hpp"
#include "leakd/core/position_map.hpp"
#include "leakd/core/signal_validator.hpp"

namespace leakd::core {

enum class InitialFriction { datasheet, swamee_jain };
/// What a slope of the learnt friction level does after the alarm (docs/algorithm.md, "The
/// level's drift"): nothing (no trend models), widen the interval only, also move the level
/// along it, or fit it with the position; `automatic` fits it unless the water's temperature
/// is read (its viscosity then moves the law), and widens the interval by it if so.
enum class LevelTrend { off, widen, extrapolate, fit, automatic };

struct EngineConfig {
    PipeParameters pipe;
    int reaches = 2;                         ///< N (core::auto_reaches: chosen)
    int max_substeps = 64;                   ///< M at most (docs/algorithm.md, "The grid")
    double sample_period_s = 0.118;          ///< must match Z/(N·b) within 1 %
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
    double steady_batch_s = 60.0;    ///< steady_state isolation: batches of its confidence interval

    // steady or transient (SteadinessDetector): the learner and the steady-state isolation use
    // steady blocks only
    double steadiness_block_s = 5.0;
    double steadiness_sigmas = 5.0;
    double steadiness_noise_time_constant_s = 600.0;
    double steadiness_holdoff_s = 10.0;

    // magnitude (20)
    int magnitude_window = 200;  ///< n_w

    // friction (21)–(29)
    InitialFriction initial_friction = InitialFriction::datasheet;
    double friction_datasheet = 0.019;  ///< f0
    double roughness_m = 0.0;           ///< for the Swamee–Jain initial value
    FrictionEstimatorParams friction;   ///< ζ, guards
    int freeze_window = 170;            ///< W
    int freeze_offset = 127;            ///< ω0

    // learning while leak-free (docs/algorithm.md, "Learning"); frozen at the alarm
    bool learning = false;
    double learning_time_constant_s = 3600.0;
    double learning_delay_s = 60.0;  ///< data reaches the statistics this much later
    double learning_min_s = 60.0;    ///< they are used after this much leak-free data
    double learning_shape_time_constant_s =
        60.0;                              ///< the recent operating point, for the law's shape
    double learning_correlation_s = 60.0;  ///< correlation time of f̂, for f̄'s uncertainty
    bool learn_flow_offset = true;         ///< remove the meters' differential offset
    /// Prior standard deviation of dδ/dQ, how the meters' difference moves with the flow
    /// (docs/algorithm.md, "The meters' offset and the flow"); 0: δ is one number.
    double learning_offset_flow_slope_max = 0.2;
    /// After the alarm each meter misreads its own flow's change by half of dδ/dQ, as δ is
    /// split evenly; false: δ frozen at the flow before the leak, for both meters.
    bool learning_offset_split = true;
    /// The balance guard (docs/algorithm.md, "A step in the balance"): 0 sigmas, none.
    double learning_guard_sigmas = 3.5;
    double learning_guard_window_s = 10.0;
    double learning_guard_hold_s = 600.0;
    /// Φ's alarm needs the balance to show a loss: the guard's window at or above its learnt
    /// leak-free mean (docs/algorithm.md, "The balance confirms the alarm"); needs the guard.
    bool learning_balance_confirms_alarm = true;
    LevelTrend learning_level_trend = LevelTrend::automatic;  ///< a slope of the law's level
    /// With `fit`: a learnt slope this many of its standard errors from none is resolved, and
    /// the prior's doubt of it saturates there (docs/algorithm.md, "The level's slope after the
    /// alarm"); 0: the slope's square alone.
    double learning_slope_resolved_sigmas = 5.0;
    /// The friction law's exponent beyond its shape is used once this many of its standard
    /// errors from the shape's (0: never; docs/algorithm.md, "The law's exponent").
    double learning_exponent_resolved_sigmas = 7.0;
    /// a = min(floor, mean(Φ) − k·std(Φ)) once the learner has threshold_min_s of Φ: guideline
    /// 1 on line, never more sensitive than the floor. Before, a default that follows the
    /// operating point. Floor and default are Φ's level for a leak of the given fraction of the
    /// flow Q at the pipe's middle, −(m+1)·(ρ·Q/2)² (docs/algorithm.md, "The alarm threshold").
    bool adaptive_threshold = false;
    double threshold_floor_leak_fraction = 0.0039;
    double threshold_default_leak_fraction = 0.10;
    double threshold_min_s = 60.0;
    double threshold_sigmas = 20.0;  ///< k

    /// The friction after the alarm: constant = the paper's one frozen factor; swamee_jain or
    /// power = a law through the learnt (Q̄, f̄), evaluated per reach with its own flow.
    FrictionLaw::Kind friction_law = FrictionLaw::Kind::constant;
    double friction_law_exponent = 0.2;  ///< n of the power law
    /// The standard uncertainty of the law's exponent where one operating point says nothing
    /// of it: constant friction (n = 0) to a smooth pipe's (about 0.25) about Swamee–Jain's
    /// (docs/algorithm.md, "The exponent's uncertainty"). 0: not counted.
    double friction_law_exponent_std = 0.12;

    // states
    double startup_s = 60.0;         ///< STARTING: observer and filters warm up, no alarm
    double fault_recovery_s = 30.0;  ///< after a fault clears: warm-up before decisions resume
    /// A failed sample (a read error, a spike) at most this many in a row is bridged with the
    /// last good values instead of a fault and its warm-up; 0: every failed sample is a fault.
    int max_gap_samples = 2;

    std::array<SignalCheckParams, channel_count> checks{};  ///< per channel, Channel order

    /// With temperature inputs the water's viscosity follows them (water_viscosity.hpp);
    /// this filters the measured temperature (a fading memory, like α of (31)).
    double temperature_filter_alpha = 0.99;
};

/// Throws ParameterError when a value is out of its range; derive_pipe's checks included.
/// Returns the derived pipe so that callers can print it.
DerivedPipe validate(const EngineConfig& config);

}  // namespace leakd::core
