// Engine step cost (issue 2 target: N = 2 under 1 µs per step, cost linear in N), and the cost
// of the methods beyond the paper after the alarm (issue 4: within the real-time budget).
// Run: build/release/tests/bench/bench_engine

#include <cmath>

#include <benchmark/benchmark.h>

#include "core_test_support.hpp"
#include "leakd/core/engine.hpp"

namespace {

using leakd::core::Engine;
using leakd::core::EngineConfig;
using leakd::core::EngineState;

leakd::core::Sample noisy(const EngineConfig& cfg, long k, double q_in, double q_out) {
    // Noise-like variation so that nothing is constant-folded or stuck.
    const double w = 1e-6 * std::sin(0.37 * static_cast<double>(k));
    return leakd::test::steady_sample(static_cast<double>(k) * cfg.sample_period_s, q_in + w,
                                      q_out - w, 5.0 + w, 2.0 - w);
}

EngineConfig improved(EngineConfig cfg) {
    cfg.learning = true;
    cfg.learning_time_constant_s = 30.0;
    cfg.learning_delay_s = 5.0;
    cfg.steadiness_block_s = 2.0;  // decided within the delay
    cfg.threshold_min_s = 10.0;
    cfg.learning_min_s = 10.0;
    cfg.adaptive_threshold = true;
    cfg.friction_law = leakd::core::FrictionLaw::Kind::swamee_jain;
    cfg.isolation_method = leakd::core::IsolationMethod::steady_state;
    cfg.isolation_settle_s = 1.0;
    return cfg;
}

/// The timed loop: steady samples at flow q.
void steady_steps(benchmark::State& state, Engine& engine, const EngineConfig& cfg, double q) {
    long k = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(engine.step(noisy(cfg, k, q, q)));
        ++k;
    }
    state.SetItemsProcessed(state.iterations());
}

/// Before the alarm: MONITORING (the paper's scheme), as in steady operation.
void BM_EngineStep(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    auto cfg = leakd::test::prototype_engine(n);
    cfg.startup_s = 1.0;
    Engine engine(cfg);
    const double q = leakd::test::dw_flow(cfg.pipe, 0.021, 5.0, 2.0);
    steady_steps(state, engine, cfg, q);
    state.SetComplexityN(n);
}
BENCHMARK(BM_EngineStep)->Arg(2)->Arg(10)->Arg(100)->Arg(1000)->Complexity(benchmark::oN);

/// After the alarm (LEAK/ISOLATED), arg 1: 0 = the paper's scheme, 1 = learning, the friction
/// law per reach and steady-state isolation.
void BM_EngineStepAfterAlarm(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    auto cfg = leakd::test::prototype_engine(n);
    cfg.startup_s = 1.0;
    if (state.range(1) == 1) cfg = improved(cfg);
    Engine engine(cfg);
    const double q = leakd::test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    long k = 0;
    const long warm = std::lround(120.0 / cfg.sample_period_s);  // the learnt threshold engages
    for (; k < warm; ++k)
        engine.step(noisy(cfg, k, q, q));
    while (engine.state() != EngineState::leak && k < 20 * warm) {
        engine.step(noisy(cfg, k, q + 5e-5, q - 5e-5));
        ++k;
    }
    if (engine.state() != EngineState::leak) {
        state.SkipWithError("no alarm");
        return;
    }
    for (auto _ : state) {
        benchmark::DoNotOptimize(engine.step(noisy(cfg, k, q + 5e-5, q - 5e-5)));
        ++k;
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EngineStepAfterAlarm)->ArgsProduct({{2, 100}, {0, 1}});

/// Grids with sub-steps (docs/algorithm.md, "The grid"), MONITORING: arg 0 the WHUT bench
/// (144 m, b = 1 380 m/s, 10 Hz: auto gives N = 20, M = 19), arg 1 a 10 km line at b = 1 200 m/s
/// sampled at 1 s (N = 25, M = 3).
void BM_EngineStepSubSteps(benchmark::State& state) {
    auto cfg = leakd::test::prototype_engine(2);
    cfg.pipe.wave_speed_ms = state.range(0) == 0 ? 1380.0 : 1200.0;
    cfg.pipe.length_m = state.range(0) == 0 ? 144.0 : 10000.0;
    cfg.pipe.diameter_m = state.range(0) == 0 ? 0.042 : 0.3;
    cfg.position_map = {{0.0, 0.0}, {cfg.pipe.length_m, cfg.pipe.length_m}};
    cfg.reaches = leakd::core::auto_reaches;
    cfg.sample_period_s = state.range(0) == 0 ? 0.1 : 1.0;
    cfg.startup_s = 1.0;
    const leakd::core::DerivedPipe d = leakd::core::validate(cfg);
    state.SetLabel("N=" + std::to_string(d.reaches) + " M=" + std::to_string(d.substeps));
    Engine engine(cfg);
    const double q = leakd::test::dw_flow(cfg.pipe, 0.021, 5.0, 2.0);
    steady_steps(state, engine, cfg, q);
}
BENCHMARK(BM_EngineStepSubSteps)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
