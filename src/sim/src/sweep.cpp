#include "leakd/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "leakd/plant/plant.hpp"
#include "leakd/scenario/scenario.hpp"
#include "leakd/sim/scenario_run.hpp"

namespace leakd::sim {
namespace {

std::vector<std::string> split(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
        const auto b = item.find_first_not_of(" \t");
        const auto e = item.find_last_not_of(" \t");
        if (b == std::string::npos) throw std::invalid_argument("empty item in '" + list + "'");
        out.push_back(item.substr(b, e - b + 1));
    }
    if (out.empty()) throw std::invalid_argument("empty list");
    return out;
}

double to_number(const std::string& s, const std::string& what) {
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(s, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != s.size() || !std::isfinite(v))
        throw std::invalid_argument(what + " '" + s + "' is not a number");
    return v;
}

/// The plant's inlet flow just before t, without any leak.
double flow_before(const common::Config& config, plant::Scenario scenario, double t) {
    scenario.leaks.clear();
    scenario.valve_commands.clear();
    scenario.faults.clear();
    plant::Plant p(scenario.plant ? *scenario.plant : common::configured_plant(config), scenario);
    p.advance(t);
    return p.truth().q_in_m3s;
}

nlohmann::json num(double v) {
    if (!std::isfinite(v)) return nullptr;
    return v;
}

double mean(const std::vector<double>& v) {
    if (v.empty()) return NAN;
    double s = 0;
    for (double x : v)
        s += x;
    return s / static_cast<double>(v.size());
}

double stddev(const std::vector<double>& v) {
    if (v.size() < 2) return v.empty() ? NAN : 0.0;
    const double m = mean(v);
    double s = 0;
    for (double x : v)
        s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

}  // namespace

std::string LeakSize::label() const {
    char buf[32];
    if (percent) {
        std::snprintf(buf, sizeof buf, "%g%%", value);
    } else {
        std::snprintf(buf, sizeof buf, "%g", value);
    }
    return buf;
}

std::vector<LeakSize> parse_leak_sizes(const std::string& list) {
    std::vector<LeakSize> out;
    for (const std::string& item : split(list)) {
        LeakSize s;
        if (item.back() == '%') {
            s.percent = true;
            s.value = to_number(item.substr(0, item.size() - 1), "leak size");
        } else {
            s.value = to_number(item, "leak size");
        }
        if (!(s.value > 0.0))
            throw std::invalid_argument("leak size '" + item + "' must be positive");
        out.push_back(s);
    }
    return out;
}

std::vector<double> parse_positions(const std::string& list) {
    std::vector<double> out;
    for (const std::string& item : split(list)) {
        const double v = to_number(item, "position");
        if (v < 0.0) throw std::invalid_argument("position '" + item + "' must not be negative");
        out.push_back(v);
    }
    return out;
}

std::vector<SweepCase> sweep_cases(const common::Config& config, const plant::Scenario& scenario,
                                   const SweepOptions& options) {
    if (scenario.leaks.empty() || !scenario.leaks.front().position_m)
        throw std::invalid_argument(
            "the sweep's scenario needs a leak at a position (leaks[0].position_m), the template "
            "that the sweep moves and resizes");
    if (options.seeds < 1) throw std::invalid_argument("--seeds must be at least 1");
    const plant::LeakEvent& tmpl = scenario.leaks.front();
    std::vector<double> positions = options.positions;
    if (positions.empty()) positions.push_back(*tmpl.position_m);
    for (double p : positions) {
        if (p > config.engine.pipe.length_m)
            throw std::invalid_argument("position " + std::to_string(p) +
                                        " m is beyond the pipe's length");
    }
    std::vector<LeakSize> leaks = options.leaks;
    if (leaks.empty()) {
        if (!tmpl.flow_m3s) throw std::invalid_argument("leaks[0] has no flow_m3s; give --leaks");
        leaks.push_back({*tmpl.flow_m3s, false});
    }
    double base_flow = NAN;
    for (const auto& l : leaks)
        if (l.percent && std::isnan(base_flow)) base_flow = flow_before(config, scenario, tmpl.t_s);

    std::vector<SweepCase> cases;
    for (const auto& leak : leaks) {
        for (double pos : positions) {
            for (int s = 0; s < options.seeds; ++s) {
                SweepCase c;
                c.index = cases.size();
                c.position_m = pos;
                c.leak = leak;
                c.seed = scenario.seed + static_cast<std::uint64_t>(s);
                c.leak_flow_m3s = leak.percent ? leak.value / 100.0 * base_flow : leak.value;
                cases.push_back(c);
            }
        }
    }
    return cases;
}

std::vector<CaseResult> run_sweep(const common::Config& config, const plant::Scenario& scenario,
                                  const std::vector<SweepCase>& cases,
                                  const SweepOptions& options) {
    std::vector<CaseResult> results(cases.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex report;
    std::exception_ptr failure;
    std::optional<Imposer> imposer;
    if (options.impose) imposer.emplace(config, scenario, options.scenario_path, *options.impose);
    auto worker = [&] {
        for (;;) {
            const std::size_t i = next.fetch_add(1);
            if (i >= cases.size()) return;
            try {
                plant::Scenario s = scenario;
                s.seed = cases[i].seed;
                plant::LeakEvent& leak = s.leaks.front();
                leak.position_m = cases[i].position_m;
                leak.flow_m3s = cases[i].leak_flow_m3s;
                leak.emitter_coeff.reset();
                if (imposer) {
                    // The seed chooses the real data's shift: seeds cover it evenly.
                    SweepCase c = cases[i];
                    const double index = static_cast<double>(c.seed - scenario.seed);
                    c.shift_s = index * imposer->recording().length_s() /
                                static_cast<double>(std::max(1, options.seeds));
                    results[i] = {c, run_imposed(config, imposer->impose(s, *c.shift_s), {})};
                } else {
                    results[i] = {cases[i], run_scenario(config, s, {})};
                }
            } catch (...) {
                const std::lock_guard lock(report);
                if (!failure) failure = std::current_exception();
                next = cases.size();
                return;
            }
            const std::size_t d = done.fetch_add(1) + 1;
            if (options.on_case) {
                const std::lock_guard lock(report);
                options.on_case(results[i], d, cases.size());
            }
        }
    };
    const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(cases.size())));
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(jobs));
    for (int j = 0; j < jobs; ++j)
        threads.emplace_back(worker);
    for (auto& t : threads)
        t.join();
    if (failure) std::rethrow_exception(failure);
    return results;
}

