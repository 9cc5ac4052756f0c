#include "leakd/core/engine.hpp"

#include <algorithm>
#include <cmath>

#include "leakd/core/water_viscosity.hpp"

namespace leakd::core {

std::uint64_t Engine::samples_for(double seconds, double period) {
    return seconds <= 0.0 ? 0 : static_cast<std::uint64_t>(std::ceil(seconds / period - 1e-9));
}

Engine::Engine(const EngineConfig& config)
    : config_(config),
      pipe_(validate(config)),
      map_(config.position_map),
      observer_(pipe_),
      friction_(config.friction, pipe_.friction_term_s_per_m3),
      freezer_(config.freeze_window, config.freeze_offset),
      detector_(config.correlation_lambda, config.correlation_shifts),
      locator_(config.pipe.length_m, config.isolation_mu, config.isolation_shifts),
      magnitude_(static_cast<std::size_t>(config.magnitude_window)),
      balance_(static_cast<std::size_t>(config.magnitude_window)),
      positions_(static_cast<std::size_t>(config.isolation_window)),
      learner_(
          {config.learning_time_constant_s,
           config.learning_delay_s,
           config.sample_period_s,
           config.learning_min_s,
           config.friction_law,
           pipe_.diameter_m,
           pipe_.diameter_m / (pipe_.area_m2 * pipe_.kinematic_viscosity_m2s),
           config.friction_law_exponent,
           config.learning_shape_time_constant_s,
           1.0 / (2.0 * config.pipe.gravity_ms2 * pipe_.diameter_m * pipe_.area_m2 * pipe_.area_m2),
           config.pipe.length_m,
           config.learning_correlation_s,
           config.learning_level_trend != LevelTrend::off,
           config.learning_offset_flow_slope_max,
           config.learning_guard_sigmas,
           config.learning_guard_window_s,
           config.learning_guard_hold_s,
           config.learning_balance_confirms_alarm,
           config.learning_exponent_resolved_sigmas,
           config.friction_law_exponent_std}),
      steadiness_({.sample_period_s = config.sample_period_s,
                   .block_s = config.steadiness_block_s,
                   .sigmas = config.steadiness_sigmas,
                   .noise_time_constant_s = config.steadiness_noise_time_constant_s,
                   .holdoff_s = config.steadiness_holdoff_s}),
      head_resolution_{
          ResolutionEstimator(config.steadiness_noise_time_constant_s / config.sample_period_s),
          ResolutionEstimator(config.steadiness_noise_time_constant_s / config.sample_period_s)},
      steady_(
          {config.pipe.length_m,
           1.0 / (2.0 * config.pipe.gravity_ms2 * pipe_.diameter_m * pipe_.area_m2 * pipe_.area_m2),
           config.sample_period_s, config.steady_batch_s}),
      steady_unsplit_(steady_),
      steady_exponent_(steady_),
      rpf_(pipe_.diameter_m / (pipe_.area_m2 * pipe_.kinematic_viscosity_m2s)),
      threshold_(config.threshold),
      startup_samples_(samples_for(config.startup_s, config.sample_period_s)),
      recovery_samples_(samples_for(config.fault_recovery_s, config.sample_period_s)),
      settle_samples_(samples_for(config.isolation_settle_s, config.sample_period_s)) {
    for (std::size_t i = 0; i < channel_count; ++i) {
        filters_[i] = FadingFilter(config.filter_alpha);
        validators_[i] = SignalValidator(config.checks[i]);
    }
}

void Engine::start(const Sample& s) {
    double f0 = config_.friction_datasheet;
    if (config_.initial_friction == InitialFriction::swamee_jain) {
        const double re = std::abs(s.q_in_m3s) * pipe_.diameter_m /
                          (pipe_.area_m2 * pipe_.kinematic_viscosity_m2s);
        f0 = swamee_jain(re, config_.roughness_m, pipe_.diameter_m);
    }
    friction_.reset(f0);
    started_ = true;
    restart_after_fault(s);
    state_ = EngineState::starting;
    warmup_left_ = startup_samples_;
}

void Engine::restart_after_fault(const Sample& s) {
    filters_[0].reset(s.q_in_m3s);
    filters_[1].reset(s.q_out_m3s);
    filters_[2].reset(s.h_in_m);
    filters_[3].reset(s.h_out_m);
    // The observer restarts from the steady state of this sample (docs/algorithm.md (12)–(13)),
    // with the friction in use.
    observer_.initialise_steady(
        s.h_in_m, s.h_out_m,
        frozen_ && use_law_ ? law_ : FrictionLaw::constant_f(friction_in_use()));
}

Estimate Engine::step(const Sample& s) {
    Estimate e;
    e.t_s = s.t_s;
    e.sample_index = k_++;
    e.events = pending_events_;
    pending_events_ = 0;

    // Plausibility of every channel; any failure means no decision from this sample.
    std::uint8_t mask = 0;
    for (std::size_t i = 0; i < channel_count; ++i) {
        e.status[i] = validators_[i].check(s.value(static_cast<Channel>(i)), s.status[i]);
        if (e.status[i] != ChannelStatus::ok) mask |= static_cast<std::uint8_t>(1u << i);
    }
    e.fault_mask = mask;
    if (mask != fault_mask_ && (mask != 0 && fault_mask_ != 0)) e.events |= event::fault_change;

    // A short gap (a failed read, a one-sample spike) is bridged with the last good values: the
    // observer keeps its time grid and nothing restarts, where a fault would cost the
    // fault_recovery_s warm-up (a board failing one read in fifty would never decide again).
    // Bridged samples are neither learnt nor used for the position.
    Sample held;
    const Sample* in = &s;
    const bool bridged = mask != 0 && started_ && have_good_ && state_ != EngineState::fault &&
                         gap_run_ < config_.max_gap_samples;
    if (bridged) {
        ++gap_run_;
        held = last_good_;
        held.t_s = s.t_s;
        for (std::size_t i = 0; i < channel_count; ++i) {
            const auto c = static_cast<Channel>(i);
            held.set(c, e.status[i] == ChannelStatus::ok ? s.value(c) : bridge_value(i));
        }
        in = &held;
        e.events |= event::gap_bridged;
    }

    if (mask != 0 && !bridged) {
        if (state_ != EngineState::fault) {
            state_before_fault_ = state_;
            state_ = EngineState::fault;
            e.events |= event::fault_begin;
            learner_.flush_delay();  // no leak-free statistics bridge a fault
            recent_count_ = 0;       // nor do the values before it
            steadiness_.interrupt();
            each_isolator([](SteadyStateIsolator& i) { i.interrupt(); });
        }
        fault_mask_ = mask;
        e.q_in_m3s = s.q_in_m3s;
        e.q_out_m3s = s.q_out_m3s;
        e.h_in_m = s.h_in_m;
        e.h_out_m = s.h_out_m;
    } else {
        if (!bridged) {
            gap_run_ = 0;
            last_good_ = s;
            have_good_ = true;
            for (std::size_t i = 0; i < channel_count; ++i)
                recent_good_[i][recent_count_ % bridge_median_samples] =
                    s.value(static_cast<Channel>(i));
            ++recent_count_;
            head_resolution_[0].add(s.h_in_m);
            head_resolution_[1].add(s.h_out_m);
        }
        if (!started_) {
            start(s);
        } else if (state_ == EngineState::fault) {
            e.events |= event::fault_end;
            restart_after_fault(s);
            if (latched_) {
                state_ = state_before_fault_ == EngineState::isolated ? EngineState::isolated
                                                                      : EngineState::leak;
            } else {
                state_ = EngineState::starting;
                detector_.reset();
            }
            warmup_left_ = recovery_samples_;
        }
        fault_mask_ = 0;

        // (31) fading-memory filters
        const double q_in = filters_[0].update(in->q_in_m3s);
        const double q_out = filters_[1].update(in->q_out_m3s);
        const double h_in = filters_[2].update(in->h_in_m);
        const double h_out = filters_[3].update(in->h_out_m);
        const double rpf = reynolds_per_flow(*in);
        // Steady or transient: the block this sample belongs to, decided one block later.
        const std::uint64_t block = steadiness_.block();
        const bool decided = steadiness_.add({q_in, q_out, h_in, h_out});

        // (21)–(22) on x̂(k−1) and u(k), f̂(k) by (26)–(28), then the observer step (12) with
        // it; with M sub-steps per sample the regressors are the sample's (docs/algorithm.md,
        // "The grid"). Frozen, the observer steps with the frozen law.
        if (!frozen_) {
            const FrictionRegressors reg = observer_.prepare_sample(h_in, h_out, friction_in_use());
            friction_.update(reg, q_in, q_out);  // (26)–(28)
            freezer_.push(friction_.value());
            observer_.finish_sample(h_in, h_out, friction_in_use());
        } else {
            step_observer(h_in, h_out, true);
            step_observer(h_in, h_out, false);
        }
        const double q_in_hat = observer_.q_in();
        const double q_out_hat = observer_.q_out();

        // (14)
        const double r_in = q_in - q_in_hat;
        const double r_out = q_out - q_out_hat;
        // The meters' learnt differential offset looks like a leak to (14): remove it, split
        // evenly, before correlating; at the present flow (docs/algorithm.md, "The meters'
        // offset and the flow").
        q_mean_ = 0.5 * (q_in + q_out);
        const double offset = flow_offset(q_mean_);
        // How long the offset has been taken off (16)'s residuals: while its memory still holds
        // residuals from before, Φ is not learnt (LearnerInput::phi_usable).
        if (config_.learning && config_.learn_flow_offset && learner_.offset_valid()) {
            // Φ as the offset is first taken off (the last one without it): what the memory of
            // (16) still holds of the residuals from before, fading as λ^n.
            if (offset_on_samples_++ == 0 && std::isfinite(detector_.value()))
                phi_before_offset_ = std::abs(detector_.value());
        }
        const double phi =
            detector_.update(r_in - 0.5 * offset, r_out + 0.5 * offset);  // (15)–(16)
        locator_.update(r_in - 0.5 * offset, r_out + 0.5 * offset, q_in_hat, q_out_hat);  // (19)
        magnitude_.push(r_in - r_out - offset);                                           // (20)
        balance_.push(q_in - q_out - offset);
        if (state_ == EngineState::monitoring && config_.learning && !bridged) {
            LearnerInput li{q_in, q_out, h_in, h_out, friction_.value(), phi, s.t_s, block, rpf};
            li.has_moments = true;
            li.moments = detector_.moments();
            li.offset_applied = offset;
            li.phi_usable =
                offset_on_samples_ == 0 ||
                static_cast<double>(offset_on_samples_) * (1.0 - config_.correlation_lambda) >=
                    phi_settling_time_constants(0.5 * std::abs(q_in + q_out));
            learner_.add(li, steadiness_);
        }
        if (config_.adaptive_threshold && !frozen_) {
            // Φ is in (m³/s)²: floor and default follow the operating point. The learnt
            // threshold once Φ has threshold_min_s of leak-free statistics; a conservative
            // default until then.
            const LearntState l = learner_.state();
            const double q_op = l.phi_valid ? std::abs(l.flow) : 0.5 * std::abs(q_in + q_out);
            const double floor = phi_of_leak(config_.threshold_floor_leak_fraction, q_op);
            if (l.phi_valid && l.phi_seconds >= config_.threshold_min_s) {
                threshold_ = std::min(floor, l.phi_mean - config_.threshold_sigmas * l.phi_std);
                // What the offset's uncertainty alone makes of Φ, which a short stretch of Φ
                // has not yet shown: an error e ~ N(0, σ_δ²) left on the residuals gives
                // Φ ≈ −(m+1)·e²/4, whose mean − k·std is −(m+1)·σ_δ²/4·(1 + √2·k)
                // (docs/algorithm.md, "The alarm threshold").
                if (config_.learn_flow_offset && l.offset_valid)
                    threshold_ =
                        std::min(threshold_, phi_of_leak(1.0, l.offset_std_at(q_mean_)) *
                                                 (1.0 + std::sqrt(2.0) * config_.threshold_sigmas));
            } else {
                threshold_ = phi_of_leak(config_.threshold_default_leak_fraction, q_op);
            }
        }

        const bool deciding = warmup_left_ == 0;
        if (warmup_left_ > 0) --warmup_left_;

        switch (state_) {
            case EngineState::starting:
                if (warmup_left_ == 0) state_ = EngineState::monitoring;
                break;
            case EngineState::monitoring:
                // No decision from a bridged sample: Φ has it, the next good sample decides.
                // A leak loses water: a Φ the balance contradicts (below its leak-free mean)
                // is a transient's, not a leak's (docs/algorithm.md, "The balance confirms
                // the alarm"). Not before the guard has engaged, nor without learning (the
                // learner then sees no sample).
                if (phi < threshold_ && !bridged && !learner_.balance_contradicts_a_leak()) {
                    raise_alarm(s.t_s);
                    e.events |= event::alarm;
                }
                break;
            case EngineState::leak:
            case EngineState::isolated:
                if (config_.isolation_method == IsolationMethod::steady_state && steady_.active()) {
                    if (use_law_ && have_temperature_)
                        each_isolator(
                            [&](SteadyStateIsolator& i) { i.set_reynolds_per_flow(rpf); });
                    // The level's uncertainty grows after its data as its models predict;
                    // held (widen) it includes the slope's bias, extrapolated it follows the
                    // slope.
                    const LevelForecast& lf = learnt_.level_forecast;
                    const double dt = std::max(0.0, s.t_s - learnt_.level_time_s);
                    const bool extrapolate = level_trend_ == LevelTrend::extrapolate;
                    const bool fitted = level_trend_ == LevelTrend::fit;
                    // Fitted, the slope's uncertainty is the fit's; the level's at its data
                    // and its random walk since remain.
                    const double var = extrapolate ? lf.variance(dt)
                                       : fitted ? std::max(lf.c0, lf.variance(dt) - lf.c2 * dt * dt)
                                                : lf.frozen_variance(dt);
                    if (learnt_.valid && learnt_.level > 0.0 && std::isfinite(var)) {
                        each_isolator([&](SteadyStateIsolator& i) {
                            i.set_law_uncertainty(std::sqrt(var) / learnt_.level);
                            if (extrapolate) i.set_level_factor(lf.mean(dt) / learnt_.level);
                        });
                    }
                    // A quantised head's bias, once in the learnt level and once after the
                    // leak (different operating points: independent), for each head.
                    const double head_bias = std::hypot(head_resolution_[0].mean_bias(),
                                                        head_resolution_[1].mean_bias());
                    each_isolator([&](SteadyStateIsolator& i) { i.set_head_bias(head_bias); });
                    if (learnt_.valid && config_.learn_flow_offset) {
                        const double sd = learnt_.offset_std_at(learnt_.flow);
                        const double offset_sd = std::sqrt(
                            sd * sd + learnt_.flow_offset_drift *
                                          std::max(0.0, s.t_s - learnt_.flow_offset_time_s));
                        each_isolator(
                            [&](SteadyStateIsolator& i) { i.set_offset_uncertainty(offset_sd); });
                    }
                    if (deciding && k_ > isolate_from_ && !bridged)
                        each_isolator([&](SteadyStateIsolator& i) {
                            i.add(q_in, q_out, h_in, h_out, block, s.t_s);
                        });
                    if (decided)
                        each_isolator([&](SteadyStateIsolator& i) {
                            i.decide(steadiness_.decided_block(), steadiness_.decided_steady());
                        });
                }
                if (deciding && k_ > isolate_from_ && !bridged) {
                    double z = 0.0;
                    if (config_.isolation_method == IsolationMethod::steady_state) {
                        z = steady_.position();
                    } else {
                        z = locator_.position(config_.isolation_method);
                    }
                    e.position_m = z;
                    if (std::isfinite(z)) positions_.push(z);
                    if (state_ == EngineState::leak && positions_.full()) {
                        state_ = EngineState::isolated;
                        e.events |= event::isolated;
                    }
                }
                break;
            case EngineState::fault:
                break;
        }

        e.q_in_m3s = q_in;
        e.q_out_m3s = q_out;
        e.h_in_m = h_in;
        e.h_out_m = h_out;
        e.q_in_hat_m3s = q_in_hat;
        e.q_out_hat_m3s = q_out_hat;
        e.r_in_m3s = r_in;
        e.r_out_m3s = r_out;
        e.phi = phi;
        e.friction_in = friction_.f_in();
        e.friction_out = friction_.f_out();
        e.leak_flow_m3s = magnitude_.mean();
        e.leak_flow_balance_m3s = balance_.mean();
        // The steady segment's mean averages more samples than the window of (20).
        if (steady_.active() && steady_.segment_samples() >= magnitude_.capacity())
            e.leak_flow_m3s = steady_.leak_flow();
    }

    e.state = state_;
    e.friction = friction_in_use();
    e.friction_frozen = friction_frozen_;
    if (frozen_ && config_.learning && learnt_.valid) {
        e.friction_exponent_shift = learnt_.exponent_shift;
        e.friction_exponent_learnt = learnt_.exponent_learnt;
        e.friction_exponent_learnt_std = learnt_.exponent_learnt_std;
        e.friction_exponent_std = exponent_std_;
    }
    e.acknowledged = acknowledged_;
    e.alarm_t_s = alarm_t_s_;
    e.phi_at_alarm = phi_at_alarm_;
    e.threshold = threshold_;
    if (config_.learning) {
        const LearntState l = learnt();
        e.flow_offset_m3s = flow_offset(q_mean_);
        if (l.valid) e.phi_std = l.phi_std;
        e.learning_held = state_ == EngineState::monitoring && l.guarded;
    }
    if (positions_.size() > 0) {
        // The steady-state estimate is a least-squares mean of its own, with its confidence
        // interval; the window gives the spread of the running estimate of the other methods.
        if (config_.isolation_method == IsolationMethod::steady_state) {
            const double z = steady_.position();
            place(e, z, steady_ci95(z));
            if (std::isfinite(e.position_m)) e.position_m = e.position_mean_m;
        } else {
            e.position_mean_m = positions_.mean();
            e.position_std_m = positions_.stddev();
            e.position_real_m = map_.to_real(e.position_mean_m);
        }
    }
    if (e.state != last_reported_) e.events |= event::state_changed;
    last_reported_ = e.state;
    return e;
}

void Engine::raise_alarm(double t_s) {
    latched_ = true;
    acknowledged_ = false;
    alarm_t_s_ = t_s;
    phi_at_alarm_ = detector_.value();
    learnt_ = learner_.state();
    const bool learnt = config_.learning && learnt_.valid;
    // With the temperatures read, the law follows the viscosity, and the level's slope fitted
    // after the alarm would mostly follow the heads' noise: the level is held and the interval
    // widened by its learnt slope instead (docs/algorithm.md, "The level's slope after the
    // alarm", "With the temperatures read").
    // A temperature that has stopped being read no longer follows the viscosity (it keeps its
    // last value): the level then drifts as without one, and is fitted.
    level_trend_ = config_.learning_level_trend;
    if (level_trend_ == LevelTrend::automatic)
        level_trend_ = temperatures_current(t_s) ? LevelTrend::widen : LevelTrend::fit;
    // With learning, the friction law fitted to the leak-free data before the leak (the delay
    // line keeps the leak's onset out), evaluated at the recent flow; without, the paper's
    // window (29) and a law through that value.
    if (learnt) {
        law_ = learnt_.law;
        friction_frozen_ = law_(learnt_.flow);
    } else {
        friction_frozen_ = freezer_.freeze();
        if (!std::isfinite(friction_frozen_)) friction_frozen_ = friction_.value();
        law_ = FrictionLaw::anchored(
            config_.friction_law, friction_frozen_, observer_.q_in(), pipe_.diameter_m,
            pipe_.diameter_m / (pipe_.area_m2 * pipe_.kinematic_viscosity_m2s),
            config_.friction_law_exponent);
    }
    frozen_ = true;
    use_law_ = config_.friction_law != FrictionLaw::Kind::constant;
    if (config_.isolation_method == IsolationMethod::steady_state) {
        // The level's uncertainty: the spread of f̂ over the effective number of independent
        // samples behind the mean (an exponential window spans about two time constants).
        // The level's uncertainty: the variance of the drifting level filter (or, without
        // learning, none known).
        const double rel = learnt ? learnt_.law_relative_std : 0.0;
        const double offset_std =
            learnt && config_.learn_flow_offset ? learnt_.offset_std_at(learnt_.flow) : 0.0;
        // δ's slope in the flow moves the meters' errors as the leak moves their flows. b is
        // shrunk by the variance of the slopes the data show beyond their noise (an empirical
        // Bayes prior, b² − var(b) at least 0): at one flow b is noise about its prior's 0, with
        // the prior's variance.
        const bool split = learnt && config_.learn_flow_offset && config_.learning_offset_split &&
                           learnt_.offset_valid && std::isfinite(learnt_.flow_offset_slope);
        const double b = learnt_.flow_offset_slope;
        const double b_var = std::max(0.0, learnt_.flow_offset_slope_var);
        const double shrink = split && b * b > b_var ? 1.0 - b_var / (b * b) : 0.0;
        split_b_ = shrink * b;
        split_b_std_ = std::sqrt(shrink * b_var);
        const FrictionLaw law = use_law_ ? law_ : FrictionLaw::constant_f(friction_frozen_);
        const double offset = flow_offset(q_mean_);
        each_isolator([&](SteadyStateIsolator& i) {
            i.start(law, offset, rel, offset_std);
            if (learnt) i.set_uncertainty_dof(learnt_.level_dof, learnt_.offset_dof);
        });
        // One operating point says nothing of how f follows the flow, and a leak moves the
        // flows either side of it: an error of the exponent moves z (docs/algorithm.md, "The
        // exponent's uncertainty"). Not for the paper's scalar f, which has no exponent. Set
        // after the start above, which is the unturned law's; from here each_isolator feeds it.
        exponent_std_ =
            learnt && use_law_ && std::isfinite(learnt_.exponent_std) ? learnt_.exponent_std : 0.0;
        if (exponent_std_ != 0.0) {
            // Turned about the level's last batch, where the level is what the data say. A
            // shift already in use has that batch as its pivot too, so one pivot serves both.
            FrictionLaw turned = law;
            turned.exponent_shift += exponent_std_;
            turned.exponent_re = learnt_.exponent_pivot_re;
            steady_exponent_.start(turned, offset, rel, offset_std);
            if (learnt) steady_exponent_.set_uncertainty_dof(learnt_.level_dof, learnt_.offset_dof);
            steady_exponent_.set_offset_slope(split_b_, learnt_.flow);
        }
        steady_.set_offset_slope(split_b_, learnt_.flow);
        const LevelForecast& lf = learnt_.level_forecast;
        // The slope after the alarm is fitted; the learnt one is its prior, with its variance
        // and its square (a slope from minutes of data is not told from none: docs/algorithm.md,
        // "The level's slope after the alarm"), the square saturating at k² times the variance
        // of the slopes a line through the leak-free batches cannot exclude (A6: a slope they
        // resolve is in doubt by no more). The interval also reaches the fit with those slopes
        // (A5), or with the slope doubted as a whole where that is wider (A6: a drift that
        // changes after the data, a warming that stops).
        if (learnt && level_trend_ == LevelTrend::fit && learnt_.level > 0.0) {
            const double square = lf.slope * lf.slope;
            const double k2 =
                config_.learning_slope_resolved_sigmas * config_.learning_slope_resolved_sigmas;
            const double resolved = k2 * lf.slope_resolution;
            const double doubt = k2 > 0.0 && square > 0.0 && std::isfinite(resolved)
                                     ? square * resolved / (square + resolved)
                                     : square;
            const double l2 = learnt_.level * learnt_.level;
            each_isolator([&](SteadyStateIsolator& i) {
                i.set_slope_prior(learnt_.level_time_s, lf.slope / learnt_.level,
                                  (lf.c2 + doubt) / l2,
                                  std::max(lf.slope_resolution, lf.c2 + square) / l2);
            });
        }
    }
    state_ = EngineState::leak;
    isolate_from_ = k_ + settle_samples_;
    positions_.clear();
}

double Engine::reynolds_per_flow(const Sample& s) {
    // The mean of the temperatures that were read, through a fading memory (their noise would
    // otherwise reach the friction law sample by sample).
    double t = 0.0;
    int n = 0;
    for (double v : {s.t_in_c, s.t_out_c}) {
        if (std::isfinite(v) && v > -10.0 && v < 150.0) {
            t += v;
            ++n;
        }
    }
    if (n > 0) {
        t /= n;
        temperature_t_s_ = s.t_s;
        if (!have_temperature_) {
            t_filtered_c_ = t;
            have_temperature_ = true;
        } else {
            t_filtered_c_ += (1.0 - config_.temperature_filter_alpha) * (t - t_filtered_c_);
        }
    }
    // A temperature that stops being read keeps its last value: the viscosity does not jump
    // back to the configured one.
    if (have_temperature_)
        rpf_ = pipe_.diameter_m / (pipe_.area_m2 * water_kinematic_viscosity(t_filtered_c_));
    return rpf_;
}

bool Engine::temperatures_current(double t_s) const {
    // Read within the last of the level's batches (learning.correlation_s): the level's recent
    // data followed the viscosity.
    return have_temperature_ && t_s - temperature_t_s_ <= config_.learning_correlation_s;
}

double Engine::phi_settling_time_constants(double q_op) const {
    // Φ is learnt once λ^n·|Φ₀| (the pre-offset residuals' share, Φ₀ being Φ as the offset was
    // first taken off) is below the floor's Φ, and after at least three time constants
    // (docs/algorithm.md, "The alarm threshold"). A real pair of meters that differ by 5 % gave
    // a Φ₀ 170 times the floor: after three time constants its tail was still 8 times it, and Φ's
    // learnt spread, and so the threshold, was 7 times that of a start without it.
    constexpr double min_time_constants = 3.0;
    const double floor = std::abs(phi_of_leak(config_.threshold_floor_leak_fraction, q_op));
    if (!(floor > 0.0) || !(phi_before_offset_ > floor)) return min_time_constants;
    return std::max(min_time_constants, std::log(phi_before_offset_ / floor));
}

double Engine::phi_of_leak(double fraction, double q) const {
    // A leak Q_L at the middle splits into r_in ≈ Q_L/2, r_out ≈ −Q_L/2 (15): each of the m + 1
    // shifts of (16) tends to −(Q_L/2)².
    const double half = 0.5 * fraction * q;
    return -static_cast<double>(config_.correlation_shifts + 1) * half * half;
}

void Engine::place(Estimate& e, double z, double ci) const {
    // Never a position outside [0, Z]: a solution outside that its interval does not bring
    // back into the pipe is reported as such (the instruments or the model are wrong), one
    // within its interval of the pipe is clamped to the nearer end.
    const double length = config_.pipe.length_m;
    e.position_unclamped_m = z;
    e.position_ci95_m = ci;
    if (!std::isfinite(z)) return;
    const double reach = std::isfinite(ci) ? ci : 0.0;
    if (z < -reach || z > length + reach) {
        e.position_outside = true;
        return;
    }
    e.position_mean_m = std::clamp(z, 0.0, length);
    e.position_std_m = std::isfinite(ci) ? ci / 1.96 : Estimate::none;
    e.position_real_m = map_.to_real(e.position_mean_m);
}

void Engine::step_observer(double h_in, double h_out, bool first_substeps) {
    if (frozen_ && use_law_) {
        if (have_temperature_) law_.reynolds_per_flow = rpf_;
        if (first_substeps) {
            observer_.prepare(h_in, h_out, law_);
        } else {
            observer_.step(h_in, h_out, law_);
        }
    } else if (first_substeps) {
        observer_.prepare(h_in, h_out, friction_in_use());
    } else {
        observer_.step(h_in, h_out, friction_in_use());
    }
}

double Engine::steady_ci95(double z) const {
    double half = steady_.ci95();
    if (exponent_std_ != 0.0 && std::isfinite(half) && std::isfinite(z)) {
        // Linear in the exponent to first order: the turned isolation's position is z moved by
        // one standard uncertainty of it, independent of the rest of the interval.
        const double zn = steady_exponent_.position();
        if (std::isfinite(zn))
            half = std::min(std::hypot(half, 1.96 * (zn - z)), steady_.whole_pipe_from(z));
    }
    if (split_b_ == 0.0 || !(split_b_std_ > 0.0)) return half;
    // The position is linear in b to first order (docs/algorithm.md, "The meters' offset and
    // the flow"): dz/db from the two isolations, and b's standard uncertainty through it,
    // independent of the rest of the interval.
    const double z0 = steady_unsplit_.position();
    if (!std::isfinite(half) || !std::isfinite(z) || !std::isfinite(z0)) return half;
    const double b_part = 1.96 * std::abs((z - z0) / split_b_) * split_b_std_;
    return std::min(std::hypot(half, b_part), steady_.whole_pipe_from(z));
}

double Engine::flow_offset(double q) const {
    if (!config_.learning || !config_.learn_flow_offset) return 0.0;
    const LearntState l = learnt();
    // After the alarm, the offset at the flow before the leak: the leak moves (Qin + Qout)/2
    // too, and that is not the meters' operating point moving.
    return l.offset_valid ? l.offset_at(frozen_ ? l.flow : q) : 0.0;
}

bool Engine::acknowledge() {
    if (!latched_ || acknowledged_) return false;
    acknowledged_ = true;
    pending_events_ |= event::acknowledged;
    return true;
}

double Engine::bridge_value(std::size_t channel) const {
    const std::size_t n = std::min(recent_count_, bridge_median_samples);
    if (n == 0) return last_good_.value(static_cast<Channel>(channel));
    std::array<double, bridge_median_samples> v = recent_good_[channel];
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(v.begin(), mid, v.begin() + static_cast<std::ptrdiff_t>(n));
    return *mid;
}

bool Engine::rearm() {
    if (!latched_) return false;
    latched_ = false;
    acknowledged_ = false;
    frozen_ = false;
    friction_frozen_ = Estimate::none;
    alarm_t_s_ = Estimate::none;
    phi_at_alarm_ = Estimate::none;
    positions_.clear();
    freezer_.clear();
    detector_.reset();
    steady_.stop();
    steady_unsplit_.stop();
    steady_exponent_.stop();
    split_b_ = split_b_std_ = exponent_std_ = 0.0;
    use_law_ = false;
    threshold_ = config_.threshold;
    learner_.flush_delay();
    if (state_ == EngineState::fault) {
        state_before_fault_ = EngineState::starting;
    } else {
        state_ = EngineState::starting;
        warmup_left_ = startup_samples_;
    }
    pending_events_ |= event::rearmed;
    return true;
}

}  // namespace leakd::core
