#include "leakd/ctl/formatting.hpp"

#include <cmath>
#include <cstdio>

namespace leakd::ctl {
namespace {

using protocol::json;

double num(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_number())
        return std::numeric_limits<double>::quiet_NaN();
    return j[key].get<double>();
}

std::string str(const json& j, const char* key, const char* fallback = "?") {
    if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return fallback;
    return j[key].get<std::string>();
}

/// printf into a string; "-" for a missing number.
template <class... A>
std::string f(const char* format, A... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, format, args...);
    return buf;
}

std::string lps(double m3s) {
    return std::isfinite(m3s) ? f("%.3f L/s", m3s * 1000.0) : "-";
}
std::string metres(double m) {
    return std::isfinite(m) ? f("%.3f m", m) : "-";
}
std::string celsius(double c) {
    return std::isfinite(c) ? f("%.2f degC", c) : "-";
}

std::string g(double v, const char* format = "%.4g") {
    return std::isfinite(v) ? f(format, v) : "-";
}

/// The position's uncertainty as an operator reads it: the 95 % confidence half-width when the
/// isolation has one (steady_state, after two batches of steady data), else the spread of the
/// running estimate, named as such.
std::string uncertainty(const json& j) {
    const double ci = num(j, "position_ci95_m");
    if (std::isfinite(ci)) return f("+- %.2f m (95 %%)", ci);
    return f("spread %.2f m", num(j, "position_std_m"));
}

std::string row(const char* label, const std::string& text) {
    return f("%-13s", label) + text + "\n";
}

std::string latency(const json& l) {
    if (!l.is_object() || num(l, "count") == 0) return "no cycles yet";
    return f("p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.1f us (%.0f cycles%s)", num(l, "p50"),
             num(l, "p99"), num(l, "p999"), num(l, "max"), num(l, "count"),
             num(l, "overflows") > 0 ? f(", %.0f beyond the histogram", num(l, "overflows")).c_str()
                                     : "");
}

}  // namespace

