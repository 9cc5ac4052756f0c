#pragma once
// What the real-time loop hands to the supervisor every cycle, through a lock-free SPSC ring:
// one plain, fixed-size struct (no pointer, no string), copied whole. It is the only way the
// DAQ's state (its counters, its last error) reaches the supervisor: the driver is the loop's
// (daemon::Cycle) while it is not parked.

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include "leakd/core/estimate.hpp"
#include "leakd/core/sample.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::daemon {

/// Why the outputs are held at their safe values (none: they follow the commands).
enum class SafeReason : std::uint8_t {
    none = 0,
    daq_failures,     ///< `daq.max_consecutive_failures` failed cycles in a row
    device_lost,      ///< the driver reported the device gone
    deadline_misses,  ///< `daemon.rt.max_consecutive_misses` missed deadlines in a row
    shutdown,         ///< leakd is stopping
};
std::string_view safe_reason_name(SafeReason r);

/// Why a valve's set point changed in this cycle.
enum class ValveChange : std::uint8_t {
    none = 0,
    command,  ///< an operator's command
    expired,  ///< the command's duration ran out: the valve closed by itself
    safe,     ///< the outputs went to their safe values (SafeReason)
};
std::string_view valve_change_name(ValveChange c);

struct Snapshot {
    static constexpr double none = std::numeric_limits<double>::quiet_NaN();
    static constexpr std::size_t error_text_size = 256;

    std::uint64_t cycle = 0;  ///< period index since start (skipped periods included)
    double t_s = 0.0;         ///< plant time of the sample

    core::Sample sample;                        ///< the engine's input (engineering units)
    std::array<double, hal::input_count> ma{};  ///< loop currents (NaN: replay, failed read)
    core::Estimate estimate;                    ///< the engine's output

    std::uint8_t valve_count = 0;
    std::array<double, hal::max_outputs> valve_percent{};      ///< written this cycle
    std::array<double, hal::max_outputs> valve_expires_t_s{};  ///< NaN: no test running
    std::array<ValveChange, hal::max_outputs> valve_change{};

    SafeReason safe_reason = SafeReason::none;
    hal::IoStatus read_status = hal::IoStatus::ok;
    hal::IoStatus write_status = hal::IoStatus::ok;
    int daq_error = 0;
    bool daq_parked = false;    ///< the loop left the DAQ to the supervisor to reopen
    bool end_of_input = false;  ///< replay: the recording has ended; the loop stops
    bool input_error = false;   ///< replay: it ended on a corrupt row (daq_error_message())
    /// The driver's transfer statistics and its last error text (NUL-terminated, cut at
    /// error_text_size - 1 bytes), as of the last cycle that owned the DAQ.
    hal::DaqCounters daq_counters;
    std::array<char, error_text_size> daq_error_text{};
    [[nodiscard]] std::string_view daq_error_message() const noexcept {
        return daq_error_text.data();
    }

    std::int64_t wake_latency_ns = 0;
    std::int64_t cycle_time_ns = 0;     ///< of the previous cycle (this one is not over yet)
    std::uint32_t skipped_periods = 0;  ///< periods skipped before this cycle

    // running totals
    std::uint64_t deadline_misses = 0;
    std::uint64_t skipped_total = 0;
    std::uint64_t daq_failures = 0;
    std::uint64_t snapshots_dropped = 0;  ///< ring full (real-time clock only)
};

}  // namespace leakd::daemon
