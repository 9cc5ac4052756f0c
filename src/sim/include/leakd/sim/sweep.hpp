#pragma once
// `leaksim sweep`: one scenario, its leak moved to each position and sized to each leak size,
// for several seeds, run in parallel; one summary line per case, then the aggregate table.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "leakd/config/config.hpp"
#include "leakd/plant/scenario.hpp"
#include "leakd/sim/impose.hpp"
#include "leakd/sim/run_summary.hpp"

namespace leakd::sim {

/// A leak size: a flow in m³/s, or a percentage of the plant's flow just before the leak.
struct LeakSize {
    double value = 0.0;
    bool percent = false;
    [[nodiscard]] std::string label() const;
};

/// Parses "1%,2%,1.0e-4" (throws std::invalid_argument naming the bad item).
std::vector<LeakSize> parse_leak_sizes(const std::string& list);
/// Parses "10,20,42.5" (throws std::invalid_argument naming the bad item).
std::vector<double> parse_positions(const std::string& list);

struct SweepCase {
    std::size_t index = 0;
    double position_m = 0.0;
    LeakSize leak;
    std::uint64_t seed = 0;
    double leak_flow_m3s = 0.0;  ///< the flow given to the plant
    /// `--recording`: the circular shift of the real data this case was imposed on.
    std::optional<double> shift_s;
};

struct CaseResult {
    SweepCase c;
    RunSummary summary;
};

struct SweepOptions {
    int seeds = 1;
    std::vector<double> positions;  ///< empty: the scenario's leak position
    std::vector<LeakSize> leaks;    ///< empty: the scenario's leak flow
    int jobs = 1;
    /// `--recording`: every case is an imposed-leak run on this recording (impose.hpp), the
    /// seed choosing the circular shift of the real data: (seed − the scenario's seed) ·
    /// length / seeds. The scenario's duration is cut to the recording's cropped length.
    std::optional<ImposeOptions> impose;
    std::string scenario_path;  ///< the scenario's file, for the location of errors
    /// Called from the worker threads (serialised) as each case ends.
    std::function<void(const CaseResult&, std::size_t done, std::size_t total)> on_case;
};

/// The cases of a sweep. The scenario needs one position leak (leaks[0]): it is the template
/// whose time and opening are kept. Percent sizes are turned into flows from the plant's inlet
/// flow at the leak's start, found by running the leak-free plant up to it.
std::vector<SweepCase> sweep_cases(const common::Config& config, const plant::Scenario& scenario,
                                   const SweepOptions& options);

/// Runs every case on `jobs` threads (imposed on the recording when options.impose is set: the
/// recording is read and the scenario checked against it before any case runs).
std::vector<CaseResult> run_sweep(const common::Config& config, const plant::Scenario& scenario,
                                  const std::vector<SweepCase>& cases, const SweepOptions& options);

/// One summary line of a case: the run summary with the case's position, leak and seed.
nlohmann::json case_json(const CaseResult& r);

/// Per leak size and position: cases, detection rate, false alarms, delay p50/p95, position
/// error mean/std/mean |e|, magnitude error, the mean 95 % half-width and how many isolated cases
/// have the truth within it; and the false alarms per simulated leak-free day. With `imposed`
/// (the recording, its crop and the durations) when the cases were imposed on one.
nlohmann::json aggregate(const std::vector<CaseResult>& results);

/// The aggregate as a Markdown table (README, docs/accuracy.md).
std::string markdown_table(const nlohmann::json& aggregate);

/// Linear-interpolated percentile (p in [0, 100]) of unsorted values; NaN for none.
double percentile(std::vector<double> values, double p);

}  // namespace leakd::sim
