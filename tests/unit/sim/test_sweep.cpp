// The run summary's and the sweep's output: the 95 % half-width of the position, per case and
// per row of the table, on hand-made summaries (no plant is run).

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "leakd/sim/run_summary.hpp"
#include "leakd/sim/sweep.hpp"

using namespace leakd;

namespace {

/// An isolated case of the 2 % leak at `position_m`: its error and, when given, its half-width.
sim::CaseResult isolated_case(std::size_t index, double position_m, double error_m,
                              std::optional<double> ci95_m) {
    sim::CaseResult r;
    r.c.index = index;
    r.c.position_m = position_m;
    r.c.leak = {2.0, true};
    r.c.seed = index;
    sim::RunSummary& s = r.summary;
    s.alarm_times_s = {105.0};
    s.scored = true;
    s.truth = sim::LeakTruthSummary{100.0, position_m, 1e-4};
    s.detection_delay_s = 5.0;
    s.position_m = position_m + error_m;
    s.position_std_m = 0.1;
    s.position_ci95_m = ci95_m;
    s.position_error_m = error_m;
    s.leak_flow_m3s = 1e-4;
    s.leak_flow_error_pct = 0.0;
    return r;
}

/// The cells of a Markdown table row, without the outer bars.
std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, '|');  // before the first bar
    while (std::getline(ss, cell, '|')) {
        const auto b = cell.find_first_not_of(' ');
        const auto e = cell.find_last_not_of(' ');
        out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    return out;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string line;
    while (std::getline(ss, line))
        out.push_back(line);
    return out;
}

TEST(RunSummary, HalfWidthIsTheLastEstimates) {
    sim::SummaryCollector c;
    core::Estimate e;
    e.t_s = 1.0;
    e.alarm_t_s = 0.5;
    e.position_mean_m = 42.0;
    e.position_ci95_m = 3.0;
    c.add(e);
    e.t_s = 2.0;
    e.position_ci95_m = 0.25;
    c.add(e);
    const sim::RunSummary s = c.finish(0.0);
    ASSERT_TRUE(s.position_ci95_m);
    EXPECT_DOUBLE_EQ(*s.position_ci95_m, 0.25);
    EXPECT_DOUBLE_EQ(sim::to_json(s)["position_ci95_m"].get<double>(), 0.25);
}

TEST(RunSummary, HalfWidthIsNullWhenAbsent) {
    sim::SummaryCollector c;
    core::Estimate e;
    e.alarm_t_s = 0.5;
    e.position_mean_m = 42.0;  // isolated by a method without a half-width: NaN
    c.add(e);
    const sim::RunSummary s = c.finish(0.0);
    EXPECT_TRUE(s.position_m);
    EXPECT_FALSE(s.position_ci95_m);
    const nlohmann::json j = sim::to_json(s);
    ASSERT_TRUE(j.contains("position_ci95_m"));
    EXPECT_TRUE(j["position_ci95_m"].is_null());
}

TEST(RunSummary, NoHalfWidthWithoutALeak) {
    sim::SummaryCollector c;
    core::Estimate e;
    e.position_ci95_m = 1.0;  // no alarm: nothing of the isolation is reported
    c.add(e);
    EXPECT_FALSE(c.finish(0.0).position_ci95_m);
}

