#pragma once
// The per-cycle CSV recording, written by the supervisor from the snapshots: the columns of
// common::RecordingFormat (the contract of docs/recording.md and its superset, shared with leaksim)
// followed by the daemon's own (cycle, outputs, wake-up latency, skipped periods;
// docs/operations.md). Buffered in memory, written and fdatasync'ed every flush period (a crash
// loses at most that much), rotated by size and by age, the oldest files pruned beyond a count.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "leakd/config/daemon_config.hpp"
#include "leakd/daemon/snapshot.hpp"
#include "leakd/recording/recording_format.hpp"

namespace leakd::daemon {

class Recorder {
  public:
    /// `valves`: the names of the outputs, in output order (their columns). `temperatures`:
    /// temperature inputs are configured (DaqConfig::measures_temperature()), so the rows
    /// carry t_in_c, t_out_c after h_out_m; without them the columns are those of before.
    Recorder(common::RecordingConfig config, std::vector<std::string> valves,
             bool temperatures = false);
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    /// Creates the directory if needed and opens the first file. Throws std::runtime_error
    /// naming the path.
    void open();
    /// One row; rotates first when the file is too big or too old.
    void append(const Snapshot& s);
    /// Writes the buffered rows and syncs them; `wall_s` is the monotonic wall time, for the
    /// flush period and the rotation by age.
    void flush();
    /// flush() when the flush period has passed since the last one; without a file (the
    /// directory refused one), first a new attempt to open one.
    void tick(double wall_s);
    /// Closes the current file and starts a new one (SIGHUP, rotation).
    void reopen();
    /// Flushes and closes (shutdown).
    void close();
    /// New settings (a reload): applies from the next rotation on, the directory included.
    void reconfigure(const common::RecordingConfig& config) { config_ = config; }

    [[nodiscard]] bool enabled() const { return config_.enabled; }
    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] std::uint64_t rows() const { return rows_total_; }
    [[nodiscard]] std::uint64_t file_bytes() const { return file_bytes_; }
    /// Rows discarded because the disk refused them for too long (the buffer is bounded).
    [[nodiscard]] std::uint64_t rows_lost() const { return rows_lost_; }
    [[nodiscard]] const std::string& last_error() const { return error_; }
    /// The header line (without newline), for the docs and tests.
    [[nodiscard]] std::string header() const;

  private:
    void open_file();
    void open_keeping_rows();
    void prune();

    common::RecordingConfig config_;
    common::RecordingFormat format_;  ///< the columns leaksim writes too
    int fd_ = -1;
    std::string path_;
    std::string buffer_;
    std::uint64_t file_bytes_ = 0;
    std::uint64_t rows_total_ = 0;
    std::uint64_t rows_lost_ = 0;
    std::array<double, 4> last_value_{};  ///< per channel, for rows without a value
    double opened_wall_s_ = 0.0;
    double last_flush_wall_s_ = 0.0;
    double now_wall_s_ = 0.0;
    std::uint64_t file_serial_ = 0;
    std::string error_;
};

/// Monotonic time in seconds (for flush periods and rotation ages).
double monotonic_s();

}  // namespace leakd::daemon
