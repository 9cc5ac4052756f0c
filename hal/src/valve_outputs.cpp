#include "leakd/hal/valve_outputs.hpp"

#include <algorithm>
#include <cmath>

namespace leakd::hal {

ValveOutputs::ValveOutputs(const common::DaqConfig& config) {
    if (config.outputs.size() > max_outputs)
        throw DaqError(std::to_string(config.outputs.size()) + " outputs configured; at most " +
                       std::to_string(max_outputs) + " are supported");
    count_ = config.outputs.size();
    std::copy(config.outputs.begin(), config.outputs.end(), outputs_.begin());
    safe_.count = count_;
    for (std::size_t i = 0; i < count_; ++i)
        safe_.volts[i] = percent_to_volts(i, outputs_[i].safe_open_percent);
}

std::size_t ValveOutputs::index_of(std::string_view valve) const noexcept {
    for (std::size_t i = 0; i < count_; ++i)
        if (outputs_[i].valve == valve) return i;
    return npos;
}

double ValveOutputs::percent_to_ma(std::size_t i, double percent) const noexcept {
    if (!std::isfinite(percent)) percent = outputs_[i].safe_open_percent;
    return 4.0 + 16.0 * std::clamp(percent, 0.0, 100.0) / 100.0;
}

double ValveOutputs::ma_to_volts(std::size_t i, double ma) const noexcept {
    const auto& o = outputs_[i];
    return std::clamp(o.offset_v + o.volts_per_ma * ma, o.clamp_min_v, o.clamp_max_v);
}

double ValveOutputs::volts_to_ma(std::size_t i, double volts) const noexcept {
    const auto& o = outputs_[i];
    return (volts - o.offset_v) / o.volts_per_ma;
}

double ValveOutputs::ma_to_percent(double ma) noexcept {
    if (!std::isfinite(ma)) return 0.0;
    return std::clamp((ma - 4.0) / 16.0 * 100.0, 0.0, 100.0);
}

void ValveOutputs::set(OutputFrame& frame, std::size_t i, double percent) const noexcept {
    frame.count = count_;
    if (i < count_) frame.volts[i] = percent_to_volts(i, percent);
}

void ValveOutputs::fill(OutputFrame& frame,
                        const std::array<double, max_outputs>& percent) const noexcept {
    frame.count = count_;
    for (std::size_t i = 0; i < count_; ++i)
        frame.volts[i] = percent_to_volts(i, percent[i]);
}

}  // namespace leakd::hal
