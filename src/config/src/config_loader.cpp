#include <string>

#include "leakd/config/config.hpp"
#include "leakd/config/config_sections.hpp"

namespace leakd::common {
namespace {

/// Reports an error at a dotted key path ("detector.sample_period_s"), as deep as it exists.
[[noreturn]] void fail_at_path(const YamlMap& root, const std::string& path,
                               const std::string& message) {
    YamlMap m = root;
    std::string rest = path;
    for (std::size_t dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
        const std::string head = rest.substr(0, dot);
        if (!m.node()[head].IsMap()) break;
        m = m.map(head);
        rest = rest.substr(dot + 1);
    }
    throw ConfigError(m.location_of(rest), path, message);
}

Config load(YamlMap root) {
    Config c;
    c.path = root.file();
    load_pipe_section(root.map("pipe"), c.engine);
    load_detector_section(root.map("detector"), c.engine);
    const core::PositionMap map(c.engine.position_map);
    c.valves = load_valves_section(root.list("valves", false), map);
    for (const auto& v : c.valves) {
        if (v.position_m > c.engine.pipe.length_m) {
            root.fail("valves", "valve " + v.name + " at " + std::to_string(v.position_m) +
                                    " m lies beyond the pipe's length " +
                                    std::to_string(c.engine.pipe.length_m) + " m");
        }
    }
    c.daq = load_daq_section(root.optional_map("daq"), c.valves, c.engine.sample_period_s, c.path);
    c.daemon = load_daemon_section(root.optional_map("daemon"));
    c.recording = load_recording_section(root.optional_map("recording"));
    c.mqtt = load_mqtt_section(root.optional_map("mqtt"));
    c.modbus = load_modbus_section(root.optional_map("modbus"));
    c.plant = load_plant_section(root.optional_map("plant"), c);
    root.finish();

    // Cross-checks of the core (the sampling period against Z/(N·b) above all), located at the
    // detector section.
    try {
        (void)core::validate(c.engine);
    } catch (const core::ParameterError& e) {
        fail_at_path(root, e.key(), e.message());
    }
    return c;
}

}  // namespace

Config load_config(const std::string& path) {
    return load(YamlMap::load_file(path));
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
    return load(YamlMap::load_file(path, overrides));
}

Config parse_config(const std::string& text, const std::string& name) {
    return load(YamlMap::load_string(text, name));
}

}  // namespace leakd::common
