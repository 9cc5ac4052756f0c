// The recording CSV of docs/recording.md: columns by name in any order, others ignored, the
// period checked against Δt within 1 %, and every kind of bad input named by line and column.

#include <cmath>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal_test_support.hpp"
#include "leakd/recording/recording_reader.hpp"

namespace {

using leakd::common::RecordingError;
using leakd::common::RecordingReader;
using leakd::common::RecordingRow;
using testing::HasSubstr;

constexpr double dt = 0.118;

std::string rows(int n, double t0 = 0.0, double step = dt) {
    std::ostringstream s;
    s.precision(12);
    for (int k = 0; k < n; ++k)
        s << t0 + k * step << ",0.0046,0.0045," << 4.0 + 1e-3 * k << ",1.0\n";
    return s.str();
}

const std::string header = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";

/// Reads the whole file; returns the error, or fails the test when there is none.
RecordingError error_reading(const std::string& path, double period = dt) {
    try {
        RecordingReader r(path, period);
        RecordingRow row;
        while (r.next(row)) {
        }
    } catch (const RecordingError& e) {
        return e;
    }
    ADD_FAILURE() << "expected a RecordingError";
    return RecordingError({}, "", "none");
}

TEST(RecordingReader, ReadsEveryRowInOrder) {
    leakd::test::TempDir d;
    const auto p = d.write("a.csv", header + rows(30));
    RecordingReader r(p, dt);
    EXPECT_NEAR(r.period_s(), dt, 1e-12);
    RecordingRow row;
    int n = 0;
    while (r.next(row)) {
        EXPECT_NEAR(row.t_s, n * dt, 1e-9);
        EXPECT_DOUBLE_EQ(row.q_in_m3s, 0.0046);
        EXPECT_DOUBLE_EQ(row.q_out_m3s, 0.0045);
        EXPECT_NEAR(row.h_in_m, 4.0 + 1e-3 * n, 1e-12);
        EXPECT_DOUBLE_EQ(row.h_out_m, 1.0);
        EXPECT_EQ(row.line, static_cast<std::size_t>(n + 2));
        ++n;
    }
    EXPECT_EQ(n, 30);
    EXPECT_EQ(r.rows(), 30u);
}

TEST(RecordingReader, ColumnsByNameInAnyOrderOthersIgnored) {
    leakd::test::TempDir d;
    const auto p = d.write("b.csv",
                           "state,h_out_m,raw_ma_q_in,t_s,q_out_m3s,note,h_in_m,q_in_m3s\r\n"
                           "MONITORING,1.5,12.0,0.0,0.0045,x y,4.5,0.0046\r\n"
                           "LEAK,1.6,abc,0.118,0.0044,,4.6,0.0047\r\n");
    RecordingReader r(p, dt);
    RecordingRow row;
    ASSERT_TRUE(r.next(row));
    EXPECT_DOUBLE_EQ(row.t_s, 0.0);
    EXPECT_DOUBLE_EQ(row.h_out_m, 1.5);
    EXPECT_DOUBLE_EQ(row.h_in_m, 4.5);
    EXPECT_DOUBLE_EQ(row.q_in_m3s, 0.0046);
    ASSERT_TRUE(r.next(row));
    EXPECT_DOUBLE_EQ(row.q_out_m3s, 0.0044);
    EXPECT_FALSE(r.next(row));
}

TEST(RecordingReader, AMissingColumnIsNamed) {
    leakd::test::TempDir d;
    const auto e = error_reading(d.write("c.csv", "t_s,q_in_m3s,q_out_m3s,h_in_m\n0,1,1,1\n"));
    EXPECT_THAT(e.what(), HasSubstr("c.csv:1: h_out_m: the required column 'h_out_m' is missing"));
    EXPECT_EQ(e.where().line, 1);
}

TEST(RecordingReader, ANonNumericCellIsNamedByLineAndColumn) {
    leakd::test::TempDir d;
    std::string text = header + rows(20);
    text += "2.478,0.0046,zero,4.0,1.0\n";
    const auto e = error_reading(d.write("d.csv", text));
    EXPECT_EQ(e.where().line, 22);
    EXPECT_EQ(e.where().column, 3);
    EXPECT_EQ(e.key(), "q_out_m3s");
    EXPECT_THAT(e.what(), HasSubstr("d.csv:22:3: q_out_m3s: 'zero' is not a number"));
}

TEST(RecordingReader, AnEmptyCellIsNamed) {
    leakd::test::TempDir d;
    const auto e = error_reading(d.write("e.csv", header + "0,0.0046,,4,1\n"));
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 3);
    EXPECT_THAT(e.what(), HasSubstr("empty"));
}

