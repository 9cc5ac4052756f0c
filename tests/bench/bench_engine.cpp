// Engine step cost for N = 2, 10, 100, 1000 reaches (issue 2 target: N = 2 under 1 µs).
// Run: build/release/tests/bench/bench_engine

#include <benchmark/benchmark.h>

#include <cmath>

#include "core_test_support.hpp"
#include "leakd/core/engine.hpp"

namespace {

void BM_EngineStep(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    auto cfg = leakd::test::prototype_engine(n);
    cfg.startup_s = 1.0;
    leakd::core::Engine engine(cfg);
    const double q = leakd::test::dw_flow(cfg.pipe, 0.021, 5.0, 2.0);
    long k = 0;
    for (auto _ : state) {
        // Noise-like variation so that nothing is constant-folded or stuck.
        const double w = 1e-6 * std::sin(0.37 * static_cast<double>(k));
        auto s = leakd::test::steady_sample(static_cast<double>(k) * cfg.sample_period_s, q + w,
                                            q - w, 5.0 + w, 2.0 - w);
        benchmark::DoNotOptimize(engine.step(s));
        ++k;
    }
    state.SetItemsProcessed(state.iterations());
    state.SetComplexityN(n);
}

BENCHMARK(BM_EngineStep)->Arg(2)->Arg(10)->Arg(100)->Arg(1000)->Complexity(benchmark::oN);

}  // namespace

BENCHMARK_MAIN();
