#include "leakd/recording/recording_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace leakd::common {
namespace {

void put(std::string& out, double v, int digits) {
    char buf[32];
    int n = 0;
    if (std::isnan(v)) {
        n = std::snprintf(buf, sizeof buf, "nan");
    } else {
        n = std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    }
    out.append(buf, static_cast<std::size_t>(n));
    out.push_back(',');
}

void put(std::string& out, std::string_view s) {
    out.append(s);
    out.push_back(',');
}

void put(std::string& out, std::uint64_t v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
    out.push_back(',');
}

}  // namespace

RecordingFormat::RecordingFormat(std::vector<std::string> valves, bool temperatures)
    : valves_(std::move(valves)), temperatures_(temperatures) {
    header_ = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m";
    if (temperatures_) header_ += ",t_in_c,t_out_c";
    for (const char* ch : {"q_in", "q_out", "h_in", "h_out"})
        header_ += std::string(",") + ch + "_ma";
    for (const char* ch : {"q_in", "q_out", "h_in", "h_out"})
        header_ += std::string(",") + ch + "_status";
    header_ +=
        ",q_in_filt_m3s,q_out_filt_m3s,h_in_filt_m,h_out_filt_m,q_in_hat_m3s,q_out_hat_m3s,"
        "r_in_m3s,r_out_m3s,phi,threshold,friction,friction_in,friction_out,friction_frozen,"
        "state,k,position_m,position_mean_m,position_std_m,position_ci95_m,position_real_m,"
        "leak_flow_m3s,leak_flow_balance_m3s";
    for (const auto& v : valves_)
        header_ += ",valve_" + v + "_percent";
    header_ += ",learning_held\n";
}

std::size_t RecordingFormat::max_row_length() const {
    return 32 * (49 + (temperatures_ ? 2 : 0) + valves_.size()) + 64;
}

void RecordingFormat::append_row(const core::Sample& s, std::span<const double> ma,
                                 const core::Estimate& e, std::span<const double> valve_percent,
                                 std::string& out) const {
    put(out, s.t_s, 17);
    put(out, s.q_in_m3s, 17);
    put(out, s.q_out_m3s, 17);
    put(out, s.h_in_m, 17);
    put(out, s.h_out_m, 17);
    if (temperatures_) {
        // 17 digits like the engine's inputs: a replay gets the very same temperatures.
        for (double t : {s.t_in_c, s.t_out_c})
            put(out, std::isfinite(t) ? t : NAN, 17);
    }
    for (std::size_t i = 0; i < core::channel_count; ++i)
        put(out, i < ma.size() ? ma[i] : NAN, 9);
    for (std::size_t i = 0; i < core::channel_count; ++i)
        put(out, core::status_name(e.status[i]));
    for (double v : {e.q_in_m3s, e.q_out_m3s, e.h_in_m, e.h_out_m, e.q_in_hat_m3s, e.q_out_hat_m3s,
                     e.r_in_m3s, e.r_out_m3s, e.phi, e.threshold, e.friction, e.friction_in,
                     e.friction_out, e.friction_frozen})
        put(out, v, 10);
    put(out, core::state_name(e.state));
    put(out, e.sample_index);
    for (double v : {e.position_m, e.position_mean_m, e.position_std_m, e.position_ci95_m,
                     e.position_real_m, e.leak_flow_m3s, e.leak_flow_balance_m3s})
        put(out, v, 10);
    for (std::size_t i = 0; i < valves_.size(); ++i)
        put(out, i < valve_percent.size() ? valve_percent[i] : NAN, 6);
    put(out, std::string_view(e.learning_held ? "1" : "0"));
    out.back() = '\n';
}

}  // namespace leakd::common
