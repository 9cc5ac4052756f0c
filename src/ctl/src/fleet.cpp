#include "leakd/ctl/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace leakd::ctl {
namespace {

using protocol::json;

double number_or(const json& j, const char* key, double fallback) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string fmt(const char* format, double a, double b = 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, format, a, b);
    return buf;
}

std::string alarm_text(const FleetRow& r) {
    if (!r.alarm.is_object()) return "-";
    std::string s = fmt("t = %.1f s", number_or(r.alarm, "alarm_t_s", NAN));
    if (r.alarm.value("acknowledged", false)) s += ", acknowledged";
    return s;
}

std::string position_text(const FleetRow& r) {
    if (!r.isolation.is_object()) return "-";
    if (r.isolation.value("position_outside", false)) return "outside the pipe";
    const double p = number_or(r.isolation, "position_m", NAN);
    const double ci = number_or(r.isolation, "position_ci95_m", NAN);
    if (!std::isfinite(p)) return "-";
    std::string s = std::isfinite(ci) ? fmt("%.2f m +- %.2f m (95 %%)", p, ci) : fmt("%.2f m", p);
    if (!r.isolation.value("settled", false)) s += ", settling";
    return s;
}

std::string iso_time(double unix_s) {
    if (!(unix_s > 0)) return "";
    const std::time_t t = static_cast<std::time_t>(unix_s);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

}  // namespace

void FleetTable::add(const std::string& topic, const std::string& payload) {
    // <prefix>/<site>/<pipeline>/<kind>
    const std::string head = prefix_ + "/";
    if (topic.compare(0, head.size(), head) != 0) return;
    const auto a = head.size();
    const auto b = topic.find('/', a);
    if (b == std::string::npos) return;
    const auto c = topic.find('/', b + 1);
    if (c == std::string::npos || topic.find('/', c + 1) != std::string::npos) return;
    const std::string site = topic.substr(a, b - a), pipeline = topic.substr(b + 1, c - b - 1);
    const std::string kind = topic.substr(c + 1);
    if (kind != "state" && kind != "status") return;
    const json j = json::parse(payload, nullptr, false);
    if (!j.is_object()) return;
    FleetRow& r = rows_[{site, pipeline}];
    r.site = site;
    r.pipeline = pipeline;
    r.last_seen_unix = std::max(r.last_seen_unix, number_or(j, "unix_time", 0));
    if (kind == "state") {
        if (j.contains("state") && j["state"].is_string()) r.state = j["state"].get<std::string>();
        return;
    }
    r.online = j.value("online", false);
    r.reason = j.value("reason", "");
    if (r.online) {
        r.alarm = j.value("alarm", json());
        r.isolation = j.value("isolation", json());
        if (j.contains("state") && j["state"].is_string()) r.state = j["state"].get<std::string>();
    }
}

std::vector<FleetRow> FleetTable::rows() const {
    std::vector<FleetRow> out;
    for (const auto& [key, row] : rows_)
        out.push_back(row);
    return out;
}

std::string fleet_text(const std::vector<FleetRow>& rows, double now_unix) {
    std::string out;
    char line[512];
    std::snprintf(line, sizeof line, "%-12s %-16s %-26s %-28s %-30s %s\n", "SITE", "PIPELINE",
                  "STATE", "LAST ALARM", "POSITION", "LAST SEEN");
    out += line;
    for (const auto& r : rows) {
        std::string state = r.state.empty() ? "?" : r.state;
        if (!r.online) state = "OFFLINE (" + (r.reason.empty() ? "no status" : r.reason) + ")";
        const std::string seen = r.last_seen_unix > 0
                                     ? fmt("%.0f s ago", std::max(0.0, now_unix - r.last_seen_unix))
                                     : "never";
        std::snprintf(line, sizeof line, "%-12s %-16s %-26s %-28s %-30s %s\n", r.site.c_str(),
                      r.pipeline.c_str(), state.c_str(), alarm_text(r).c_str(),
                      position_text(r).c_str(), seen.c_str());
        out += line;
    }
    if (rows.empty()) out += "(no pipeline has published to this broker)\n";
    return out;
}

protocol::json fleet_json(const std::vector<FleetRow>& rows) {
    json out = json::array();
    for (const auto& r : rows)
        out.push_back(
            {{"site", r.site},
             {"pipeline", r.pipeline},
             {"state", r.state.empty() ? json() : json(r.state)},
             {"online", r.online},
             {"reason", r.reason.empty() ? json() : json(r.reason)},
             {"alarm", r.alarm},
             {"isolation", r.isolation},
             {"last_seen_unix", r.last_seen_unix > 0 ? json(r.last_seen_unix) : json()},
             {"last_seen", r.last_seen_unix > 0 ? json(iso_time(r.last_seen_unix)) : json()}});
    return out;
}

}  // namespace leakd::ctl
