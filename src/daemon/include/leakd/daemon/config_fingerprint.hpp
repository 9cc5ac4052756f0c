#pragma once
// What a reload cannot change in a running leakd: the sections that shape the engine, the
// board and the real-time thread. Their YAML text is kept at start and compared on SIGHUP, so
// that the log says which edits wait for a restart.

#include <map>
#include <string>
#include <vector>

namespace leakd::daemon {

/// Section path → its YAML text, for the sections that apply only at start. Empty when the
/// file cannot be read (the loader has said why already).
std::map<std::string, std::string> restart_sections(const std::string& config_path);

/// The sections whose text differs between two fingerprints.
std::vector<std::string> changed_sections(const std::map<std::string, std::string>& running,
                                          const std::map<std::string, std::string>& fresh);

}  // namespace leakd::daemon
