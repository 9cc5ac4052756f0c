// The `daq:` section: driver, board, channel map, 4–20 mA scaling, NAMUR NE 43 thresholds,
// valve outputs and the failure policy (hal/ uses it; docs/algorithm.md "The prototype" gives the
// hardware). Each driver's own keys are read by the driver's registered reader (daq_drivers.hpp).

#include "leakd/config/daq_config.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "leakd/config/config_sections.hpp"
#include "leakd/config/daq_drivers.hpp"

namespace leakd::common {
namespace {

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

AnalogReference load_aref(YamlMap& m, AnalogReference fallback) {
    return m.choice<AnalogReference>("aref", fallback,
                                     {{"ground", AnalogReference::ground},
                                      {"common", AnalogReference::common},
                                      {"diff", AnalogReference::diff},
                                      {"other", AnalogReference::other}});
}

void load_span(std::optional<YamlMap> m, VoltageSpan& span, AnalogReference& aref) {
    if (!m) return;
    span.min_v = m->number("min_v", span.min_v, Range::any());
    span.max_v = m->number("max_v", span.max_v, Range::any());
    if (!(span.min_v < span.max_v))
        m->fail(m->has("max_v") ? "max_v" : "min_v",
                "the span [" + fmt(span.min_v) + ", " + fmt(span.max_v) + "] V is empty");
    aref = load_aref(*m, aref);
    m->finish();
}

/// Absolute zero: an end of a temperature transmitter's range below it is a typing error.
constexpr double absolute_zero_c = -273.15;

/// One 4–20 mA input. `temperature`: t_in/t_out, which have no default channel or range, so
/// `channel`, `at_4ma` and `at_20ma` are required, and the range is in °C.
void load_input(YamlMap m, DaqInputConfig& in, const DaqConfig& daq, bool temperature = false) {
    const int last = daq.board.ai_channels - 1;
    if (temperature && !m.has("channel"))
        m.fail_here("the key 'channel' is missing (" + m.path() +
                    ".channel): a temperature input has no default AI channel");
    in.channel = static_cast<int>(m.integer("channel", in.channel, 0, last));
    if (m.has("shunt_ohms") && m.has("volts_per_ma"))
        m.fail("volts_per_ma", "give either shunt_ohms or volts_per_ma, not both");
    if (m.has("shunt_ohms")) {
        in.volts_per_ma = m.number("shunt_ohms", Range::positive()) / 1000.0;
    } else {
        m.ignore("shunt_ohms");
        in.volts_per_ma = m.number("volts_per_ma", in.volts_per_ma, Range::positive());
    }
    in.offset_v = m.number("offset_v", in.offset_v, Range::any());
    if (temperature) {
        for (const char* key : {"at_4ma", "at_20ma"})
            if (!m.has(key))
                m.fail_here("the key '" + std::string(key) + "' is missing (" + m.path() + "." +
                            key + "): the transmitter's range in °C must be given");
        in.at_4ma = m.number("at_4ma", Range::closed(absolute_zero_c, 1e4));
        in.at_20ma = m.number("at_20ma", Range::closed(absolute_zero_c, 1e4));
    } else {
        in.at_4ma = m.number("at_4ma", in.at_4ma, Range::any());
        in.at_20ma = m.number("at_20ma", in.at_20ma, Range::any());
    }
    if (in.at_4ma == in.at_20ma)
        m.fail("at_20ma", "equals at_4ma: the sensor's range over 4–20 mA is empty");

    // Every NAMUR class must be distinguishable: the span has to hold the volts from the
    // open-loop to the short-circuit threshold, else a short reads as a clipped measurement.
    const double v_lo = in.offset_v + in.volts_per_ma * daq.namur.open_loop_below_ma;
    const double v_hi = in.offset_v + in.volts_per_ma * daq.namur.short_above_ma;
    if (v_lo < daq.ai_span.min_v || v_hi > daq.ai_span.max_v) {
        m.fail(m.has("shunt_ohms")     ? "shunt_ohms"
               : m.has("volts_per_ma") ? "volts_per_ma"
               : m.has("offset_v")     ? "offset_v"
                                       : "channel",
               "the AI span [" + fmt(daq.ai_span.min_v) + ", " + fmt(daq.ai_span.max_v) +
                   "] V cannot hold " + fmt(daq.namur.open_loop_below_ma) + "–" +
                   fmt(daq.namur.short_above_ma) + " mA through " + fmt(in.volts_per_ma * 1000) +
                   " Ω" + (in.offset_v != 0.0 ? " + " + fmt(in.offset_v) + " V" : "") + " (" +
                   fmt(v_lo) + "–" + fmt(v_hi) + " V)");
    }
    m.finish();
}

void load_namur(YamlMap m, NamurThresholds& n) {
    n.open_loop_below_ma = m.number("open_loop_below_ma", n.open_loop_below_ma, Range::positive());
    n.measure_min_ma = m.number("measure_min_ma", n.measure_min_ma, Range::positive());
    n.measure_max_ma = m.number("measure_max_ma", n.measure_max_ma, Range::positive());
    n.short_above_ma = m.number("short_above_ma", n.short_above_ma, Range::positive());
    if (!(n.open_loop_below_ma <= n.measure_min_ma))
        m.fail("measure_min_ma",
               "must be at least open_loop_below_ma (" + fmt(n.open_loop_below_ma) + " mA)");
    if (!(n.measure_min_ma <= 4.0)) m.fail("measure_min_ma", "must be at most 4 mA");
    if (!(n.measure_max_ma >= 20.0)) m.fail("measure_max_ma", "must be at least 20 mA");
    if (!(n.short_above_ma >= n.measure_max_ma))
        m.fail("short_above_ma",
               "must be at least measure_max_ma (" + fmt(n.measure_max_ma) + " mA)");
    m.finish();
}

DaqOutputConfig load_output(YamlMap m, const DaqConfig& daq, const std::vector<ValveConfig>& valves,
                            const std::vector<DaqOutputConfig>& before) {
    DaqOutputConfig o;
    o.valve = m.string("valve");
    bool known = false;
    std::string names;
    for (const auto& v : valves) {
        known = known || v.name == o.valve;
        names += (names.empty() ? "" : ", ") + v.name;
    }
    if (!known)
        m.fail("valve", "'" + o.valve + "' is not in valves: (" +
                            (names.empty() ? std::string("none configured") : names) + ")");
    for (const auto& b : before)
        if (b.valve == o.valve) m.fail("valve", "'" + o.valve + "' is driven twice");
    const int last = daq.board.ao_channels - 1;
    if (m.has("channel")) {
        const auto ch = m.integer("channel", 0, 1'000'000);
        if (ch > last)
            m.fail("channel", "AO channel " + std::to_string(ch) + " is beyond the board (" +
                                  std::to_string(daq.board.ao_channels) + " AO channels: 0–" +
                                  std::to_string(last) + ")");
        o.channel = static_cast<int>(ch);
    } else {
        m.fail_here("the key 'channel' is missing (" + m.path() + ".channel)");
    }
    for (const auto& b : before)
        if (b.channel == o.channel)
            m.fail("channel",
                   "AO channel " + std::to_string(o.channel) + " already drives " + b.valve);
    o.volts_per_ma = m.number("volts_per_ma", o.volts_per_ma, Range::positive());
    o.offset_v = m.number("offset_v", o.offset_v, Range::any());
    o.clamp_min_v = daq.ao_span.min_v;
    o.clamp_max_v = daq.ao_span.max_v;
    if (m.has("clamp_v")) {
        const auto c = m.numbers("clamp_v");
        if (c.size() != 2 || !(c[0] < c[1]))
            m.fail("clamp_v", "expected [min_v, max_v] with min_v < max_v");
        if (c[0] < daq.ao_span.min_v || c[1] > daq.ao_span.max_v)
            m.fail("clamp_v", "[" + fmt(c[0]) + ", " + fmt(c[1]) + "] V exceeds the AO span [" +
                                  fmt(daq.ao_span.min_v) + ", " + fmt(daq.ao_span.max_v) + "] V");
        o.clamp_min_v = c[0];
        o.clamp_max_v = c[1];
    } else {
        m.ignore("clamp_v");
    }
    const double v4 = o.offset_v + o.volts_per_ma * 4.0;
    const double v20 = o.offset_v + o.volts_per_ma * 20.0;
    if (v4 < daq.ao_span.min_v || v20 > daq.ao_span.max_v)
        m.fail(m.has("volts_per_ma") ? "volts_per_ma" : "valve",
               "the AO span [" + fmt(daq.ao_span.min_v) + ", " + fmt(daq.ao_span.max_v) +
                   "] V cannot hold 4–20 mA through " + fmt(o.volts_per_ma) + " V/mA (" + fmt(v4) +
                   "–" + fmt(v20) + " V)");
    o.safe_open_percent =
        m.number("safe_open_percent", o.safe_open_percent, Range::closed(0.0, 100.0));
    m.finish();
    return o;
}

}  // namespace

const char* aref_name(AnalogReference a) {
    switch (a) {
        case AnalogReference::ground:
            return "ground";
        case AnalogReference::common:
            return "common";
        case AnalogReference::diff:
            return "diff";
        case AnalogReference::other:
            return "other";
    }
    return "?";
}

DaqConfig load_daq_section(std::optional<YamlMap> section, const std::vector<ValveConfig>& valves,
                           double sample_period_s, const std::string& config_file) {
    DaqConfig d;
    if (!section) {
        // No section: the simulated board, every valve on its own AO channel.
        d.board = {8, 8, 16};
        for (std::size_t i = 0; i < valves.size() && i < 8; ++i) {
            DaqOutputConfig o;
            o.valve = valves[i].name;
            o.channel = static_cast<int>(i);
            d.outputs.push_back(o);
        }
        return d;
    }
    YamlMap m = *section;
    d.driver = m.string("driver");
    const auto& drivers = daq_driver_readers();
    const auto selected =
        std::find_if(drivers.begin(), drivers.end(),
                     [&](const DaqDriverReader& r) { return r.name == d.driver; });
    if (selected == drivers.end()) {
        std::string names;
        for (const auto& r : drivers)
            names += (names.empty() ? "" : ", ") + r.name;
        m.fail("driver", "'" + d.driver + "' is not one of: " + names);
    }
    d.board = selected->default_board;
    if (auto b = m.optional_map("board")) {
        d.board.ai_channels =
            static_cast<int>(b->integer("ai_channels", d.board.ai_channels, 1, 65536));
        d.board.ao_channels =
            static_cast<int>(b->integer("ao_channels", d.board.ao_channels, 0, 65536));
        d.board.bits = static_cast<int>(b->integer("bits", d.board.bits, 8, 31));
        b->finish();
    }
    load_span(m.optional_map("ai"), d.ai_span, d.ai_aref);
    load_span(m.optional_map("ao"), d.ao_span, d.ao_aref);

    // NAMUR first: the inputs' span check uses its thresholds.
    if (auto n = m.optional_map("namur")) load_namur(*n, d.namur);

    if (auto inputs = m.optional_map("inputs")) {
        for (std::size_t i = 0; i < core::channel_count; ++i) {
            const std::string name(core::channel_name(static_cast<core::Channel>(i)));
            if (auto in = inputs->optional_map(name)) load_input(*in, d.inputs[i], d);
        }
        // The optional temperature inputs: absent, not measured.
        for (std::size_t i = 0; i < d.temperature_inputs.size(); ++i) {
            if (auto in = inputs->optional_map(temperature_input_names[i])) {
                DaqInputConfig t;
                load_input(*in, t, d, true);
                d.temperature_inputs[i] = t;
            }
        }
        inputs->finish();
        // A channel read for two signals is a wiring error the engine could not see.
        std::vector<std::pair<std::string, int>> used;
        for (std::size_t i = 0; i < core::channel_count; ++i)
            used.emplace_back(core::channel_name(static_cast<core::Channel>(i)),
                              d.inputs[i].channel);
        for (std::size_t i = 0; i < d.temperature_inputs.size(); ++i)
            if (const auto& t = d.temperature_inputs[i])
                used.emplace_back(temperature_input_names[i], t->channel);
        for (std::size_t i = 0; i < used.size(); ++i) {
            for (std::size_t j = 0; j < i; ++j) {
                if (used[i].second == used[j].second) {
                    std::string a = used[i].first;
                    std::string b = used[j].first;
                    // Name the signal whose entry says so (the other may be a default).
                    if (!inputs->has(a)) std::swap(a, b);
                    const bool listed = inputs->has(a) && inputs->map(a).has("channel");
                    const std::string text =
                        "AI channel " + std::to_string(used[i].second) + " is already used by " + b;
                    if (listed) inputs->map(a).fail("channel", text);
                    inputs->fail(a, text);
                }
            }
        }
    } else {
        for (auto& in : d.inputs) {
            if (in.channel >= d.board.ai_channels)
                m.fail("board", "the default channel map needs AI 0–3");
        }
    }
    // Defaults and the span/NAMUR checks also for signals not listed under inputs:.
    for (std::size_t i = 0; i < core::channel_count; ++i) {
        const auto& in = d.inputs[i];
        const double v_lo = in.offset_v + in.volts_per_ma * d.namur.open_loop_below_ma;
        const double v_hi = in.offset_v + in.volts_per_ma * d.namur.short_above_ma;
        if (v_lo < d.ai_span.min_v || v_hi > d.ai_span.max_v)
            m.fail("ai", "the AI span [" + fmt(d.ai_span.min_v) + ", " + fmt(d.ai_span.max_v) +
                             "] V cannot hold " +
                             std::string(core::channel_name(static_cast<core::Channel>(i))) +
                             "'s " + fmt(d.namur.open_loop_below_ma) + "–" +
                             fmt(d.namur.short_above_ma) + " mA (" + fmt(v_lo) + "–" + fmt(v_hi) +
                             " V)");
    }

    if (m.has("outputs")) {
        for (const YamlMap& o : m.list("outputs"))
            d.outputs.push_back(load_output(o, d, valves, d.outputs));
    } else {
        m.ignore("outputs");
        if (static_cast<int>(valves.size()) > d.board.ao_channels)
            m.fail("driver", std::to_string(valves.size()) + " valves but the board has " +
                                 std::to_string(d.board.ao_channels) +
                                 " AO channels: list daq.outputs explicitly");
        for (std::size_t i = 0; i < valves.size(); ++i) {
            DaqOutputConfig o;
            o.valve = valves[i].name;
            o.channel = static_cast<int>(i);
            if (o.offset_v + 4.0 * o.volts_per_ma < d.ao_span.min_v ||
                o.offset_v + 20.0 * o.volts_per_ma > d.ao_span.max_v)
                m.fail("ao", "the AO span [" + fmt(d.ao_span.min_v) + ", " + fmt(d.ao_span.max_v) +
                                 "] V cannot hold the default valve drive (4–20 mA at " +
                                 fmt(o.volts_per_ma) + " V/mA): list daq.outputs explicitly");
            o.clamp_min_v = std::max(o.clamp_min_v, d.ao_span.min_v);
            o.clamp_max_v = std::min(o.clamp_max_v, d.ao_span.max_v);
            d.outputs.push_back(o);
        }
    }

    if (auto f = m.optional_map("failures")) {
        d.read_retries = static_cast<int>(f->integer("read_retries", d.read_retries, 0, 100));
        d.max_consecutive_failures = static_cast<int>(
            f->integer("max_consecutive", d.max_consecutive_failures, 1, 1'000'000));
        f->finish();
    }
    // Every registered driver's own keys, in registration order.
    const DaqReadContext context{sample_period_s, config_file};
    for (const auto& r : drivers)
        r.read(m, d, context);
    m.finish();
    return d;
}

}  // namespace leakd::common
