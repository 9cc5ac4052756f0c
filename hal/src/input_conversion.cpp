#include "leakd/hal/input_conversion.hpp"

#include <cmath>

#include "leakd/hal/namur.hpp"

namespace leakd::hal {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void store(core::Sample& s, std::size_t i, double v) {
    switch (static_cast<core::Channel>(i)) {
        case core::Channel::q_in:
            s.q_in_m3s = v;
            break;
        case core::Channel::q_out:
            s.q_out_m3s = v;
            break;
        case core::Channel::h_in:
            s.h_in_m = v;
            break;
        case core::Channel::h_out:
            s.h_out_m = v;
            break;
    }
}

}  // namespace

InputConversion::InputConversion(const common::DaqConfig& config)
    : inputs_(config.inputs), namur_(config.namur) {}

double InputConversion::volts_to_ma(core::Channel c, double volts) const noexcept {
    const auto& in = inputs_[static_cast<std::size_t>(c)];
    return (volts - in.offset_v) / in.volts_per_ma;
}

double InputConversion::ma_to_volts(core::Channel c, double ma) const noexcept {
    const auto& in = inputs_[static_cast<std::size_t>(c)];
    return in.offset_v + in.volts_per_ma * ma;
}

double InputConversion::ma_to_value(core::Channel c, double ma) const noexcept {
    const auto& in = inputs_[static_cast<std::size_t>(c)];
    return in.at_4ma + (ma - 4.0) / 16.0 * (in.at_20ma - in.at_4ma);
}

double InputConversion::value_to_ma(core::Channel c, double value) const noexcept {
    const auto& in = inputs_[static_cast<std::size_t>(c)];
    return 4.0 + 16.0 * (value - in.at_4ma) / (in.at_20ma - in.at_4ma);
}

void InputConversion::convert(const InputFrame& in, double t_s,
                              ConvertedInput& out) const noexcept {
    out.sample.t_s = std::isfinite(in.t_s) ? in.t_s : t_s;
    for (std::size_t i = 0; i < input_count; ++i) {
        const auto c = static_cast<core::Channel>(i);
        if (in.engineering) {
            const double v = in.values[i];
            store(out.sample, i, v);
            out.ma[i] = nan;
            out.sample.status[i] = in.status[i] != core::ChannelStatus::ok ? in.status[i]
                                   : std::isfinite(v)                      ? core::ChannelStatus::ok
                                                      : core::ChannelStatus::not_finite;
            continue;
        }
        const double ma = volts_to_ma(c, in.volts[i]);
        out.ma[i] = ma;
        out.sample.status[i] = classify_namur(ma, namur_);
        // The value is kept for failed channels too (the recording shows it); the status
        // keeps the engine from using it.
        store(out.sample, i, ma_to_value(c, ma));
    }
}

void InputConversion::mark_failed(double t_s, ConvertedInput& out) noexcept {
    out.sample.t_s = t_s;
    for (std::size_t i = 0; i < input_count; ++i) {
        store(out.sample, i, nan);
        out.ma[i] = nan;
        out.sample.status[i] = core::ChannelStatus::daq_error;
    }
}

}  // namespace leakd::hal