nlohmann::json case_json(const CaseResult& r) {
    nlohmann::json j = to_json(r.summary);
    j["case"] = r.c.index;
    j["case_position_m"] = r.c.position_m;
    j["case_leak"] = r.c.leak.label();
    j["case_leak_flow_m3s"] = r.c.leak_flow_m3s;
    j["seed"] = r.c.seed;
    if (r.c.shift_s) j["case_shift_s"] = *r.c.shift_s;
    return j;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const double x = p / 100.0 * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(x));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (x - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json aggregate(const std::vector<CaseResult>& results) {
    struct Group {
        std::string leak;
        double position = 0;
        int cases = 0, detected = 0, isolated = 0, false_alarms = 0;
        int ci95_cases = 0;    ///< isolated cases with a 95 % half-width
        int ci95_covered = 0;  ///< ... of them with the truth inside it
        std::vector<double> delay, err, abs_err, std_, mag, ci95;
    };
    std::map<std::pair<std::string, double>, Group> groups;
    std::vector<std::string> leak_order;
    int false_alarms = 0;
    double leak_free_s = 0.0;
    for (const auto& r : results) {
        const auto key = std::make_pair(r.c.leak.label(), r.c.position_m);
        if (std::find(leak_order.begin(), leak_order.end(), key.first) == leak_order.end())
            leak_order.push_back(key.first);
        Group& g = groups[key];
        g.leak = key.first;
        g.position = key.second;
        ++g.cases;
        const RunSummary& s = r.summary;
        g.false_alarms += s.false_alarms;
        false_alarms += s.false_alarms;
        if (s.truth) leak_free_s += s.truth->leak_start_s;
        if (s.detection_delay_s) {
            ++g.detected;
            g.delay.push_back(*s.detection_delay_s);
        }
        if (s.position_error_m) {
            ++g.isolated;
            g.err.push_back(*s.position_error_m);
            g.abs_err.push_back(std::abs(*s.position_error_m));
            if (s.position_std_m) g.std_.push_back(*s.position_std_m);
            if (s.position_ci95_m) {
                ++g.ci95_cases;
                g.ci95.push_back(*s.position_ci95_m);
                if (std::abs(*s.position_error_m) <= *s.position_ci95_m) ++g.ci95_covered;
            }
        }
        if (s.leak_flow_error_pct) g.mag.push_back(*s.leak_flow_error_pct);
    }
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& leak : leak_order) {
        for (const auto& [key, g] : groups) {
            if (key.first != leak) continue;
            std::vector<double> abs_mag;
            for (double m : g.mag)
                abs_mag.push_back(std::abs(m));
            rows.push_back(
                {{"leak", g.leak},
                 {"position_m", g.position},
                 {"cases", g.cases},
                 {"detected", g.detected},
                 {"detection_rate", g.cases ? static_cast<double>(g.detected) / g.cases : 0.0},
                 {"isolated", g.isolated},
                 {"false_alarms", g.false_alarms},
                 {"delay_p50_s", num(percentile(g.delay, 50))},
                 {"delay_p95_s", num(percentile(g.delay, 95))},
                 {"delay_max_s",
                  num(g.delay.empty() ? NAN : *std::max_element(g.delay.begin(), g.delay.end()))},
                 {"position_error_mean_m", num(mean(g.err))},
                 {"position_error_std_m", num(stddev(g.err))},
                 {"position_abs_error_mean_m", num(mean(g.abs_err))},
                 {"position_window_std_mean_m", num(mean(g.std_))},
                 {"magnitude_error_mean_pct", num(mean(g.mag))},
                 {"magnitude_abs_error_mean_pct", num(mean(abs_mag))},
                 {"ci95_mean_m", num(mean(g.ci95))},
                 {"ci95_covered", g.ci95_covered},
                 // Of the isolated cases (one without a half-width is not covered); null when
                 // none of them has one (the paper's isolation methods).
                 {"ci95_coverage",
                  num(g.ci95_cases ? static_cast<double>(g.ci95_covered) / g.isolated : NAN)}});
        }
    }
    nlohmann::json agg = {
        {"type", "sweep"},
        {"cases", results.size()},
        {"false_alarms", false_alarms},
        {"leak_free_s", leak_free_s},
        {"false_alarms_per_day", leak_free_s > 0 ? false_alarms * 86400.0 / leak_free_s : 0.0},
        {"table", rows}};
    if (!results.empty() && results.front().summary.imposed) {
        // What all cases share (each case line has its own shift).
        nlohmann::json imposed = to_json(*results.front().summary.imposed);
        imposed.erase("shift_s");
        imposed.erase("real_mean");
        agg["imposed"] = imposed;
    }
    return agg;
}

