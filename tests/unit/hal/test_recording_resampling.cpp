// A recording of another sample period, resampled to the configured Δt (docs/recording.md,
// "Another sample period"): each grid point the latest row at or before it, a faster file
// sampled, a slower one held, a gap of the file left a gap.

#include <sstream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal_test_support.hpp"
#include "leakd/hal/replay_daq.hpp"
#include "leakd/recording/recording_reader.hpp"

namespace {

using leakd::common::RecordingError;
using leakd::common::RecordingReader;
using leakd::common::RecordingRow;
using leakd::hal::InputFrame;
using leakd::hal::OutputFrame;
using leakd::hal::ReplayDaq;
using testing::HasSubstr;

constexpr auto resampled = RecordingReader::Timing::resampled;
const std::string header = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";

/// Rows at the given times; row k's h_in is 4 + 1e-3·k, so that a delivered row tells its source.
std::string rows_at(const std::vector<double>& times) {
    std::ostringstream s;
    s.precision(12);
    for (std::size_t k = 0; k < times.size(); ++k)
        s << times[k] << ",0.0046,0.0045," << 4.0 + 1e-3 * static_cast<double>(k) << ",1.0\n";
    return s.str();
}

std::vector<double> evenly(int n, double step) {
    std::vector<double> t;
    for (int k = 0; k < n; ++k)
        t.push_back(k * step);
    return t;
}

/// The source row (from h_in) and the time of every row delivered.
struct Delivered {
    std::vector<int> source;
    std::vector<double> t;
};

Delivered read_all(RecordingReader& r) {
    Delivered d;
    RecordingRow row;
    while (r.next(row)) {
        d.source.push_back(static_cast<int>(std::lround((row.h_in_m - 4.0) / 1e-3)));
        d.t.push_back(row.t_s);
    }
    return d;
}

TEST(RecordingResampling, AFasterFileIsSampledOnTheGrid) {
    leakd::test::TempDir dir;
    // 1 s at 0.01 s (a simulator's step), replayed at 0.1 s: every tenth row.
    RecordingReader r(dir.write("fast.csv", header + rows_at(evenly(100, 0.01))), 0.1, resampled);
    EXPECT_DOUBLE_EQ(r.period_s(), 0.1);
    EXPECT_NEAR(r.file_period_s(), 0.01, 1e-12);
    const Delivered d = read_all(r);
    ASSERT_EQ(d.t.size(), 10u);  // 0 … 0.9; the last row is at 0.99
    for (std::size_t k = 0; k < d.t.size(); ++k) {
        EXPECT_NEAR(d.t[k], 0.1 * static_cast<double>(k), 1e-12);
        EXPECT_EQ(d.source[k], static_cast<int>(10 * k));
    }
    EXPECT_EQ(r.rows(), 10u);
}

TEST(RecordingResampling, ASlowerFileIsHeldAsASlowPollHoldsIt) {
    leakd::test::TempDir dir;
    // Five rows 0.3 s apart (a historian's poll), replayed at 0.1 s: each row three times, the
    // last one until its own time.
    RecordingReader r(dir.write("slow.csv", header + rows_at(evenly(5, 0.3))), 0.1, resampled);
    const Delivered d = read_all(r);
    ASSERT_EQ(d.t.size(), 13u);  // 0 … 1.2
    for (std::size_t k = 0; k < d.t.size(); ++k)
        EXPECT_EQ(d.source[k], static_cast<int>(k / 3)) << "grid point " << k;
    EXPECT_NEAR(d.t.back(), 1.2, 1e-12);
}

TEST(RecordingResampling, AGapOfTheFileStaysAGapNotAHeldValue) {
    leakd::test::TempDir dir;
    // 0.1 s rows with 0.4–0.9 missing: a grid point within 1.5 of the file's periods of its row
    // holds it (jitter), later ones are not delivered.
    RecordingReader r(dir.write("gap.csv", header + rows_at({0.0, 0.1, 0.2, 0.3, 1.0, 1.1})), 0.1,
                      resampled);
    const Delivered d = read_all(r);
    const std::vector<int> source = {0, 1, 2, 3, 3, 4, 5};
    EXPECT_EQ(d.source, source);
    ASSERT_EQ(d.t.size(), 7u);
    EXPECT_NEAR(d.t[4], 0.4, 1e-12);
    EXPECT_NEAR(d.t[5], 1.0, 1e-12);
}

TEST(RecordingResampling, ALongGapIsCrossedInOneStep) {
    leakd::test::TempDir dir;
    // A day without rows: the next row is the grid point at or after it, found at once (the
    // replay then counts the day's missing samples or stops: ReplayDaq's max_gap_s).
    RecordingReader r(dir.write("day.csv", header + rows_at({0.0, 0.1, 86400.05, 86400.15})), 0.1,
                      resampled);
    const Delivered d = read_all(r);
    // 0, 0.1, 0.2 (row 1 held), 86400.1 (row 2); 86400.2 is past the last row.
    const std::vector<int> source = {0, 1, 1, 2};
    EXPECT_EQ(d.source, source);
    ASSERT_EQ(d.t.size(), 4u);
    EXPECT_NEAR(d.t[3], 86400.1, 1e-6);
}

TEST(RecordingResampling, TheStatusAndTemperatureColumnsComeWithTheirRows) {
    leakd::test::TempDir dir;
    std::ostringstream s;
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,q_in_status,t_in_c\n";
    for (int k = 0; k < 20; ++k)
        s << 0.05 * k << ",0.0046,0.0045,4.0,1.0," << (k == 4 ? "open_loop" : "ok") << ","
          << 20.0 + k << "\n";
    RecordingReader r(dir.write("st.csv", s.str()), 0.2, resampled);
    RecordingRow row;
    ASSERT_TRUE(r.next(row));
    EXPECT_DOUBLE_EQ(row.t_in_c, 20.0);
    ASSERT_TRUE(r.next(row));  // 0.2 s: row 4
    EXPECT_EQ(row.status[0], leakd::core::ChannelStatus::open_loop);
    EXPECT_DOUBLE_EQ(row.t_in_c, 24.0);
    EXPECT_EQ(row.line, 6u);
}

TEST(RecordingResampling, WithoutItAnotherPeriodIsRefusedNamingTheOption) {
    leakd::test::TempDir dir;
    const auto path = dir.write("fast.csv", header + rows_at(evenly(30, 0.01)));
    try {
        RecordingReader r(path, 0.118);
        ADD_FAILURE() << "a file at 0.01 s was accepted for 0.118 s";
    } catch (const RecordingError& e) {
        EXPECT_THAT(e.what(), HasSubstr("sample period 0.01 s"));
        EXPECT_THAT(e.what(), HasSubstr("leaksim replay --resample"));
        EXPECT_THAT(e.what(), HasSubstr("daq.replay.resample"));
    }
}

TEST(RecordingResampling, AResampledReplayCountsTheFilesGapAsMissingSamples) {
    leakd::test::TempDir dir;
    std::vector<double> times = evenly(40, 0.05);  // 0 … 1.95 s
    for (int k = 0; k < 20; ++k)
        times.push_back(3.0 + 0.05 * k);  // after a gap of about a second
    ReplayDaq daq(dir.write("gap.csv", header + rows_at(times)), 0.118, true);
    daq.configure();
    daq.activate(OutputFrame{});
    InputFrame in;
    int failed = 0, good = 0;
    while (!daq.exhausted()) {
        ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
        (in.status[0] == leakd::core::ChannelStatus::daq_error ? failed : good) += 1;
    }
    // Grid points 0 … 16 (to 1.888 s) and 26 … 33 (3.068–3.894 s) have rows; 2.006 s holds the
    // row at 1.95 s (0.056 s after it, within 1.5 file periods, 0.075 s); 2.124–2.950 s, eight
    // grid points, have none and are the replay's missing samples.
    EXPECT_EQ(good, 17 + 1 + 8);
    EXPECT_EQ(failed, 8);
    EXPECT_EQ(daq.counters().missing_samples, 8u);
}

}  // namespace
