// Scenario files (docs/configuration.md): duration, seed, pump set points, leaks, sensor overrides,
// faults, valve commands and plant overrides.

#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "leakd/config/config_sections.hpp"
#include "leakd/scenario/scenario.hpp"

namespace leakd::common {
namespace {

using plant::Channel;
using plant::FaultKind;

constexpr double max_speed = 1.5;  // a VFD may overspeed a little; beyond is a typing error

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

/// Times in a list must not go backwards (strictly: must increase, `what` says why).
void check_order(YamlMap& item, double t, double previous, bool first, bool strict,
                 const char* what = "set points") {
    if (first) return;
    if (strict ? !(t > previous) : !(t >= previous))
        item.fail("t_s", "times go backwards: " + fmt(t) + " s follows " + fmt(previous) + " s" +
                             (strict ? " (" + std::string(what) + " need increasing times)" : ""));
}

bool has_valve(const plant::PlantConfig& p, const std::string& name) {
    for (const auto& v : p.valves)
        if (v.name == name) return true;
    return false;
}

std::string valve_names(const plant::PlantConfig& p) {
    std::string s;
    for (const auto& v : p.valves)
        s += (s.empty() ? "" : ", ") + v.name;
    return s.empty() ? "none is configured" : "configured: " + s;
}

std::string valve_of(YamlMap& m, const plant::PlantConfig& p) {
    std::string name = m.string("valve");
    if (!has_valve(p, name))
        m.fail("valve", "no valve named '" + name + "' (" + valve_names(p) + ")");
    return name;
}

/// Finds where a dotted key ("leaks[1].valve", "plant.reaches") is in the document, as deep as
/// it exists there; keys the scenario did not write are reported at the scenario itself.
[[noreturn]] void fail_at(const YamlMap& root, const std::string& key, const std::string& message) {
    YamlMap m = root;
    std::string rest = key;
    for (std::size_t dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
        std::string head = rest.substr(0, dot);
        const std::size_t bracket = head.find('[');
        if (bracket != std::string::npos) {
            const std::string list = head.substr(0, bracket);
            const std::size_t i = std::stoul(head.substr(bracket + 1));
            if (!m.node()[list].IsSequence()) break;
            auto items = m.list(list, false);
            if (i >= items.size()) break;
            m = items[i];
        } else {
            if (!m.node()[head].IsMap()) break;
            m = m.map(head);
        }
        rest = rest.substr(dot + 1);
    }
    throw ConfigError(m.location_of(rest), key, message);
}

plant::FaultEvent read_fault(YamlMap& m, double duration) {
    plant::FaultEvent f;
    f.t_s = m.number("t_s", Range::closed(0.0, duration));
    f.channel = m.choice<Channel>("channel", {{"q_in", Channel::q_in},
                                              {"q_out", Channel::q_out},
                                              {"h_in", Channel::h_in},
                                              {"h_out", Channel::h_out}});
    f.kind = m.choice<FaultKind>("kind", {{"open_loop", FaultKind::open_loop},
                                          {"short", FaultKind::short_circuit},
                                          {"stuck", FaultKind::stuck},
                                          {"spike", FaultKind::spike},
                                          {"drift", FaultKind::drift}});
    if (m.has("duration_s")) f.duration_s = m.number("duration_s", Range::positive());
    // Only the parameters of the fault's own kind: another kind's would be silently unused.
    switch (f.kind) {
        case FaultKind::open_loop:
            f.current_ma = m.number("current_ma", f.current_ma, Range{0.0, 3.6, false, true});
            break;
        case FaultKind::short_circuit:
            f.current_ma = m.number("current_ma", f.current_ma, Range{21.0, 50.0, true, false});
            break;
        case FaultKind::spike:
            f.amplitude = m.number("amplitude", f.amplitude, Range::any());
            if (f.amplitude == 0.0) m.fail("amplitude", "a spike needs a non-zero amplitude");
            f.width_s = m.number("width_s", f.width_s, Range::positive());
            f.interval_s = m.number("interval_s", f.interval_s, Range::positive());
            break;
        case FaultKind::drift:
            f.rate = m.number("rate", f.rate, Range::any());
            break;
        case FaultKind::stuck:
        case FaultKind::none:
            break;
    }
    return f;
}

plant::Scenario load(YamlMap root, const Config& config) {
    plant::Scenario s;
    // At most 1e8 s (about three years of plant time): the runners count the cycles in a
    // `long`, and a longer run would never end anyway.
    constexpr double max_duration_s = 1e8;
    s.duration_s = root.number("duration_s", Range{0.0, max_duration_s, true, false});
    s.seed = static_cast<std::uint64_t>(
        root.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));