std::string markdown_table(const nlohmann::json& agg) {
    auto cell = [](const nlohmann::json& v, const char* fmt) {
        if (v.is_null()) return std::string("–");
        char buf[32];
        std::snprintf(buf, sizeof buf, fmt, v.get<double>());
        return std::string(buf);
    };
    std::ostringstream s;
    s << "| leak | position (m) | detected | delay p50 (s) | delay p95 (s) | position error mean "
         "(m) "
         "| std (m) | mean abs (m) | magnitude error mean (%) | mean abs (%) | ci95 mean (m) "
         "| truth within ci95 |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : agg["table"]) {
        s << "| " << r["leak"].get<std::string>() << " | " << cell(r["position_m"], "%.1f") << " | "
          << r["detected"].get<int>() << "/" << r["cases"].get<int>() << " | "
          << cell(r["delay_p50_s"], "%.1f") << " | " << cell(r["delay_p95_s"], "%.1f") << " | "
          << cell(r["position_error_mean_m"], "%+.2f") << " | "
          << cell(r["position_error_std_m"], "%.2f") << " | "
          << cell(r["position_abs_error_mean_m"], "%.2f") << " | "
          << cell(r["magnitude_error_mean_pct"], "%+.2f") << " | "
          << cell(r["magnitude_abs_error_mean_pct"], "%.2f") << " | "
          << cell(r["ci95_mean_m"], "%.2f") << " | "
          << (r["ci95_coverage"].is_null() ? std::string("–")
                                           : std::to_string(r["ci95_covered"].get<int>()) + "/" +
                                                 std::to_string(r["isolated"].get<int>()))
          << " |\n";
    }
    s << "\nFalse alarms: " << agg["false_alarms"].get<int>() << " in "
      << cell(agg["leak_free_s"].get<double>() / 3600.0, "%.1f") << " h of leak-free operation ("
      << cell(agg["false_alarms_per_day"], "%.2f") << " per day).\n";
    if (agg.contains("imposed")) {
        const nlohmann::json& i = agg["imposed"];
        s << "\nImposed on " << i["recording"].get<std::string>() << " ("
          << cell(i["from_s"], "%.1f") << "–" << cell(i["to_s"], "%.1f") << " s, one seed per "
          << "circular shift, heads x" << cell(i["head_scale"], "%.4g") << ", flows x"
          << cell(i["flow_scale"], "%.4g") << "); ";
        if (i["duration_cut"].get<bool>()) {
            s << "the scenario's " << cell(i["scenario_duration_s"], "%.1f") << " s cut to "
              << cell(i["duration_s"], "%.1f") << " s, the recording's cropped length.\n";
        } else {
            s << cell(i["duration_s"], "%.1f") << " s.\n";
        }
    }
    return s.str();
}

}  // namespace leakd::sim
