#include "hil_support.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "leakd/scenario/scenario.hpp"

namespace leakd::test {

std::string source_path(const std::string& relative) {
    return std::string(LEAKD_SOURCE_DIR) + "/" + relative;
}

common::Config sim_config(const std::vector<std::string>& overrides) {
    return common::load_config(source_path("config/prototype-sim.yaml"), overrides);
}

plant::Scenario scenario(const common::Config& config, const std::string& relative) {
    return common::load_scenario(source_path(relative), config);
}

sim::RunSummary run(const common::Config& config, const std::string& relative, std::uint64_t seed,
                    const std::function<void(const core::Estimate&)>& on_estimate) {
    plant::Scenario s = scenario(config, relative);
    s.seed = seed;
    sim::RunOptions o;
    o.on_estimate = on_estimate;
    return sim::run_scenario(config, s, o);
}

std::vector<sim::CaseResult> sweep(const common::Config& config, const std::string& relative,
                                   int seeds, const std::vector<double>& positions,
                                   const std::string& leaks,
                                   const std::optional<sim::ImposeOptions>& impose) {
    const plant::Scenario s = scenario(config, relative);
    sim::SweepOptions o;
    o.impose = impose;
    o.scenario_path = source_path(relative);
    o.seeds = seeds;
    o.positions = positions;
    o.leaks = sim::parse_leak_sizes(leaks);
    o.jobs = 2;
    return sim::run_sweep(config, s, sim::sweep_cases(config, s, o), o);
}

double Group::mean_abs_error() const {
    double s = 0;
    int n = 0;
    for (const auto* r : runs) {
        if (!r->position_error_m) return INFINITY;  // not isolated: fails any bound
        s += std::abs(*r->position_error_m);
        ++n;
    }
    return n ? s / n : INFINITY;
}

int Group::covered() const {
    int n = 0;
    for (const auto* r : runs)
        if (r->position_error_m && r->position_ci95_m &&
            std::abs(*r->position_error_m) <= *r->position_ci95_m)
            ++n;
    return n;
}

int Group::isolated() const {
    int n = 0;
    for (const auto* r : runs)
        if (r->position_error_m) ++n;
    return n;
}

double Group::error_std() const {
    std::vector<double> e;
    for (const auto* r : runs)
        if (r->position_error_m) e.push_back(*r->position_error_m);
    if (e.size() < 2) return 0.0;
    double m = 0;
    for (double x : e)
        m += x;
    m /= static_cast<double>(e.size());
    double v = 0;
    for (double x : e)
        v += (x - m) * (x - m);
    return std::sqrt(v / static_cast<double>(e.size() - 1));
}

double Group::max_delay() const {
    double d = 0;
    for (const auto* r : runs)
        d = std::max(d, r->detection_delay_s.value_or(INFINITY));
    return d;
}

double Group::max_abs_magnitude_error_pct() const {
    double d = 0;
    for (const auto* r : runs)
        d = std::max(d, std::abs(r->leak_flow_error_pct.value_or(INFINITY)));
    return d;
}

int Group::detected() const {
    int n = 0;
    for (const auto* r : runs)
        n += r->detection_delay_s ? 1 : 0;
    return n;
}

int Group::false_alarms() const {
    int n = 0;
    for (const auto* r : runs)
        n += r->false_alarms;
    return n;
}

std::vector<Group> groups(const std::vector<sim::CaseResult>& results) {
    std::map<std::pair<std::string, double>, Group> g;
    for (const auto& r : results) {
        Group& x = g[{r.c.leak.label(), r.c.position_m}];
        x.leak = r.c.leak.label();
        x.position_m = r.c.position_m;
        x.runs.push_back(&r.summary);
    }
    std::vector<Group> out;
    for (auto& [k, v] : g)
        out.push_back(v);
    return out;
}

}  // namespace leakd::test
