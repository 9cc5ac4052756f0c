// The register image of docs/scada.md "Register map" (modbus_register_map.hpp).

#include "leakd/daemon/modbus_register_map.hpp"

#include <bit>
#include <cmath>

namespace leakd::daemon::modbus_map {
namespace {

void put_u32(std::uint16_t* at, std::uint32_t v, common::FloatWordOrder order) {
    const auto hi = static_cast<std::uint16_t>(v >> 16);
    const auto lo = static_cast<std::uint16_t>(v & 0xffffu);
    at[0] = order == common::FloatWordOrder::high_first ? hi : lo;
    at[1] = order == common::FloatWordOrder::high_first ? lo : hi;
}

double value_of(const Snapshot& s, Quantity q) {
    const core::Estimate& e = s.estimate;
    switch (q) {
        case Quantity::position_m:
            return e.position_mean_m;
        case Quantity::position_real_m:
            return e.position_real_m;
        case Quantity::position_ci95_m:
            return e.position_ci95_m;
        case Quantity::leak_flow_m3s:
            return e.leak_flow_m3s;
        case Quantity::q_in_m3s:
            return s.sample.q_in_m3s;
        case Quantity::q_out_m3s:
            return s.sample.q_out_m3s;
        case Quantity::h_in_m:
            return s.sample.h_in_m;
        case Quantity::h_out_m:
            return s.sample.h_out_m;
        case Quantity::t_in_c:
            return s.sample.t_in_c;
        case Quantity::t_out_c:
            return s.sample.t_out_c;
        case Quantity::friction:
            return e.friction;
        case Quantity::phi:
            return e.phi;
        case Quantity::threshold:
            return e.threshold;
        case Quantity::count:
            break;
    }
    return Snapshot::none;
}

void set_flag(Image& image, unsigned bit, bool on) {
    if (!on) return;
    image.registers[flags] = static_cast<std::uint16_t>(image.registers[flags] | (1u << bit));
    if (bit < flag_count) image.discrete[bit] = 1;
}

}  // namespace

double scale(Quantity q) {
    switch (q) {
        case Quantity::position_m:
        case Quantity::position_real_m:
        case Quantity::position_ci95_m:
            return 100.0;  // cm: 327 m at most
        case Quantity::leak_flow_m3s:
        case Quantity::q_in_m3s:
        case Quantity::q_out_m3s:
            return 1.0e6;  // mL/s: 32.7 L/s at most
        case Quantity::h_in_m:
        case Quantity::h_out_m:
        case Quantity::t_in_c:
        case Quantity::t_out_c:
            return 100.0;  // cm: 327 m at most; 0.01 °C
        case Quantity::friction:
            return 1.0e5;
        case Quantity::phi:
        case Quantity::threshold:
            return 1.0e12;  // (mm³/s)²·1e6: −6e-9 (m³/s)² is −6000
        case Quantity::count:
            break;
    }
    return 1.0;
}

void put_float(std::uint16_t* at, double value, common::FloatWordOrder order) {
    put_u32(at, std::bit_cast<std::uint32_t>(static_cast<float>(value)), order);
}

Scaled scaled(double value, double scale) {
    if (!std::isfinite(value)) return {0x8000u, quality_not_available};
    const double v = std::round(value * scale);
    if (v > 32767.0) return {32767u, quality_clipped};
    if (v < -32767.0) return {static_cast<std::uint16_t>(-32767 & 0xffff), quality_clipped};
    return {static_cast<std::uint16_t>(static_cast<std::int16_t>(v)), quality_ok};
}

Image image_of(const Snapshot& s, common::FloatWordOrder order, bool measures_temperature) {
    Image image;
    auto& r = image.registers;
    const core::Estimate& e = s.estimate;
    r[state] = static_cast<std::uint16_t>(e.state);
    r[heartbeat] = static_cast<std::uint16_t>(s.cycle & 0xffffu);
    r[fault_mask] = e.fault_mask;
    r[safe_reason] = static_cast<std::uint16_t>(s.safe_reason);
    r[valve_count] = s.valve_count;
    const double tenths = std::round(s.t_s * 10.0);
    put_u32(&r[plant_time],
            tenths > 0 && tenths < 4294967295.0 ? static_cast<std::uint32_t>(tenths) : 0u, order);
    put_u32(&r[cycle], static_cast<std::uint32_t>(s.cycle & 0xffffffffu), order);
    r[map_version] = 1;

    const bool alarm = e.state == core::EngineState::leak ||
                       e.state == core::EngineState::isolated || std::isfinite(e.alarm_t_s);
    set_flag(image, flag_alarm, alarm);
    set_flag(image, flag_acknowledged, alarm && e.acknowledged);
    set_flag(image, flag_fault, e.state == core::EngineState::fault || e.fault_mask != 0);
    set_flag(image, flag_outputs_safe, s.safe_reason != SafeReason::none);
    set_flag(image, flag_isolated, e.state == core::EngineState::isolated);
    set_flag(image, flag_daq_parked, s.daq_parked);
    set_flag(image, flag_position_outside, e.position_outside);
    set_flag(image, flag_learning_held, e.learning_held);

    for (std::size_t i = 0; i < quantity_count; ++i) {
        const auto q = static_cast<Quantity>(i);
        std::uint16_t* at = &r[quantity_address(q)];
        const double v = value_of(s, q);
        put_float(at, v, order);
        const Scaled sc = scaled(v, scale(q));
        at[2] = sc.value;
        at[3] = sc.quality;
    }

    for (std::size_t c = 0; c < core::channel_count; ++c)
        r[first_channel_status + c] = static_cast<std::uint16_t>(e.status[c]);
    const std::array<double, 2> temps{s.sample.t_in_c, s.sample.t_out_c};
    for (std::size_t c = 0; c < temps.size(); ++c)
        r[first_channel_status + core::channel_count + c] =
            !measures_temperature     ? temperature_not_measured
            : std::isfinite(temps[c]) ? std::uint16_t{0}
                                      : static_cast<std::uint16_t>(core::ChannelStatus::not_finite);

    for (std::size_t i = 0; i < s.valve_count && i < hal::max_outputs; ++i) {
        std::uint16_t* at = &r[first_valve + valve_stride * i];
        put_float(at, s.valve_percent[i], order);
        at[2] = scaled(s.valve_percent[i], 100.0).value;
        const bool testing = std::isfinite(s.valve_expires_t_s[i]);
        at[3] = testing ? 1 : 0;
        image.discrete[first_valve_test_input + i] = testing ? 1 : 0;
        image.coils[first_valve_coil + i] = testing ? 1 : 0;
    }
    return image;
}

void mark_stale(Image& image) {
    set_flag(image, flag_stale, true);
}

}  // namespace leakd::daemon::modbus_map
