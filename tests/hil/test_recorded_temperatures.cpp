// leaksim's `--record` writes what leakd's recorder writes: with a temperature input configured,
// the t_in_c and t_out_c columns, carrying the measured temperature (docs/recording.md); and a
// recording whose temperatures stop being read replays as a pipe without them.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "csv_cells.hpp"
#include "hil_support.hpp"
#include "leakd/sim/scenario_run.hpp"

using namespace leakd;

namespace {

using leakd::test::csv_cells;

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
    return header.size();
}

const std::vector<std::string> temperature_inputs = {
    "daq.inputs.t_in={channel: 4, at_4ma: 0.0, at_20ma: 50.0}",
    "daq.inputs.t_out={channel: 5, at_4ma: 0.0, at_20ma: 50.0}"};

std::vector<std::string> recorded_header(const std::vector<std::string>& overrides,
                                         std::vector<std::string>* last_row) {
    const common::Config config = test::sim_config(overrides);
    plant::Scenario s = test::scenario(config, "config/scenarios/instruments/warming.yaml");
    s.duration_s = 120.0;
    sim::RunOptions o;
    o.record_path = "/tmp/leakd-recorded-temperatures-" + std::to_string(::getpid()) + ".csv";
    (void)sim::run_scenario(config, s, o);
    std::ifstream in(o.record_path);
    std::string line, last;
    std::getline(in, line);
    const std::vector<std::string> header = csv_cells(line);
    while (std::getline(in, last))
        if (!last.empty()) *last_row = csv_cells(last);
    std::remove(o.record_path.c_str());
    return header;
}

TEST(RecordedTemperatures, ConfiguredInputsAreRecordedColumns) {
    std::vector<std::string> row;
    const auto header = recorded_header(temperature_inputs, &row);
    const std::size_t t_in = column(header, "t_in_c"), t_out = column(header, "t_out_c");
    ASSERT_LT(t_in, header.size());
    ASSERT_LT(t_out, header.size());
    ASSERT_EQ(row.size(), header.size());
    // warming.yaml: 20 °C + 2 °C/h, 120 s in: 20.07 °C, read with the transmitters' noise.
    EXPECT_NEAR(std::stod(row[t_in]), 20.07, 0.3);
    EXPECT_NEAR(std::stod(row[t_out]), 20.07, 0.3);
}

TEST(RecordedTemperatures, WithoutInputsThereAreNoColumns) {
    std::vector<std::string> row;
    const auto header = recorded_header({}, &row);
    EXPECT_EQ(column(header, "t_in_c"), header.size());
    EXPECT_EQ(column(header, "t_out_c"), header.size());
}

// Both temperatures read, then lost from 120 s (empty cells: failed readings). The viscosity keeps
// its last value and the law no longer follows the warming: the level drifts as without
// temperatures, and level_trend auto fits its slope as it does then (docs/algorithm.md, "With the
// temperatures read"). Held, as while they were being read (commit 3c30b10), a 2 % leak at 42 m was
// placed 1.0 to 1.6 m short in these three seeds; fitted, within 0.2 m.
TEST(RecordedTemperatures, TemperaturesThatStopBeingReadLeaveTheLevelFitted) {
    const common::Config config = test::sim_config(temperature_inputs);
    const std::string base = "/tmp/leakd-lost-temperatures-" + std::to_string(::getpid());
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        plant::Scenario s = test::scenario(config, "config/scenarios/instruments/warming.yaml");
        s.seed = seed;
        ASSERT_EQ(s.leaks.size(), 1U);
        s.leaks[0].position_m = 42.0;
        s.leaks[0].flow_m3s = 9.8e-5;  // 2 % of the flow
        sim::RunOptions o;
        o.record_path = base + ".csv";
        (void)sim::run_scenario(config, s, o);
        std::ifstream in(o.record_path);
        std::ofstream out(base + "-lost.csv");
        std::string line;
        std::getline(in, line);
        const std::vector<std::string> header = csv_cells(line);
        const std::size_t t_in = column(header, "t_in_c"), t_out = column(header, "t_out_c");
        ASSERT_LT(std::max(t_in, t_out), header.size());
        out << line << '\n';
        while (std::getline(in, line)) {
            std::vector<std::string> cells = csv_cells(line);
            if (cells.size() != header.size()) continue;
            if (std::stod(cells[0]) >= 120.0) cells[t_in] = cells[t_out] = "";
            for (std::size_t i = 0; i < cells.size(); ++i)
                out << (i > 0 ? "," : "") << cells[i];
            out << '\n';
        }
        out.close();
        const sim::RunSummary r = sim::run_replay(config, base + "-lost.csv", {});
        std::remove(o.record_path.c_str());
        std::remove((base + "-lost.csv").c_str());
        ASSERT_TRUE(r.position_m.has_value());
        ASSERT_TRUE(r.position_ci95_m.has_value());
        std::printf("seed %d: %.2f m +- %.2f m\n", static_cast<int>(seed), *r.position_m,
                    *r.position_ci95_m);
        EXPECT_NEAR(*r.position_m, 42.0, 0.5);
        EXPECT_LE(std::abs(*r.position_m - 42.0), *r.position_ci95_m);
    }
}

}  // namespace
