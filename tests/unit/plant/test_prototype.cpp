// The prototype's defaults (docs/algorithm.md "The prototype", "Experiment 1") and the plant's
// behaviour over a scenario: pump ramps, leaks and their truth, valves, stepping, determinism.

#include <cmath>

#include <gtest/gtest.h>

#include "leakd/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace leakd::plant {
namespace {

Truth steady_at(double speed) {
    Scenario s;
    s.pump = {{0.0, speed}};
    Plant p(test::prototype_config(), s);
    p.advance(1.0);
    return p.truth();
}

TEST(Prototype, OperatingPointsOfThePaper) {
    // 4.6 L/s at speed 0.80 and 4.9 L/s at 0.86; Hin − Hout ≈ 3.1 m and ≈ 3.45 m.
    const Truth a = steady_at(0.80);
    EXPECT_NEAR(a.q_in_m3s, 0.0046, 0.005 * 0.0046);
    EXPECT_NEAR(a.h_in_m - a.h_out_m, 3.1, 0.05);
    const Truth b = steady_at(0.86);
    EXPECT_NEAR(b.q_in_m3s, 0.0049, 0.005 * 0.0049);
    EXPECT_NEAR(b.h_in_m - b.h_out_m, 3.45, 0.05);
}

TEST(Prototype, FrictionNearThePapers) {
    // 0.02144 before the operating-point change (docs/algorithm.md "Experiment 1"); it falls as the
    // flow rises.
    const Truth a = steady_at(0.80);
    EXPECT_NEAR(a.mean_friction, 0.0214, 0.005 * 0.0214);
    const Truth b = steady_at(0.86);
    EXPECT_LT(b.mean_friction, a.mean_friction);
    EXPECT_NEAR(b.mean_friction, 0.0212, 0.01 * 0.0212);
}

TEST(Prototype, FrictionBeforeAndAfterAnOperatingPointChange) {
    Scenario s;
    s.pump = {{0.0, 0.80}, {200.0, 0.86}};
    LeakEvent e;
    e.t_s = 600.0;
    e.position_m = 20.0;
    e.flow_m3s = 1.0e-4;
    s.leaks.push_back(e);
    Plant p(test::prototype_config(), s);
    const Truth& t = p.truth();
    ASSERT_EQ(t.friction_before_set_point.size(), 2u);
    EXPECT_TRUE(std::isnan(t.friction_before_set_point[1]));
    p.advance(700.0);
    EXPECT_NEAR(t.friction_before_set_point[0], steady_at(0.80).mean_friction, 1e-12);
    EXPECT_NEAR(t.friction_before_set_point[1], steady_at(0.80).mean_friction, 1e-9);
    EXPECT_NEAR(t.leaks[0].friction_before, steady_at(0.86).mean_friction, 1e-8);
    EXPECT_LT(t.leaks[0].friction_before, t.friction_before_set_point[1]);
}

TEST(Prototype, HeadsWithinTheSensorsRangeOverTheSpeedRange) {
    for (double speed : {0.70, 0.80, 0.90, 1.00}) {
        const Truth t = steady_at(speed);
        EXPECT_GT(t.h_out_m, 0.5) << speed;
        EXPECT_LT(t.h_in_m, 6.8) << speed;  // 0–7 m, with room for noise and transients
        EXPECT_LT(t.q_in_m3s, 0.006) << speed;
    }
}

TEST(Prototype, GridOfThePrototype) {
    Scenario s;
    s.pump = {{0.0, 0.8}};
    Plant p(test::prototype_config(), s);
    EXPECT_EQ(p.reaches(), 68);
    EXPECT_DOUBLE_EQ(p.reach_length_m(), 1.25);
    EXPECT_NEAR(p.wave_speed_ms(), 360.4, 0.1);  // docs/algorithm.md (3) with E = 1.38 GPa
    EXPECT_DOUBLE_EQ(p.step_s(), 1.25 / p.wave_speed_ms());
    EXPECT_EQ(p.heads().size(), 69u);
}

TEST(Prototype, PumpRampsToItsSetPoint) {
    Scenario s;
    s.pump = {{0.0, 0.80}, {10.0, 0.86}};
    Plant p(test::prototype_config(), s);
    p.advance(10.0 + 1.5);  // 50 s from 0 to full speed: 0.06 takes 3 s
    EXPECT_NEAR(p.truth().pump_speed, 0.80 + 0.06 * 1.5 / 3.0, 2e-3);
    p.advance(2.0);
    EXPECT_DOUBLE_EQ(p.truth().pump_speed, 0.86);
}

TEST(Prototype, AdvanceTakesWholeStepsAndCarriesTheRest) {
    Scenario s;
    s.pump = {{0.0, 0.8}};
    Plant p(test::prototype_config(), s);
    const double dt = p.step_s();
    for (int i = 1; i <= 1000; ++i) {
        p.advance(0.118);
        const double requested = 0.118 * i;
        const double steps = p.time_s() / dt;
        EXPECT_NEAR(steps, std::round(steps), 1e-6);
        EXPECT_LE(p.time_s(), requested + 1e-9);
        EXPECT_GT(p.time_s(), requested - dt);
    }
}

TEST(Prototype, LeakByFlowAtItsNearestNode) {
    Scenario s;
    s.pump = {{0.0, 0.86}};
    LeakEvent e;
    e.t_s = 10.0;
    e.position_m = 20.3;  // nearest node: 16 of 68, at 20.0 m
    e.flow_m3s = 1.0e-4;
    e.opening_s = 30.0;
    s.leaks.push_back(e);
    Plant p(test::prototype_config(), s);
    const LeakTruth& lt = p.truth().leaks[0];
    EXPECT_EQ(lt.node, 16u);
    EXPECT_DOUBLE_EQ(lt.position_m, 20.0);
    EXPECT_DOUBLE_EQ(lt.requested_position_m, 20.3);
    EXPECT_FALSE(lt.started);
    const double head_before = p.heads()[16];
    p.advance(9.9);
    EXPECT_EQ(p.truth().leak_flow_m3s, 0.0);
    p.advance(0.2);
    EXPECT_TRUE(lt.started);
    EXPECT_DOUBLE_EQ(lt.start_s, 10.0);
    EXPECT_NEAR(lt.nominal_flow_m3s, 1.0e-4, 1e-12);  // at the head just before it opened
    EXPECT_NEAR(lt.coefficient, 1.0e-4 / std::sqrt(head_before), 1e-12);
    p.advance(14.9);  // halfway through the 30 s ramp
    EXPECT_NEAR(lt.opening, 0.5, 2e-3);
    p.advance(120.0);
    EXPECT_DOUBLE_EQ(lt.opening, 1.0);
    // The leak lowers the head it sees, so it settles a little below its nominal flow.
    EXPECT_LT(lt.flow_m3s, 1.0e-4);
    EXPECT_GT(lt.flow_m3s, 0.97e-4);
    EXPECT_NEAR(lt.full_flow_m3s, lt.flow_m3s, 1e-15);
    EXPECT_NEAR(p.truth().leak_flow_m3s, p.truth().q_in_m3s - p.truth().q_out_m3s, 1e-9);
}

TEST(Prototype, LeakThroughAValveFollowsItsActuator) {
    Scenario s;
    s.pump = {{0.0, 0.86}};
    LeakEvent e;
    e.t_s = 5.0;
    e.valve = "V-2";
    e.open_percent = 100.0;
    s.leaks.push_back(e);
    Plant p(test::prototype_config(), s);
    EXPECT_EQ(p.truth().leaks[0].valve, 1);
    EXPECT_DOUBLE_EQ(p.truth().leaks[0].position_m, 42.5);  // node 34, nearest to 42.0 m
    p.advance(5.0 + 15.0);                                  // half the 30 s stroke
    EXPECT_NEAR(p.truth().valve_opening[1], 0.5, 2e-3);
    p.advance(60.0);
    EXPECT_DOUBLE_EQ(p.truth().valve_opening[1], 1.0);
    const double flow = p.truth().leaks[0].flow_m3s;
    EXPECT_NEAR(flow, 5.0e-5 * std::sqrt(p.heads()[34]), 1e-12);
    EXPECT_NEAR(p.truth().valve_flow_m3s[1], flow, 0.0);
    EXPECT_GT(flow, 0.8e-4);  // about 1e-4 at V-1; V-2 sees a lower head
    EXPECT_LT(flow, 1.1e-4);
}

TEST(Prototype, CommandedValveOpensAndCloses) {
    Scenario s;
    s.pump = {{0.0, 0.8}};
    Plant p(test::prototype_config(), s);
    const auto v3 = p.valve_index("V-3");
    ASSERT_TRUE(v3.has_value());
    EXPECT_FALSE(p.valve_index("V-9").has_value());
    p.command_valve(*v3, 40.0);
    p.advance(30.0);
    EXPECT_NEAR(p.truth().valve_opening[*v3], 0.4, 1e-9);
    EXPECT_GT(p.truth().leak_flow_m3s, 0.0);
    p.command_valve(*v3, 0.0);
    p.advance(30.0);
    EXPECT_DOUBLE_EQ(p.truth().valve_opening[*v3], 0.0);
    p.advance(60.0);
    EXPECT_NEAR(p.truth().q_in_m3s, p.truth().q_out_m3s, 1e-9);
    p.command_valve(99, 50.0);  // ignored
}

TEST(Prototype, SameSeedSameRunOtherSeedOtherNoise) {
    auto run = [](std::uint64_t seed) {
        Scenario s;
        s.seed = seed;
        s.pump = {{0.0, 0.8}, {20.0, 0.86}};
        LeakEvent e;
        e.t_s = 30.0;
        e.position_m = 42.0;
        e.flow_m3s = 1e-4;
        s.leaks.push_back(e);
        s.faults.push_back(
            {.t_s = 40.0, .duration_s = 10.0, .channel = Channel::q_out, .kind = FaultKind::spike});
        Plant p(test::prototype_config(), s);
        std::vector<double> out;
        for (int i = 0; i < 500; ++i) {
            p.advance(0.118);
            const SensorFrame f = p.sensors();
            for (std::size_t c = 0; c < channel_count; ++c) {
                out.push_back(f.current_ma[c]);
                out.push_back(f.measured[c]);
            }
        }
        return out;
    };
    const auto a = run(7);
    const auto b = run(7);
    const auto c = run(8);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

TEST(Prototype, ConfigurationErrorsNameTheKey) {
    Scenario s;
    s.pump = {{0.0, 0.8}};
    PlantConfig c = test::prototype_config();
    c.reaches = 1;
    try {
        Plant p(c, s);
        FAIL() << "expected a PlantError";
    } catch (const PlantError& e) {
        EXPECT_EQ(e.key(), "plant.reaches");
    }
    LeakEvent e;
    e.valve = "V-7";
    s.leaks.push_back(e);
    try {
        Plant p(test::prototype_config(), s);
        FAIL() << "expected a PlantError";
    } catch (const PlantError& err) {
        EXPECT_EQ(err.key(), "leaks[0].valve");
    }
    EXPECT_THROW(Plant(test::prototype_config(), Scenario{}), PlantError);  // a pump, no speed
}

}  // namespace
}  // namespace leakd::plant