    plant::PlantConfig p = configured_plant(config);
    if (auto pm = root.optional_map("plant")) read_plant_overrides(*pm, p);
    if (auto sm = root.optional_map("sensors")) {
        read_channel_overrides(*sm, p);
        sm->finish();
    }

    {
        bool first = true;
        double previous = 0.0;
        for (YamlMap m : root.list("pump", false)) {
            plant::SpeedSetPoint sp;
            sp.t_s = m.number("t_s", Range::closed(0.0, s.duration_s));
            check_order(m, sp.t_s, previous, first, true);
            sp.speed = m.number("speed", Range::closed(0.0, max_speed));
            m.finish();
            s.pump.push_back(sp);
            previous = sp.t_s;
            first = false;
        }
        if (s.pump.empty() && p.upstream.kind == plant::UpstreamSpec::Kind::pump)
            root.fail_here(
                "the list 'pump' is missing: the plant is fed by a pump, which needs "
                "its speed set points (or set plant.upstream to a reservoir)");
    }

    {
        bool first = true;
        double previous = 0.0;
        for (YamlMap m : root.list("leaks", false)) {
            plant::LeakEvent e;
            e.t_s = m.number("t_s", Range::closed(0.0, s.duration_s));
            check_order(m, e.t_s, previous, first, false);
            const bool at_valve = m.has("valve");
            if (at_valve == m.has("position_m"))
                m.fail_here("a leak needs either position_m or valve (" + m.path() + ")");
            if (at_valve) {
                e.valve = valve_of(m, p);
                e.open_percent = m.number("open_percent", 100.0, Range::closed(0.0, 100.0));
            } else {
                e.position_m = m.number("position_m", Range::any());
                if (*e.position_m < 0.0 || *e.position_m > p.pipe.length_m)
                    m.fail("position_m", fmt(*e.position_m) + " m lies beyond the pipe (0 to " +
                                             fmt(p.pipe.length_m) + " m)");
                if (m.has("flow_m3s") == m.has("emitter_coeff"))
                    m.fail_here("a leak needs either flow_m3s or emitter_coeff (" + m.path() + ")");
                if (m.has("flow_m3s")) e.flow_m3s = m.number("flow_m3s", Range::positive());
                if (m.has("emitter_coeff"))
                    e.emitter_coeff = m.number("emitter_coeff", Range::positive());
                e.opening_s = m.number("opening_s", p.leak_opening_s, Range::non_negative());
            }
            m.finish();
            s.leaks.push_back(e);
            previous = e.t_s;
            first = false;
        }
    }

    {
        bool first = true;
        double previous = 0.0;
        for (YamlMap m : root.list("faults", false)) {
            plant::FaultEvent f = read_fault(m, s.duration_s);
            check_order(m, f.t_s, previous, first, false);
            m.finish();
            s.faults.push_back(f);
            previous = f.t_s;
            first = false;
        }
    }

    {
        bool first = true;
        double previous = 0.0;
        for (YamlMap m : root.list("valve_commands", false)) {
            plant::ValveCommand c;
            c.t_s = m.number("t_s", Range::closed(0.0, s.duration_s));
            check_order(m, c.t_s, previous, first, false);
            c.valve = valve_of(m, p);
            c.open_percent = m.number("open_percent", Range::closed(0.0, 100.0));
            m.finish();
            s.valve_commands.push_back(c);
            previous = c.t_s;
            first = false;
        }
    }
    {
        // The water's temperature: piecewise linear, held beyond its ends. Its points may lie
        // beyond duration_s (a profile written for a longer run still shapes this one).
        bool first = true;
        double previous = 0.0;
        for (YamlMap m : root.list("temperature", false)) {
            plant::TemperaturePoint tp;
            tp.t_s = m.number("t_s", Range::closed(0.0, max_duration_s));
            check_order(m, tp.t_s, previous, first, true, "a profile's points");
            tp.celsius = m.number("celsius", Range::closed(plant::min_water_temperature_c,
                                                           plant::max_water_temperature_c));
            m.finish();
            s.temperature.push_back(tp);
            previous = tp.t_s;
            first = false;
        }
    }
    root.finish();

    // Whatever only the plant can judge (the steady state of the first speed, ...).
    s.plant = p;
    try {
        const plant::Plant probe(p, s);
    } catch (const plant::PlantError& e) {
        fail_at(root, e.key(), e.message());
    }
    return s;
}

}  // namespace

plant::PlantConfig configured_plant(const Config& config) {
    return config.plant ? *config.plant : base_plant_config(config);
}

plant::Scenario load_scenario(const std::string& path, const Config& config) {
    return load(YamlMap::load_file(path), config);
}

plant::Scenario parse_scenario(const std::string& text, const std::string& name,
                               const Config& config) {
    return load(YamlMap::load_string(text, name), config);
}

}  // namespace leakd::common
