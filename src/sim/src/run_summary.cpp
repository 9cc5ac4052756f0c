#include "leakd/sim/run_summary.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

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
    s.friction_exponent_shift = finite(last_.friction_exponent_shift);
    s.friction_exponent_learnt = finite(last_.friction_exponent_learnt);
    s.friction_exponent_learnt_std = finite(last_.friction_exponent_learnt_std);
    s.friction_exponent_std = finite(last_.friction_exponent_std);
    s.friction = finite(last_.friction);
    s.flow_offset_m3s = finite(last_.flow_offset_m3s);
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
    j["friction_exponent_shift"] = opt(s.friction_exponent_shift);
    j["friction_exponent_learnt"] = opt(s.friction_exponent_learnt);
    j["friction_exponent_learnt_std"] = opt(s.friction_exponent_learnt_std);
    j["friction_exponent_std"] = opt(s.friction_exponent_std);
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
    if (s.imposed) j["imposed"] = to_json(*s.imposed);
    j["friction"] = opt(s.friction);
    j["flow_offset_m3s"] = opt(s.flow_offset_m3s);
    if (s.missing_samples) j["missing_samples"] = *s.missing_samples;
    return j;
}

nlohmann::json to_json(const ImposedSource& s) {
    return {{"recording", s.recording},
            {"from_s", s.from_s},
            {"to_s", s.to_s},
            {"rows", s.rows},
            {"period_s", s.period_s},
            {"length_s", s.length_s},
            {"shift_s", s.shift_s},
            {"head_scale", s.head_scale},
            {"recording_head_span_m",
             opt(s.recording_head_span_m > 0.0 ? std::optional(s.recording_head_span_m)
                                               : std::nullopt)},
            {"flow_scale", s.flow_scale},
            {"real_mean",
             {{"q_in_m3s", s.real_mean[0]},
              {"q_out_m3s", s.real_mean[1]},
              {"h_in_m", s.real_mean[2]},
              {"h_out_m", s.real_mean[3]}}},
            {"scenario_duration_s", s.scenario_duration_s},
            {"duration_s", s.duration_s},
            {"duration_cut", s.duration_cut()}};
}

std::string to_text(const RunSummary& s) {
    std::ostringstream o;
    char buf[160];
    auto line = [&](std::string_view key, const std::string& value) {
        o << key << std::string(key.size() < 20 ? 21 - key.size() : 1, ' ') << value << '\n';
    };
    auto fmt = [&](const char* f, double v) {
        std::snprintf(buf, sizeof buf, f, v);
        return std::string(buf);
    };
    auto or_none = [&](const std::optional<double>& v, const char* f) {
        return v && std::isfinite(*v) ? fmt(f, *v) : std::string("-");
    };
    if (s.imposed) {
        const ImposedSource& i = *s.imposed;
        line("imposed on", i.recording + " (" + fmt("%.3f", i.from_s) + " to " +
                               fmt("%.3f", i.to_s) + " s, " + std::to_string(i.rows) + " rows, " +
                               fmt("%.1f s", i.length_s) + ")");
        line("shift", fmt("%.3f s", i.shift_s));
        line("scaling",
             "heads x" + fmt("%.6g", i.head_scale) +
                 (i.recording_head_span_m > 0.0
                      ? " (assumed real span " + fmt("%g m", i.recording_head_span_m) + ")"
                      : std::string()) +
                 ", flows x" + fmt("%.6g", i.flow_scale));
        line("duration", i.duration_cut() ? fmt("%.1f s", i.duration_s) + " (the scenario's " +
                                                fmt("%.1f s", i.scenario_duration_s) +
                                                " cut to the recording's cropped length)"
                                          : fmt("%.1f s", i.duration_s));
    }
    std::string alarms;
    for (double t : s.alarm_times_s)
        alarms += (alarms.empty() ? "" : ", ") + fmt("%.3f", t);
    line("alarms (s)", alarms.empty() ? std::string("none") : alarms);
    if (s.scored) {
        if (s.truth) {
            line("truth", "leak from " + fmt("%.3f s", s.truth->leak_start_s) + " at " +
                              fmt("%.2f m", s.truth->position_m) + ", " +
                              fmt("%.4g m3/s", s.truth->leak_flow_m3s) + " at the end");
        } else {
            line("truth", "no leak");
        }
        line("detection delay", or_none(s.detection_delay_s, "%.2f s"));
    }
    line("position", or_none(s.position_m, "%.3f m") + " (std " +
                         or_none(s.position_std_m, "%.3f m") + ", ci95 " +
                         or_none(s.position_ci95_m, "%.3f m") + ", real " +
                         or_none(s.position_real_m, "%.3f m") + ")");
    if (s.scored) line("position error", or_none(s.position_error_m, "%+.3f m"));
    line("leak flow", or_none(s.leak_flow_m3s, "%.4g m3/s"));
    if (s.scored) {
        line("leak flow error", or_none(s.leak_flow_error_pct, "%+.2f %%"));
        line("false alarms", std::to_string(s.false_alarms));
    }
    line("friction frozen", or_none(s.friction_frozen, "%.5f"));
    line("friction exponent", or_none(s.friction_exponent_shift, "%+.4f beyond the shape's"));
    line("friction exponent learnt", or_none(s.friction_exponent_learnt, "%+.4f") +
                                         or_none(s.friction_exponent_learnt_std, " +- %.4f"));
    line("friction exponent std", or_none(s.friction_exponent_std, "%.4f (in the interval)"));
    line("final state", std::string(core::state_name(s.final_state)));
    line("phi min", or_none(s.phi_min, "%.4g (m3/s)^2"));
    std::string faults;
    for (const auto& f : s.faults)
        faults += (faults.empty() ? "" : "; ") + f;
    line("faults", faults.empty() ? std::string("none") : faults);
    line("samples", std::to_string(s.samples) + " (" + fmt("%.2f s", s.wall_s) + " wall)");
    return o.str();
}

}  // namespace leakd::sim