TEST(RecordingReader, TimeGoingBackwardsIsNamed) {
    leakd::test::TempDir d;
    const auto e = error_reading(d.write("f.csv", header + rows(15) + "1.0,0.0046,0.0045,4,1\n"));
    EXPECT_EQ(e.where().line, 17);
    EXPECT_EQ(e.where().column, 1);
    EXPECT_EQ(e.key(), "t_s");
    EXPECT_THAT(e.what(), HasSubstr("does not increase"));
}

TEST(RecordingReader, ARepeatedTimeIsNotIncreasing) {
    leakd::test::TempDir d;
    const auto e =
        error_reading(d.write("g.csv", header + "0,1,1,1,1\n0.118,1,1,1,1\n0.118,1,1,1,1\n"));
    EXPECT_EQ(e.where().line, 4);
    EXPECT_THAT(e.what(), HasSubstr("strictly increasing"));
}

TEST(RecordingReader, NaNIsNamed) {
    leakd::test::TempDir d;
    std::string text = header + rows(12) + "1.416,0.0046,0.0045,NaN,1\n";
    const auto e = error_reading(d.write("h.csv", text));
    EXPECT_EQ(e.where().line, 14);
    EXPECT_EQ(e.where().column, 4);
    EXPECT_EQ(e.key(), "h_in_m");
    EXPECT_THAT(e.what(), HasSubstr("NaN"));
    const auto inf = error_reading(d.write("i.csv", header + "0,inf,1,1,1\n"));
    EXPECT_EQ(inf.where().column, 2);
    EXPECT_THAT(inf.what(), HasSubstr("not finite"));
}

TEST(RecordingReader, AShortRowNamesTheMissingColumn) {
    leakd::test::TempDir d;
    const auto e = error_reading(d.write("j.csv", header + "0,0.0046,0.0045\n"));
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 4);
    EXPECT_EQ(e.key(), "h_in_m");
    EXPECT_THAT(e.what(), HasSubstr("is missing"));
}

TEST(RecordingReader, APeriodOffByMoreThanOnePercentNamesBothNumbers) {
    leakd::test::TempDir d;
    const auto e = error_reading(d.write("k.csv", header + rows(20, 0.0, 0.1)));
    EXPECT_THAT(e.what(), HasSubstr("sample period 0.1 s"));
    EXPECT_THAT(e.what(), HasSubstr("configured 0.118 s"));
    EXPECT_THAT(e.what(), HasSubstr("more than 1 %"));
    EXPECT_EQ(e.where().line, 2);
    // Within 1 % it is accepted.
    const auto ok = d.write("l.csv", header + rows(20, 0.0, dt * 1.009));
    EXPECT_NO_THROW(RecordingReader(ok, dt));
    const auto off = d.write("m.csv", header + rows(20, 0.0, dt * 1.011));
    EXPECT_THROW(RecordingReader(off, dt), RecordingError);
}

TEST(RecordingReader, EmptyAndUnreadableFiles) {
    leakd::test::TempDir d;
    EXPECT_THAT(error_reading(d.write("n.csv", "")).what(), HasSubstr("the file is empty"));
    EXPECT_THAT(error_reading(d.path("absent.csv")).what(), HasSubstr("cannot open the file"));
    // A header alone is a recording without samples.
    RecordingReader r(d.write("o.csv", header), dt);
    RecordingRow row;
    EXPECT_FALSE(r.next(row));
}

TEST(RecordingReader, ADuplicateRequiredColumnIsRefused) {
    leakd::test::TempDir d;
    const auto e = error_reading(d.write("p.csv", "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_s\n"));
    EXPECT_EQ(e.where().column, 6);
    EXPECT_THAT(e.what(), HasSubstr("appears twice"));
}

TEST(RecordingReader, AnOverlongLineIsRefusedWithoutReadingItWhole) {
    leakd::test::TempDir d;
    std::string text = header + rows(3) + std::string(RecordingReader::max_line + 10, '1') + "\n";
    const auto e = error_reading(d.write("q.csv", text));
    EXPECT_EQ(e.where().line, 5);
    EXPECT_THAT(e.what(), HasSubstr("longer than"));
}

TEST(RecordingReader, TheLastLineNeedsNoNewlineAndBlankLinesAreSkipped) {
    leakd::test::TempDir d;
    RecordingReader r(d.write("r.csv", "\xEF\xBB\xBF" + header + "0,1,1,1,1\n\n0.118,1,1,1,2"), dt);
    RecordingRow row;
    ASSERT_TRUE(r.next(row));
    ASSERT_TRUE(r.next(row));
    EXPECT_DOUBLE_EQ(row.h_out_m, 2.0);
    EXPECT_EQ(row.line, 4u);
    EXPECT_FALSE(r.next(row));
}

}  // namespace
