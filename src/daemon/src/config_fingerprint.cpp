#include "leakd/daemon/config_fingerprint.hpp"

#include <yaml-cpp/yaml.h>

namespace leakd::daemon {

std::map<std::string, std::string> restart_sections(const std::string& config_path) {
    std::map<std::string, std::string> out;
    YAML::Node root;
    try {
        root = YAML::LoadFile(config_path);
    } catch (const YAML::Exception&) {
        return out;
    }
    if (!root.IsMap()) return out;
    for (const char* s : {"pipe", "detector", "valves", "daq", "plant", "mqtt"})
        out[s] = root[s] ? YAML::Dump(root[s]) : std::string();
    const YAML::Node d = root["daemon"];
    for (const char* s : {"socket", "rt"})
        out[std::string("daemon.") + s] = d && d.IsMap() && d[s] ? YAML::Dump(d[s]) : std::string();
    return out;
}

std::vector<std::string> changed_sections(const std::map<std::string, std::string>& running,
                                          const std::map<std::string, std::string>& fresh) {
    std::vector<std::string> out;
    for (const auto& [name, text] : fresh) {
        const auto it = running.find(name);
        if (it == running.end() || it->second != text) out.push_back(name);
    }
    return out;
}

}  // namespace leakd::daemon
