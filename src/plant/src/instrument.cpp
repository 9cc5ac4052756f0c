#include "instrument.hpp"

#include <algorithm>
#include <cmath>

namespace leakd::plant::detail {
namespace {

double or_default(double v, double fallback) {
    return std::isnan(v) ? fallback : v;
}

}  // namespace

Instrument::Instrument(const SensorSpec& spec, const SensorsSpec& common, std::uint64_t stream,
                       double volts_per_ma, double offset_v, std::uint64_t seed, double dt_s)
    : spec_(spec),
      span_(spec.range_max - spec.range_min),
      saturation_low_ma_(common.saturation_low_ma),
      saturation_high_ma_(common.saturation_high_ma),
      volts_per_ma_(volts_per_ma),
      offset_v_(offset_v),
      ai_min_v_(common.daq.ai_min_v),
      ai_max_v_(common.daq.ai_max_v),
      maxdata_(std::ldexp(1.0, common.daq.bits) - 1.0),
      defaults_(common.faults),
      dt_s_(dt_s) {
    // A first-order lag: y += (1 − e^(−Δt/τ))·(x − y), τ given, or from the 10–90 % rise
    // t_r = τ·ln 9.
    if (spec.time_constant_s > 0.0)
        lag_gain_ = 1.0 - std::exp(-dt_s / spec.time_constant_s);
    else if (spec.rise_time_s > 0.0)
        lag_gain_ = 1.0 - std::exp(-dt_s * std::log(9.0) / spec.rise_time_s);
    // Separate streams per channel and purpose: a fault does not change the noise of any
    // channel, and one channel's settings do not change another's noise.
    std::seed_seq noise_seed{seed, stream, std::uint64_t{1}};
    std::seed_seq fault_seed{seed, stream, std::uint64_t{2}};
    noise_rng_.seed(noise_seed);
    fault_rng_.seed(fault_seed);
}

Instrument::Instrument(const SensorSpec& spec, const SensorsSpec& common, Channel channel,
                       const std::vector<FaultEvent>& faults, std::uint64_t seed, double dt_s)
    : Instrument(spec, common, static_cast<std::uint64_t>(channel),
                 common.daq.volts_per_ma[static_cast<std::size_t>(channel)],
                 common.daq.offset_v[static_cast<std::size_t>(channel)], seed, dt_s) {
    for (const FaultEvent& f : faults)
        if (f.channel == channel) faults_.push_back({f, false});
}

Instrument Instrument::temperature(const SensorSpec& spec, const SensorsSpec& common,
                                   std::size_t index, std::uint64_t seed, double dt_s) {
    // Streams 4 and 5: after the four channels'.
    return {spec,
            common,
            static_cast<std::uint64_t>(channel_count + index),
            common.daq.temperature_volts_per_ma[index],
            common.daq.temperature_offset_v[index],
            seed,
            dt_s};
}

double Instrument::noise_level(double speed) const noexcept {
    return (1.0 + spec_.speed_gain * speed) / (1.0 + spec_.speed_gain);
}

void Instrument::start(double value, double speed) {
    lagged_ = value;
    sum_ = 0.0;
    count_ = 0;
    next_refresh_s_ = spec_.update_period_s;
    slow_ = normal_(noise_rng_);  // from the stationary distribution
    const double level = noise_level(speed);
    unfaulted_ = value * (1.0 + spec_.gain_error) + spec_.bias +
                 level * (spec_.noise_std * normal_(noise_rng_) + spec_.slow_noise_std * slow_);
    reading_ = quantise(unfaulted_);
    publish();
    holds_ = 0;
    next_hold_s_ = spec_.hold_s;
}

double Instrument::quantise(double v) const noexcept {
    // Rounded to the nearest multiple (halves away from zero), as a transmitter's or a SCADA's
    // resolution.
    return spec_.quantum > 0.0 ? spec_.quantum * std::round(v / spec_.quantum) : v;
}

void Instrument::publish() noexcept {
    measured_ = reading_;
    out_fault_ = fault_;
    out_fault_current_ma_ = fault_current_ma_;
}

void Instrument::step(double t_s, double value, double speed) noexcept {
    lagged_ += lag_gain_ * (value - lagged_);
    if (spec_.update_period_s > 0.0) {
        sum_ += lagged_;
        ++count_;
        // The meter averages over its measuring period and then updates its output.
        if (t_s + 1e-9 * dt_s_ >= next_refresh_s_) {
            const double raw = sum_ / static_cast<double>(count_);
            sum_ = 0.0;
            count_ = 0;
            next_refresh_s_ += spec_.update_period_s;
            refresh(t_s, raw, spec_.update_period_s, speed);
        }
    } else {
        refresh(t_s, lagged_, dt_s_, speed);
    }
    // A SCADA or DAQ polling the instrument: the output takes its reading at the first step at
    // or after each multiple of hold_s and keeps it in between (a sample, not a mean).
    if (spec_.hold_s > 0.0 && t_s + 1e-9 * dt_s_ >= next_hold_s_) {
        publish();
        ++holds_;
        next_hold_s_ = static_cast<double>(holds_ + 1) * spec_.hold_s;
    }
}

void Instrument::refresh(double t_s, double raw, double interval_s, double speed) noexcept {
    // Noise is drawn on every refresh, faulty or not, so that the streams stay aligned.
    const double level = noise_level(speed);
    const double rho =
        spec_.slow_noise_time_s > 0.0 ? std::exp(-interval_s / spec_.slow_noise_time_s) : 0.0;
    slow_ = rho * slow_ + std::sqrt(1.0 - rho * rho) * normal_(noise_rng_);
    const double white = normal_(noise_rng_);
    unfaulted_ = raw * (1.0 + spec_.gain_error) + spec_.bias +
                 level * (spec_.noise_std * white + spec_.slow_noise_std * slow_);

    // The last listed fault active at t_s wins.
    const ActiveFault* active = nullptr;
    for (ActiveFault& f : faults_) {
        const bool on = t_s + 1e-9 >= f.event.t_s && t_s < f.event.t_s + f.event.duration_s;
        if (on && !f.was_active && f.event.kind == FaultKind::stuck) stuck_value_ = reading_;
        f.was_active = on;
        if (on) active = &f;
    }
    fault_ = active ? active->event.kind : FaultKind::none;
    double v = unfaulted_;
    if (active) {
        const FaultEvent& e = active->event;
        switch (e.kind) {
            case FaultKind::none:
                break;
            case FaultKind::open_loop:
                fault_current_ma_ = or_default(e.current_ma, defaults_.open_loop_ma);
                break;
            case FaultKind::short_circuit:
                fault_current_ma_ = or_default(e.current_ma, defaults_.short_ma);
                break;
            case FaultKind::stuck:
                v = stuck_value_;
                break;
            case FaultKind::drift:
                v += or_default(e.rate, defaults_.drift_rate * span_) * (t_s - e.t_s);
                break;
            case FaultKind::spike: {
                if (t_s >= spike_end_s_) {
                    // Poisson arrivals: the chance of a spike starting in this interval.
                    const double mean = or_default(e.interval_s, defaults_.spike_interval_s);
                    if (uniform_(fault_rng_) < interval_s / mean) {
                        const double a = or_default(e.amplitude, defaults_.spike_amplitude * span_);
                        spike_value_ = uniform_(fault_rng_) < 0.5 ? -a : a;
                        spike_end_s_ = t_s + or_default(e.width_s, defaults_.spike_width_s);
                    }
                }
                if (t_s < spike_end_s_) v += spike_value_;
                break;
            }
        }
    }
    if (fault_ != FaultKind::spike) spike_end_s_ = -1.0;
    reading_ = quantise(v);
    if (!(spec_.hold_s > 0.0)) publish();
}

EncodedValue Instrument::encode() const noexcept {
    double ma = 0.0;
    if (out_fault_ == FaultKind::open_loop || out_fault_ == FaultKind::short_circuit) {
        ma = out_fault_current_ma_;
    } else {
        ma = 4.0 + 16.0 * (measured_ - spec_.range_min) / span_;
        ma = std::clamp(ma, saturation_low_ma_, saturation_high_ma_);
    }
    // Through the I→V converter into the board's range: the code the ADC gives, and back.
    const double lsb = (ai_max_v_ - ai_min_v_) / maxdata_;
    const double v = offset_v_ + volts_per_ma_ * ma;
    double code = std::isfinite(v) ? std::nearbyint((v - ai_min_v_) / lsb) : 0.0;
    code = std::clamp(code, 0.0, maxdata_);
    EncodedValue e;
    e.counts = static_cast<std::int32_t>(code);
    e.volts = ai_min_v_ + code * lsb;
    e.current_ma = (e.volts - offset_v_) / volts_per_ma_;
    return e;
}

}  // namespace leakd::plant::detail
