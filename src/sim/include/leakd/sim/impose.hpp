#pragma once
// `leaksim impose` and `leaksim sweep --recording`: a simulated leak imposed on a real leak-free
// recording, the way pipeline leak-detection systems are tested offline (docs/leaksim.md).
//
//   1. the plant runs the scenario twice, with its leaks and without, noise-free (its Truth:
//      no instrument noise, bias, lag or quantisation), so that their difference is the leak's
//      effect alone;
//   2. the real recording is read (common::RecordingReader: the same line/column errors as a
//      replay), cropped to [from, to] and shifted circularly;
//   3. it is put at the plant's operating point: resampled to the detector's period by nearest
//      neighbour on its own time stamps (quantisation steps and held values kept), flows
//      multiplicatively (q = q_plant · q_real / mean(q_in,real) · flow_scale), heads additively
//      (h = h_plant + head_scale · (h_real − mean(h_real)));
//   4. the leak's effect is added sample by sample; the result is a replay CSV, or goes straight
//      through the detector as `leaksim replay` would feed it.

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/core/sample.hpp"
#include "leakd/plant/scenario.hpp"
#include "leakd/sim/run_summary.hpp"
#include "leakd/sim/scenario_run.hpp"

namespace leakd::sim {

/// The span the real recording's head transmitters are assumed to have when --head-scale is not
/// given: 1.4 MPa of water (the WHUT bench's pressure range), 142.7 m.
inline constexpr double default_recording_head_span_m = 142.7;

/// A real recording, cropped, in memory.
struct RealRecording {
    std::string path;
    std::vector<double> t_s;  ///< from the first row kept (0, ...)
    std::array<std::vector<double>, core::channel_count> values;  ///< q_in, q_out, h_in, h_out
    /// Per row, when the file has status columns; empty otherwise (all ok).
    std::vector<std::array<core::ChannelStatus, core::channel_count>> status;
    double from_s = 0.0;    ///< the file's time of the first row kept
    double to_s = 0.0;      ///< ... and of the last
    double period_s = 0.0;  ///< the mean period of the rows kept

