// The 1 µs latency histogram: bins, overflow, percentiles as cyclictest reads them.

#include <gtest/gtest.h>

#include "leakd/daemon/latency_histogram.hpp"

using leakd::daemon::LatencyHistogram;
using leakd::daemon::percentile_us;

TEST(LatencyHistogram, OneMicrosecondBinsAndAnOverflow) {
    LatencyHistogram h(100);
    h.record(0);
    h.record(999);      // 0 µs bin
    h.record(1000);     // 1 µs
    h.record(42'500);   // 42 µs
    h.record(-5);       // a clock step backwards counts as 0
    h.record(100'000);  // 100 µs: beyond the last bin (0..99)
    const auto b = h.bins();
    EXPECT_EQ(b[0], 3u);
    EXPECT_EQ(b[1], 1u);
    EXPECT_EQ(b[42], 1u);
    const auto s = h.summary();
    EXPECT_EQ(s.count, 6u);
    EXPECT_EQ(s.overflows, 1u);
    EXPECT_DOUBLE_EQ(s.min_us, 0.0);
    EXPECT_DOUBLE_EQ(s.max_us, 100.0);
}

TEST(LatencyHistogram, Percentiles) {
    std::vector<std::uint64_t> bins(10, 0);
    bins[2] = 900;
    bins[5] = 99;
    bins[9] = 1;
    EXPECT_DOUBLE_EQ(percentile_us(bins, 0, 0.5), 2.0);
    EXPECT_DOUBLE_EQ(percentile_us(bins, 0, 0.9), 2.0);
    EXPECT_DOUBLE_EQ(percentile_us(bins, 0, 0.99), 5.0);
    EXPECT_DOUBLE_EQ(percentile_us(bins, 0, 0.999), 5.0);
    EXPECT_DOUBLE_EQ(percentile_us(bins, 0, 1.0), 9.0);
    EXPECT_DOUBLE_EQ(percentile_us(bins, 10, 0.999), 10.0);  // in the overflow
    EXPECT_DOUBLE_EQ(percentile_us(std::vector<std::uint64_t>(5, 0), 0, 0.5), 0.0);
}

TEST(LatencyHistogram, SummaryAverages) {
    LatencyHistogram h(1000);
    for (int i = 1; i <= 100; ++i)
        h.record(i * 1000);
    const auto s = h.summary();
    EXPECT_DOUBLE_EQ(s.avg_us, 50.5);
    EXPECT_DOUBLE_EQ(s.p50_us, 50.0);
    EXPECT_DOUBLE_EQ(s.p99_us, 99.0);
    EXPECT_DOUBLE_EQ(s.min_us, 1.0);
}
