#pragma once
// The columns of the recording that leakd and `leaksim run --record` write: a superset of the
// replay CSV of docs/recording.md (which lists every column). The engine's inputs are
// written with 17 significant digits, so that replaying a recording feeds the engine the very
// same numbers and gives the same alarms and isolation.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "leakd/core/estimate.hpp"
#include "leakd/core/sample.hpp"

namespace leakd::common {

class RecordingFormat {
  public:
    /// `valves`: the names of the driven valves, one column each (their opening, %).
    /// `temperatures`: temperature inputs are configured (DaqConfig::measures_temperature()):
    /// the columns t_in_c, t_out_c follow h_out_m (an extension; without them the columns
    /// are exactly those of before).
    explicit RecordingFormat(std::vector<std::string> valves, bool temperatures = false);

    [[nodiscard]] bool temperatures() const { return temperatures_; }

    /// The header line, newline included.
    [[nodiscard]] const std::string& header() const { return header_; }

    /// Appends one row (newline included) to `out`. `ma` holds the loop currents (NaN when
    /// unknown), `valve_percent` one value per valve of the constructor. Appending to a string
    /// whose capacity is reserved does not allocate.
    void append_row(const core::Sample& sample, std::span<const double> ma,
                    const core::Estimate& estimate, std::span<const double> valve_percent,
                    std::string& out) const;

    /// Upper bound of one row's length, to reserve buffers.
    [[nodiscard]] std::size_t max_row_length() const;

  private:
    std::vector<std::string> valves_;
    bool temperatures_ = false;
    std::string header_;
};

}  // namespace leakd::common
