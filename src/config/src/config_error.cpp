#include "leakd/config/config_error.hpp"

#include <sstream>
#include <utility>

namespace leakd::common {
namespace {

std::string format(const SourceLocation& w, const std::string& key, const std::string& message) {
    // A stream, not string concatenation: g++ 12 reports a false -Wrestrict on the latter.
    std::ostringstream s;
    s << (w.file.empty() ? "<input>" : w.file);
    if (w.line > 0) {
        s << ':' << w.line;
        if (w.column > 0) s << ':' << w.column;
    }
    s << ": ";
    if (!key.empty()) s << key << ": ";
    s << message;
    return s.str();
}

}  // namespace

ConfigError::ConfigError(SourceLocation where, std::string key, const std::string& message)
    : std::runtime_error(format(where, key, message)),
      where_(std::move(where)),
      key_(std::move(key)),
      message_(message) {}

}  // namespace leakd::common
