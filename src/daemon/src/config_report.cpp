// What `leakd --check-config` prints: the values derived from the configuration (N, b, Δt,
// Ca, docs/algorithm.md (1)–(7), (30)) and the channel map, so that a site can check them before
// starting.

#include <cstdio>
#include <string>

#include "leakd/core/engine_config.hpp"
#include "leakd/daemon/daemon.hpp"
#include "leakd/hal/driver_registry.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace leakd::daemon {
namespace {

template <class... A>
std::string line(const char* format, A... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, format, args...);
    return std::string(buf) + "\n";
}

std::string g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

std::string describe_config(const common::Config& c) {
    const core::DerivedPipe p = core::validate(c.engine);
    std::string out = c.path + ": valid\n\npipe and model (docs/algorithm.md (1)-(7), (30))\n";
    out += line("  Z   = %g m (equivalent length), D = %g m, A = %.6g m2", p.length_m, p.diameter_m,
                p.area_m2);
    out += line("  b   = %.6g m/s (%s)", p.wave_speed_ms,
                p.wave_speed_computed ? "eq. 3, from the pipe and the fluid" : "configured");
    out += line("  N   = %d reaches%s, dz = %.6g m", p.reaches,
                c.engine.reaches == core::auto_reaches ? " (auto)" : "", p.reach_length_m);
    out += line(
        "  dt  = Z/(N b) = %.6g s (eq. 30); sample period %.6g s, %d model step%s per "
        "sample, Courant b T/(M dz) = %.5f",
        p.model_dt_s, p.sample_period_s, p.substeps, p.substeps == 1 ? "" : "s", p.courant);
    out += line("  b as given %.6g m/s, as used %.6g m/s (Z M/(N T): %+.3f %%)", p.wave_speed_ms,
                p.effective_wave_speed_ms,
                100.0 * (p.effective_wave_speed_ms / p.wave_speed_ms - 1.0));
    out += line("  Ca  = g A / b = %.6g m2/s", p.ca);
    out += line("  detector: threshold a = %g (m3/s)2, lambda %g, %d shifts; warm-up %g s",
                c.engine.threshold, c.engine.correlation_lambda, c.engine.correlation_shifts,
                c.engine.startup_s);

    const auto& d = c.daq;
    out += line("\nchannel map (driver %s%s)", d.driver.c_str(), hal::describe_driver(c).c_str());
    out += line("  %-6s %-4s %-12s %-14s %-14s", "input", "AI", "I->V", "at 4 mA", "at 20 mA");
    for (std::size_t i = 0; i < core::channel_count; ++i) {
        const auto ch = static_cast<core::Channel>(i);
        const auto& in = d.input(ch);
        const char* unit = (ch == core::Channel::q_in || ch == core::Channel::q_out) ? "m3/s" : "m";
        out += line("  %-6s %-4d %-12s %-14s %-14s", std::string(core::channel_name(ch)).c_str(),
                    in.channel, (g(in.volts_per_ma) + " V/mA").c_str(),
                    (g(in.at_4ma) + " " + unit).c_str(), (g(in.at_20ma) + " " + unit).c_str());
    }
    // The optional water temperatures (the viscosity follows them: docs/algorithm.md).
    for (std::size_t i = 0; i < d.temperature_inputs.size(); ++i) {
        const auto& t = d.temperature_inputs[i];
        if (!t) continue;
        out += line("  %-6s %-4d %-12s %-14s %-14s", common::temperature_input_names[i], t->channel,
                    (g(t->volts_per_ma) + " V/mA").c_str(), (g(t->at_4ma) + " degC").c_str(),
                    (g(t->at_20ma) + " degC").c_str());
    }
    if (!d.measures_temperature())
        out += line("  no temperature inputs: the viscosity is pipe.fluid's, %g m2/s",
                    c.engine.pipe.kinematic_viscosity_m2s);
    out += line("  NAMUR NE 43: failed below %g mA or above %g mA, measurement %g..%g mA",
                d.namur.open_loop_below_ma, d.namur.short_above_ma, d.namur.measure_min_ma,
                d.namur.measure_max_ma);
    const hal::ValveOutputs outputs(d);
    out += line("  %-6s %-4s %-12s %-14s", "valve", "AO", "V per mA", "safe opening");
    for (std::size_t i = 0; i < outputs.count(); ++i) {
        const auto& o = outputs.output(i);
        out += line("  %-6s %-4d %-12s %g %%", o.valve.c_str(), o.channel,
                    (g(o.volts_per_ma) + " V/mA").c_str(), o.safe_open_percent);
    }

    const auto& dm = c.daemon;
    out += line("\ndaemon: socket %s (mode %04o%s%s), operators: root and group '%s'",
                dm.socket.path.c_str(), dm.socket.mode, dm.socket.group.empty() ? "" : ", group ",
                dm.socket.group.c_str(), dm.operator_group.c_str());
    if (dm.valve_tests.allowed)
        out += line("  valve tests allowed: %g s by default, at most %g s",
                    dm.valve_tests.default_duration_s, dm.valve_tests.max_duration_s);
    else
        out += "  valve tests not allowed\n";
    std::string cpus;
    for (int cpu : dm.rt.cpus) {
        if (!cpus.empty()) cpus += ',';
        cpus += std::to_string(cpu);
    }
    out += line(
        "  real time: SCHED_FIFO %d%s, CPUs %s, memory %s; safe outputs after %d missed "
        "deadlines or %d failed DAQ cycles",
        dm.rt.priority, dm.rt.required ? " (required)" : "", cpus.empty() ? "any" : cpus.c_str(),
        dm.rt.lock_memory ? "locked" : "not locked", dm.rt.max_consecutive_misses,
        d.max_consecutive_failures);
    out += line("  clients: at most %d, lines up to %lld bytes, %d queued messages each",
                dm.clients.max_clients, static_cast<long long>(dm.clients.max_line_bytes),
                dm.clients.queue_messages);
    const auto& r = c.recording;
    if (r.enabled)
        out += line(
            "recording: %s, a new file past %lld bytes or %g s, flushed every %g s%s",
            r.dir.c_str(), static_cast<long long>(r.max_file_bytes), r.max_file_age_s,
            r.flush_period_s,
            r.max_files > 0 ? (", " + std::to_string(r.max_files) + " files kept").c_str() : "");
    else
        out += "recording: off\n";
    return out;
}

}  // namespace leakd::daemon
