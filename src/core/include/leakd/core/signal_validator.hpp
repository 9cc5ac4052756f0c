#pragma once
// Plausibility checks on each measured signal, on top of the HAL's NAMUR checks: a value out of
// its plausible range, a jump no physical signal makes in one sample, a value that stopped
// changing (a real, noisy sensor never repeats itself for long). Each check is off when its
// parameter is zero. Besides the fixed largest step, a step can be judged against the signal's
// own learnt step noise (spike_sigmas): a real flow meter's spikes, and the tail of their decay,
// are many times its sample-to-sample noise but far below any fixed plausible step
// (docs/algorithm.md, "Spikes").

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "leakd/core/sample.hpp"

namespace leakd::core {

struct SignalCheckParams {
    double min = -INFINITY;  ///< plausible range (engineering units)
    double max = INFINITY;
    double max_step = 0.0;  ///< largest plausible change between two samples; 0 = off
    int spike_samples = 0;  ///< a jump that persists this long is a new level, not a spike
    int stuck_samples = 0;  ///< identical values for this many samples = stuck; 0 = off
    /// A step from the last good value beyond this many times the learnt RMS step is a spike
    /// (with the same persistence rule as max_step); 0 = off.
    double spike_sigmas = 0.0;
    double learn_time_constant_samples =
        1000.0;  ///< memory of the learnt RMS step and repeat chance
    /// The learnt RMS step is taken as at least this fraction of the value: a noise-free signal
    /// (a simulation) has none, and its operating-point changes are no spikes.
    double spike_floor_fraction = 5e-4;
    /// A run of identical values that ended in a change, not called stuck, shows what the live
    /// signal does: the stuck limit is at least this many times the longest such run. A signal
    /// without noise (a simulation, a reservoir's head) repeats itself for minutes between its
    /// changes, a noisy one for a few samples.
    double stuck_live_run_factor = 2.0;
    /// A run that follows settle_changes changes each at most this fraction of the signal's
    /// learnt RMS change is a signal without noise that has settled after a transient (a
    /// simulation's water hammer dying away to its last digit), not a stuck one: a noisy
    /// signal that freezes does so after changes of its noise's size. 0 = off.
    double settle_fraction = 0.1;
    /// How many of the last changes must have died away for a run to be a settled one: for
    /// white noise, all four below a tenth of its RMS change has a chance of about 4e-5.
    /// 1 to max_settle_changes.
    int settle_changes = 4;
    static constexpr int max_settle_changes = 16;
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
            const bool repeat = has_last_ && v == last_raw_;
            // A run that ends in a change without having been called stuck was the live
            // signal's; every change also tells the size of the signal's changes (settling).
            if (has_last_ && !repeat) {
                if (!stuck_run_) longest_live_run_ = std::max(longest_live_run_, repeats_);
                learn_change(v - last_raw_);
            }
            if (!repeat) stuck_run_ = false;
            repeats_ = repeat ? repeats_ + 1 : 0;
            last_raw_ = v;
            has_last_ = true;
            // How often the signal repeats itself when it is live, learnt from the runs not
            // yet called stuck (a stuck run must not teach that sticking is normal). A signal
            // constant from its first sample (a simulation without noise, a reservoir's head)
            // so learns that it repeats itself, and its limit outgrows any run.
            if (repeats_ + 1 < stuck_limit()) learn_repeat(repeat);
            if (repeats_ + 1 >= stuck_limit() && !settled_) {
                stuck_run_ = true;
                return ChannelStatus::stuck;
            }
        }
        const double step = has_good_ ? v - last_good_ : 0.0;
        if (has_good_ && implausible(step)) {
            // A jump is a new level (after a repair, say) once it has settled: spike_samples
            // suspect values in a row, each a plausible step from the one before. A spike's
            // decaying tail moves by more than that every sample until it is back near the
            // old level, so it is never taken for a new level (docs/algorithm.md, "Spikes").
            const bool settled = settle_run_ > 0 && !implausible(v - last_suspect_);
            settle_run_ = settled ? settle_run_ + 1 : 1;
            last_suspect_ = v;
            if (settle_run_ < std::max(p_.spike_samples, 1)) return ChannelStatus::spike;
        }
        settle_run_ = 0;
        if (has_good_ && p_.spike_sigmas > 0.0) learn_step(step);
        last_good_ = v;
        has_good_ = true;
        return ChannelStatus::ok;
    }

    /// Identical values in a row that make a stuck signal: stuck_samples, or more when the
    /// signal repeats itself (quantised, held by a slow poll): a run that a live signal with
    /// the learnt chance p of repeating makes with a chance below 1e-9, ln(1e-9)/ln(p); and at
    /// least stuck_live_run_factor times the longest run the live signal has shown
    /// (docs/algorithm.md, "Spikes").
    [[nodiscard]] int stuck_limit() const {
        const double live =
            p_.stuck_live_run_factor * (static_cast<double>(longest_live_run_) + 1.0);
        int limit = static_cast<int>(std::min(std::ceil(live), 1e9));
        limit = std::max(limit, p_.stuck_samples);
        if (!(repeat_fraction_ > 0.0) || repeat_count_ < warmup_steps) return limit;
        if (repeat_fraction_ >= 1.0) return std::numeric_limits<int>::max();
        const double n = std::log(1e-9) / std::log(repeat_fraction_);
        return n > 1e9 ? std::numeric_limits<int>::max()
                       : std::max(limit, static_cast<int>(std::ceil(n)));
    }

    /// The learnt RMS step of the good values (0 before the warm-up).
    [[nodiscard]] double rms_step() const {
        return steps_ >= warmup_steps ? std::sqrt(ms_step_) : 0.0;
    }

    /// The last run followed changes that died away to far below the signal's own: a signal
    /// without noise that has settled (it is not called stuck).
    [[nodiscard]] bool settled() const { return settled_; }

    void reset() {
        has_last_ = has_good_ = false;
        repeats_ = settle_run_ = 0;
        stuck_run_ = settled_ = false;
    }

    static constexpr std::size_t warmup_steps = 32;

  private:
    SignalCheckParams p_;
    double last_raw_ = 0.0;
    double last_good_ = 0.0;
    bool has_last_ = false;
    bool has_good_ = false;
    int repeats_ = 0;
    int settle_run_ = 0;  ///< suspect values in a row, each a plausible step from the last
    double last_suspect_ = 0.0;
    double ms_step_ = 0.0;  ///< mean square of the good steps, robust
    std::size_t steps_ = 0;
    double repeat_fraction_ = 0.0;  ///< chance that a live sample repeats the last one
    std::size_t repeat_count_ = 0;
    int longest_live_run_ = 0;  ///< repeats in the longest run that ended in a change, not stuck
    bool stuck_run_ = false;    ///< the current run has been called stuck
    double ms_change_ = 0.0;    ///< mean square of the raw signal's changes (repeats not counted)
    std::size_t changes_ = 0;
    /// |change|, the latest settle_changes of them (a fixed array: check() never allocates).
    std::array<double, SignalCheckParams::max_settle_changes> last_changes_{};
    bool settled_ = false;  ///< the present run follows changes that died away

    /// A step no physical signal makes in one sample: beyond max_step, or beyond spike_sigmas
    /// times the learnt RMS step (taken as at least spike_floor_fraction of the value).
    [[nodiscard]] bool implausible(double step) const {
        const bool too_big = p_.max_step > 0.0 && std::abs(step) > p_.max_step;
        const double floor = p_.spike_floor_fraction * std::abs(last_good_);
        const bool unlike =
            p_.spike_sigmas > 0.0 && steps_ >= warmup_steps &&
            step * step > p_.spike_sigmas * p_.spike_sigmas * std::max(ms_step_, floor * floor);
        return too_big || unlike;
    }

    void learn_repeat(bool repeat) {
        ++repeat_count_;
        const double w = std::max(1.0 / std::max(p_.learn_time_constant_samples, 1.0),
                                  1.0 / static_cast<double>(repeat_count_));
        repeat_fraction_ += w * ((repeat ? 1.0 : 0.0) - repeat_fraction_);
    }

    /// One change of the raw value: its square joins the mean square as learn_step's do (a
    /// spike's moves it little), and whether the latest settle_changes changes were all below
    /// settle_fraction of the RMS change before them decides `settled_`.
    void learn_change(double change) {
        const double a = std::abs(change);
        const double rms = std::sqrt(ms_change_);
        const auto n = static_cast<std::size_t>(
            std::clamp(p_.settle_changes, 1, SignalCheckParams::max_settle_changes));
        last_changes_[changes_ % n] = a;
        learn_square(a * a, ms_change_, changes_);
        const auto latest = std::span(last_changes_).first(n);
        const double largest = *std::max_element(latest.begin(), latest.end());
        settled_ = p_.settle_fraction > 0.0 && changes_ > warmup_steps + n &&
                   largest <= p_.settle_fraction * rms;
    }

    void learn_step(double step) { learn_square(step * step, ms_step_, steps_); }

    /// A plain mean over the warm-up, then exponentially weighted, each square clipped at 3²
    /// times the mean square (/0.9707, the clipped mean square of a Gaussian), so that a
    /// transient moves it little and a lasting rise of the noise still raises it.
    void learn_square(double sq, double& mean_square, std::size_t& count) const {
        ++count;
        if (count > warmup_steps) sq = std::min(sq, 9.0 * mean_square) / 0.9707;
        const double w = std::max(1.0 / std::max(p_.learn_time_constant_samples, 1.0),
                                  1.0 / static_cast<double>(count));
        mean_square += w * (sq - mean_square);
    }
};

}  // namespace leakd::core
