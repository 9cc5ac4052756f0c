#pragma once
// A fixed-capacity window of the last n values with O(1) mean and standard deviation.
// Storage is allocated once, at construction; push() never allocates.

#include <cmath>
#include <cstddef>
#include <vector>

namespace leakd::core {

class RunningWindow {
  public:
    explicit RunningWindow(std::size_t capacity = 1) : values_(capacity == 0 ? 1 : capacity, 0.0) {}

    void push(double v) {
        if (count_ == values_.size()) {
            const double old = values_[head_];
            sum_ -= old;
            sum_sq_ -= old * old;
        } else {
            ++count_;
        }
        values_[head_] = v;
        sum_ += v;
        sum_sq_ += v * v;
        head_ = (head_ + 1) % values_.size();
        // Re-sum once per lap so that rounding in the running sums cannot accumulate.
        if (head_ == 0) resum();
    }

    void clear() {
        head_ = count_ = 0;
        sum_ = sum_sq_ = 0.0;
    }

    [[nodiscard]] std::size_t size() const { return count_; }
    [[nodiscard]] std::size_t capacity() const { return values_.size(); }
    [[nodiscard]] bool full() const { return count_ == values_.size(); }
    [[nodiscard]] double sum() const { return sum_; }
    [[nodiscard]] double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }

    /// Population standard deviation of the values in the window.
    [[nodiscard]] double stddev() const {
        if (count_ < 2) return 0.0;
        const double n = static_cast<double>(count_);
        const double m = sum_ / n;
        // Subtracting the mean inside the sum would be exact but O(n); the running form loses
        // digits only when |mean| ≫ spread, which a re-sum per lap keeps in check.
        const double var = sum_sq_ / n - m * m;
        return var > 0.0 ? std::sqrt(var) : 0.0;
    }

    /// The i-th oldest value still in the window (0 = oldest).
    [[nodiscard]] double oldest(std::size_t i) const {
        const std::size_t start = (head_ + values_.size() - count_) % values_.size();
        return values_[(start + i) % values_.size()];
    }

  private:
    void resum() {
        sum_ = sum_sq_ = 0.0;
        for (std::size_t i = 0; i < count_; ++i) {
            const double v = oldest(i);
            sum_ += v;
            sum_sq_ += v * v;
        }
    }

    std::vector<double> values_;
    std::size_t head_ = 0;
    std::size_t count_ = 0;
    double sum_ = 0.0;
    double sum_sq_ = 0.0;
};

}  // namespace leakd::core
