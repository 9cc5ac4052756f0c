// The `detector:` section: the LDI algorithm's parameters (docs/algorithm.md).

#include <limits>

#include "leakd/config/config_sections.hpp"

namespace leakd::common {
namespace {

constexpr std::int64_t max_samples = 10'000'000;  // ~14 days at 0.118 s: a typing error beyond

core::SignalCheckParams load_check(YamlMap m) {
    core::SignalCheckParams p;
    p.min = m.number("min", -std::numeric_limits<double>::infinity());
    p.max = m.number("max", std::numeric_limits<double>::infinity());
    if (!(p.min < p.max)) m.fail("max", "must exceed min");
    p.max_step = m.number("max_step", 0.0, Range::non_negative());
    p.spike_samples = static_cast<int>(m.integer("spike_samples", 0, 0, max_samples));
    p.stuck_samples = static_cast<int>(m.integer("stuck_samples", 0, 0, max_samples));
    p.spike_sigmas = m.number("spike_sigmas", 0.0, Range::non_negative());
    p.spike_floor_fraction =
        m.number("spike_floor_fraction", p.spike_floor_fraction, Range::non_negative());
    p.learn_time_constant_samples = m.number(
        "learn_time_constant_samples", p.learn_time_constant_samples, Range::closed(1.0, 1e9));
    p.stuck_live_run_factor =
        m.number("stuck_live_run_factor", p.stuck_live_run_factor, Range::closed(1.0, 1e6));
    p.settle_fraction = m.number("settle_fraction", p.settle_fraction, Range::unit());
    p.settle_changes = static_cast<int>(m.integer("settle_changes", p.settle_changes, 1,
                                                  core::SignalCheckParams::max_settle_changes));
    m.finish();
    return p;
}

}  // namespace

void load_detector_section(YamlMap d, core::EngineConfig& e) {
    // N, or `auto`: the grid with the fewest sub-steps that fits (docs/algorithm.md, "The grid").
    if (d.has("reaches") && d.node()["reaches"].IsScalar() &&
        d.node()["reaches"].Scalar() == "auto") {
        d.ignore("reaches");
        e.reaches = core::auto_reaches;
    } else {
        e.reaches = static_cast<int>(d.integer("reaches", 2, 100000));
    }
    e.max_substeps = static_cast<int>(d.integer("max_substeps", e.max_substeps, 1, 10000));
    e.sample_period_s = d.number("sample_period_s", Range::positive());
    e.filter_alpha = d.number("filter_alpha", Range{0.0, 1.0, false, true});
    e.startup_s = d.number("startup_s", Range::non_negative());
    e.fault_recovery_s = d.number("fault_recovery_s", Range::non_negative());
    e.max_gap_samples = static_cast<int>(d.integer("max_gap_samples", e.max_gap_samples, 0, 100));

    YamlMap corr = d.map("correlation");
    e.correlation_lambda = corr.number("lambda", Range::open_unit());
    e.correlation_shifts = static_cast<int>(corr.integer("shifts", 0, 100000));
    e.threshold = corr.number("threshold", Range::negative());
    corr.finish();

    YamlMap iso = d.map("isolation");
    e.isolation_method =
        iso.choice<core::IsolationMethod>("method", core::IsolationMethod::exact,
                                          {{"exact", core::IsolationMethod::exact},
                                           {"linearised", core::IsolationMethod::linearised},
                                           {"sign_free", core::IsolationMethod::sign_free},
                                           {"steady_state", core::IsolationMethod::steady_state}});
    e.isolation_mu = iso.number("mu", Range::open_unit());
    e.isolation_shifts = static_cast<int>(iso.integer("shifts", 0, 0, 100000));
    e.isolation_settle_s = iso.number("settle_s", Range::non_negative());
    e.isolation_window = static_cast<int>(iso.integer("window_samples", 1, max_samples));
    if (auto st = iso.optional_map("steady")) {
        for (const char* old : {"max_head_rate_ms", "holdoff_s"})
            if (st->has(old))
                st->fail(old,
                         "replaced by the statistical test of detector.steadiness (block_s, "
                         "sigmas, noise_time_constant_s, holdoff_s; docs/configuration.md)");
        e.steady_batch_s = st->number("batch_s", e.steady_batch_s, Range::positive());
        st->finish();
    }
    iso.finish();

    // Optional: steady or transient, from the learnt noise (docs/algorithm.md, "Steadiness").
    if (auto st = d.optional_map("steadiness")) {
        e.steadiness_block_s = st->number("block_s", e.steadiness_block_s, Range::positive());
        e.steadiness_sigmas = st->number("sigmas", e.steadiness_sigmas, Range::positive());
        e.steadiness_noise_time_constant_s = st->number(
            "noise_time_constant_s", e.steadiness_noise_time_constant_s, Range::positive());
        e.steadiness_holdoff_s =
            st->number("holdoff_s", e.steadiness_holdoff_s, Range::non_negative());
        st->finish();
    }
    e.temperature_filter_alpha = d.number("temperature_filter_alpha", e.temperature_filter_alpha,
                                          Range{0.0, 1.0, false, true});

    YamlMap mag = d.map("magnitude");
    e.magnitude_window = static_cast<int>(mag.integer("window_samples", 1, max_samples));
    mag.finish();

    YamlMap fr = d.map("friction");
    e.initial_friction = fr.choice<core::InitialFriction>(
        "initial", {{"datasheet", core::InitialFriction::datasheet},
                    {"swamee_jain", core::InitialFriction::swamee_jain}});
    e.friction_datasheet = fr.number("datasheet", Range{0.0, 1.0, true, false});
    e.roughness_m = fr.number("roughness_m", 0.0, Range::non_negative());
    e.friction.zeta = fr.number("zeta", Range{0.0, 1.0, false, true});
    e.friction.min_flow_m3s = fr.number("min_flow_m3s", Range::non_negative());
    e.friction.f_min = fr.number("f_min", Range::non_negative());
    e.friction.f_max = fr.number("f_max", Range::positive());
    if (!(e.friction.f_min < e.friction.f_max)) fr.fail("f_max", "must exceed f_min");
    e.freeze_window = static_cast<int>(fr.integer("freeze_window_samples", 1, max_samples));
    e.freeze_offset = static_cast<int>(fr.integer("freeze_offset_samples", 0, max_samples));
    fr.finish();

    // Optional: without these sections the engine is the paper's scheme.
    if (auto l = d.optional_map("learning")) {
        e.learning = l->boolean("enabled");
        e.learning_time_constant_s =
            l->number("time_constant_s", e.learning_time_constant_s, Range::positive());
        e.learning_delay_s = l->number("delay_s", e.learning_delay_s, Range::non_negative());
        e.learning_min_s = l->number("min_s", e.learning_min_s, Range::non_negative());
        e.learning_shape_time_constant_s =
            l->number("shape_time_constant_s", e.learning_shape_time_constant_s, Range::positive());
        e.learning_correlation_s =
            l->number("correlation_s", e.learning_correlation_s, Range::positive());
        e.learn_flow_offset = l->boolean("flow_offset", e.learn_flow_offset);
        e.learning_offset_flow_slope_max = l->number(
            "flow_offset_slope_max", e.learning_offset_flow_slope_max, Range::closed(0.0, 1.0));
        e.learning_offset_split = l->boolean("flow_offset_split", e.learning_offset_split);
        e.learning_guard_sigmas =
            l->number("balance_guard_sigmas", e.learning_guard_sigmas, Range::non_negative());
        e.learning_guard_window_s =
            l->number("balance_guard_window_s", e.learning_guard_window_s, Range::positive());
        e.learning_guard_hold_s =
            l->number("balance_guard_hold_s", e.learning_guard_hold_s, Range::non_negative());
        e.learning_balance_confirms_alarm =
            l->boolean("balance_confirms_alarm", e.learning_balance_confirms_alarm);
        e.learning_level_trend =
            l->choice<core::LevelTrend>("level_trend", e.learning_level_trend,
                                        {{"off", core::LevelTrend::off},
                                         {"widen", core::LevelTrend::widen},
                                         {"extrapolate", core::LevelTrend::extrapolate},
                                         {"fit", core::LevelTrend::fit},
                                         {"auto", core::LevelTrend::automatic}});
        e.learning_slope_resolved_sigmas = l->number(
            "level_slope_resolved_sigmas", e.learning_slope_resolved_sigmas, Range::non_negative());
        e.learning_exponent_resolved_sigmas = l->number(
            "exponent_resolved_sigmas", e.learning_exponent_resolved_sigmas, Range::non_negative());
        e.adaptive_threshold = l->boolean("adaptive_threshold", e.adaptive_threshold);
        if (l->has("threshold_floor"))
            l->fail("threshold_floor",
                    "replaced by threshold_floor_leak_fraction: Φ is in (m³/s)², so the floor "
                    "follows the flow (docs/configuration.md)");
        e.threshold_floor_leak_fraction =
            l->number("threshold_floor_leak_fraction", e.threshold_floor_leak_fraction,
                      Range{0.0, 1.0, true, false});
        e.threshold_default_leak_fraction =
            l->number("threshold_default_leak_fraction", e.threshold_default_leak_fraction,
                      Range{0.0, 1.0, true, false});
        e.threshold_min_s = l->number("threshold_min_s", e.threshold_min_s, Range::non_negative());
        e.threshold_sigmas = l->number("threshold_sigmas", e.threshold_sigmas, Range::positive());
        l->finish();
    }
    if (auto fl = d.optional_map("friction_law")) {
        e.friction_law = fl->choice<core::FrictionLaw::Kind>(
            "model", {{"scalar", core::FrictionLaw::Kind::constant},
                      {"swamee_jain", core::FrictionLaw::Kind::swamee_jain},
                      {"power", core::FrictionLaw::Kind::power}});
        e.friction_law_exponent = fl->number("exponent", e.friction_law_exponent, Range{0.0, 1.0});
        e.friction_law_exponent_std =
            fl->number("exponent_std", e.friction_law_exponent_std, Range{0.0, 1.0});
        fl->finish();
    }
    if ((e.adaptive_threshold || e.friction_law != core::FrictionLaw::Kind::constant) &&
        !e.learning) {
        d.fail("learning", "the adaptive threshold and a friction law need learning.enabled: true");
    }

    e.checks = {};
    if (auto checks = d.optional_map("checks")) {
        for (std::size_t i = 0; i < core::channel_count; ++i) {
            const std::string name(core::channel_name(static_cast<core::Channel>(i)));
            if (auto c = checks->optional_map(name)) e.checks[i] = load_check(*c);
        }
        checks->finish();
    }
    d.finish();
}

}  // namespace leakd::common
