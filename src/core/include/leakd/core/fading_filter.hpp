#pragma once
// Fading-memory (first-order recursive) filter, eq. (31): s̄(k) = α·s̄(k−1) + (1−α)·s(k).

namespace leakd::core {

class FadingFilter {
  public:
    explicit FadingFilter(double alpha = 0.0) : alpha_(alpha) {}

    /// Starts the filter at a value (the first sample), so it has no start-up transient.
    void reset(double value) {
        value_ = value;
        primed_ = true;
    }

    double update(double sample) {
        if (!primed_) {
            reset(sample);
        } else {
            value_ = alpha_ * value_ + (1.0 - alpha_) * sample;
        }
        return value_;
    }

    [[nodiscard]] double value() const { return value_; }
    [[nodiscard]] bool primed() const { return primed_; }
    void clear() {
        value_ = 0.0;
        primed_ = false;
    }

  private:
    double alpha_;
    double value_ = 0.0;
    bool primed_ = false;
};

}  // namespace leakd::core
