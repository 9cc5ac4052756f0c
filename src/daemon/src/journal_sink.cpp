#include "leakd/daemon/journal_sink.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

namespace leakd::daemon {

JournalSink::JournalSink(const common::Config& config, std::vector<std::string> valves)
    : pipe_length_m_(config.engine.pipe.length_m),
      guard_hold_s_(config.engine.learning_guard_hold_s),
      valves_(std::move(valves)) {}

std::string JournalSink::daq_error_text(const Snapshot& s) {
    return std::string(s.daq_error_message());
}

void JournalSink::on_snapshot(const Snapshot& s) {
    const auto& est = s.estimate;
    if (est.events & core::event::alarm)
        spdlog::warn(
            "LEAK ALARM at t = {:.2f} s: phi = {:.3g} below {:.3g}, friction frozen at {:.5f}",
            est.alarm_t_s, est.phi_at_alarm, est.threshold, est.friction_frozen);
    // The position with its 95 % half-width; a solution outside the pipe is no position.
    const bool outside_now =
        est.position_outside && (!have_previous_ || !previous_.estimate.position_outside);
    if (est.position_outside && ((est.events & core::event::isolated) || outside_now))
        spdlog::error(
            "leak placed outside the pipe (the equations give {:.1f} m +- {:.1f} m on a "
            "{:.1f} m pipe): check the instruments",
            est.position_unclamped_m, est.position_ci95_m, pipe_length_m_);
    else if (est.events & core::event::isolated)
        spdlog::warn(
            "leak isolated at {:.2f} m (equivalent; {:.2f} m real) +- {:.2f} m (95 %), {:.3g} m3/s",
            est.position_mean_m, est.position_real_m,
            std::isfinite(est.position_ci95_m) ? est.position_ci95_m : 1.96 * est.position_std_m,
            est.leak_flow_m3s);
    if (have_previous_ && s.safe_reason != previous_.safe_reason) {
        if (s.safe_reason == SafeReason::none)
            spdlog::info("outputs follow the commands again");
        else
            spdlog::error("outputs to their safe values: {}{}", safe_reason_name(s.safe_reason),
                          s.daq_error ? " (" + daq_error_text(s) + ")" : std::string());
    }
    // The balance guard (docs/algorithm.md, "A step in the balance"): an operator should know
    // that the learning waits, and why; released by the alarm, the alarm's line says it all.
    if (have_previous_ && est.learning_held != previous_.estimate.learning_held) {
        if (est.learning_held)
            spdlog::warn(
                "leak-free learning held at t = {:.1f} s: the meters' balance Qin - Qout stepped "
                "beyond its learnt noise (a slow leak, or a meter's step); held for up to {:.0f} s",
                est.t_s, guard_hold_s_);
        else if (est.state == core::EngineState::monitoring)
            spdlog::info("leak-free learning resumed at t = {:.1f} s", est.t_s);
    }
    if (have_previous_ && est.state != previous_.estimate.state)
        spdlog::info("state {} -> {}", core::state_name(previous_.estimate.state),
                     core::state_name(est.state));
    for (std::size_t i = 0; i < s.valve_count && i < valves_.size(); ++i)
        if (s.valve_change[i] == ValveChange::expired)
            spdlog::info("valve {}: the test's time is up, closed", valves_[i]);
    if (s.input_error) spdlog::error("input: {}", daq_error_text(s));
    previous_ = s;
    have_previous_ = true;
}

}  // namespace leakd::daemon
