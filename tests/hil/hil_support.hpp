#pragma once
// Helpers of the accuracy tests: the repository's configurations and scenarios, runs and sweeps.

#include <optional>
#include <string>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/plant/scenario.hpp"
#include "leakd/sim/scenario_run.hpp"
#include "leakd/sim/sweep.hpp"

namespace leakd::test {

std::string source_path(const std::string& relative);
common::Config sim_config(const std::vector<std::string>& overrides = {});
plant::Scenario scenario(const common::Config& config, const std::string& relative);

/// Runs `relative` with `seed`; `on_estimate` sees every estimate.
sim::RunSummary run(const common::Config& config, const std::string& relative, std::uint64_t seed,
                    const std::function<void(const core::Estimate&)>& on_estimate = {});

/// A sweep of the scenario (its leak moved and resized) on both cores.
std::vector<sim::CaseResult> sweep(const common::Config& config, const std::string& relative,
                                   int seeds, const std::vector<double>& positions,
                                   const std::string& leaks,
                                   const std::optional<sim::ImposeOptions>& impose = {});

/// Per (leak, position) group: the results of its seeds.
struct Group {
    std::string leak;
    double position_m = 0.0;
    std::vector<const sim::RunSummary*> runs;
    [[nodiscard]] double mean_abs_error() const;
    [[nodiscard]] double error_std() const;
    [[nodiscard]] double max_delay() const;
    [[nodiscard]] double max_abs_magnitude_error_pct() const;
    [[nodiscard]] int detected() const;
    [[nodiscard]] int false_alarms() const;
    /// Isolated runs whose position error is within their 95 % half-width, and isolated runs.
    [[nodiscard]] int covered() const;
    [[nodiscard]] int isolated() const;
};
std::vector<Group> groups(const std::vector<sim::CaseResult>& results);
/// A group points into `results`: a temporary would leave it dangling once the full expression
/// ends (a range-for over groups(sweep(...)) read freed summaries), so keep the results named.
std::vector<Group> groups(std::vector<sim::CaseResult>&& results) = delete;

}  // namespace leakd::test
