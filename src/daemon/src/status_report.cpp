#include "leakd/daemon/status_report.hpp"

#include <cmath>
#include <unistd.h>

#include "leakd/daemon/event_publisher.hpp"

namespace leakd::daemon {
namespace {

using protocol::json;
using protocol::number;

json latency(const LatencyHistogram& h, bool bins) {
    const LatencySummary s = h.summary();
    json j = {{"count", s.count},  {"min", s.min_us},
              {"avg", s.avg_us},   {"max", s.max_us},
              {"p50", s.p50_us},   {"p99", s.p99_us},
              {"p999", s.p999_us}, {"overflows", s.overflows},
              {"bin_us", 1},       {"bins_total", h.bin_count()}};
    if (bins) {
        // Only the non-empty bins, as [µs, count] pairs (cyclictest's histogram, sparse).
        json list = json::array();
        const auto b = h.bins();
        for (std::size_t i = 0; i < b.size(); ++i)
            if (b[i] != 0) list.push_back({i, b[i]});
        j["bins"] = std::move(list);
    }
    return j;
}

}  // namespace

json status_report(const StatusSources& s, bool with_histograms) {
    const Snapshot empty{};
    const Snapshot& snap = s.latest ? *s.latest : empty;
    const auto& e = snap.estimate;
    const bool running = s.latest != nullptr;

    json r;
    r["state"] = std::string(core::state_name(e.state));
    r["t_s"] = running ? number(snap.t_s) : json(nullptr);
    r["cycle"] = snap.cycle;
    r["samples"] = running ? e.sample_index + 1 : 0;
    r["outputs"] = outputs_name(snap.safe_reason);
    r["safe_reason"] = std::string(safe_reason_name(snap.safe_reason));

    r["measured"] = {{"q_in_m3s", number(e.q_in_m3s)},
                     {"q_out_m3s", number(e.q_out_m3s)},
                     {"h_in_m", number(e.h_in_m)},
                     {"h_out_m", number(e.h_out_m)},
                     // The optional temperature inputs: null when not measured or failed.
                     {"t_in_c", number(snap.sample.t_in_c)},
                     {"t_out_c", number(snap.sample.t_out_c)}};
    json raw = json::object();
    json faults = json::object();
    for (std::size_t i = 0; i < core::channel_count; ++i) {
        const auto c = static_cast<core::Channel>(i);
        const std::string name(core::channel_name(c));
        const bool flow = c == core::Channel::q_in || c == core::Channel::q_out;
        raw[name + (flow ? "_m3s" : "_m")] = number(snap.sample.value(c));
        raw[name + "_ma"] = number(snap.ma[i]);
        faults[name] = std::string(core::status_name(e.status[i]));
    }
    r["raw"] = std::move(raw);
    r["signals"] = std::move(faults);
    r["estimated"] = {{"q_in_hat_m3s", number(e.q_in_hat_m3s)},
                      {"q_out_hat_m3s", number(e.q_out_hat_m3s)},
                      {"r_in_m3s", number(e.r_in_m3s)},
                      {"r_out_m3s", number(e.r_out_m3s)}};
    r["detector"] = {{"phi", number(e.phi)},
                     {"threshold", number(e.threshold)},
                     {"friction", number(e.friction)},
                     {"friction_in", number(e.friction_in)},
                     {"friction_out", number(e.friction_out)},
                     {"friction_frozen", number(e.friction_frozen)},
                     {"learning_held", e.learning_held}};
    if (std::isfinite(e.alarm_t_s)) {
        r["alarm"] = {{"alarm_t_s", e.alarm_t_s},
                      {"phi", number(e.phi_at_alarm)},
                      {"friction_frozen", number(e.friction_frozen)},
                      {"acknowledged", e.acknowledged}};
    } else {
        r["alarm"] = nullptr;
    }
    if (std::isfinite(e.position_mean_m)) {
        json iso = {{"position_m", e.position_mean_m},
                    {"position_std_m", number(e.position_std_m)},
                    {"position_ci95_m", number(e.position_ci95_m)},
                    {"position_real_m", number(e.position_real_m)},
                    {"leak_flow_m3s", number(e.leak_flow_m3s)},
                    {"leak_flow_balance_m3s", number(e.leak_flow_balance_m3s)},
                    {"settled", e.state == core::EngineState::isolated}};
        // The nearest configured valve, as an operator would look for it.
        const common::ValveConfig* nearest = nullptr;
        for (const auto& v : s.config.valves)
            if (!nearest || std::abs(v.position_m - e.position_mean_m) <
                                std::abs(nearest->position_m - e.position_mean_m))
                nearest = &v;
        if (nearest)
            iso["nearest_valve"] = {{"name", nearest->name},
                                    {"position_m", nearest->position_m},
                                    {"distance_m", e.position_mean_m - nearest->position_m}};
        r["isolation"] = std::move(iso);
    } else if (e.position_outside) {
        // The equations place the leak outside the pipe beyond their uncertainty: no position.
        r["isolation"] = {{"position_m", nullptr},
                          {"position_outside", true},
                          {"position_unclamped_m", number(e.position_unclamped_m)},
                          {"position_ci95_m", number(e.position_ci95_m)},
                          {"leak_flow_m3s", number(e.leak_flow_m3s)},
                          {"settled", e.state == core::EngineState::isolated}};
    } else {
        r["isolation"] = nullptr;
    }

    json valves = json::array();
    for (std::size_t i = 0; i < s.valves.size(); ++i) {
        json v = {{"name", s.valves[i]},
                  {"output", i},
                  {"open_percent", running ? number(snap.valve_percent[i]) : json(nullptr)},
                  {"expires_t_s", running ? number(snap.valve_expires_t_s[i]) : json(nullptr)}};
        if (const auto* cfg = s.config.valve(s.valves[i])) v["position_m"] = cfg->position_m;
        valves.push_back(std::move(v));
    }
    r["valves"] = std::move(valves);
    const auto& vt = s.config.daemon.valve_tests;
    r["valve_tests"] = {{"allowed", vt.allowed},
                        {"max_duration_s", vt.max_duration_s},
                        {"default_duration_s", vt.default_duration_s},
                        {"operator_group", s.config.daemon.operator_group}};

    const auto& o = s.loop.options();
    json rt = {{"fifo", s.rt && s.rt->fifo},
               {"priority", s.rt ? s.rt->priority : 0},
               {"memory_locked", s.rt && s.rt->memory_locked},
               {"affinity", s.rt && s.rt->affinity},
               {"cpus", s.rt ? json(s.rt->cpus) : json::array()},
               {"problems", s.rt ? json(s.rt->problems) : json::array()}};
    const auto& dc = snap.daq_counters;  // the loop's copy: the driver is the loop's
    r["loop"] = {{"period_s", s.loop.period_s()},
                 {"wall_period_s", o.simulated_clock ? 0.0 : s.loop.period_s() / o.time_scale},
                 {"simulated_clock", o.simulated_clock},
                 {"time_scale", o.time_scale},
                 {"rt", std::move(rt)},
                 {"cycles", s.loop.heartbeat()},
                 {"deadline_misses", snap.deadline_misses},
                 {"skipped_periods", snap.skipped_total},
                 {"daq_failures", snap.daq_failures},
                 {"snapshots_dropped", snap.snapshots_dropped},
                 {"daq_parked", snap.daq_parked},
                 {"wake_latency_us", latency(s.loop.wake_latency(), with_histograms)},
                 {"cycle_time_us", latency(s.loop.cycle_time(), with_histograms)}};
    r["daq"] = {{"driver", std::string(s.daq.driver())},
                {"reads", dc.reads},
                {"read_failures", dc.read_failures},
                {"read_retries", dc.read_retries},
                {"writes", dc.writes},
                {"write_failures", dc.write_failures},
                {"reopens", dc.reopens}};
    r["clients"] = {{"connected", s.clients},
                    {"max", s.config.daemon.clients.max_clients},
                    {"served", s.clients_served},
                    {"messages_dropped", s.messages_dropped}};
    r["recording"] = {
        {"enabled", s.recorder.enabled()},     {"path", s.recorder.path()},
        {"rows", s.recorder.rows()},           {"file_bytes", s.recorder.file_bytes()},
        {"rows_lost", s.recorder.rows_lost()}, {"error", s.recorder.last_error()}};
    r["daemon"] = {{"version", LEAKD_VERSION},
                   {"pid", static_cast<long>(::getpid())},
                   {"config", s.config.path},
                   {"socket", s.socket_path},
                   {"uptime_s", s.uptime_s},
                   {"systemd_notify", s.notifier.enabled()},
                   {"watchdog_interval_s", s.notifier.watchdog_interval_s()},
                   {"watchdog_pings", s.notifier.pings()}};
    return r;
}

std::string systemd_status(const Snapshot* latest, const RtLoop& loop) {
    const auto lat = loop.wake_latency().summary();
    std::string s = latest ? std::string(core::state_name(latest->estimate.state)) : "starting";
    s += ", " + std::to_string(loop.heartbeat()) + " cycles, worst wake-up latency " +
         std::to_string(static_cast<long long>(std::llround(lat.max_us))) + " us";
    if (latest && latest->safe_reason != SafeReason::none)
        s += ", outputs safe (" + std::string(safe_reason_name(latest->safe_reason)) + ")";
    if (latest && latest->deadline_misses > 0)
        s += ", " + std::to_string(latest->deadline_misses) + " missed deadlines";
    return s;
}

}  // namespace leakd::daemon