std::string status_table(const json& s) {
    std::string out;
    const json& d = s.value("daemon", json::object());
    const json& daq = s.value("daq", json::object());
    out +=
        f("leakd %s on the %s driver, pid %.0f, config %s, up %.0f s\n", str(d, "version").c_str(),
          str(daq, "driver").c_str(), num(d, "pid"), str(d, "config").c_str(), num(d, "uptime_s"));

    std::string state = str(s, "state");
    const json& alarm = s.value("alarm", json());
    if (alarm.is_object())
        state += f(" (leak alarm at t = %.1f s, %s)", num(alarm, "alarm_t_s"),
                   alarm.value("acknowledged", false) ? "acknowledged" : "not acknowledged");
    out += row("state", state);
    out += row("plant time", f("%.2f s, cycle %.0f", num(s, "t_s"), num(s, "cycle")));
    out += row("outputs", str(s, "outputs"));

    const json& m = s.value("measured", json::object());
    const json& e = s.value("estimated", json::object());
    out += row("", f("%-18s %-18s", "inlet", "outlet"));
    out += row("flow", f("%-18s %-18s (estimated %s, %s)", lps(num(m, "q_in_m3s")).c_str(),
                         lps(num(m, "q_out_m3s")).c_str(), lps(num(e, "q_in_hat_m3s")).c_str(),
                         lps(num(e, "q_out_hat_m3s")).c_str()));
    out += row("head", f("%-18s %-18s", metres(num(m, "h_in_m")).c_str(),
                         metres(num(m, "h_out_m")).c_str()));
    // The optional temperature inputs (daq.inputs.t_in, t_out): a row only when one is read.
    const double t_in = num(m, "t_in_c"), t_out = num(m, "t_out_c");
    if (std::isfinite(t_in) || std::isfinite(t_out))
        out += row("temperature", f("%-18s %-18s", celsius(t_in).c_str(), celsius(t_out).c_str()));
    out += row("residual",
               f("%-18s %-18s", lps(num(e, "r_in_m3s")).c_str(), lps(num(e, "r_out_m3s")).c_str()));
    const json& det = s.value("detector", json::object());
    const bool frozen = std::isfinite(num(det, "friction_frozen"));
    out += row("detector", f("phi = %s (alarm below %s), friction %s%s", g(num(det, "phi")).c_str(),
                             g(num(det, "threshold")).c_str(),
                             g(num(det, "friction"), "%.5f").c_str(), frozen ? " (frozen)" : ""));
    if (det.value("learning_held", false))
        out += row("learning", "held: the meters' balance stepped beyond its learnt noise");
    const json& iso = s.value("isolation", json());
    if (iso.is_object() && iso.value("position_outside", false)) {
        out += row("isolation",
                   f("outside the pipe (the equations give %.1f m): check the "
                     "instruments; leak %s",
                     num(iso, "position_unclamped_m"), lps(num(iso, "leak_flow_m3s")).c_str()));
    } else if (iso.is_object()) {
        std::string t = f("%.2f m equivalent (%.2f m real) %s, leak %s%s", num(iso, "position_m"),
                          num(iso, "position_real_m"), uncertainty(iso).c_str(),
                          lps(num(iso, "leak_flow_m3s")).c_str(),
                          iso.value("settled", false) ? "" : " (settling)");
        if (iso.contains("nearest_valve"))
            t += f(", nearest valve %s (%+.2f m)", str(iso["nearest_valve"], "name").c_str(),
                   num(iso["nearest_valve"], "distance_m"));
        out += row("isolation", t);
    } else {
        out += row("isolation", "-");
    }
    std::string sig;
    const json signals = s.value("signals", json::object());
    for (const char* name : {"q_in", "q_out", "h_in", "h_out"}) {  // the channels' order
        if (!sig.empty()) sig += ", ";
        sig += name;
        sig += ' ';
        sig += str(signals, name);
    }
    out += row("signals", sig);
    std::string valves;
    const json valve_list = s.value("valves", json::array());
    for (const auto& v : valve_list) {
        if (!valves.empty()) valves += ", ";
        valves += str(v, "name") + " " + g(num(v, "open_percent"), "%.0f") + " %";
        if (std::isfinite(num(v, "expires_t_s")))
            valves += f(" (test until t = %.1f s)", num(v, "expires_t_s"));
    }
    const json& vt = s.value("valve_tests", json::object());
    out += row("valves", (valves.empty() ? std::string("none driven") : valves) +
                             (vt.value("allowed", false) ? "; valve tests allowed"
                                                         : "; valve tests not allowed"));
    const json& loop = s.value("loop", json::object());
    const json& rt = loop.value("rt", json::object());
    std::string sched = loop.value("simulated_clock", false) ? std::string("simulated clock")
                        : rt.value("fifo", false)
                            ? f("SCHED_FIFO %.0f%s", num(rt, "priority"),
                                rt.value("memory_locked", false) ? ", memory locked" : "")
                            : std::string("normal scheduling (no real-time privilege)");
    out += row("loop",
               f("period %g s, %s; %.0f missed deadlines, %.0f DAQ failures", num(loop, "period_s"),
                 sched.c_str(), num(loop, "deadline_misses"), num(loop, "daq_failures")));
    out += row("wake-up", latency(loop.value("wake_latency_us", json())));
    out += row("cycle time", latency(loop.value("cycle_time_us", json())));
    const json& rec = s.value("recording", json::object());
    out += row("recording", rec.value("enabled", false)
                                ? f("%s (%.0f rows)", str(rec, "path").c_str(), num(rec, "rows"))
                                : std::string("off"));
    const json& cl = s.value("clients", json::object());
    out += row("clients", f("%.0f connected (at most %.0f), %.0f messages dropped to slow clients",
                            num(cl, "connected"), num(cl, "max"), num(cl, "messages_dropped")));
    // Only when the publisher is on (docs/fleet.md "Nothing lost").
    if (const auto mq = s.find("mqtt"); mq != s.end() && mq->is_object()) {
        const std::string err = str(*mq, "last_error");
        out += row("mqtt",
                   f("%s %s, %.0f delivered, %.0f spooled, %.0f estimates dropped%s",
                     mq->value("connected", false) ? "connected to" : "NOT connected to",
                     str(*mq, "broker").c_str(), num(*mq, "delivered"), num(*mq, "spooled"),
                     num(*mq, "estimates_dropped"), err.empty() ? "" : (" (" + err + ")").c_str()));
    }
    return out;
}

