#include "leakd/sim/run_summary.hpp"

#include <cmath>
#include <sstream>

namespace leakd::sim {
namespace {

nlohmann::json opt(const std::optional<double>& v) {
    if (!v || !std::isfinite(*v)) return nullptr;
    return *v;
}

std::optional<double> finite(double v) {
    if (!std::isfinite(v)) return std::nullopt;
    return v;
}

}  // namespace

void SummaryCollector::add(const core::Estimate& e) {
    if (e.events & core::event::alarm) s_.alarm_times_s.push_back(e.t_s);
    if (e.state == core::EngineState::monitoring && std::isfinite(e.phi)) {
        if (!s_.phi_min || e.phi < *s_.phi_min) s_.phi_min = e.phi;
    }
    if (e.events & (core::event::fault_begin | core::event::fault_change)) {
        for (std::size_t i = 0; i < core::channel_count; ++i) {
            if (e.status[i] == core::ChannelStatus::ok) continue;
            std::ostringstream f;
            f << e.t_s << ' ' << core::channel_name(static_cast<core::Channel>(i)) << ' '
              << core::status_name(e.status[i]);
            s_.faults.push_back(f.str());
        }
    }
    last_ = e;
    any_ = true;
    ++s_.samples;
}

RunSummary SummaryCollector::finish(double wall_s) const {
    RunSummary s = s_;
    s.wall_s = wall_s;
    if (!any_) return s;
    s.final_state = last_.state;
    const bool leak = std::isfinite(last_.alarm_t_s);
    s.friction_frozen = finite(last_.friction_frozen);
    if (leak) {
        s.position_m = finite(last_.position_mean_m);
        s.position_std_m = finite(last_.position_std_m);
        s.position_real_m = finite(last_.position_real_m);
        s.position_ci95_m = finite(last_.position_ci95_m);
        s.leak_flow_m3s = finite(last_.leak_flow_m3s);
    }
    return s;
}

void score(RunSummary& s, const std::optional<LeakTruthSummary>& truth) {
    s.scored = true;
    s.truth = truth;
    s.false_alarms = 0;
    s.detection_delay_s.reset();
    s.position_error_m.reset();
    s.leak_flow_error_pct.reset();
    for (double t : s.alarm_times_s) {
        if (!truth || t < truth->leak_start_s) {
            ++s.false_alarms;
        } else if (!s.detection_delay_s) {
            s.detection_delay_s = t - truth->leak_start_s;
        }
    }
    if (!truth || !s.detection_delay_s) return;
    if (s.position_m) s.position_error_m = *s.position_m - truth->position_m;
    if (s.leak_flow_m3s && truth->leak_flow_m3s > 0.0)
        s.leak_flow_error_pct =
            100.0 * (*s.leak_flow_m3s - truth->leak_flow_m3s) / truth->leak_flow_m3s;
}

nlohmann::json to_json(const RunSummary& s) {
    nlohmann::json j;
    j["alarm_times_s"] = s.alarm_times_s;
    j["first_alarm_s"] = opt(s.first_alarm_s());
    j["position_m"] = opt(s.position_m);
    j["position_std_m"] = opt(s.position_std_m);
    j["position_real_m"] = opt(s.position_real_m);
    j["position_ci95_m"] = opt(s.position_ci95_m);
    j["leak_flow_m3s"] = opt(s.leak_flow_m3s);
    j["friction_frozen"] = opt(s.friction_frozen);
    j["final_state"] = std::string(core::state_name(s.final_state));
    j["samples"] = s.samples;
    j["wall_s"] = s.wall_s;
    if (s.scored) {
        if (s.truth) {
            j["truth"] = {{"leak_start_s", s.truth->leak_start_s},
                          {"position_m", s.truth->position_m},
                          {"leak_flow_m3s", s.truth->leak_flow_m3s}};
        } else {
            j["truth"] = nullptr;
        }
        j["detection_delay_s"] = opt(s.detection_delay_s);
        j["position_error_m"] = opt(s.position_error_m);
        j["leak_flow_error_pct"] = opt(s.leak_flow_error_pct);
        j["false_alarms"] = s.false_alarms;
    }
    j["phi_min"] = opt(s.phi_min);
    j["faults"] = s.faults;
    return j;
}

}  // namespace leakd::sim
