#include "leakd/recording/recording_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string_view>

namespace leakd::common {
namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
        s.remove_suffix(1);
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
    return s;
}

std::string shown(std::string_view s) {
    std::string out(s.substr(0, 40));
    if (s.size() > 40) out += "...";
    return "'" + out + "'";
}

std::string num(double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
}

constexpr std::size_t first_status = RecordingReader::required.size();
constexpr std::size_t first_temperature = first_status + RecordingReader::status_columns.size();

/// The column read as `id`: the required ones, then the status columns, then the temperatures.
const char* column_name(std::size_t id) {
    if (id < first_status) return RecordingReader::required[id];
    if (id < first_temperature) return RecordingReader::status_columns[id - first_status];
    return RecordingReader::temperature_columns[id - first_temperature];
}

/// A status as core::status_name writes it; false for anything else.
bool parse_status(std::string_view cell, core::ChannelStatus& out) {
    for (std::uint8_t i = 0; i <= static_cast<std::uint8_t>(core::ChannelStatus::not_finite); ++i) {
        const auto s = static_cast<core::ChannelStatus>(i);
        if (cell == core::status_name(s)) {
            out = s;
            return true;
        }
    }
    return false;
}

double& slot(RecordingRow& r, std::size_t i) {
    switch (i) {
        case 0:
            return r.t_s;
        case 1:
            return r.q_in_m3s;
        case 2:
            return r.q_out_m3s;
        case 3:
            return r.h_in_m;
        default:
            return r.h_out_m;
    }
}

}  // namespace

RecordingReader::RecordingReader(const std::string& path, double expected_period_s, Timing timing)
    : path_(path),
      in_(path, std::ios::binary),
      buf_(max_line + 1),
      timing_(timing),
      grid_s_(expected_period_s) {
    if (!in_) throw RecordingError({path_, 0, 0}, "", "cannot open the file");
    if (!(expected_period_s > 0.0) || !std::isfinite(expected_period_s))
        throw RecordingError(
            {path_, 0, 0}, "",
            "the configured sample period " + num(expected_period_s) + " s is not positive");

    // Header.
    if (!read_line())
        fail(0, 0, "",
             "the file is empty: a header line with t_s,q_in_m3s,q_out_m3s,h_in_m,"
             "h_out_m is expected");
    std::string_view header(buf_.data(), len_);
    if (header.starts_with("\xEF\xBB\xBF")) header.remove_prefix(3);  // a UTF-8 byte-order mark
    std::array<bool, max_wanted> found{};
    std::size_t col = 0;
    for (std::size_t start = 0;; ++col) {
        const std::size_t comma = header.find(',', start);
        const std::string_view name = trim(header.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        for (std::size_t id = 0; id < max_wanted; ++id) {
            if (name != column_name(id)) continue;
            if (found[id])
                fail(line_, col + 1, column_name(id),
                     "the column appears twice (also column " + std::to_string(index_[id] + 1) +
                         ")");
            found[id] = true;
            index_[id] = col;
        }
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    columns_ = col + 1;
    for (std::size_t r = 0; r < required.size(); ++r) {
        if (!found[r])
            fail(line_, 0, required[r],
                 std::string("the required column '") + required[r] +
                     "' is missing from the header (required: t_s,q_in_m3s,q_out_m3s,h_in_m,"
                     "h_out_m, in any order)");
    }
    wanted_ = 0;
    for (std::size_t id = 0; id < max_wanted; ++id)
        if (found[id]) order_[wanted_++] = id;
    for (std::size_t id = first_status; id < first_temperature; ++id)
        has_status_ = has_status_ || found[id];
    for (std::size_t i = 0; i < temperature_columns.size(); ++i)
        has_temperature_[i] = found[first_temperature + i];
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(wanted_),
              [&](std::size_t a, std::size_t b) { return index_[a] < index_[b]; });

    // The period from the first rows, before any row is delivered: their span over the number
    // of periods in it, an interval counting as round(interval / median interval) periods, so
    // that neither a real recorder's jitter nor its missed samples (doubled periods) move it
    // (a replay takes a doubled period as a gap: ReplayDaq).
    while (ahead_count_ < lookahead && parse_row(ahead_[ahead_count_]))
        ++ahead_count_;
    period_s_ = expected_period_s;
    if (ahead_count_ >= 2) {
        const auto& first = ahead_[0];
        const auto& last = ahead_[ahead_count_ - 1];
        std::array<double, lookahead> steps{};
        const std::size_t n = ahead_count_ - 1;
        for (std::size_t i = 0; i < n; ++i)
            steps[i] = ahead_[i + 1].t_s - ahead_[i].t_s;
        const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(n / 2);
        std::nth_element(steps.begin(), mid, steps.begin() + static_cast<std::ptrdiff_t>(n));
        const double median = *mid;
        double periods = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double step = ahead_[i + 1].t_s - ahead_[i].t_s;
            periods += median > 0.0 ? std::max(1.0, std::round(step / median)) : 1.0;
        }
        period_s_ = (last.t_s - first.t_s) / periods;
        if (timing_ == Timing::checked &&
            std::abs(period_s_ - expected_period_s) > period_tolerance * expected_period_s) {
            fail(first.line, index_[0] + 1, "t_s",
                 "the file's sample period " + num(period_s_) + " s (lines " +
                     std::to_string(first.line) + "–" + std::to_string(last.line) +
                     ") differs from the configured " + num(expected_period_s) +
                     " s by more than 1 %; to play it on the configured period, resample it "
                     "(leaksim replay --resample, daq.replay.resample: true)");
        }
    }
}