TEST(SweepSummary, CaseLineHasTheHalfWidth) {
    const nlohmann::json j = sim::case_json(isolated_case(3, 42.0, 0.1, 0.5));
    EXPECT_DOUBLE_EQ(j["position_ci95_m"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j["position_std_m"].get<double>(), 0.1);
    EXPECT_EQ(j["case"].get<int>(), 3);
    EXPECT_TRUE(
        sim::case_json(isolated_case(4, 42.0, 0.1, std::nullopt))["position_ci95_m"].is_null());
}

TEST(SweepSummary, HalfWidthMeanAndCoveragePerRow) {
    const std::vector<sim::CaseResult> results = {
        isolated_case(0, 42.0, 0.3, 0.5),   // inside
        isolated_case(1, 42.0, -0.8, 0.4),  // outside: |−0.8| > 0.4
        isolated_case(2, 42.0, -0.5, 0.5),  // on the edge counts as inside
        isolated_case(3, 10.0, 0.2, std::nullopt), isolated_case(4, 10.0, 0.1, std::nullopt),
    };
    const nlohmann::json agg = sim::aggregate(results);
    ASSERT_EQ(agg["table"].size(), 2u);
    const nlohmann::json* at10 = nullptr;
    const nlohmann::json* at42 = nullptr;
    for (const auto& row : agg["table"])
        (row["position_m"].get<double>() == 10.0 ? at10 : at42) = &row;
    ASSERT_TRUE(at10 && at42);

    EXPECT_NEAR((*at42)["ci95_mean_m"].get<double>(), (0.5 + 0.4 + 0.5) / 3, 1e-12);
    EXPECT_EQ((*at42)["ci95_covered"].get<int>(), 2);
    EXPECT_NEAR((*at42)["ci95_coverage"].get<double>(), 2.0 / 3.0, 1e-12);
    // The existing keys are still there.
    EXPECT_EQ((*at42)["isolated"].get<int>(), 3);
    EXPECT_NEAR((*at42)["position_window_std_mean_m"].get<double>(), 0.1, 1e-12);

    // No case with a half-width (the paper's isolation methods): null, not 0 %.
    EXPECT_TRUE((*at10)["ci95_mean_m"].is_null());
    EXPECT_TRUE((*at10)["ci95_coverage"].is_null());
    EXPECT_EQ((*at10)["ci95_covered"].get<int>(), 0);
}

TEST(SweepSummary, CaseWithoutHalfWidthIsNotCovered) {
    const std::vector<sim::CaseResult> results = {
        isolated_case(0, 42.0, 0.1, 0.5),
        isolated_case(1, 42.0, 0.1, std::nullopt),
    };
    const nlohmann::json row = sim::aggregate(results)["table"][0];
    EXPECT_DOUBLE_EQ(row["ci95_mean_m"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(row["ci95_coverage"].get<double>(), 0.5);
}

TEST(SweepSummary, NotIsolatedCasesAreLeftOutOfTheCoverage) {
    sim::CaseResult missed = isolated_case(1, 42.0, 0.0, 0.5);
    missed.summary.alarm_times_s.clear();
    missed.summary.detection_delay_s.reset();
    missed.summary.position_error_m.reset();
    missed.summary.leak_flow_error_pct.reset();
    const nlohmann::json row =
        sim::aggregate({isolated_case(0, 42.0, 1.0, 0.5), missed})["table"][0];
    EXPECT_EQ(row["isolated"].get<int>(), 1);
    EXPECT_DOUBLE_EQ(row["ci95_coverage"].get<double>(), 0.0);
    EXPECT_EQ(row["ci95_covered"].get<int>(), 0);
}

TEST(SweepSummary, MarkdownHasTheHalfWidthColumnsLast) {
    const std::vector<sim::CaseResult> results = {
        isolated_case(0, 42.0, 0.3, 0.5),
        isolated_case(1, 42.0, -0.8, 0.4),
        isolated_case(2, 42.0, 0.1, 0.36),
        isolated_case(3, 10.0, 0.2, std::nullopt),
    };
    const std::vector<std::string> md = lines(sim::markdown_table(sim::aggregate(results)));
    ASSERT_GE(md.size(), 4u);
    const std::vector<std::string> header = cells(md[0]);
    const std::vector<std::string> expected = {
        "leak",          "position (m)",  "detected",
        "delay p50 (s)", "delay p95 (s)", "position error mean (m)",
        "std (m)",       "mean abs (m)",  "magnitude error mean (%)",
        "mean abs (%)",  "ci95 mean (m)", "truth within ci95"};
    EXPECT_EQ(header, expected);
    EXPECT_EQ(cells(md[1]).size(), expected.size());
    // Rows in the order of the map: 10 m, then 42 m.
    const std::vector<std::string> at10 = cells(md[2]);
    const std::vector<std::string> at42 = cells(md[3]);
    ASSERT_EQ(at10.size(), expected.size());
    ASSERT_EQ(at42.size(), expected.size());
    EXPECT_EQ(at10[1], "10.0");
    EXPECT_EQ(at10[10], "–");
    EXPECT_EQ(at10[11], "–");
    EXPECT_EQ(at42[1], "42.0");
    EXPECT_EQ(at42[2], "3/3");
    EXPECT_EQ(at42[10], "0.42");
    EXPECT_EQ(at42[11], "2/3");
}

}  // namespace
