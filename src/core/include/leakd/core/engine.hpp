#pragma once
// The LDI engine: filters (31), observer (12)–(13), residuals (14), detector (15)–(16),
// friction adaptation and freezing (21)–(29), isolation (17)–(19) and magnitude (20), composed
// with the states of docs/algorithm.md "States". step() allocates nothing and takes no locks: every
// buffer is sized in the constructor.

#include <array>
#include <cstdint>

#include "leakd/core/cross_correlation_detector.hpp"
#include "leakd/core/engine_config.hpp"
#include "leakd/core/estimate.hpp"
#include "leakd/core/fading_filter.hpp"
#include "leakd/core/friction_estimator.hpp"
#include "leakd/core/leak_free_learner.hpp"
#include "leakd/core/leak_locator.hpp"
#include "leakd/core/moc_observer.hpp"
#include "leakd/core/position_map.hpp"
#include "leakd/core/resolution_estimator.hpp"
#include "leakd/core/running_window.hpp"
#include "leakd/core/sample.hpp"
#include "leakd/core/signal_validator.hpp"
#include "leakd/core/steadiness_detector.hpp"
#include "leakd/core/steady_state_isolator.hpp"

namespace leakd::core {

class Engine {
  public:
    /// Validates the configuration (throws ParameterError) and allocates every buffer.
    explicit Engine(const EngineConfig& config);

    /// Processes one sample and returns the estimate for it.
    Estimate step(const Sample& sample);

    /// Acknowledges a raised alarm without clearing it. False when there is none.
    bool acknowledge();
    /// Clears a raised alarm (after repair): friction adapts again after a new warm-up.
    /// False when there is no alarm to clear.
    bool rearm();

    [[nodiscard]] EngineState state() const { return state_; }
    [[nodiscard]] bool leak_latched() const { return latched_; }
    [[nodiscard]] const DerivedPipe& pipe() const { return pipe_; }
    [[nodiscard]] const EngineConfig& config() const { return config_; }
    [[nodiscard]] const PositionMap& position_map() const { return map_; }
    [[nodiscard]] const MocObserver& observer() const { return observer_; }
    [[nodiscard]] std::uint64_t samples() const { return k_; }
    /// What the learner holds now (or held at the alarm, once frozen).
    [[nodiscard]] LearntState learnt() const { return frozen_ ? learnt_ : learner_.state(); }
    /// The friction law in use after the alarm.
    [[nodiscard]] const FrictionLaw& frozen_law() const { return law_; }

  private:
    void start(const Sample& s);
    void restart_after_fault(const Sample& s);
    void raise_alarm(double t_s);
    double friction_in_use() const { return frozen_ ? friction_frozen_ : friction_.value(); }
    /// The observer's first M − 1 sub-steps (`first_substeps`), or its last.
    void step_observer(double h_in, double h_out, bool first_substeps);
    /// The meters' learnt differential offset at flow q (0 until learnt).
    [[nodiscard]] double flow_offset(double q) const;
    static std::uint64_t samples_for(double seconds, double period);
    /// D/(A·ν) from the measured temperature when there is one, else the configured ν.
    double reynolds_per_flow(const Sample& s);
    /// A temperature was read within the last batch of the level's data before t_s.
    [[nodiscard]] bool temperatures_current(double t_s) const;
    /// Φ's level for a leak of `fraction` of the flow q at the pipe's middle.
    [[nodiscard]] double phi_of_leak(double fraction, double q) const;
    /// Time constants of (16)'s memory before Φ is learnt, once the offset is taken off.
    [[nodiscard]] double phi_settling_time_constants(double q_op) const;
    void place(Estimate& e, double z, double ci) const;

