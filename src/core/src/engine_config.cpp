#include "leakd/core/engine_config.hpp"

#include <cmath>
#include <sstream>

namespace leakd::core {
namespace {

[[noreturn]] void fail(const char* key, double value, const char* expected) {
    std::ostringstream msg;
    msg << value << " is out of range: " << expected;
    throw ParameterError(key, msg.str());
}

void in_open_unit(double v, const char* key) {
    if (!(v > 0.0 && v < 1.0)) fail(key, v, "it must be strictly between 0 and 1");
}
void in_half_open_unit(double v, const char* key) {
    if (!(v >= 0.0 && v < 1.0)) fail(key, v, "it must be in [0, 1)");
}
void positive(double v, const char* key) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(key, v, "it must be positive");
}
void non_negative(double v, const char* key) {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(key, v, "it must be zero or positive");
}
/// The engine counts these durations in samples, and keeps learning.delay_s worth of them: more
/// than 10^7 sample periods (two weeks at 0.118 s) is a typing error, and beyond the range of
/// the counts, undefined behaviour (1e300 s) or an allocation that cannot succeed.
constexpr double max_duration_samples = 1e7;
void at_most_samples(double seconds, double period_s, const char* key) {
    if (!(seconds >= 0.0 && seconds / period_s <= max_duration_samples)) {
        std::ostringstream msg;
        msg << seconds << " s is out of range: it must be from 0 to " << max_duration_samples
            << " sample periods (" << max_duration_samples * period_s << " s)";
        throw ParameterError(key, msg.str());
    }
}
void count_at_least(int v, int lo, const char* key) {
    if (v < lo) {
        std::ostringstream msg;
        msg << v << " is out of range: it must be at least " << lo;
        throw ParameterError(key, msg.str());
    }
}

}  // namespace

DerivedPipe validate(const EngineConfig& c) {
    const DerivedPipe d = derive_pipe(c.pipe, c.reaches, c.sample_period_s, 0.01, c.max_substeps);
    in_half_open_unit(c.filter_alpha, "detector.filter_alpha");
    in_open_unit(c.correlation_lambda, "detector.correlation.lambda");
    count_at_least(c.correlation_shifts, 0, "detector.correlation.shifts");
    count_at_least(c.max_gap_samples, 0, "detector.max_gap_samples");
    if (!(c.threshold < 0.0))
        fail("detector.correlation.threshold", c.threshold, "it must be negative");
    in_open_unit(c.isolation_mu, "detector.isolation.mu");
    count_at_least(c.isolation_shifts, 0, "detector.isolation.shifts");
    non_negative(c.isolation_settle_s, "detector.isolation.settle_s");
    count_at_least(c.isolation_window, 1, "detector.isolation.window_samples");
    count_at_least(c.magnitude_window, 1, "detector.magnitude.window_samples");
    positive(c.friction_datasheet, "detector.friction.datasheet");
    non_negative(c.roughness_m, "detector.friction.roughness_m");
    in_half_open_unit(c.friction.zeta, "detector.friction.zeta");
    non_negative(c.friction.min_flow_m3s, "detector.friction.min_flow_m3s");
    if (!(c.friction.f_min < c.friction.f_max))
        fail("detector.friction.f_max", c.friction.f_max, "it must exceed detector.friction.f_min");
    count_at_least(c.freeze_window, 1, "detector.friction.freeze_window_samples");
    count_at_least(c.freeze_offset, 0, "detector.friction.freeze_offset_samples");
    positive(c.threshold_floor_leak_fraction, "detector.learning.threshold_floor_leak_fraction");
    positive(c.threshold_default_leak_fraction,
             "detector.learning.threshold_default_leak_fraction");
    non_negative(c.threshold_min_s, "detector.learning.threshold_min_s");
    positive(c.steadiness_block_s, "detector.steadiness.block_s");
    positive(c.steadiness_sigmas, "detector.steadiness.sigmas");
    positive(c.steadiness_noise_time_constant_s, "detector.steadiness.noise_time_constant_s");
    non_negative(c.steadiness_holdoff_s, "detector.steadiness.holdoff_s");
    if (c.steadiness_block_s < 2.0 * c.sample_period_s)
        fail("detector.steadiness.block_s", c.steadiness_block_s,
             "it must span at least two samples");
    if (c.learning && c.learning_delay_s < 2.0 * c.steadiness_block_s + c.sample_period_s)
        fail("detector.learning.delay_s", c.learning_delay_s,
             "it must exceed two steadiness blocks (detector.steadiness.block_s): a block is "
             "decided at the end of the next");
    in_half_open_unit(c.temperature_filter_alpha, "detector.temperature_filter_alpha");
    positive(c.learning_time_constant_s, "detector.learning.time_constant_s");
    non_negative(c.learning_delay_s, "detector.learning.delay_s");
    positive(c.steady_batch_s, "detector.isolation.steady.batch_s");
    non_negative(c.startup_s, "detector.startup_s");
    non_negative(c.fault_recovery_s, "detector.fault_recovery_s");
    for (std::size_t i = 0; i < channel_count; ++i) {
        const SignalCheckParams& p = c.checks[i];
        if (!(p.min < p.max)) {
            std::ostringstream msg;
            msg << "min = " << p.min << " must be below max = " << p.max;
            throw ParameterError(
                "detector.checks." + std::string(channel_name(static_cast<Channel>(i))), msg.str());
        }
        non_negative(p.max_step, "detector.checks.*.max_step");
        count_at_least(p.stuck_samples, 0, "detector.checks.*.stuck_samples");
        count_at_least(p.spike_samples, 0, "detector.checks.*.spike_samples");
    }
    at_most_samples(c.startup_s, c.sample_period_s, "detector.startup_s");
    at_most_samples(c.fault_recovery_s, c.sample_period_s, "detector.fault_recovery_s");
    at_most_samples(c.isolation_settle_s, c.sample_period_s, "detector.isolation.settle_s");
    at_most_samples(c.steadiness_holdoff_s, c.sample_period_s, "detector.steadiness.holdoff_s");
    at_most_samples(c.steadiness_block_s, c.sample_period_s, "detector.steadiness.block_s");
    at_most_samples(c.steady_batch_s, c.sample_period_s, "detector.isolation.steady.batch_s");
    at_most_samples(c.learning_delay_s, c.sample_period_s, "detector.learning.delay_s");
    at_most_samples(c.learning_shape_time_constant_s, c.sample_period_s,
                    "detector.learning.shape_time_constant_s");
    try {
        const PositionMap check(c.position_map);
        (void)check;
    } catch (const std::invalid_argument& e) {
        throw ParameterError("pipe.positions", e.what());
    }
    return d;
}

}  // namespace leakd::core