void RecordingReader::fail(std::size_t line, std::size_t column, const std::string& key,
                           const std::string& message) const {
    throw RecordingError({path_, static_cast<int>(line), static_cast<int>(column)}, key, message);
}

bool RecordingReader::read_line() {
    for (;;) {
        if (!in_.getline(buf_.data(), static_cast<std::streamsize>(buf_.size()))) {
            if (in_.eof() && in_.gcount() > 0) {
                // A last line without a newline.
                unterminated_ = true;
            } else if (in_.eof()) {
                return false;
            } else if (in_.bad()) {
                fail(line_ + 1, 0, "", "cannot read the file");
            } else {
                fail(line_ + 1, 0, "",
                     "the line is longer than " + std::to_string(max_line) + " bytes");
            }
        }
        ++line_;
        len_ = static_cast<std::size_t>(in_.gcount());
        if (len_ > 0 && buf_[len_ - 1] == '\0') --len_;  // getline counts the newline
        if (len_ > 0 && buf_[len_ - 1] == '\r') --len_;
        if (len_ > 0) return true;
        if (in_.eof()) return false;
        // An empty line carries no sample; skip it.
    }
}

bool RecordingReader::parse_row(RecordingRow& row) {
    if (!read_line()) return false;
    if (!unterminated_) {
        parse_cells(row);
        return true;
    }
    // The last line, without its newline: complete, it is a row like any other; cut short by
    // a crash in the middle of a write, it is no row at all (the rows before it are intact).
    try {
        parse_cells(row);
    } catch (const RecordingError&) {
        truncated_line_ = line_;
        return false;
    }
    return true;
}