    EngineConfig config_;
    DerivedPipe pipe_;
    PositionMap map_;
    std::array<FadingFilter, channel_count> filters_;
    std::array<SignalValidator, channel_count> validators_;
    MocObserver observer_;
    FrictionEstimator friction_;
    FrictionFreezer freezer_;
    CrossCorrelationDetector detector_;
    LeakLocator locator_;
    RunningWindow magnitude_, balance_, positions_;
    LeakFreeLearner learner_;
    LearntState learnt_;  ///< frozen at the alarm
    SteadinessDetector steadiness_;
    /// The heads' resolution: the bias a quantised head leaves in the isolation's means.
    std::array<ResolutionEstimator, 2> head_resolution_;
    SteadyStateIsolator steady_;
    /// The same isolation with δ frozen at the flow before the leak for both meters, while
    /// steady_ splits δ's slope b between them: the difference, over b, is how the position
    /// moves with b, and b's uncertainty enters the interval through it (docs/algorithm.md, "The
    /// meters' offset and the flow"). Fed only while split_b_ is not 0.
    SteadyStateIsolator steady_unsplit_;
    double split_b_ = 0.0, split_b_std_ = 0.0;
    /// The same isolation with the law's exponent turned by its standard uncertainty about
    /// the level's operating point: the difference of the positions is how far that
    /// uncertainty moves z (docs/algorithm.md, "The exponent's uncertainty"). Fed only while
    /// exponent_std_ is not 0.
    SteadyStateIsolator steady_exponent_;
    double exponent_std_ = 0.0;
    /// The level's trend after this alarm: the configured one, `automatic` resolved at the
    /// alarm (LevelTrend).
    LevelTrend level_trend_ = LevelTrend::fit;
    /// Every call that feeds or tunes the isolation goes to both.
    template <class F>
    void each_isolator(F&& f) {
        f(steady_);
        if (split_b_ != 0.0) f(steady_unsplit_);
        if (exponent_std_ != 0.0) f(steady_exponent_);
    }
    /// steady_'s interval about its position z, with b's and the exponent's uncertainties.
    [[nodiscard]] double steady_ci95(double z) const;
    double rpf_ = 0.0;  ///< D/(A·ν): of the configured ν until a temperature is read
    double t_filtered_c_ = 0.0;
    bool have_temperature_ = false;
    double temperature_t_s_ = 0.0;         ///< the time of the last temperature read
    std::uint64_t offset_on_samples_ = 0;  ///< since the learnt offset is taken off the residuals
    double phi_before_offset_ = 0.0;       ///< |Φ| as the offset was first taken off
    FrictionLaw law_;                      ///< after the alarm
    bool use_law_ = false;                 ///< the observer follows law_ per reach after the alarm
    double threshold_ = 0.0;               ///< a, adaptive or configured
    double q_mean_ = 0.0;                  ///< (Qin + Qout)/2 of the last sample, filtered

    std::uint64_t startup_samples_, recovery_samples_, settle_samples_;

    EngineState state_ = EngineState::starting;
    EngineState state_before_fault_ = EngineState::starting;
    bool started_ = false;
    bool latched_ = false;  ///< a leak alarm is raised (until rearm)
    bool acknowledged_ = false;
    bool frozen_ = false;
    double friction_frozen_ = Estimate::none;
    double alarm_t_s_ = Estimate::none;
    double phi_at_alarm_ = Estimate::none;
    std::uint64_t k_ = 0;             ///< samples processed
    std::uint64_t warmup_left_ = 0;   ///< samples until STARTING ends, or decisions resume
    std::uint64_t isolate_from_ = 0;  ///< sample index from which positions are estimated
    std::uint8_t fault_mask_ = 0;
    // The last sample whose channels were all good, and the failed samples bridged since.
    Sample last_good_{};
    bool have_good_ = false;
    // Each channel's last good values: a gap is bridged with their median, so that the rising
    // edge of a spike that passed as good is not held for the whole gap
    // (docs/algorithm.md, "Spikes").
    static constexpr std::size_t bridge_median_samples = 5;
    std::array<std::array<double, bridge_median_samples>, channel_count> recent_good_{};
    std::size_t recent_count_ = 0;
    [[nodiscard]] double bridge_value(std::size_t channel) const;
    int gap_run_ = 0;
    std::uint32_t pending_events_ = 0;  ///< from ack/rearm, reported with the next sample
    EngineState last_reported_ = EngineState::starting;
};

}  // namespace leakd::core
