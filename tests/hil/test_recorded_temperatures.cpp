// leaksim's `--record` writes what leakd's recorder writes: with a temperature input configured,
// the t_in_c and t_out_c columns, carrying the measured temperature (docs/recording.md).

#include <cmath>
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
    const auto header =
        recorded_header({"daq.inputs.t_in={channel: 4, at_4ma: 0.0, at_20ma: 50.0}",
                         "daq.inputs.t_out={channel: 5, at_4ma: 0.0, at_20ma: 50.0}"},
                        &row);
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

}  // namespace
