// The `daemon:` and `recording:` sections (docs/operations.md lists every key).

#include "leakd/config/daemon_config.hpp"

#include <cmath>

#include "leakd/config/config_sections.hpp"

namespace leakd::common {
namespace {

/// A file mode in octal with its leading zero ("0660"): YAML 1.1 and 1.2 disagree on what a
/// bare 660 or 0660 means, so the text is read as octal and a mode without the 0 is refused.
std::uint32_t load_mode(YamlMap& m, const std::string& key, std::uint32_t fallback) {
    if (!m.has(key)) return fallback;
    const std::string s = m.string(key);
    if (s.size() < 2 || s[0] != '0')
        m.fail(key,
               "write the mode in octal with its leading zero, e.g. \"0660\"; got '" + s + "'");
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] < '0' || s[i] > '7' || i > 4)
            m.fail(key, "'" + s + "' is not an octal file mode such as \"0660\"");
        v = v * 8 + static_cast<std::uint32_t>(s[i] - '0');
    }
    if (s.empty() || v > 07777) m.fail(key, "'" + s + "' is not an octal file mode");
    return v;
}

void load_rt(YamlMap m, RtConfig& rt) {
    rt.priority = static_cast<int>(m.integer("priority", rt.priority, 1, 99));
    rt.required = m.boolean("required", rt.required);
    if (m.has("cpus")) {
        rt.cpus.clear();
        for (double c : m.numbers("cpus", Range::closed(0, 4095))) {
            if (c != std::floor(c)) m.fail("cpus", "CPU numbers are integers");
            rt.cpus.push_back(static_cast<int>(c));
        }
    }
    rt.lock_memory = m.boolean("lock_memory", rt.lock_memory);
    rt.stack_prefault_bytes =
        m.integer("stack_prefault_bytes", rt.stack_prefault_bytes, 0, 64LL * 1024 * 1024);
    rt.max_consecutive_misses = static_cast<int>(
        m.integer("max_consecutive_misses", rt.max_consecutive_misses, 1, 1000000));
    rt.histogram_bins =
        static_cast<int>(m.integer("histogram_bins", rt.histogram_bins, 10, 1000000));
    m.finish();
}

}  // namespace

DaemonConfig load_daemon_section(std::optional<YamlMap> section) {
    DaemonConfig d;
    if (!section) return d;
    YamlMap& m = *section;
    if (auto s = m.optional_map("socket")) {
        d.socket.path = s->string("path", d.socket.path);
        if (d.socket.path.empty()) s->fail("path", "must not be empty");
        // sun_path holds 108 bytes with the terminating NUL.
        if (d.socket.path.size() > 107)
            s->fail("path", "is " + std::to_string(d.socket.path.size()) +
                                " bytes long; a Unix socket path holds at most 107");
        d.socket.mode = load_mode(*s, "mode", d.socket.mode);
        d.socket.group = s->string("group", d.socket.group);
        s->finish();
    }
    d.operator_group = m.string("operator_group", d.operator_group);
    if (auto v = m.optional_map("valve_tests")) {
        d.valve_tests.allowed = v->boolean("allowed", d.valve_tests.allowed);
        d.valve_tests.max_duration_s =
            v->number("max_duration_s", d.valve_tests.max_duration_s, Range::positive());
        d.valve_tests.default_duration_s =
            v->number("default_duration_s", d.valve_tests.default_duration_s, Range::positive());
        if (d.valve_tests.default_duration_s > d.valve_tests.max_duration_s)
            v->fail("default_duration_s", "must not exceed max_duration_s (" +
                                              std::to_string(d.valve_tests.max_duration_s) + " s)");
        v->finish();
    }
    if (auto rt = m.optional_map("rt")) load_rt(*rt, d.rt);
    if (auto c = m.optional_map("clients")) {
        d.clients.max_clients =
            static_cast<int>(c->integer("max_clients", d.clients.max_clients, 1, 100000));
        d.clients.max_line_bytes =
            c->integer("max_line_bytes", d.clients.max_line_bytes, 256, 64LL * 1024 * 1024);
        d.clients.queue_messages =
            static_cast<int>(c->integer("queue_messages", d.clients.queue_messages, 4, 10000000));
        d.clients.socket_buffer_bytes =
            static_cast<int>(c->integer("socket_buffer_bytes", d.clients.socket_buffer_bytes, 0,
                                        std::int64_t{64} * 1024 * 1024));
        c->finish();
    }
    d.estimate_decimation =
        static_cast<int>(m.integer("estimate_decimation", d.estimate_decimation, 1, 10000000));
    d.status_period_s = m.number("status_period_s", d.status_period_s, Range::positive());
    d.log_file = m.string("log_file", d.log_file);
    d.log_level = m.choice<std::string>("log_level", d.log_level,
                                        {{"trace", "trace"},
                                         {"debug", "debug"},
                                         {"info", "info"},
                                         {"warn", "warn"},
                                         {"error", "error"}});
    d.lock_dir = m.string("lock_dir", d.lock_dir);
    if (d.lock_dir.empty()) m.fail("lock_dir", "must not be empty");
    m.finish();
    return d;
}

RecordingConfig load_recording_section(std::optional<YamlMap> section) {
    RecordingConfig r;
    if (!section) return r;
    YamlMap& m = *section;
    r.enabled = m.boolean("enabled", r.enabled);
    r.dir = m.string("dir", r.dir);
    if (r.dir.empty()) m.fail("dir", "must not be empty");
    r.max_file_bytes = m.integer("max_file_bytes", r.max_file_bytes, 4096, INT64_MAX);
    r.max_file_age_s = m.number("max_file_age_s", r.max_file_age_s, Range::positive());
    r.flush_period_s = m.number("flush_period_s", r.flush_period_s, Range{0.01, 60.0});
    r.max_files = static_cast<int>(m.integer("max_files", r.max_files, 0, 1000000));
    m.finish();
    return r;
}

}  // namespace leakd::common
