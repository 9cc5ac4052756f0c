#pragma once
// The Modbus register map of docs/scada.md: where each part of a snapshot goes among the input
// registers, the discrete inputs and the coils, and the image of one cycle built from a
// snapshot. Pure: no socket, no clock (the stale flag is the server's, at reply time). The
// addresses here and the tables of docs/scada.md are one contract: change both or neither
// (tests/unit/daemon/test_modbus_register_map.cpp and tests/hil/modbus_client.py read them).

#include <array>
#include <cstddef>
#include <cstdint>

#include "leakd/config/modbus_config.hpp"
#include "leakd/daemon/snapshot.hpp"

namespace leakd::daemon::modbus_map {

// ---- input registers (function 04; mirrored read-only as holding registers, function 03) --
inline constexpr std::uint16_t state = 0;         ///< core::EngineState: 0 STARTING .. 4 FAULT
inline constexpr std::uint16_t flags = 1;         ///< the flag_* bits below
inline constexpr std::uint16_t heartbeat = 2;     ///< the cycle's index, low 16 bits
inline constexpr std::uint16_t fault_mask = 3;    ///< bit i: channel i failed
inline constexpr std::uint16_t safe_reason = 4;   ///< SafeReason: 0 none .. 4 shutdown
inline constexpr std::uint16_t valve_count = 5;   ///< outputs driven
inline constexpr std::uint16_t plant_time = 6;    ///< uint32 (2 registers), 0.1 s
inline constexpr std::uint16_t cycle = 8;         ///< uint32 (2 registers), low 32 bits
inline constexpr std::uint16_t map_version = 10;  ///< this map's version (1)

/// flags' bits (and the discrete inputs at the same numbers).
inline constexpr unsigned flag_alarm = 0;             ///< LEAK or ISOLATED: the alarm stands
inline constexpr unsigned flag_acknowledged = 1;      ///< the alarm is acknowledged
inline constexpr unsigned flag_fault = 2;             ///< FAULT, or any channel failed
inline constexpr unsigned flag_stale = 3;             ///< the image is older than the stale limit
inline constexpr unsigned flag_outputs_safe = 4;      ///< the outputs are held safe (safe_reason)
inline constexpr unsigned flag_isolated = 5;          ///< ISOLATED: the position is settled
inline constexpr unsigned flag_daq_parked = 6;        ///< the DAQ is parked, being reopened
inline constexpr unsigned flag_position_outside = 7;  ///< no position: outside the pipe
inline constexpr std::size_t flag_count = 8;          ///< the bits mirrored as discrete inputs
/// In register 1 only (an extension of map version 1): discrete input 8 is the first valve
/// test's. MONITORING with the leak-free learning held by the balance guard.
inline constexpr unsigned flag_learning_held = 8;

/// The quantities: each a block of 4 registers from `first_quantity`: float32 (2 registers,
/// the configured word order), the scaled int16 (value × scale, rounded, clipped to
/// ±32767; −32768 when not available) and a quality word (quality_*).
enum class Quantity : std::uint8_t {
    position_m,       ///< equivalent length, mean over the isolation window
    position_real_m,  ///< on the real pipe
    position_ci95_m,  ///< 95 % half-width
    leak_flow_m3s,    ///< (20)
    q_in_m3s,         ///< the measurements (the engine's input, engineering units)
    q_out_m3s,
    h_in_m,
    h_out_m,
    t_in_c,  ///< temperatures, when measured
    t_out_c,
    friction,   ///< in use by the observer
    phi,        ///< Φ, (m³/s)²
    threshold,  ///< a, (m³/s)²
    count
};
inline constexpr std::size_t quantity_count = static_cast<std::size_t>(Quantity::count);
inline constexpr std::uint16_t first_quantity = 16;
inline constexpr std::uint16_t quantity_stride = 4;
[[nodiscard]] constexpr std::uint16_t quantity_address(Quantity q) {
    return static_cast<std::uint16_t>(first_quantity +
                                      quantity_stride * static_cast<std::uint16_t>(q));
}
inline constexpr std::uint16_t quality_ok = 0;
inline constexpr std::uint16_t quality_not_available = 1;  ///< NaN: not measured, not known
inline constexpr std::uint16_t quality_clipped = 2;        ///< the scaled int16 is clipped

/// The scale of each quantity's int16: value in SI units × scale.
[[nodiscard]] double scale(Quantity q);

/// Per-channel statuses: core::ChannelStatus of q_in, q_out, h_in, h_out; then t_in, t_out
/// (0 ok, 8 not_finite: the reading failed, 255 not measured).
inline constexpr std::uint16_t first_channel_status = 72;
inline constexpr std::uint16_t temperature_not_measured = 255;

/// Per output (valve) i: 4 registers from first_valve + 4 i: float32 opening %, int16 opening
/// in 0.01 %, 1 while a valve test runs.
inline constexpr std::uint16_t first_valve = 80;
inline constexpr std::uint16_t valve_stride = 4;

inline constexpr std::size_t input_register_count = first_valve + valve_stride * hal::max_outputs;

// ---- discrete inputs (function 02) ----------------------------------------------------------
/// 0..7: the flags (flag_*); 8 + i: a valve test runs on output i.
inline constexpr std::uint16_t first_valve_test_input = 8;
inline constexpr std::size_t discrete_input_count = first_valve_test_input + hal::max_outputs;

// ---- coils (functions 01, 05, 15) -------------------------------------------------------------
inline constexpr std::uint16_t coil_acknowledge = 0;  ///< write 1: ack (reads 0)
inline constexpr std::uint16_t coil_rearm = 1;        ///< write 1: rearm (reads 0)
/// 8 + i: write 1 opens output i's valve to 100 % for daemon.valve_tests.default_duration_s,
/// 0 closes it; reads 1 while its test runs.
inline constexpr std::uint16_t first_valve_coil = 8;
inline constexpr std::size_t coil_count = first_valve_coil + hal::max_outputs;

/// One cycle's image, as the clients read it.
struct Image {
    std::array<std::uint16_t, input_register_count> registers{};
    std::array<std::uint8_t, discrete_input_count> discrete{};
    std::array<std::uint8_t, coil_count> coils{};
};

/// A float32 split into two registers in the given order.
void put_float(std::uint16_t* at, double value, common::FloatWordOrder order);
/// The value × scale as an int16 register, and its quality.
struct Scaled {
    std::uint16_t value;
    std::uint16_t quality;
};
[[nodiscard]] Scaled scaled(double value, double scale);

/// The image of a snapshot (stale clear: the server sets it when it reads an old image).
/// `measures_temperature`: the configuration has t_in and t_out inputs.
[[nodiscard]] Image image_of(const Snapshot& s, common::FloatWordOrder order,
                             bool measures_temperature);
/// Marks an image stale (the flag word and the discrete input).
void mark_stale(Image& image);

}  // namespace leakd::daemon::modbus_map
