#pragma once
// Streaming reader of the replay/recording CSV of docs/recording.md: one header line, the
// required columns t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m by name in any order (others are
// ignored), strictly increasing time, the period checked against the configured Δt within
// 1 %. One row at a time into fixed buffers: a day of samples is never held in memory, and
// next() allocates nothing.
//
// Extension (docs/recording.md): the optional columns q_in_status … h_out_status, as leakd and
// leaksim write them, are read too, so that a replay sees a failed channel as failed rather
// than as the value the recorder held for it. So are the optional temperature columns
// t_in_c, t_out_c (°C; an empty cell or nan is a failed reading, NaN; absent, NaN throughout).
//
// Extension (docs/recording.md, "Another sample period"): opened with Timing::resampled, a file
// of any period is delivered on the configured Δt's grid from its first time, each grid point
// taking the latest row at or before it (what a DAQ polling the stream every Δt would read: a
// faster file's rows are sampled, a slower file's held). A grid point more than 1.5 of the
// file's own periods after that row falls in a gap of the file and is not delivered (a replay
// counts it as a missing sample).
//
// Bad input throws RecordingError (a ConfigError) naming the file, line and column. The one
// exception is a last line without its newline that does not parse: that is a write cut short
// (a crash), left out and reported by truncated_tail().

#include <array>
#include <cstddef>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "leakd/config/config_error.hpp"
#include "leakd/core/sample.hpp"

namespace leakd::common {

/// A recording's content error; line and column are 1-based, the key is the column's name.
class RecordingError : public ConfigError {
  public:
    using ConfigError::ConfigError;
};

/// One sample of the recording (SI units).
struct RecordingRow {
    std::size_t line = 0;  ///< its line in the file
    double t_s = 0.0;
    double q_in_m3s = 0.0;
    double q_out_m3s = 0.0;
    double h_in_m = 0.0;
    double h_out_m = 0.0;
    /// From the status columns when the file has them (all ok otherwise).
    std::array<core::ChannelStatus, core::channel_count> status{};
    /// From the temperature columns, °C: NaN when the file has none, or for an empty or nan
    /// cell (a failed reading).
    double t_in_c = std::numeric_limits<double>::quiet_NaN();
    double t_out_c = std::numeric_limits<double>::quiet_NaN();
};

class RecordingReader {
  public:
    /// Whether the file's period must match the configured Δt or is resampled to it.
    enum class Timing { checked, resampled };
    /// The required columns, in the order of RecordingRow.
    static constexpr std::array<const char*, 5> required = {"t_s", "q_in_m3s", "q_out_m3s",
                                                            "h_in_m", "h_out_m"};
    /// The optional status columns, in channel order (an extension of the contract of
    /// docs/recording.md).
    static constexpr std::array<const char*, core::channel_count> status_columns = {
        "q_in_status", "q_out_status", "h_in_status", "h_out_status"};
    /// The optional temperature columns, t_in then t_out (an extension of the contract of
    /// docs/recording.md).
    static constexpr std::array<const char*, 2> temperature_columns = {"t_in_c", "t_out_c"};
    /// Rows read ahead at open to measure the period (intervals = lookahead − 1).
    static constexpr std::size_t lookahead = 11;
    /// Longest line accepted (a recording line is well below 4 KiB).
    static constexpr std::size_t max_line = 1 << 20;
    /// Allowed relative difference between the file's period and the configured Δt.
    static constexpr double period_tolerance = 0.01;

    /// Opens `path`, reads the header and the first rows, and checks the period against
    /// `expected_period_s` (docs/recording.md), or, resampled, takes it as the grid's.
    /// Throws RecordingError.
    RecordingReader(const std::string& path, double expected_period_s,
                    Timing timing = Timing::checked);

    /// The next row (resampled: the next grid point's); false at the end of the file. Throws
    /// RecordingError for a bad row.
    bool next(RecordingRow& row);

    /// The period of the rows delivered: the one measured from the first rows (the expected
    /// one for a single-row file); resampled, the configured Δt.
    [[nodiscard]] double period_s() const {
        return timing_ == Timing::resampled ? grid_s_ : period_s_;
    }
    /// The file's own period, measured from its first rows.
    [[nodiscard]] double file_period_s() const { return period_s_; }
    [[nodiscard]] const std::string& path() const { return path_; }
    /// Rows delivered so far (resampled: grid points).
    [[nodiscard]] std::size_t rows() const { return delivered_; }
    /// The file has at least one of the status columns.
    [[nodiscard]] bool has_status() const { return has_status_; }
    /// The file has the temperature column `i` (0: t_in_c, 1: t_out_c).
    [[nodiscard]] bool has_temperature(std::size_t i) const {
        return i < temperature_columns.size() && has_temperature_[i];
    }
    /// The last line had no newline and did not parse (a write cut short): it was left out.
    /// Its line number, 0 when there was none.
    [[nodiscard]] std::size_t truncated_tail() const { return truncated_line_; }

  private:
    bool next_row(RecordingRow& row);
    bool next_resampled(RecordingRow& row);
    bool read_line();
    bool parse_row(RecordingRow& row);
    void parse_cells(RecordingRow& row);
    [[noreturn]] void fail(std::size_t line, std::size_t column, const std::string& key,
                           const std::string& message) const;

    std::string path_;
    std::ifstream in_;
    std::vector<char> buf_;  ///< the current line (max_line), reused
    std::size_t len_ = 0;
    std::size_t line_ = 0;
    static constexpr std::size_t max_wanted =
        required.size() + status_columns.size() + temperature_columns.size();
    std::size_t columns_ = 0;  ///< cells in the header
    /// Header position of each column read, by id: the required ones (0–4), then the status
    /// columns (5–8), then the temperature columns (9–10); unset when absent.
    std::array<std::size_t, max_wanted> index_{};
    std::array<std::size_t, max_wanted> order_{};  ///< the ids read, sorted by position
    std::size_t wanted_ = required.size();         ///< how many columns are read
    bool has_status_ = false;
    std::array<bool, temperature_columns.size()> has_temperature_{};
    bool unterminated_ = false;  ///< the current line has no newline
    std::size_t truncated_line_ = 0;
    std::array<RecordingRow, lookahead> ahead_{};
    std::size_t ahead_count_ = 0, ahead_next_ = 0;
    double last_t_ = 0.0;
    bool have_last_ = false;
    double period_s_ = 0.0;
    std::size_t delivered_ = 0;
    // Resampled: the grid (its origin, step and next index), the latest row at or before the
    // grid point and the row after it.
    Timing timing_ = Timing::checked;
    double grid_s_ = 0.0;
    double grid_origin_s_ = 0.0;
    std::size_t grid_index_ = 0;
    RecordingRow held_{}, after_{};
    bool started_ = false, has_after_ = false;
};

}  // namespace leakd::common
