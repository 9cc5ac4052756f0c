#include "leakd/hal/replay_daq.hpp"

#include <cerrno>
#include <exception>
#include <limits>

namespace leakd::hal {
namespace {

/// What the replayed sample carries of a recorded status. The HAL's own verdicts (NAMUR, a
/// failed read, a value that was not finite) cannot be seen again in the recorded value, which
/// is the last good one for a failed read: they are replayed as they were. The engine's verdicts
/// (stuck, spike, out of range) come again from the values, which are recorded exactly, and
/// replaying them as inputs would reset the checks' state where the live run did not.
core::ChannelStatus replayed(core::ChannelStatus recorded) noexcept {
    switch (recorded) {
        case core::ChannelStatus::saturated:
        case core::ChannelStatus::open_loop:
        case core::ChannelStatus::short_circuit:
        case core::ChannelStatus::daq_error:
        case core::ChannelStatus::not_finite:
            return recorded;
        case core::ChannelStatus::ok:
        case core::ChannelStatus::stuck:
        case core::ChannelStatus::spike:
        case core::ChannelStatus::out_of_range:
            break;
    }
    return core::ChannelStatus::ok;
}

}  // namespace

ReplayDaq::ReplayDaq(std::string path, double sample_period_s, bool resample, double max_gap_s)
    : path_(std::move(path)),
      expected_period_s_(sample_period_s),
      resample_(resample),
      max_gap_s_(max_gap_s) {}

void ReplayDaq::configure() {
    if (path_.empty())
        throw DaqError("replay: no recording given (daq.replay.input, or leaksim's --input)");
    try {
        reader_ = std::make_unique<common::RecordingReader>(
            path_, expected_period_s_,
            resample_ ? common::RecordingReader::Timing::resampled
                      : common::RecordingReader::Timing::checked);
    } catch (const common::RecordingError& e) {
        throw DaqError(std::string("replay: ") + e.what());
    }
    period_s_ = reader_->period_s();
    broken_ = false;
    error_.clear();
    counters_ = {};
    has_last_t_ = false;
    advance();
    if (broken_) throw DaqError("replay: " + error_.str());
}

void ReplayDaq::advance() noexcept {
    // The next row is read ahead so that exhausted() is true right after the last one.
    try {
        has_next_ = reader_->next(next_);
    } catch (const std::exception& e) {
        // A corrupt row: reported by the read that would have delivered it.
        has_next_ = false;
        broken_ = true;
        error_.set("%s", e.what());
    }
}

void ReplayDaq::activate(const OutputFrame& safe) {
    last_out_ = safe;
}

void ReplayDaq::deactivate(const OutputFrame& safe) noexcept {
    last_out_ = safe;
}

IoResult ReplayDaq::read(InputFrame& in) noexcept {
    ++counters_.reads;
    if (!reader_) {
        error_.set("replay: read before configure()");
        ++counters_.read_failures;
        return {IoStatus::bad_input, EINVAL};
    }
    if (!has_next_) {
        ++counters_.read_failures;
        if (broken_) return {IoStatus::bad_input, EINVAL};
        error_.set("replay: %s: no more samples after %zu rows", path_.c_str(), reader_->rows());
        return {IoStatus::failed, ENODATA};
    }
    in.engineering = true;
    // A jump beyond max_gap_s is no gap a recorder leaves but two recordings joined (or a
    // corrupt time): replaying it as missing samples would take as long as the jump.
    if (has_last_t_ && next_.t_s - last_row_t_s_ > max_gap_s_) {
        has_next_ = false;
        broken_ = true;
        error_.set(
            "replay: %s:%zu: t_s: the time jumps by %.6g s from the row before (more than "
            "daq.replay.max_gap_s, %.6g s); replay the rows before and after it as two recordings",
            path_.c_str(), next_.line, next_.t_s - last_row_t_s_, max_gap_s_);
        ++counters_.read_failures;
        return {IoStatus::bad_input, EINVAL};
    }
    // A period of the recording well beyond its own (a doubled period: a sample the recorder
    // missed) is a gap: one failed sample per missing period, the engine bridges or faults as
    // for a failed read, and the row waits. Within ±50 % the row's own time is used (jitter).
    if (has_last_t_ && next_.t_s - last_t_s_ > 1.5 * period_s_) {
        last_t_s_ += period_s_;
        ++counters_.missing_samples;
        in.t_s = last_t_s_;
        for (std::size_t i = 0; i < input_count; ++i) {
            in.values[i] = std::numeric_limits<double>::quiet_NaN();
            in.status[i] = core::ChannelStatus::daq_error;
        }
        for (std::size_t i = 0; i < temperature_input_count; ++i)
            in.temperature_present[i] = reader_->has_temperature(i);
        in.temperature_values = {std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::quiet_NaN()};
        in.counts = {};
        in.volts = {};
        in.temperature_counts = {};
        in.temperature_volts = {};
        return {};
    }
    in.t_s = next_.t_s;
    last_t_s_ = next_.t_s;
    last_row_t_s_ = next_.t_s;
    has_last_t_ = true;
    in.values = {next_.q_in_m3s, next_.q_out_m3s, next_.h_in_m, next_.h_out_m};
    for (std::size_t i = 0; i < input_count; ++i)
        in.status[i] = replayed(next_.status[i]);
    in.counts = {};
    in.volts = {};
    // The optional t_in_c, t_out_c columns (an empty cell or nan: a failed reading).
    for (std::size_t i = 0; i < temperature_input_count; ++i)
        in.temperature_present[i] = reader_->has_temperature(i);
    in.temperature_values = {next_.t_in_c, next_.t_out_c};
    in.temperature_counts = {};
    in.temperature_volts = {};
    advance();
    return {};
}

IoResult ReplayDaq::write(const OutputFrame& out) noexcept {
    ++counters_.writes;
    last_out_ = out;
    return {};
}

bool ReplayDaq::reopen() {
    return false;
}

}  // namespace leakd::hal