std::string watch_line(const json& e) {
    const double phi = num(e, "phi"), a = num(e, "threshold");
    std::string valves;
    const json valve_map = e.value("valves", json::object());
    for (const auto& [name, pct] : valve_map.items())
        if (pct.is_number() && pct.get<double>() > 0.0)
            valves += f("  %s %.0f%%", name.c_str(), pct.get<double>());
    return f("t %9.1f s  %-10s  Qin %s  Qout %s  Hin %s  Hout %s  phi %s / %s (%s)  f %s%s",
             num(e, "t_s"), str(e, "state").c_str(), lps(num(e, "q_in_m3s")).c_str(),
             lps(num(e, "q_out_m3s")).c_str(), metres(num(e, "h_in_m")).c_str(),
             metres(num(e, "h_out_m")).c_str(), g(phi, "%.2e").c_str(), g(a, "%.1e").c_str(),
             std::isfinite(phi) && std::isfinite(a) && a != 0 ? f("%3.0f%%", 100 * phi / a).c_str()
                                                              : "-",
             g(num(e, "friction"), "%.5f").c_str(), valves.c_str());
}

std::string event_line(const json& m) {
    const std::string type = str(m, "type");
    const double t = num(m, "t_s");
    if (type == "alarm")
        return f(">> t %9.1f s  LEAK ALARM: phi %.3g below %.3g; friction frozen at %.5f", t,
                 num(m, "phi"), num(m, "threshold"), num(m, "friction_frozen"));
    if (type == "isolation" && m.value("position_outside", false))
        return f(
            ">> t %9.1f s  ISOLATED outside the pipe (the equations give %.1f m): check the "
            "instruments; leak %s",
            t, num(m, "position_unclamped_m"), lps(num(m, "leak_flow_m3s")).c_str());
    if (type == "isolation")
        return f(">> t %9.1f s  ISOLATED: %.2f m equivalent (%.2f m real) %s, leak %s", t,
                 num(m, "position_m"), num(m, "position_real_m"), uncertainty(m).c_str(),
                 lps(num(m, "leak_flow_m3s")).c_str());
    if (type == "state" && str(m, "previous") == str(m, "state"))
        return f(">> t %9.1f s  state %s (%s)", t, str(m, "state").c_str(),
                 str(m, "reason", "").c_str());
    if (type == "state")
        return f(">> t %9.1f s  state %s -> %s%s%s", t, str(m, "previous").c_str(),
                 str(m, "state").c_str(), str(m, "reason", "").empty() ? "" : ": ",
                 str(m, "reason", "").c_str());
    if (type == "fault")
        return f(">> t %9.1f s  fault %s: %s %s", t, str(m, "channel").c_str(),
                 str(m, "kind").c_str(), m.value("active", false) ? "" : "(cleared)");
    if (type == "valve")
        return f(">> t %9.1f s  valve %s -> %.0f %% (%s)%s", t, str(m, "valve").c_str(),
                 num(m, "open_percent"), str(m, "reason").c_str(),
                 std::isfinite(num(m, "expires_t_s"))
                     ? f(", closes itself at t = %.1f s", num(m, "expires_t_s")).c_str()
                     : "");
    if (type == "acknowledged") return f(">> t %9.1f s  alarm acknowledged", t);
    if (type == "rearmed") return f(">> t %9.1f s  alarm re-armed", t);
    if (type == "log")
        return f(">> log %s: %s", str(m, "level").c_str(), str(m, "message").c_str());
    if (type == "dropped")
        return f(">> %.0f messages dropped (this terminal reads too slowly)", num(m, "count"));
    return "";
}

}  // namespace leakd::ctl
