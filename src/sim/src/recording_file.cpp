#include "leakd/sim/recording_file.hpp"

#include <stdexcept>

namespace leakd::sim {

RecordingFile::RecordingFile(const std::string& path, std::vector<std::string> valves,
                             bool temperatures)
    : path_(path), format_(std::move(valves), temperatures) {
    if (path.empty()) return;
    out_.open(path, std::ios::out | std::ios::trunc);
    if (!out_) throw std::runtime_error(path + ": cannot open the recording for writing");
    out_ << format_.header();
    row_.reserve(format_.max_row_length());
    enabled_ = true;
}

void RecordingFile::add(const hal::ConvertedInput& in, const core::Estimate& e,
                        std::span<const double> valve_percent) {
    if (!enabled_) return;
    row_.clear();
    format_.append_row(in.sample, in.ma, e, valve_percent, row_);
    out_ << row_;
    if (!out_) throw std::runtime_error(path_ + ": cannot write the recording (disk full?)");
}

void RecordingFile::close() {
    if (!enabled_) return;
    out_.flush();
    if (!out_) throw std::runtime_error(path_ + ": cannot write the recording (disk full?)");
    out_.close();
    enabled_ = false;
}

}  // namespace leakd::sim
