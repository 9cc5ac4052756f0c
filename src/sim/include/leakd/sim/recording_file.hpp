#pragma once
// `--record CSV`: every cycle in the recording format leakd writes (common::RecordingFormat).

#include <fstream>
#include <string>
#include <vector>

#include "leakd/hal/input_conversion.hpp"
#include "leakd/recording/recording_format.hpp"

namespace leakd::sim {

class RecordingFile {
  public:
    /// An empty path records nothing. Throws std::runtime_error when it cannot be written.
    /// `temperatures`: the t_in_c, t_out_c columns too (a temperature input is configured),
    /// as leakd's recorder writes them.
    RecordingFile(const std::string& path, std::vector<std::string> valves, bool temperatures);
    void add(const hal::ConvertedInput& in, const core::Estimate& e,
             std::span<const double> valve_percent);
    /// Flushes; throws when the data could not be written (a full disk).
    void close();

  private:
    std::string path_;
    common::RecordingFormat format_;
    std::ofstream out_;
    std::string row_;
    bool enabled_ = false;
};

}  // namespace leakd::sim
