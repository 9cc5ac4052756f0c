// leaksim and leakd run the same cycle (daemon::Cycle): on the same scenario and seed,
// `leaksim run --record` and `leakd --simulated-clock` record the same rows, column for column
// (leakd's own columns after them, the cycle and the clock's, aside): the same time stamps, the
// same inputs, the same estimates, the same alarm (docs/recording.md).

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "csv_cells.hpp"
#include "leakd_process.hpp"

namespace {

using leakd::hil::Leakd;
using leakd::hil::Result;
using leakd::hil::sh;
using leakd::hil::TempDir;
const std::string& src = leakd::hil::source_dir;

using leakd::test::csv_cells;

std::string strip_newline(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r'))
        s.pop_back();
    return s;
}

TEST(OneCycle, LeaksimAndLeakdRecordTheSameRowsOnTheSameScenario) {
    // Experiment 1: seed 1, a 1e-4 m3/s leak at 600 s, the alarm near 614 s.
    const std::string scenario = src + "/config/scenarios/experiment1.yaml";
    const std::string config = src + "/config/prototype-sim.yaml";
    TempDir dir;

    // leakd on the simulated clock, until its alarm and isolation, then stopped (it records
    // every cycle, in files that may rotate: their rows in order, one header).
    Leakd d(dir, scenario);
    ASSERT_TRUE(d.wait_for_socket()) << sh("cat " + d.log).out;
    const Result watched = d.ctl("watch --until ISOLATED --max-time 120");
    ASSERT_EQ(watched.code, 0) << watched.out << sh("cat " + d.log).out;
    ASSERT_EQ(d.terminate(), 0) << sh("cat " + d.log).out;
    const auto files = leakd::hil::recordings(d.record_dir);
    ASSERT_FALSE(files.empty());
    std::vector<std::string> daemon_rows;
    for (const auto& f : files) {
        const auto lines = leakd::hil::read_lines(f).lines;
        daemon_rows.insert(daemon_rows.end(), lines.begin() + (daemon_rows.empty() ? 0 : 1),
                           lines.end());
    }

    // leaksim on the same scenario and seed.
    const std::string csv = dir / "leaksim.csv";
    const Result run = sh(std::string(LEAKSIM_BIN) + " run --config " + config + " --scenario " +
                          scenario + " --seed 1 --record " + csv);
    ASSERT_EQ(run.code, 0) << run.out;
    const auto sim_rows = leakd::hil::read_lines(csv).lines;

    ASSERT_GE(sim_rows.size(), 2u);
    ASSERT_GE(daemon_rows.size(), 2u);
    const std::vector<std::string> sim_header = csv_cells(strip_newline(sim_rows[0]));
    const std::vector<std::string> daemon_header = csv_cells(strip_newline(daemon_rows[0]));
    // leakd's header is leaksim's, then its own columns.
    ASSERT_GT(daemon_header.size(), sim_header.size());
    ASSERT_TRUE(std::equal(sim_header.begin(), sim_header.end(), daemon_header.begin()))
        << sim_rows[0] << daemon_rows[0];
    const auto state = static_cast<std::size_t>(
        std::find(sim_header.begin(), sim_header.end(), "state") - sim_header.begin());
    ASSERT_LT(state, sim_header.size());

    // Row for row, as far as both go (leaksim runs the scenario's 1200 s, leakd as long as it
    // ran), the alarm among them.
    const std::size_t rows = std::min(daemon_rows.size(), sim_rows.size());
    std::size_t alarm_row = 0;
    for (std::size_t i = 1; i < rows; ++i) {
        const std::vector<std::string> a = csv_cells(strip_newline(sim_rows[i]));
        std::vector<std::string> b = csv_cells(strip_newline(daemon_rows[i]));
        ASSERT_GE(b.size(), a.size()) << "row " << i;
        b.resize(a.size());
        ASSERT_EQ(a, b) << "row " << i << "\nleaksim: " << sim_rows[i]
                        << "leakd:   " << daemon_rows[i];
        if (alarm_row == 0 && a[state] == "LEAK") alarm_row = i;
    }
    EXPECT_GT(alarm_row, 0u) << "the alarm is among the rows compared";
    // The first row is stamped 0, as the first period of the loop.
    EXPECT_EQ(csv_cells(strip_newline(sim_rows[1]))[0], "0");
}

}  // namespace
