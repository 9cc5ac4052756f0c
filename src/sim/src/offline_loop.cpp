#include "leakd/sim/offline_loop.hpp"

namespace leakd::sim {

OfflineLoop::OfflineLoop(const common::Config& config, hal::Daq& daq)
    : config_(config),
      daq_(daq),
      engine_(config.engine),
      conversion_(config.daq),
      outputs_(config.daq) {
    for (std::size_t i = 0; i < outputs_.count(); ++i)
        percent_[i] = outputs_.safe_percent(i);
    outputs_.fill(out_, percent_);
    daq_.configure();
    daq_.activate(outputs_.safe());
}

OfflineLoop::~OfflineLoop() {
    daq_.deactivate(outputs_.safe());
}

OfflineLoop::Result OfflineLoop::cycle() {
    if (daq_.exhausted()) return Result::exhausted;
    const double t = static_cast<double>(cycles_ + 1) * config_.engine.sample_period_s;
    const hal::IoResult r = daq_.read(frame_);
    if (r.status == hal::IoStatus::bad_input) return Result::bad_input;
    if (r.ok()) {
        conversion_.convert(frame_, t, input_);
    } else {
        hal::InputConversion::mark_failed(t, input_);
    }
    if (!r.ok() && daq_.exhausted()) return Result::exhausted;
    estimate_ = engine_.step(input_.sample);
    outputs_.fill(out_, percent_);
    (void)daq_.write(out_);
    ++cycles_;
    return Result::ok;
}

bool OfflineLoop::set_valve(std::string_view name, double open_percent) {
    const std::size_t i = outputs_.index_of(name);
    if (i == hal::ValveOutputs::npos) return false;
    percent_[i] = open_percent;
    return true;
}

}  // namespace leakd::sim
