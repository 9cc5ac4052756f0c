// The recording: docs/recording.md's columns and the superset, rotation, flushing, reopening,
// and that it reads back through the replay reader.

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "csv_cells.hpp"
#include "daemon_test_support.hpp"
#include "leakd/daemon/recorder.hpp"
#include "leakd/recording/recording_format.hpp"
#include "leakd/recording/recording_reader.hpp"

using namespace leakd;

namespace {

daemon::Snapshot snapshot(std::uint64_t k, double period) {
    daemon::Snapshot s;
    s.cycle = k;
    s.t_s = static_cast<double>(k) * period;
    s.sample.t_s = s.t_s;
    s.sample.q_in_m3s = 4.9e-3 + 1e-9 * static_cast<double>(k);
    s.sample.q_out_m3s = 4.8e-3;
    s.sample.h_in_m = 4.7;
    s.sample.h_out_m = 1.3;
    s.ma = {16.1, 16.0, 14.7, 7.0};
    s.estimate.t_s = s.t_s;
    s.estimate.sample_index = k;
    s.valve_count = 2;
    s.valve_percent[0] = 100.0;
    s.valve_percent[1] = 0.0;
    return s;
}

std::vector<std::string> files(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(Recorder, TheHeaderHoldsTheContractsColumnsAndMore) {
    common::RecordingConfig c;
    c.dir = "/nonexistent";
    daemon::Recorder r(c, {"V-1", "V-2"});
    const std::string h = r.header();
    EXPECT_EQ(h.rfind("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,", 0), 0u);
    for (const char* col :
         {"q_in_ma", "q_in_status", "q_in_filt_m3s", "phi", "friction", "state", "position_mean_m",
          "valve_V-1_percent", "learning_held", "cycle", "outputs", "wake_latency_us"})
        EXPECT_NE(h.find(col), std::string::npos) << col;
}

TEST(Recorder, RowsReplayThroughTheReplayReader) {
    test::TempDir dir;
    common::RecordingConfig c;
    c.dir = dir / "rec";
    daemon::Recorder r(c, {"V-1", "V-2"});
    r.open();
    const double period = 0.118;
    for (std::uint64_t k = 0; k < 50; ++k)
        r.append(snapshot(k, period));
    // A failed read: no values; the required columns repeat the last ones.
    auto failed = snapshot(50, period);
    failed.sample.q_in_m3s = failed.sample.q_out_m3s = failed.sample.h_in_m =
        failed.sample.h_out_m = NAN;
    failed.sample.status.fill(core::ChannelStatus::daq_error);
    r.append(failed);
    r.close();
    EXPECT_EQ(r.rows(), 51u);

    common::RecordingReader in(r.path(), period);
    common::RecordingRow row;
    std::uint64_t k = 0;
    while (in.next(row)) {
        const auto expected = snapshot(std::min<std::uint64_t>(k, 49), period);
        EXPECT_DOUBLE_EQ(row.t_s, static_cast<double>(k) * period);
        EXPECT_DOUBLE_EQ(row.q_in_m3s, expected.sample.q_in_m3s);  // exact: replay is bit-true
        EXPECT_DOUBLE_EQ(row.h_out_m, 1.3);
        ++k;
    }
    EXPECT_EQ(k, 51u);
}

TEST(Recorder, RotatesBySizeAndOnReopenAndPrunes) {
    test::TempDir dir;
    common::RecordingConfig c;
    c.dir = dir / "rec";
    c.max_file_bytes = 20000;
    c.max_files = 3;
    daemon::Recorder r(c, {"V-1"});
    r.open();
    for (std::uint64_t k = 0; k < 400; ++k) {
        r.append(snapshot(k, 0.118));
        if (k % 20 == 0) r.flush();
    }
    r.close();
    const auto f = files(c.dir);
    EXPECT_EQ(f.size(), 3u);  // more were written; the oldest were pruned
    for (const auto& p : f) {
        const std::string text = test::read_file(p);
        EXPECT_EQ(text.rfind("t_s,q_in_m3s", 0), 0u) << p << " has no header";
        EXPECT_LT(text.size(), 20000u + 4096u);
    }
    daemon::Recorder r2(c, {"V-1"});
    r2.open();
    const std::string first = r2.path();
    r2.reopen();  // SIGHUP
    EXPECT_NE(r2.path(), first);
    EXPECT_TRUE(std::filesystem::exists(first));
}

TEST(Recorder, FlushPeriodBoundsWhatACrashLoses) {
    test::TempDir dir;
    common::RecordingConfig c;
    c.dir = dir / "rec";
    c.flush_period_s = 1.0;
    daemon::Recorder r(c, {"V-1"});
    r.open();
    const double t0 = daemon::monotonic_s();
    r.tick(t0);
    r.append(snapshot(0, 0.118));
    r.tick(t0 + 0.5);
    EXPECT_EQ(std::filesystem::file_size(r.path()), 0u);  // buffered
    r.tick(t0 + 1.01);
    EXPECT_GT(std::filesystem::file_size(r.path()), 0u);  // on disk within the period
}

TEST(Recorder, AnUnwritableDirectoryIsAnErrorNamingIt) {
    common::RecordingConfig c;
    c.dir = "/proc/leakd-cannot-be-here";
    daemon::Recorder r(c, {});
    try {
        r.open();
        FAIL() << "opened";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("/proc/leakd-cannot-be-here"), std::string::npos);
    }
}

TEST(Recorder, TheBalanceGuardsHoldIsAColumn) {
    const common::RecordingFormat format({"V-1", "V-2"});
    std::string header = format.header();
    header.pop_back();  // the newline
    const auto names = test::csv_cells(header);
    const auto col = std::find(names.begin(), names.end(), "learning_held") - names.begin();
    ASSERT_LT(static_cast<std::size_t>(col), names.size()) << header;
    for (const bool held : {false, true}) {
        auto s = snapshot(7, 0.118);
        s.estimate.learning_held = held;
        std::string row;
        format.append_row(s.sample, s.ma, s.estimate, {s.valve_percent.data(), s.valve_count}, row);
        EXPECT_LE(row.size(), format.max_row_length());
        ASSERT_EQ(row.back(), '\n');
        row.pop_back();
        const auto values = test::csv_cells(row);
        ASSERT_EQ(values.size(), names.size()) << row;
        EXPECT_EQ(values[static_cast<std::size_t>(col)], held ? "1" : "0");
    }
}

TEST(Recorder, TemperatureColumnsOnlyWhenConfigured) {
    common::RecordingConfig c;
    c.dir = "/nonexistent";
    // Not configured: the columns of before, exactly.
    const daemon::Recorder plain(c, {"V-1", "V-2"});
    EXPECT_EQ(plain.header().find("t_in_c"), std::string::npos);
    EXPECT_EQ(plain.header().rfind("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,q_in_ma,", 0), 0u);
    const daemon::Recorder with(c, {"V-1", "V-2"}, true);
    EXPECT_EQ(
        with.header().rfind("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_in_c,t_out_c,q_in_ma,", 0),
        0u);
    std::string rest = with.header();
    rest.erase(rest.find(",t_in_c,t_out_c"), std::string(",t_in_c,t_out_c").size());
    EXPECT_EQ(rest, plain.header());
}

TEST(Recorder, TemperaturesReplayThroughTheReplayReader) {
    test::TempDir dir;
    common::RecordingConfig c;
    c.dir = dir / "rec";
    daemon::Recorder r(c, {"V-1", "V-2"}, true);
    r.open();
    const double period = 0.118;
    for (std::uint64_t k = 0; k < 30; ++k) {
        auto s = snapshot(k, period);
        s.sample.t_in_c = 18.0 + 1e-3 * static_cast<double>(k);
        s.sample.t_out_c = k == 20 ? NAN : 19.5;  // a failed reading
        r.append(s);
    }
    r.close();
    common::RecordingReader in(r.path(), period);
    EXPECT_TRUE(in.has_temperature(0));
    EXPECT_TRUE(in.has_temperature(1));
    common::RecordingRow row;
    std::uint64_t k = 0;
    while (in.next(row)) {
        EXPECT_EQ(row.t_in_c, 18.0 + 1e-3 * static_cast<double>(k));  // bit-true
        if (k == 20)
            EXPECT_TRUE(std::isnan(row.t_out_c));
        else
            EXPECT_EQ(row.t_out_c, 19.5);
        EXPECT_DOUBLE_EQ(row.h_out_m, 1.3);
        ++k;
    }
    EXPECT_EQ(k, 30u);
}

}  // namespace
