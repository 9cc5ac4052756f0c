// The plant against TSNet, an independent MOC simulator (tests/data/tsnet/README.md, copied
// from shared/reference/tsnet): the same setup, traces compared sample by sample.
//
// Tolerances: both are first-order MOC schemes with Courant number 1 on the same grid
// (51 reaches, Δt = 1/216 s), so the traces agree closely: observed, 1.1 mm in the outlet head
// and 9e-8 m³/s in the inlet flow for the closure (the largest differences come during the
// closure, where TSNet evaluates friction at the new velocity), 2e-5 m and 5e-9 m³/s for the
// leak. The bounds are about 5× those, leaving room for TSNet's known limits (README): an
// initial state from EPANET in single precision (≈1e-5 m, 2e-8 m³/s) and its friction at a
// closing valve. A plant with a wrong wave speed, friction term or boundary misses them by
// orders of magnitude (1 % off in b shifts the front by a step: 0.25 m during this closure).
// TSNet's outlet "demand" is pressure-dependent (an orifice, Q ∝ √H: its final outlet flow
// is 4.53957 L/s, not 4.6), so it is modelled here by the plant's valve boundary with no
// closure, which is exactly that.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

struct Comparison {
    double max_dh = 0.0;  ///< |Δh_out| over the whole trace
    double max_dq = 0.0;  ///< max of |Δq_in|, |Δq_out| over the whole trace
    double peak_h = -1e9;
    double peak_t = 0.0;
};

/// Runs the plant along the trace's time column and compares.
template <class Extra>
Comparison compare(Plant& p, const std::vector<test::TraceRow>& ref, Extra&& extra) {
    Comparison c;
    for (const auto& r : ref) {
        p.advance_to(r.t_s + 0.5 * p.step_s());  // the CSV rounds times to 1e-9 s
        const Truth& t = p.truth();
        EXPECT_NEAR(t.t_s, r.t_s, 1e-8);
        EXPECT_DOUBLE_EQ(t.h_in_m, r.h_in_m);  // the reservoir
        c.max_dh = std::max(c.max_dh, std::abs(t.h_out_m - r.h_out_m));
        c.max_dq = std::max(
            {c.max_dq, std::abs(t.q_in_m3s - r.q_in_m3s), std::abs(t.q_out_m3s - r.q_out_m3s)});
        if (t.h_out_m > c.peak_h) {
            c.peak_h = t.h_out_m;
            c.peak_t = t.t_s;
        }
        extra(p, r);
    }
    return c;
}

TEST(TsNet, WaterHammerValveClosure) {
    const auto ref = test::load_trace("water-hammer-valve-closure-1s.csv");
    ASSERT_GT(ref.size(), 10000u);
    PlantConfig cfg = test::tsnet_config();
    cfg.downstream.closure = {ClosureSpec::Law::linear_flow, 1.0, 1.0, 1.0};
    Plant p(cfg, Scenario{});
    ASSERT_NEAR(p.step_s(), ref[1].t_s - ref[0].t_s, 1e-9);
    const Comparison c = compare(p, ref, [](const Plant&, const test::TraceRow&) {});

    // The README's figures: peak 28.336 m at 1.4722 s.
    EXPECT_NEAR(c.peak_h, 28.336, 0.01);
    EXPECT_NEAR(c.peak_t, 1.4722, 0.5 * p.step_s());
    EXPECT_LT(c.max_dh, 0.005);  // all 60 s: the peak, the first periods and the slow decay
    EXPECT_LT(c.max_dq, 5e-7);
}

TEST(TsNet, EmitterLeakAt20m) {
    const auto ref = test::load_trace("leak-at-20m-emitter.csv");
    ASSERT_GT(ref.size(), 10000u);
    PlantConfig cfg = test::tsnet_config();  // outlet: TSNet's pressure-dependent demand
    Scenario s;
    LeakEvent e;
    e.t_s = 1.0;
    e.position_m = 20.0;
    e.emitter_coeff = 2.0e-4;
    e.opening_s = 0.1;
    s.leaks.push_back(e);
    Plant p(cfg, s);
    ASSERT_DOUBLE_EQ(p.truth().leaks[0].position_m, 20.0);  // node 12 of 51
    const std::size_t node = p.truth().leaks[0].node;

    double dip = 1e9;
    double dip_t = 0.0;
    const Comparison c = compare(p, ref, [&](const Plant& plant, const test::TraceRow&) {
        const double h = plant.heads()[node];
        if (h < dip) {
            dip = h;
            dip_t = plant.time_s();
        }
    });
    const Truth& t = p.truth();
    // README: final leak 0.40871 L/s, inlet 4.94828 L/s, outlet 4.53957 L/s; the 20 m node
    // dips to 2.447 m at 1.111 s and settles at 4.176 m.
    EXPECT_NEAR(t.leak_flow_m3s, 0.40871e-3, 0.001 * 0.40871e-3);
    EXPECT_NEAR(t.q_in_m3s, 4.94828e-3, 2e-8);
    EXPECT_NEAR(t.q_out_m3s, 4.53957e-3, 2e-8);
    EXPECT_NEAR(dip, 2.447, 0.005);
    EXPECT_NEAR(dip_t, 1.111, 0.005);
    EXPECT_NEAR(p.heads()[node], 4.176, 0.002);
    EXPECT_LT(c.max_dh, 1e-4);
    EXPECT_LT(c.max_dq, 2.5e-8);
}

}  // namespace
}  // namespace leakd::plant
