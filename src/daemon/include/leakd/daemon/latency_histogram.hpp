#pragma once
// A latency histogram as cyclictest keeps it: 1 µs bins from 0 to `bins` µs, an overflow
// count, min/max/sum. One writer (the real-time thread) records without allocating, locking
// or a read-modify-write instruction; any thread may read it at any time (relaxed atomics:
// a reader sees each counter whole, possibly a sample apart from another).

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace leakd::daemon {

struct LatencySummary {
    std::uint64_t count = 0;
    std::uint64_t overflows = 0;  ///< samples beyond the last bin
    double min_us = 0.0, avg_us = 0.0, max_us = 0.0;
    double p50_us = 0.0, p99_us = 0.0, p999_us = 0.0;  ///< bins (whole µs, rounded down)
};

class LatencyHistogram {
  public:
    explicit LatencyHistogram(int bins);

    /// Real-time path: one sample in nanoseconds (negative counts as 0).
    void record(std::int64_t ns) noexcept {
        const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
        const std::uint64_t us = v / 1000;
        auto bump = [](std::atomic<std::uint64_t>& a) {
            a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        };
        if (us < bins_.size())
            bump(bins_[us]);
        else
            bump(overflows_);
        bump(count_);
        sum_ns_.store(sum_ns_.load(std::memory_order_relaxed) + v, std::memory_order_relaxed);
        if (v > max_ns_.load(std::memory_order_relaxed))
            max_ns_.store(v, std::memory_order_relaxed);
        if (v < min_ns_.load(std::memory_order_relaxed))
            min_ns_.store(v, std::memory_order_relaxed);
    }

    /// Readers (the supervisor).
    [[nodiscard]] LatencySummary summary() const;
    /// The bin counts (index = µs), as they are now.
    [[nodiscard]] std::vector<std::uint64_t> bins() const;
    [[nodiscard]] std::size_t bin_count() const { return bins_.size(); }

  private:
    std::vector<std::atomic<std::uint64_t>> bins_;
    std::atomic<std::uint64_t> overflows_{0}, count_{0}, sum_ns_{0}, max_ns_{0};
    std::atomic<std::uint64_t> min_ns_{UINT64_MAX};
};

/// Percentile `p` (0..1) of a histogram with 1 µs bins: the bin (whole µs, rounded down, as
/// cyclictest's histogram prints them) in which the p-th sample falls; a sample in the
/// overflow gives the number of bins.
double percentile_us(const std::vector<std::uint64_t>& bins, std::uint64_t overflows, double p);

}  // namespace leakd::daemon
