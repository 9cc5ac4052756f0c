#include "leakd/daemon/latency_histogram.hpp"

#include <cmath>

namespace leakd::daemon {

LatencyHistogram::LatencyHistogram(int bins)
    : bins_(static_cast<std::size_t>(bins < 1 ? 1 : bins)) {
    for (auto& b : bins_)
        b.store(0, std::memory_order_relaxed);
}

std::vector<std::uint64_t> LatencyHistogram::bins() const {
    std::vector<std::uint64_t> out(bins_.size());
    for (std::size_t i = 0; i < bins_.size(); ++i)
        out[i] = bins_[i].load(std::memory_order_relaxed);
    return out;
}

LatencySummary LatencyHistogram::summary() const {
    LatencySummary s;
    const auto b = bins();
    s.overflows = overflows_.load(std::memory_order_relaxed);
    s.count = count_.load(std::memory_order_relaxed);
    if (s.count == 0) return s;
    s.min_us = static_cast<double>(min_ns_.load(std::memory_order_relaxed)) / 1000.0;
    s.max_us = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) / 1000.0;
    s.avg_us = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) / 1000.0 /
               static_cast<double>(s.count);
    s.p50_us = percentile_us(b, s.overflows, 0.5);
    s.p99_us = percentile_us(b, s.overflows, 0.99);
    s.p999_us = percentile_us(b, s.overflows, 0.999);
    return s;
}

double percentile_us(const std::vector<std::uint64_t>& bins, std::uint64_t overflows, double p) {
    std::uint64_t total = overflows;
    for (auto c : bins)
        total += c;
    if (total == 0) return 0.0;
    // The rank of the p-th sample, 1-based: the smallest r with r >= p·total.
    const auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(total)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < bins.size(); ++i) {
        seen += bins[i];
        if (seen >= rank && seen > 0) return static_cast<double>(i);
    }
    return static_cast<double>(bins.size());  // in the overflow
}

}  // namespace leakd::daemon