void RecordingReader::parse_cells(RecordingRow& row) {
    const std::string_view text(buf_.data(), len_);
    row.line = line_;
    row.status = {};
    row.t_in_c = row.t_out_c = std::numeric_limits<double>::quiet_NaN();
    std::size_t col = 0, start = 0, k = 0;
    while (k < wanted_) {
        const std::size_t comma = text.find(',', start);
        const std::size_t want = index_[order_[k]];
        if (col == want) {
            const std::string_view cell = trim(text.substr(
                start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
            const char* name = column_name(order_[k]);
            if (order_[k] >= first_temperature) {
                // Optional: an empty cell or nan is a failed reading.
                double v = std::numeric_limits<double>::quiet_NaN();
                if (!cell.empty()) {
                    const auto [ptr, ec] =
                        std::from_chars(cell.data(), cell.data() + cell.size(), v);
                    if (ec != std::errc() || ptr != cell.data() + cell.size())
                        fail(line_, col + 1, name,
                             shown(cell) + " is not a number (°C; empty or nan: no reading)");
                    if (std::isinf(v)) fail(line_, col + 1, name, shown(cell) + " is not finite");
                }
                (order_[k] == first_temperature ? row.t_in_c : row.t_out_c) = v;
            } else if (order_[k] >= first_status) {
                if (!parse_status(cell, row.status[order_[k] - first_status]))
                    fail(line_, col + 1, name,
                         shown(cell) +
                             " is not a channel status (ok, saturated, open_loop, short, "
                             "daq_error, stuck, spike, out_of_range, not_finite)");
            } else {
                double v = 0.0;
                const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
                if (cell.empty())
                    fail(line_, col + 1, name, "the cell is empty; a number is expected");
                if (ec != std::errc() || ptr != cell.data() + cell.size())
                    fail(line_, col + 1, name, shown(cell) + " is not a number");
                if (std::isnan(v)) fail(line_, col + 1, name, "the value is NaN");
                if (!std::isfinite(v)) fail(line_, col + 1, name, shown(cell) + " is not finite");
                slot(row, order_[k]) = v;
            }
            ++k;
        }
        if (k == wanted_) break;
        if (comma == std::string_view::npos) {
            const std::size_t missing = index_[order_[k]];
            fail(line_, missing + 1, column_name(order_[k]),
                 "the row ends after " + std::to_string(col + 1) + " of " +
                     std::to_string(columns_) + " cells: column " + std::to_string(missing + 1) +
                     " (" + column_name(order_[k]) + ") is missing");
        }
        start = comma + 1;
        ++col;
    }
    if (have_last_ && !(row.t_s > last_t_))
        fail(line_, index_[0] + 1, "t_s",
             "time " + num(row.t_s) + " s does not increase (the row before has " + num(last_t_) +
                 " s): time must be strictly increasing");
    last_t_ = row.t_s;
    have_last_ = true;
}

bool RecordingReader::next(RecordingRow& row) {
    const bool got = timing_ == Timing::resampled ? next_resampled(row) : next_row(row);
    if (got) ++delivered_;
    return got;
}

bool RecordingReader::next_row(RecordingRow& row) {
    if (ahead_next_ < ahead_count_) {
        row = ahead_[ahead_next_++];
        return true;
    }
    return parse_row(row);
}

bool RecordingReader::next_resampled(RecordingRow& row) {
    if (!started_) {
        if (!next_row(held_)) return false;
        grid_origin_s_ = held_.t_s;
        has_after_ = next_row(after_);
        started_ = true;
    }
    // A row within a millionth of a period after the grid point is the grid point's: the
    // file's time stamps are printed to a few digits.
    const double slack = 1e-6 * grid_s_;
    for (;;) {
        const double t = grid_origin_s_ + static_cast<double>(grid_index_) * grid_s_;
        while (has_after_ && after_.t_s <= t + slack) {
            held_ = after_;
            has_after_ = next_row(after_);
        }
        if (!has_after_ && t > held_.t_s + slack) return false;
        ++grid_index_;
        // In a gap of the file: no row to hold; the replay counts the missing samples. The grid
        // goes on at the first point at or after the next row (has_after_: t is past the held
        // row), in one step however long the gap.
        if (t - held_.t_s > 1.5 * period_s_ && period_s_ > 0.0) {
            const double k = std::ceil((after_.t_s - slack - grid_origin_s_) / grid_s_);
            if (!(k < 9e15))
                fail(after_.line, index_[0] + 1, "t_s",
                     "time " + num(after_.t_s) + " s is beyond any sample of the " + num(grid_s_) +
                         " s grid");
            grid_index_ = std::max(grid_index_, static_cast<std::size_t>(k));
            continue;
        }
        row = held_;
        row.t_s = t;
        return true;
    }
}

}  // namespace leakd::common
