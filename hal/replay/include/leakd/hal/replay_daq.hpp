#pragma once
// ReplayDaq: a recording (docs/recording.md) played through the Daq interface. Reads deliver
// engineering values (InputFrame::engineering) and the sample's own time; writes are accepted
// and kept (a recording has no valves). A corrupt row stops the replay with IoStatus::bad_input
// and a message naming the file, line and column; nothing throws out of read().
// When the recording has the status columns (leakd's and leaksim's do), a channel the HAL had
// failed (NAMUR, daq_error, not_finite) is failed in the replayed sample too (docs/recording.md).
// The optional temperature columns t_in_c, t_out_c give the sample's temperatures; absent, they
// are not measured (NaN), and an empty or nan cell is a failed reading (NaN).
// Resampled (`daq.replay.resample`, leaksim replay --resample), a file of another period is
// played on the configured Δt's grid (RecordingReader::Timing::resampled).

#include <memory>
#include <string>

#include "leakd/hal/daq.hpp"
#include "leakd/hal/error_text.hpp"
#include "leakd/hal/replay_settings.hpp"
#include "leakd/recording/recording_reader.hpp"

namespace leakd::hal {

class ReplayDaq final : public Daq {
  public:
    /// `path`: the CSV; `sample_period_s`: the configured Δt the file's period must match, or,
    /// with `resample`, the grid it is resampled to; a jump of the time beyond `max_gap_s`
    /// stops the replay (ReplaySettings).
    ReplayDaq(std::string path, double sample_period_s, bool resample = false,
              double max_gap_s = ReplaySettings{}.max_gap_s);

    [[nodiscard]] std::string_view driver() const noexcept override { return "replay"; }
    /// Opens the file, checks the header and the period. Throws DaqError with the reader's
    /// message (file:line:column: column name: what is wrong).
    void configure() override;
    void activate(const OutputFrame& safe) override;
    void deactivate(const OutputFrame& safe) noexcept override;
    IoResult read(InputFrame& in) noexcept override;
    IoResult write(const OutputFrame& out) noexcept override;
    /// A recording cannot resume where it broke: false.
    bool reopen() override;
    [[nodiscard]] std::string last_error() const override { return error_.str(); }
    [[nodiscard]] std::string_view error_text() const noexcept override { return error_.view(); }
    /// True once the last row has been delivered. A corrupt row keeps it false: the next
    /// read() reports it (bad_input), so a loop that stops on exhausted() cannot miss it.
    [[nodiscard]] bool exhausted() const noexcept override { return !has_next_ && !broken_; }
    [[nodiscard]] DaqCounters counters() const noexcept override { return counters_; }

    /// The last frame written (tests).
    [[nodiscard]] const OutputFrame& last_output() const noexcept { return last_out_; }
    [[nodiscard]] double period_s() const noexcept { return period_s_; }

  private:
    void advance() noexcept;

    std::string path_;
    double expected_period_s_;
    bool resample_ = false;
    double max_gap_s_;
    double period_s_ = 0.0;
    std::unique_ptr<common::RecordingReader> reader_;
    common::RecordingRow next_{};
    bool has_next_ = false;
    bool broken_ = false;
    double last_t_s_ = 0.0;      ///< time of the last frame delivered (gaps: see read())
    double last_row_t_s_ = 0.0;  ///< time of the last row delivered (a gap's start)
    bool has_last_t_ = false;
    OutputFrame last_out_;
    ErrorText error_;
    DaqCounters counters_;
};

}  // namespace leakd::hal
