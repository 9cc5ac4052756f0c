#include "leakd/hal/replay_daq.hpp"

#include <cerrno>
#include <exception>

namespace leakd::hal {

ReplayDaq::ReplayDaq(std::string path, double sample_period_s)
    : path_(std::move(path)), expected_period_s_(sample_period_s) {}

void ReplayDaq::configure() {
    if (path_.empty())
        throw DaqError("replay: no recording given (daq.replay.input, or leaksim's --input)");
    try {
        reader_ = std::make_unique<common::RecordingReader>(path_, expected_period_s_);
    } catch (const common::RecordingError& e) {
        throw DaqError(std::string("replay: ") + e.what());
    }
    period_s_ = reader_->period_s();
    broken_ = false;
    error_.clear();
    counters_ = {};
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
    in.t_s = next_.t_s;
    in.values = {next_.q_in_m3s, next_.q_out_m3s, next_.h_in_m, next_.h_out_m};
    in.counts = {};
    in.volts = {};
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
