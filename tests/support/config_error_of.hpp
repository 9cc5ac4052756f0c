#pragma once
// The configuration error a text gives (tests of the strict YAML loader), and the line of a
// needle in that text: shared by the loader's, the DAQ section's, the temperature inputs' and
// the daemon section's tests.

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"

namespace leakd::test {

/// The ConfigError that parsing `text` as "test.yaml" throws (a test failure if none).
inline common::ConfigError error_of(const std::string& text) {
    try {
        (void)common::parse_config(text, "test.yaml");
    } catch (const common::ConfigError& e) {
        return e;
    }
    ADD_FAILURE() << "expected a ConfigError";
    return common::ConfigError({}, "", "none");
}

/// 1-based line of the first `needle` in `text`, −1 when absent.
inline int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    if (pos == std::string::npos) return -1;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

}  // namespace leakd::test
