#include "leakd/core/engine.hpp"

#include <cmath>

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
    // The observer restarts from the steady state of this sample (§3), with the friction in use.
    observer_.initialise_steady(s.h_in_m, s.h_out_m, FrictionLaw::constant_f(friction_in_use()));
}

Estimate Engine::step(const Sample& s) {
    Estimate e;
    e.t_s = s.t_s;
    e.sample_index = k_++;
    e.threshold = config_.threshold;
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

    if (mask != 0) {
        if (state_ != EngineState::fault) {
            state_before_fault_ = state_;
            state_ = EngineState::fault;
            e.events |= event::fault_begin;
        }
        fault_mask_ = mask;
        e.q_in_m3s = s.q_in_m3s;
        e.q_out_m3s = s.q_out_m3s;
        e.h_in_m = s.h_in_m;
        e.h_out_m = s.h_out_m;
    } else {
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
        const double q_in = filters_[0].update(s.q_in_m3s);
        const double q_out = filters_[1].update(s.q_out_m3s);
        const double h_in = filters_[2].update(s.h_in_m);
        const double h_out = filters_[3].update(s.h_out_m);

        // (21)–(22) on x̂(k−1) and u(k), then the observer step (12) with f̂(k−1)
        const FrictionRegressors reg = observer_.regressors(h_in, h_out);
        if (!frozen_) {
            friction_.update(reg, q_in, q_out);  // (26)–(28)
            freezer_.push(friction_.value());
        }
        observer_.step(h_in, h_out, friction_in_use());
        const double q_in_hat = observer_.q_in();
        const double q_out_hat = observer_.q_out();

        // (14)
        const double r_in = q_in - q_in_hat;
        const double r_out = q_out - q_out_hat;
        const double phi = detector_.update(r_in, r_out);  // (15)–(16)
        locator_.update(r_in, r_out, q_in_hat, q_out_hat);  // (19)
        magnitude_.push(r_in - r_out);                      // (20)
        balance_.push(q_in - q_out);

        const bool deciding = warmup_left_ == 0;
        if (warmup_left_ > 0) --warmup_left_;

        switch (state_) {
            case EngineState::starting:
                if (warmup_left_ == 0) state_ = EngineState::monitoring;
                break;
            case EngineState::monitoring:
                if (phi < config_.threshold) {
                    raise_alarm(s.t_s);
                    e.events |= event::alarm;
                }
                break;
            case EngineState::leak:
            case EngineState::isolated:
                if (deciding && k_ > isolate_from_) {
                    const double z = locator_.position(config_.isolation_method);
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
    }

    e.state = state_;
    e.friction = friction_in_use();
    e.friction_frozen = friction_frozen_;
    e.acknowledged = acknowledged_;
    e.alarm_t_s = alarm_t_s_;
    e.phi_at_alarm = phi_at_alarm_;
    if (positions_.size() > 0) {
        e.position_mean_m = positions_.mean();
        e.position_std_m = positions_.stddev();
        e.position_real_m = map_.to_real(e.position_mean_m);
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
    friction_frozen_ = freezer_.freeze();  // (29)
    if (!std::isfinite(friction_frozen_)) friction_frozen_ = friction_.value();
    frozen_ = true;
    state_ = EngineState::leak;
    isolate_from_ = k_ + settle_samples_;
    positions_.clear();
}

bool Engine::acknowledge() {
    if (!latched_ || acknowledged_) return false;
    acknowledged_ = true;
    pending_events_ |= event::acknowledged;
    return true;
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
