#pragma once
// Plausibility checks on each measured signal, on top of the HAL's NAMUR checks: a value out of
// its plausible range, a jump no physical signal makes in one sample, a value that stopped
// changing (a real, noisy sensor never repeats itself for long). Each check is off when its
// parameter is zero.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "leakd/core/sample.hpp"

namespace leakd::core {

struct SignalCheckParams {
    double min = -INFINITY;  ///< plausible range (engineering units)
    double max = INFINITY;
    double max_step = 0.0;  ///< largest plausible change between two samples; 0 = off
    int spike_samples = 0;  ///< a jump that persists this long is a new level, not a spike
    int stuck_samples = 0;  ///< identical values for this many samples = stuck; 0 = off
};

class SignalValidator {
  public:
    explicit SignalValidator(const SignalCheckParams& p = {}) : p_(p) {}

    /// Classifies one value. `incoming` is what the HAL said; it wins when not ok.
    ChannelStatus check(double v, ChannelStatus incoming) {
        if (incoming != ChannelStatus::ok) {
            repeats_ = 0;
            return incoming;
        }
        if (!std::isfinite(v)) return ChannelStatus::not_finite;
        if (v < p_.min || v > p_.max) return ChannelStatus::out_of_range;

        if (p_.stuck_samples > 0) {
            repeats_ = (has_last_ && v == last_raw_) ? repeats_ + 1 : 0;
            last_raw_ = v;
            has_last_ = true;
            if (repeats_ + 1 >= p_.stuck_samples) return ChannelStatus::stuck;
        }
        if (p_.max_step > 0.0 && has_good_ && std::abs(v - last_good_) > p_.max_step) {
            // A jump that persists for spike_samples is a new level (after a repair, say).
            if (++jump_samples_ < std::max(p_.spike_samples, 1)) return ChannelStatus::spike;
        }
        jump_samples_ = 0;
        last_good_ = v;
        has_good_ = true;
        return ChannelStatus::ok;
    }

    void reset() {
        has_last_ = has_good_ = false;
        repeats_ = jump_samples_ = 0;
    }

  private:
    SignalCheckParams p_;
    double last_raw_ = 0.0;
    double last_good_ = 0.0;
    bool has_last_ = false;
    bool has_good_ = false;
    int repeats_ = 0;
    int jump_samples_ = 0;
};

}  // namespace leakd::core
