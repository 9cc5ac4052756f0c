// Plant::advance, sensors() and truth() must not allocate: counted with a replaced global
// operator new over a run that starts leaks, moves valves and the pump, and goes through
// every kind of fault.

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

TEST(PlantAllocation, AdvanceAllocatesNothing) {
    Scenario s;
    s.pump = {{0.0, 0.8}, {5.0, 0.86}, {20.0, 0.75}};
    LeakEvent a;
    a.t_s = 3.0;
    a.position_m = 30.0;
    a.flow_m3s = 1e-4;
    a.opening_s = 2.0;
    LeakEvent b;
    b.t_s = 6.0;
    b.valve = "V-1";
    s.leaks = {a, b};
    const Channel ch[] = {Channel::q_in, Channel::q_out, Channel::h_in, Channel::h_out,
                          Channel::q_in};
    const FaultKind kinds[] = {FaultKind::open_loop, FaultKind::short_circuit, FaultKind::stuck,
                               FaultKind::spike, FaultKind::drift};
    for (int i = 0; i < 5; ++i)
        s.faults.push_back(
            {.t_s = 2.0 + 3.0 * i, .duration_s = 2.0, .channel = ch[i], .kind = kinds[i]});
    Plant p(test::prototype_config(), s);  // allocates here, before counting

    double sum = 0.0;
    g_allocations = 0;
    g_counting = true;
    for (int i = 0; i < 300; ++i) {  // 35 s
        p.advance(0.118);
        if (i == 50) p.command_valve(2, 60.0);
        const SensorFrame f = p.sensors();
        sum += f.current_ma[0] + p.truth().leak_flow_m3s + p.heads()[3];
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << "advance/sensors/truth allocated";
    EXPECT_TRUE(p.truth().leaks[0].started && p.truth().leaks[1].started);
    EXPECT_GT(sum, 0.0);
}

TEST(PlantAllocation, CounterSeesAnAllocation) {
    g_allocations = 0;
    g_counting = true;
    auto* v = new std::vector<int>(10);
    g_counting = false;
    delete v;
    EXPECT_GE(g_allocations.load(), 1);
}

}  // namespace
}  // namespace leakd::plant
