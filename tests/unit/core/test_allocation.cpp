// step() must not allocate: counted with a replaced global operator new, and with Eigen's
// EIGEN_RUNTIME_NO_MALLOC guard, through every state (start, monitoring, alarm, isolation,
// fault, recovery, ack, rearm) and for N = 2 and N = 100.

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <tuple>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "core_test_support.hpp"
#include "counting_new.hpp"
#include "leakd/core/engine.hpp"

namespace {

/// (reaches, the improved methods instead of the paper's); negative reaches: that many with
/// three model sub-steps per sample (docs/algorithm.md, "The grid").
class NoAllocation : public testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(NoAllocation, StepAllocatesNothingInAnyState) {
    const int reaches = std::get<0>(GetParam());
    auto cfg = leakd::test::prototype_engine(std::abs(reaches));
    if (reaches < 0) cfg.sample_period_s *= 3.0;
    if (std::get<1>(GetParam())) {
        cfg.learning = true;
        cfg.learning_time_constant_s = 5.0;
        cfg.learning_delay_s = 2.0;
        cfg.steadiness_block_s = 0.5;  // decided within the delay
        cfg.threshold_min_s = 5.0;
        cfg.learning_min_s = 5.0;
        cfg.adaptive_threshold = true;
        cfg.friction_law = leakd::core::FrictionLaw::Kind::swamee_jain;
        cfg.isolation_method = leakd::core::IsolationMethod::steady_state;
        // Level batches of 1 s, so that they close, and the friction law's exponent is learnt
        // across the flow's step below (LeakFreeLearner::learn_exponent, in the loop).
        cfg.learning_correlation_s = 1.0;
        cfg.learning_shape_time_constant_s = 2.0;
        cfg.steadiness_holdoff_s = 1.0;
    }
    cfg.startup_s = 5.0;
    cfg.isolation_settle_s = 2.0;
    cfg.isolation_window = 20;
    cfg.isolation_shifts = 3;
    cfg.checks[0].max_step = 1.0;
    cfg.checks[0].stuck_samples = 1000;
    ASSERT_EQ(leakd::core::validate(cfg).substeps, reaches < 0 ? 3 : 1);
    leakd::core::Engine engine(cfg);  // allocates here, before counting
    const double q = leakd::test::dw_flow(cfg.pipe, 0.019, 5.0, 2.0);
    const double dt = cfg.sample_period_s;

    bool saw[5] = {};
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
    long k = 0;
    auto run = [&](double seconds, double dq_in, double dq_out, bool fault) {
        const long n = std::lround(seconds / dt);
        for (long i = 0; i < n; ++i, ++k) {
            // A wobble far below the leak, so that the stuck check sees a live signal.
            const double w = 1e-9 * std::sin(0.7 * static_cast<double>(k));
            auto s = leakd::test::steady_sample(k * dt, q + dq_in + w, q + dq_out + w, 5.0, 2.0);
            if (fault) s.status[2] = leakd::core::ChannelStatus::open_loop;
            const auto e = engine.step(s);
            saw[static_cast<int>(e.state)] = true;
        }
    };
    run(60, 0, 0, false);        // STARTING, MONITORING
    run(40, 2e-4, 2e-4, false);  // an operating-point change: the flows up 4 %, the heads not
    if (std::get<1>(GetParam())) {
        EXPECT_TRUE(std::isfinite(engine.learnt().exponent_learnt)) << "no exponent was learnt";
        EXPECT_NE(engine.learnt().exponent_shift, 0.0);
    }
    // A leak whose residuals are symmetric, so that adaptation cannot absorb them at any N.
    run(95, 5e-5, -5e-5, false);  // LEAK, ISOLATED
    engine.acknowledge();
    run(6, 5e-5, -5e-5, true);  // FAULT with the alarm kept
    run(6, 0, 0, false);        // recovery
    engine.rearm();
    run(35, 0, 0, false);
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;

    EXPECT_EQ(g_allocations.load(), 0) << "step() allocated";
    for (int s = 0; s < 5; ++s)
        EXPECT_TRUE(saw[s]) << "state " << s << " not exercised";
}

INSTANTIATE_TEST_SUITE_P(ReachesAndMethods, NoAllocation,
                         testing::Combine(testing::Values(2, 100, -4), testing::Bool()));

TEST(NoAllocationSelfCheck, CounterSeesAnAllocation) {
    // The counter must be able to fail: a vector growth is counted.
    g_allocations = 0;
    g_counting = true;
    auto* v = new std::vector<int>(10);
    g_counting = false;
    delete v;
    EXPECT_GE(g_allocations.load(), 1);
}

}  // namespace
