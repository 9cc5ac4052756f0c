// The `modbus:` section (docs/scada.md "Configuration" lists every key).

#include "leakd/config/modbus_config.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include "leakd/config/config_sections.hpp"

namespace leakd::common {
namespace {

bool is_address(const std::string& text, bool& v6) {
    in6_addr a6{};
    in_addr a4{};
    v6 = ::inet_pton(AF_INET6, text.c_str(), &a6) == 1;
    return v6 || ::inet_pton(AF_INET, text.c_str(), &a4) == 1;
}

/// "ADDRESS" or "ADDRESS/BITS"; empty when it is one, else what is wrong with it.
std::string prefix_error(const std::string& entry) {
    const auto slash = entry.find('/');
    const std::string address = entry.substr(0, slash);
    bool v6 = false;
    if (!is_address(address, v6)) return "'" + address + "' is not a numeric IPv4 or IPv6 address";
    if (slash == std::string::npos) return {};
    const std::string bits = entry.substr(slash + 1);
    const int max = v6 ? 128 : 32;
    if (bits.empty() || bits.size() > 3 ||
        bits.find_first_not_of("0123456789") != std::string::npos || std::stoi(bits) > max)
        return "prefix length '" + bits + "' is not 0.." + std::to_string(max);
    return {};
}

std::vector<std::string> load_allow_from(YamlMap& m, const std::string& key) {
    std::vector<std::string> out;
    if (!m.has(key)) return out;
    const YAML::Node list = m.node()[key];
    m.ignore(key);
    if (!list.IsSequence())
        m.fail(key, "must be a list of addresses or prefixes, e.g. [127.0.0.1, 10.1.0.0/16]");
    for (std::size_t i = 0; i < list.size(); ++i) {
        if (!list[i].IsScalar())
            m.fail(key, "entry " + std::to_string(i + 1) + " is not an address");
        const std::string entry = list[i].as<std::string>();
        if (const std::string e = prefix_error(entry); !e.empty())
            m.fail(key, "entry " + std::to_string(i + 1) + ": " + e);
        out.push_back(entry);
    }
    return out;
}

}  // namespace

ModbusConfig load_modbus_section(std::optional<YamlMap> section) {
    ModbusConfig c;
    if (!section) return c;
    YamlMap& m = *section;
    c.enabled = m.boolean("enabled", c.enabled);
    c.listen = m.string("listen", c.listen);
    bool v6 = false;
    if (!is_address(c.listen, v6))
        m.fail("listen", "'" + c.listen + "' is not a numeric IPv4 or IPv6 address");
    c.port = static_cast<int>(m.integer("port", c.port, 0, 65535));
    c.unit_id = static_cast<int>(m.integer("unit_id", c.unit_id, 1, 255));
    c.max_clients = static_cast<int>(m.integer("max_clients", c.max_clients, 1, 1000));
    c.idle_timeout_s = m.number("idle_timeout_s", c.idle_timeout_s, Range{0.1, 86400.0});
    c.float_word_order = m.choice<FloatWordOrder>(
        "float_word_order", c.float_word_order,
        {{"big", FloatWordOrder::high_first}, {"little", FloatWordOrder::low_first}});
    c.stale_after_periods =
        m.number("stale_after_periods", c.stale_after_periods, Range{1.0, 1.0e6});
    c.allow_commands = m.boolean("allow_commands", c.allow_commands);
    c.allow_from = load_allow_from(m, "allow_from");
    c.allow_valve_tests = m.boolean("allow_valve_tests", c.allow_valve_tests);
    m.finish();
    return c;
}

}  // namespace leakd::common
