#pragma once
// The summary of a `leaksim run` or `replay` (docs/leaksim.md): printed as one JSON object on
// the last line of standard output, and scored against the plant's truth for `run`.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leakd/core/estimate.hpp"

namespace leakd::sim {

/// `leaksim impose` and `sweep --recording`: the real recording the leak was imposed on and how
/// (docs/leaksim.md), reported with the summary.
struct ImposedSource {
    std::string recording;               ///< the CSV
    double from_s = 0.0;                 ///< the file's time of the first row kept
    double to_s = 0.0;                   ///< ... and of the last
    std::size_t rows = 0;                ///< rows kept
    double period_s = 0.0;               ///< their mean period
    double length_s = 0.0;               ///< rows · period_s: the circular length of the real data
    double shift_s = 0.0;                ///< the circular shift, in [0, length_s)
    double head_scale = 1.0;             ///< K of h = h_plant + K·(h_real − mean)
    double recording_head_span_m = 0.0;  ///< the real transmitters' assumed span (0: K was given)
    double flow_scale = 1.0;
    std::array<double, 4> real_mean{};  ///< mean q_in, q_out, h_in, h_out of the real data used
    double scenario_duration_s = 0.0;   ///< as the scenario says
    double duration_s = 0.0;            ///< as run: cut to length_s when longer
    [[nodiscard]] bool duration_cut() const { return duration_s < scenario_duration_s; }
};

/// What the plant produced, for scoring.
struct LeakTruthSummary {
    double leak_start_s = 0.0;
    double position_m = 0.0;     ///< the node the plant used
    double leak_flow_m3s = 0.0;  ///< the leak's flow at the end of the run
};

struct RunSummary {
    std::vector<double> alarm_times_s;
    std::optional<double> position_m;  ///< window mean, when a leak was isolated
    std::optional<double> position_std_m;
    std::optional<double> position_real_m;
    std::optional<double> position_ci95_m;  ///< 95 % half-width (steady_state isolation only)
    std::optional<double> leak_flow_m3s;
    std::optional<double> friction_frozen;
    std::optional<double> friction_exponent_shift;   ///< after the alarm, in use
    std::optional<double> friction_exponent_learnt;  ///< the data's, with its std
    std::optional<double> friction_exponent_learnt_std;
    std::optional<double> friction_exponent_std;  ///< counted in the interval
    core::EngineState final_state = core::EngineState::starting;
    long samples = 0;
    double wall_s = 0.0;

    // run only (present in the JSON once score() ran)
    bool scored = false;
    std::optional<LeakTruthSummary> truth;
    int false_alarms = 0;
    std::optional<double> detection_delay_s;
    std::optional<double> position_error_m;
    std::optional<double> leak_flow_error_pct;

    // extensions (docs/leaksim.md)
    std::optional<double> phi_min;         ///< lowest Φ while MONITORING
    std::vector<std::string> faults;       ///< "t_s channel kind" of each fault begin
    std::optional<ImposedSource> imposed;  ///< `impose`, `sweep --recording`
    /// `replay`: the samples the recording lacked (doubled periods), replayed as failed reads.
    std::optional<long> missing_samples;
    std::optional<double> friction;         ///< f in use at the end (f̂, or frozen)
    std::optional<double> flow_offset_m3s;  ///< the learnt differential offset at the end

    [[nodiscard]] std::optional<double> first_alarm_s() const {
        if (alarm_times_s.empty()) return std::nullopt;
        return alarm_times_s.front();
    }
};

/// Collects the summary from the engine's estimates, one call per sample.
class SummaryCollector {
  public:
    void add(const core::Estimate& e);
    /// Final values from the last estimate.
    [[nodiscard]] RunSummary finish(double wall_s) const;

  private:
    RunSummary s_;
    core::Estimate last_{};
    bool any_ = false;
};

/// Fills the scored fields of docs/leaksim.md from the truth: detection delay (first alarm at
/// or after the leak start), position error (estimate − truth), leak-flow error (%), false
/// alarms (alarms before the first leak started; all of them when there is no leak).
void score(RunSummary& s, const std::optional<LeakTruthSummary>& truth);

/// The summary as the JSON object of docs/leaksim.md (nulls for what is absent); with
/// `imposed` when the run was on imposed data.
nlohmann::json to_json(const RunSummary& s);
nlohmann::json to_json(const ImposedSource& s);

/// The same summary for a reader: one "key: value" line per item, the scored ones with the
/// truth beside them (`--summary text`).
std::string to_text(const RunSummary& s);

}  // namespace leakd::sim
