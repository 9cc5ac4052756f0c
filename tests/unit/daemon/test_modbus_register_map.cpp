// The register image of a snapshot (docs/scada.md "Register map"): where each value lands, the
// float32 in both word orders, the scaled int16 with its quality, the flags and the valves.

#include <bit>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "leakd/daemon/modbus_register_map.hpp"

namespace {

namespace map = leakd::daemon::modbus_map;
using leakd::common::FloatWordOrder;
using leakd::core::EngineState;
using map::Quantity;

float float_at(const map::Image& im, std::uint16_t a, FloatWordOrder order) {
    const std::uint32_t hi =
        order == FloatWordOrder::high_first ? im.registers[a] : im.registers[a + 1];
    const std::uint32_t lo =
        order == FloatWordOrder::high_first ? im.registers[a + 1] : im.registers[a];
    return std::bit_cast<float>((hi << 16) | lo);
}

std::int16_t int_at(const map::Image& im, std::uint16_t a) {
    return static_cast<std::int16_t>(im.registers[a]);
}

leakd::daemon::Snapshot isolated_leak() {
    leakd::daemon::Snapshot s;
    s.cycle = 0x12345;
    s.t_s = 1234.56;
    s.sample.q_in_m3s = 4.9e-3;
    s.sample.q_out_m3s = 4.8e-3;
    s.sample.h_in_m = 6.75;
    s.sample.h_out_m = 1.32;
    s.estimate.state = EngineState::isolated;
    s.estimate.alarm_t_s = 1100.0;
    s.estimate.acknowledged = true;
    s.estimate.position_mean_m = 19.69;
    s.estimate.position_real_m = 15.90;
    s.estimate.position_ci95_m = 0.85;
    s.estimate.leak_flow_m3s = 1.0e-4;
    s.estimate.friction = 0.02125;
    s.estimate.phi = -1.03e-9;
    s.estimate.threshold = -1.0e-9;
    s.estimate.status[2] = leakd::core::ChannelStatus::spike;
    s.valve_count = 3;
    s.valve_percent = {100.0, 0.0, 0.0};
    s.valve_expires_t_s = {1500.0, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    return s;
}

TEST(ModbusRegisterMap, StateFlagsHeartbeatAndTime) {
    const auto im = map::image_of(isolated_leak(), FloatWordOrder::high_first, false);
    EXPECT_EQ(im.registers[map::state], 3);  // ISOLATED
    const std::uint16_t flags = im.registers[map::flags];
    EXPECT_TRUE(flags & (1u << map::flag_alarm));
    EXPECT_TRUE(flags & (1u << map::flag_acknowledged));
    EXPECT_TRUE(flags & (1u << map::flag_isolated));
    EXPECT_FALSE(flags & (1u << map::flag_fault));
    EXPECT_FALSE(flags & (1u << map::flag_stale));
    EXPECT_EQ(im.discrete[map::flag_alarm], 1);
    EXPECT_EQ(im.discrete[map::flag_fault], 0);
    EXPECT_EQ(im.registers[map::heartbeat], 0x2345);
    EXPECT_EQ((std::uint32_t{im.registers[map::cycle]} << 16) | im.registers[map::cycle + 1],
              0x12345u);
    EXPECT_EQ(
        (std::uint32_t{im.registers[map::plant_time]} << 16) | im.registers[map::plant_time + 1],
        12346u);  // 0.1 s
    EXPECT_EQ(im.registers[map::valve_count], 3);
    EXPECT_EQ(im.registers[map::map_version], 1);
    EXPECT_FALSE(flags & (1u << map::flag_learning_held));
}

TEST(ModbusRegisterMap, TheLearningHeldIsBitEightOfTheFlagsAndNoDiscreteInput) {
    auto s = isolated_leak();
    s.estimate.state = EngineState::monitoring;
    s.estimate.alarm_t_s = NAN;
    s.estimate.learning_held = true;
    // Discrete input 8 stays the first valve's test: 1 while it runs, 0 when none does.
    const auto testing = map::image_of(s, FloatWordOrder::high_first, false);
    EXPECT_EQ(testing.registers[map::flags] & (1u << map::flag_learning_held), 1u << 8);
    EXPECT_EQ(testing.discrete[map::first_valve_test_input], 1);
    s.valve_expires_t_s.fill(NAN);
    s.valve_count = 0;  // nor does the flag reach it where no valve is driven
    const auto idle = map::image_of(s, FloatWordOrder::high_first, false);
    EXPECT_EQ(idle.registers[map::flags] & (1u << map::flag_learning_held), 1u << 8);
    EXPECT_EQ(idle.discrete[map::first_valve_test_input], 0);
    EXPECT_EQ(map::first_valve_test_input, map::flag_learning_held);
}

TEST(ModbusRegisterMap, FloatsInBothWordOrdersAndScaledIntegersBeside) {
    for (auto order : {FloatWordOrder::high_first, FloatWordOrder::low_first}) {
        const auto im = map::image_of(isolated_leak(), order, false);
        const auto pos = map::quantity_address(Quantity::position_m);
        EXPECT_FLOAT_EQ(float_at(im, pos, order), 19.69f);
        EXPECT_EQ(int_at(im, pos + 2), 1969);  // cm
        EXPECT_EQ(im.registers[pos + 3], map::quality_ok);
        const auto real = map::quantity_address(Quantity::position_real_m);
        EXPECT_FLOAT_EQ(float_at(im, real, order), 15.90f);
        const auto flow = map::quantity_address(Quantity::leak_flow_m3s);
        EXPECT_EQ(int_at(im, flow + 2), 100);  // 1e-4 m3/s in 1e-6
        const auto q_in = map::quantity_address(Quantity::q_in_m3s);
        EXPECT_EQ(int_at(im, q_in + 2), 4900);
        const auto h_in = map::quantity_address(Quantity::h_in_m);
        EXPECT_EQ(int_at(im, h_in + 2), 675);
        const auto phi = map::quantity_address(Quantity::phi);
        EXPECT_EQ(int_at(im, phi + 2), -1030);
        EXPECT_FLOAT_EQ(float_at(im, phi, order), -1.03e-9f);
        const auto f = map::quantity_address(Quantity::friction);
        EXPECT_EQ(int_at(im, f + 2), 2125);
    }
}

TEST(ModbusRegisterMap, NotAvailableAndClipped) {
    auto s = isolated_leak();
    s.estimate.position_ci95_m = NAN;
    s.estimate.leak_flow_m3s = 0.05;  // 50 L/s: beyond the int16's 32.7 L/s
    const auto im = map::image_of(s, FloatWordOrder::high_first, false);
    const auto ci = map::quantity_address(Quantity::position_ci95_m);
    EXPECT_TRUE(std::isnan(float_at(im, ci, FloatWordOrder::high_first)));
    EXPECT_EQ(im.registers[ci + 2], 0x8000);
    EXPECT_EQ(im.registers[ci + 3], map::quality_not_available);
    const auto flow = map::quantity_address(Quantity::leak_flow_m3s);
    EXPECT_EQ(int_at(im, flow + 2), 32767);
    EXPECT_EQ(im.registers[flow + 3], map::quality_clipped);
    EXPECT_FLOAT_EQ(float_at(im, flow, FloatWordOrder::high_first), 0.05f);
}

TEST(ModbusRegisterMap, ChannelStatusesAndTemperatures) {
    auto s = isolated_leak();
    auto im = map::image_of(s, FloatWordOrder::high_first, false);
    EXPECT_EQ(im.registers[map::first_channel_status + 2],
              static_cast<std::uint16_t>(leakd::core::ChannelStatus::spike));
    EXPECT_EQ(im.registers[map::first_channel_status + 4], map::temperature_not_measured);
    s.sample.t_in_c = 14.25;
    im = map::image_of(s, FloatWordOrder::high_first, true);
    EXPECT_EQ(im.registers[map::first_channel_status + 4], 0);
    EXPECT_EQ(im.registers[map::first_channel_status + 5], 8);  // t_out NaN: not_finite
    EXPECT_EQ(int_at(im, map::quantity_address(Quantity::t_in_c) + 2), 1425);
}

TEST(ModbusRegisterMap, ValvesAndFault) {
    auto s = isolated_leak();
    s.estimate.state = EngineState::fault;
    s.estimate.fault_mask = 0b0100;
    s.safe_reason = leakd::daemon::SafeReason::daq_failures;
    const auto im = map::image_of(s, FloatWordOrder::high_first, false);
    EXPECT_FLOAT_EQ(float_at(im, map::first_valve, FloatWordOrder::high_first), 100.0f);
    EXPECT_EQ(im.registers[map::first_valve + 2], 10000);
    EXPECT_EQ(im.registers[map::first_valve + 3], 1);  // its test runs
    EXPECT_EQ(im.registers[map::first_valve + map::valve_stride + 3], 0);
    EXPECT_EQ(im.discrete[map::first_valve_test_input], 1);
    EXPECT_EQ(im.coils[map::first_valve_coil], 1);
    EXPECT_EQ(im.coils[map::coil_acknowledge], 0);
    EXPECT_TRUE(im.registers[map::flags] & (1u << map::flag_fault));
    EXPECT_TRUE(im.registers[map::flags] & (1u << map::flag_outputs_safe));
    EXPECT_EQ(im.registers[map::fault_mask], 0b0100);
    EXPECT_EQ(im.registers[map::safe_reason], 1);
    auto stale = im;
    map::mark_stale(stale);
    EXPECT_TRUE(stale.registers[map::flags] & (1u << map::flag_stale));
    EXPECT_EQ(stale.discrete[map::flag_stale], 1);
}

}  // namespace
