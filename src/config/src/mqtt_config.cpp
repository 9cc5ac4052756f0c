// The `mqtt:` section (docs/configuration.md "mqtt", docs/fleet.md).

#include "leakd/config/mqtt_config.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <system_error>
#include <unistd.h>

#include "leakd/config/config_sections.hpp"

namespace leakd::common {
namespace {

/// One topic level: MQTT gives '/' as the separator and '+', '#' as wildcards, so a name
/// holding one would publish elsewhere than the fleet looks (docs/fleet.md "Topics").
std::string topic_level(YamlMap& m, const std::string& key, bool required) {
    if (!m.has(key)) {
        if (required) m.fail(key, "is required when mqtt.enabled is true (a topic level)");
        return {};
    }
    std::string v = m.string(key);
    if (v.empty()) m.fail(key, "must not be empty");
    if (v.size() > 128) m.fail(key, "'" + v + "' is longer than 128 bytes");
    for (const char c : v) {
        if (c == '/' || c == '+' || c == '#')
            m.fail(key, "'" + v + "' contains '" + std::string(1, c) +
                            "': it is one MQTT topic level, and '/', '+' and '#' are not "
                            "allowed in it");
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            m.fail(key, "'" + v + "' contains a control character");
    }
    if (v[0] == '$') m.fail(key, "'" + v + "' begins with '$' (reserved by brokers)");
    return v;
}

/// The password from `password_file`: its first line, without the line's end. Read when the
/// configuration is read, so that an unreadable file stops leakd at start, naming the file.
std::string read_password_file(YamlMap& m, const std::string& path) {
    if (path.empty()) m.fail("password_file", "must not be empty");
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        m.fail("password_file", "cannot read '" + path +
                                    "': " + std::system_category().message(errno) +
                                    " (leakd runs as the user leakd: root:leakd, mode 0640)");
    std::string text;
    char buf[4096];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            m.fail("password_file",
                   "cannot read '" + path + "': " + std::system_category().message(e));
        }
        if (n == 0) break;
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > 65536) {
            ::close(fd);
            m.fail("password_file", "'" + path + "' is longer than 64 KiB: not a password file");
        }
    }
    ::close(fd);
    std::string password = text.substr(0, text.find('\n'));
    if (!password.empty() && password.back() == '\r') password.pop_back();
    if (password.empty())
        m.fail("password_file", "'" + path + "' holds no password on its first line");
    return password;
}

}  // namespace

MqttConfig load_mqtt_section(std::optional<YamlMap> section) {
    MqttConfig c;
    if (!section) return c;
    YamlMap& m = *section;
    c.enabled = m.boolean("enabled", c.enabled);
    c.host = m.string("host", c.host);
    if (c.host.empty()) m.fail("host", "must not be empty");
    c.port = static_cast<int>(m.integer("port", c.port, 1, 65535));
    if (m.has("topic_prefix")) c.topic_prefix = topic_level(m, "topic_prefix", false);
    c.site = topic_level(m, "site", c.enabled);
    c.pipeline = topic_level(m, "pipeline", c.enabled);
    c.client_id = m.string("client_id", c.client_id);
    if (c.client_id.size() > 256) m.fail("client_id", "is longer than 256 bytes");
    c.username = m.string("username", c.username);
    c.password = m.string("password", c.password);
    if (m.has("password_file")) {
        if (m.has("password")) m.fail("password_file", "and mqtt.password exclude each other");
        c.password_file = m.string("password_file");
        c.password = read_password_file(m, c.password_file);
    }
    if (!c.password.empty() && c.username.empty())
        m.fail(m.has("password_file") ? "password_file" : "password",
               "is given without a username");
    if (auto t = m.optional_map("tls")) {
        c.tls.ca_file = t->string("ca_file", c.tls.ca_file);
        c.tls.cert_file = t->string("cert_file", c.tls.cert_file);
        c.tls.key_file = t->string("key_file", c.tls.key_file);
        if (c.tls.cert_file.empty() != c.tls.key_file.empty())
            t->fail(c.tls.cert_file.empty() ? "key_file" : "cert_file",
                    "cert_file and key_file go together");
        if (!c.tls.cert_file.empty() && c.tls.ca_file.empty())
            t->fail("cert_file", "a client certificate needs ca_file (TLS)");
        t->finish();
    }
    c.keepalive_s = static_cast<int>(m.integer("keepalive_s", c.keepalive_s, 5, 65535));
    c.connect_timeout_s = m.number("connect_timeout_s", c.connect_timeout_s, Range{0.1, 600.0});
    c.reconnect_min_s = m.number("reconnect_min_s", c.reconnect_min_s, Range{0.01, 3600.0});
    c.reconnect_max_s = m.number("reconnect_max_s", c.reconnect_max_s, Range{0.01, 3600.0});
    if (c.reconnect_max_s < c.reconnect_min_s)
        m.fail("reconnect_max_s", "must not be below reconnect_min_s");
    c.estimate_period_s = m.number("estimate_period_s", c.estimate_period_s, Range::non_negative());
    c.status_period_s = m.number("status_period_s", c.status_period_s, Range{0.1, 86400.0});
    c.estimate_queue = static_cast<int>(m.integer("estimate_queue", c.estimate_queue, 1, 1000000));
    c.max_inflight = static_cast<int>(m.integer("max_inflight", c.max_inflight, 1, 65535));
    c.spool_dir = m.string("spool_dir", c.spool_dir);
    if (c.spool_dir.empty()) m.fail("spool_dir", "must not be empty");
    c.spool_max_bytes =
        m.integer("spool_max_bytes", c.spool_max_bytes, 4096, std::int64_t{1} << 40);
    c.spool_fsync = m.boolean("spool_fsync", c.spool_fsync);
    m.finish();
    if (c.client_id.empty() && c.enabled) c.client_id = "leakd-" + c.site + "-" + c.pipeline;
    return c;
}

}  // namespace leakd::common
