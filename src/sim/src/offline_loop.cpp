#include "leakd/sim/offline_loop.hpp"

#include <cmath>
#include <limits>

namespace leakd::sim {
namespace {

// A scenario's opening lasts until the run ends (it closes only by its own command).
constexpr std::uint64_t until_the_end = std::numeric_limits<std::uint32_t>::max();

}  // namespace

OfflineLoop::OfflineLoop(const common::Config& config, hal::Daq& daq)
    : daq_(daq), cycle_(config, daq) {
    daq_.configure();
    daq_.activate(cycle_.outputs().safe());
}

OfflineLoop::~OfflineLoop() {
    daq_.deactivate(cycle_.outputs().safe());
}

OfflineLoop::Result OfflineLoop::cycle() {
    if (!cycle_.parked() && daq_.exhausted()) return Result::exhausted;
    reopen_when_due();
    if (cycle_.parked()) ++unread_;
    const bool was_parked = cycle_.parked();
    cycle_.run(static_cast<std::uint64_t>(cycles_), *this, snapshot_);
    pending_.clear();
    next_pending_ = 0;
    if (!was_parked && cycle_.parked()) {
        // As the supervisor: the first attempt at once, then once a second of plant time.
        unread_ = 0;
        next_reopen_ = static_cast<std::uint64_t>(cycles_) + 1;
    }
    if (snapshot_.input_error) return Result::bad_input;
    if (snapshot_.read_status != hal::IoStatus::ok && snapshot_.end_of_input)
        return Result::exhausted;
    ++cycles_;
    return Result::ok;
}

void OfflineLoop::reopen_when_due() {
    if (!cycle_.parked() || static_cast<std::uint64_t>(cycles_) < next_reopen_) return;
    next_reopen_ = static_cast<std::uint64_t>(cycles_) +
                   static_cast<std::uint64_t>(std::ceil(1.0 / cycle_.period_s() - 1e-9));
    daq_.cycles_unread(unread_);
    unread_ = 0;
    try {
        if (!daq_.reopen()) return;
        daq_.activate(cycle_.outputs().safe());
    } catch (const hal::DaqError&) {
        return;  // tried again a second later, as leakd does
    }
    cycle_.resume();
}

bool OfflineLoop::set_valve(std::string_view name, double open_percent) {
    const std::size_t i = cycle_.outputs().index_of(name);
    if (i == hal::ValveOutputs::npos) return false;
    daemon::RtCommand c;
    c.kind = daemon::RtCommandKind::valve;
    c.output = static_cast<std::uint8_t>(i);
    c.open_percent = open_percent;
    c.duration_cycles = until_the_end;
    pending_.push_back(c);
    return true;
}

double OfflineLoop::next_t_s() const {
    return static_cast<double>(cycles_) * cycle_.period_s();
}

bool OfflineLoop::next(daemon::RtCommand& c) noexcept {
    if (next_pending_ >= pending_.size()) return false;
    c = pending_[next_pending_++];
    return true;
}

}  // namespace leakd::sim