    [[nodiscard]] std::size_t rows() const { return t_s.size(); }
    /// rows · period: the length of the real data.
    [[nodiscard]] double length_s() const { return static_cast<double>(rows()) * period_s; }
    /// One turn of the real data played forwards then backwards (first row to last and back):
    /// 2·(t_last − t_first).
    [[nodiscard]] double turn_s() const { return t_s.empty() ? 0.0 : 2.0 * t_s.back(); }
};

/// Reads a recording of any period (docs/recording.md; status columns too) and keeps its rows
/// with from_s ≤ t_s ≤ to_s (the file's times; absent: from the first, to the last). Throws
/// common::RecordingError (file, line, column) for a bad file, common::ConfigError with the key
/// `--from`/`--to` for a crop that keeps fewer than two rows.
RealRecording read_real_recording(const std::string& path, std::optional<double> from_s,
                                  std::optional<double> to_s);

/// For k = 0 … n − 1, the row nearest in time to u on the recording's own time stamps, where the
/// recording is played forwards and then backwards: u = (k·dt + shift_s) mod turn_s(), reflected
/// at the last row (u → turn − u beyond it), so that the data never jump where a turn ends (a
/// circular wrap would join the meters' last values to their first: a step that looks like a
/// leak's onset). A tie goes to the earlier row.
std::vector<std::size_t> resample_nearest(const RealRecording& real, double dt, double shift_s,
                                          std::size_t n);

/// Mean with the first value as the origin: exactly that value for a constant series.
double exact_mean(const std::vector<double>& v);

struct ImposeOptions {
    std::string recording;  ///< the real CSV
    std::optional<double> from_s, to_s;
    double shift_s = 0.0;
    /// K of the heads; absent: the plant's h_in transmitter span (daq.inputs) over
    /// recording_head_span_m.
    std::optional<double> head_scale;
    double recording_head_span_m = default_recording_head_span_m;
    double flow_scale = 1.0;
    /// The recording repeats (wrapping, as --shift does) to fill a scenario longer than it,
    /// instead of the scenario being cut to the recording's length.
    bool loop = false;
};

/// The plant's noise-free signals at the detector's samples, plant time k·Δt, k = 0 … n − 1.
struct PlantSeries {
    std::array<std::vector<double>, core::channel_count> values;
    std::optional<LeakTruthSummary> truth;  ///< the first leak that started (leak_truth)
};

/// The scenario's plant (its `plant:` overrides, or the configured one) run for `samples`
/// samples of the detector's period, its Truth recorded; valve commands applied as `leaksim run`
/// applies them. `progress` gets the fraction done.
PlantSeries run_noise_free(const common::Config& config, const plant::Scenario& scenario,
                           std::size_t samples, const std::function<void(double)>& progress = {});

/// The imposed data, as a replay CSV holds it.
struct ImposedData {
    std::vector<double> t_s;  ///< (k + 1)·Δt: as `leaksim run` stamps the plant's k-th sample
    std::array<std::vector<double>, core::channel_count> values;
    std::vector<std::array<core::ChannelStatus, core::channel_count>> status;  ///< empty: ok
    std::optional<LeakTruthSummary> truth;
    ImposedSource source;
    [[nodiscard]] std::size_t rows() const { return t_s.size(); }
};

/// One recording and one scenario: the recording read and the leak-free plant run once, then
/// any number of leaks (the sweep's cases) imposed with any shift. Thread-safe after
/// construction.
class Imposer {
  public:
    /// Reads the recording, cuts the scenario's duration to its cropped length and checks that
    /// every leak and valve command starts before the end (common::ConfigError naming the
    /// scenario file, line and key otherwise; `scenario_path` may be empty), refuses sensor
    /// faults (the real instruments are the instruments), checks the scales, runs the
    /// leak-free plant.
    Imposer(const common::Config& config, const plant::Scenario& scenario,
            const std::string& scenario_path, const ImposeOptions& options,
            const std::function<void(double)>& progress = {});

    /// The scenario as it is run: its duration cut to the recording's.
    [[nodiscard]] const plant::Scenario& scenario() const { return scenario_; }
    [[nodiscard]] const RealRecording& recording() const { return real_; }
    [[nodiscard]] std::size_t samples() const { return samples_; }
    [[nodiscard]] double head_scale() const { return head_scale_; }
    [[nodiscard]] const PlantSeries& leak_free() const { return no_leak_; }

    /// The leaks of `with_leaks` (scenario() with its leaks moved or resized: sweep cases)
    /// imposed on the recording shifted by shift_s.
    [[nodiscard]] ImposedData impose(const plant::Scenario& with_leaks, double shift_s,
                                     const std::function<void(double)>& progress = {}) const;
    /// The leak run given (tests): the composition alone.
    [[nodiscard]] ImposedData compose(const PlantSeries& leak, double shift_s) const;

  private:
    const common::Config& config_;
    ImposeOptions options_;
    std::string scenario_path_;
    double scenario_duration_s_ = 0.0;
    plant::Scenario scenario_;
    RealRecording real_;
    std::size_t samples_ = 0;
    double head_scale_ = 1.0;
    PlantSeries no_leak_;
};

/// Writes the data as a replay CSV (t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m, the status columns
/// when the recording had them; 17 significant digits: a replay reads the very same numbers).
void write_replay_csv(const ImposedData& data, const std::string& path);

/// The detector on the data, through the loop of `leaksim replay` (run_replay on a Daq that
/// delivers the rows from memory), scored against the truth; the summary carries `imposed`.
RunSummary run_imposed(const common::Config& config, const ImposedData& data,
                       const RunOptions& options);

}  // namespace leakd::sim
