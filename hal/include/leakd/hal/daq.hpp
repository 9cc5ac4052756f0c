#pragma once
// The DAQ board behind an interface with a lifecycle like ros2_control's hardware components:
//   configure → activate → { read → write }* → deactivate
// configure() may allocate, open files and throw; read() and write() are the real-time path:
// noexcept, no allocation, no lock, no logging, no system call but the driver's own I/O.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "leakd/core/sample.hpp"

namespace leakd::hal {

/// Inputs are the four measured signals, in leakd::core::Channel order (q_in, q_out, h_in, h_out).
inline constexpr std::size_t input_count = 4;
/// Beside them, the optional water-temperature inputs (daq.inputs.t_in, t_out; °C). They are
/// auxiliary: not engine channels, so a failed one never makes the four-channel fault state.
enum class TemperatureInput : std::uint8_t { t_in = 0, t_out = 1 };
inline constexpr std::size_t temperature_input_count = 2;
inline constexpr std::string_view temperature_input_name(TemperatureInput t) {
    constexpr std::array<std::string_view, temperature_input_count> names{"t_in", "t_out"};
    return names[static_cast<std::size_t>(t)];
}
/// Every AI channel a frame can carry: the four, then t_in, t_out.
inline constexpr std::size_t max_ai_inputs = input_count + temperature_input_count;
/// Analog outputs (valve drives); the PCI-6014 has 2, comedi_test 8.
inline constexpr std::size_t max_outputs = 8;

/// One read: per signal, the board's raw counts and the volts its calibrated converter gives.
struct InputFrame {
    std::array<std::int32_t, input_count> counts{};
    std::array<double, input_count> volts{};
    /// Set by drivers that deliver engineering values directly (replay of a recording):
    /// `values` then holds SI values and counts/volts are not used.
    bool engineering = false;
    std::array<double, input_count> values{};
    /// Engineering frames only: a channel the recording says had failed (what the HAL had
    /// set: NAMUR, a failed read); ok means "judge by the value".
    std::array<core::ChannelStatus, input_count> status{};
    /// The sample's own time when the driver knows it (replay); NaN otherwise.
    double t_s = std::numeric_limits<double>::quiet_NaN();

    /// The temperature inputs, in TemperatureInput order, in arrays of their own so that the
    /// four keep their layout. `temperature_present`: the driver delivers this input (it is
    /// configured; replay: the recording has its column); absent ones are not measured (NaN,
    /// status ok). Counts/volts as for the four (volts NaN: the driver has no reading, which
    /// converts to a failed one); engineering frames: °C in `temperature_values`, NaN = failed.
    std::array<bool, temperature_input_count> temperature_present{};
    std::array<std::int32_t, temperature_input_count> temperature_counts{};
    std::array<double, temperature_input_count> temperature_volts{
        std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    std::array<double, temperature_input_count> temperature_values{
        std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

/// One write: volts per configured output, in the order of the configured outputs.
struct OutputFrame {
    std::size_t count = 0;
    std::array<double, max_outputs> volts{};
};

enum class IoStatus : std::uint8_t {
    ok = 0,
    failed,       ///< this cycle's transfer failed; the next one may succeed
    device_lost,  ///< the device is gone (unplugged, driver unloaded): reopen() is needed
    bad_input,    ///< replay: the recording is corrupt at last_error()'s line and column; stop
};

/// Transfer statistics since configure(). Read by the DAQ's owner only (the loop's cycle, or
/// the supervisor while the loop has parked the device): the supervisor sees them in the
/// snapshot (daemon::Cycle).
struct DaqCounters {
    std::uint64_t reads = 0;          ///< read() calls
    std::uint64_t read_failures = 0;  ///< cycles whose read failed after the retries
    std::uint64_t read_retries = 0;   ///< failed attempts retried within a cycle
    std::uint64_t writes = 0;
    std::uint64_t write_failures = 0;
    std::uint64_t reopens = 0;  ///< successful reopen() calls
    /// Samples the source did not have, delivered as failed reads (a replay's doubled period).
    std::uint64_t missing_samples = 0;
};

struct IoResult {
    IoStatus status = IoStatus::ok;
    int error = 0;  ///< driver error number (errno or comedi_errno), 0 when ok
    [[nodiscard]] bool ok() const { return status == IoStatus::ok; }
};

/// Thrown by configure()/activate()/reopen(): the message names the device, subdevice,
/// channel or range at fault.
class DaqError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class Daq {
  public:
    virtual ~Daq() = default;

    /// "comedi", "sim", "replay".
    [[nodiscard]] virtual std::string_view driver() const noexcept = 0;

    /// Opens the device, finds subdevices and ranges, builds the per-cycle instruction lists.
    virtual void configure() = 0;
    /// Writes the safe outputs; from here on read()/write() may be called.
    virtual void activate(const OutputFrame& safe) = 0;
    /// Writes the safe outputs (best effort) and releases the device. Never throws.
    virtual void deactivate(const OutputFrame& safe) noexcept = 0;

    /// Real-time path.
    virtual IoResult read(InputFrame& in) noexcept = 0;
    virtual IoResult write(const OutputFrame& out) noexcept = 0;

    /// After device_lost: closes and configures again. Not real-time (the supervisor calls it,
    /// or the loop between cycles when the config allows). False while the device is absent.
    virtual bool reopen() = 0;

    /// Text of the last error (e.g. comedi_strerror), from a buffer the driver owns. Like the
    /// counters, for the DAQ's owner only.
    [[nodiscard]] virtual std::string last_error() const = 0;
    /// The same without allocating (the cycle copies it into the snapshot): valid until the
    /// next call on the driver.
    [[nodiscard]] virtual std::string_view error_text() const noexcept { return {}; }

    /// Not real-time: while the loop has parked the device (lost, or too many failures) it
    /// does not read it; before each reopen() the supervisor says how many loop cycles passed
    /// so. A simulated device lets its world run on by as much (the plant does not stop while
    /// the board is gone); a real one has nothing to do.
    virtual void cycles_unread(std::uint64_t cycles) noexcept { (void)cycles; }

    /// Replay only: true when the recording has no more samples.
    [[nodiscard]] virtual bool exhausted() const noexcept { return false; }

    /// Transfer statistics (zero for drivers that do not count); the owner's only, as above.
    [[nodiscard]] virtual DaqCounters counters() const noexcept { return {}; }
    /// The hardware it drives, one name per channel ("/dev/comedi0 AI 2"), for the daemon's
    /// per-channel locks: two leakd instances never share one (docs/fleet.md "Instances").
    /// Empty for a driver with no hardware (sim, replay). Not on the real-time path.
    [[nodiscard]] virtual std::vector<std::string> claims() const { return {}; }
};

}  // namespace leakd::hal
