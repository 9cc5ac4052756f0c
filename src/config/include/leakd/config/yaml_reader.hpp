#pragma once
// Strict reading of a YAML mapping: every value typed, range-checked and located; every key
// the reader did not ask for is an error (a misspelt key must not silently fall back to a
// default). Errors are ConfigError with file, line, column and the key's full path.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "leakd/config/config_error.hpp"

namespace leakd::common {

/// Inclusive or exclusive bounds for a number.
struct Range {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;

    static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
    static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
    static Range negative() { return {-std::numeric_limits<double>::infinity(), 0.0, false, true}; }
    static Range open_unit() { return {0.0, 1.0, true, true}; }
    static Range unit() { return {0.0, 1.0}; }
    static Range closed(double lo, double hi) { return {lo, hi}; }
    static Range any() { return {}; }
    [[nodiscard]] bool contains(double v) const;
    [[nodiscard]] std::string describe() const;
};

/// The file a document came from, shared by every map read from it.
struct YamlSource {
    std::string file;
};

// yaml-cpp's Node assignment is not noexcept, so neither is this class's implicit move
// assignment; a YamlMap lives only while a file is read, never on the real-time path.
class YamlMap {  // NOLINT(bugprone-exception-escape)
  public:
    /// Loads a file. Throws ConfigError for an unreadable file or a YAML syntax error, and
    /// when the document is not a mapping.
    static YamlMap load_file(const std::string& path);
    /// Loads a file and applies overrides "dotted.key=value" (a YAML value: a number, a word,
    /// a flow list or mapping) before anything is read, as if the file said so. A bad override
    /// is a ConfigError naming it.
    static YamlMap load_file(const std::string& path, const std::vector<std::string>& overrides);
    /// Parses text (tests, fuzzing); `name` stands for the file name in messages.
    static YamlMap load_string(const std::string& text, const std::string& name);

    YamlMap(const YAML::Node& node, std::string path, std::shared_ptr<const YamlSource> source);

    [[nodiscard]] bool has(const std::string& key) const;

    double number(const std::string& key, Range range = Range::any());
    double number(const std::string& key, double fallback, Range range = Range::any());
    std::optional<double> optional_number(const std::string& key, Range range = Range::any());
    std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi);
    std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                         std::int64_t hi);
    bool boolean(const std::string& key);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key);
    std::string string(const std::string& key, const std::string& fallback);

    /// One of the given names; the message lists them.
    template <class E>
    E choice(const std::string& key, std::initializer_list<std::pair<const char*, E>> options) {
        return choice_impl(key, static_cast<const E*>(nullptr), options);
    }
    template <class E>
    E choice(const std::string& key, E fallback,
             std::initializer_list<std::pair<const char*, E>> options) {
        return choice_impl(key, &fallback, options);
    }

    YamlMap map(const std::string& key);
    std::optional<YamlMap> optional_map(const std::string& key);
    /// A sequence of mappings (absent = empty when `required` is false).
    std::vector<YamlMap> list(const std::string& key, bool required = true);
    std::vector<double> numbers(const std::string& key, Range range = Range::any());
    /// The keys present, in document order (for maps whose keys are names, like channels).
    [[nodiscard]] std::vector<std::string> keys() const;

    /// Reports every key that was present but never read.
    void finish();
    /// Marks a key as read without reading it (a section parsed by another reader).
    void ignore(const std::string& key);

    [[noreturn]] void fail(const std::string& key, const std::string& message) const;
    [[noreturn]] void fail_here(const std::string& message) const;

    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] SourceLocation location_of(const std::string& key) const;
    [[nodiscard]] SourceLocation location() const;
    [[nodiscard]] const std::string& file() const { return source_->file; }
    [[nodiscard]] const YAML::Node& node() const { return node_; }

  private:
    template <class E>
    E choice_impl(const std::string& key, const E* fallback,
                  std::initializer_list<std::pair<const char*, E>> options) {
        if (fallback && !has(key)) return *fallback;
        const std::string v = string(key);
        std::string names;
        for (const auto& [name, value] : options) {
            if (v == name) return value;
            names += names.empty() ? "" : ", ";
            names += name;
        }
        fail(key, "'" + v + "' is not one of: " + names);
    }

    [[nodiscard]] YAML::Node child(const std::string& key) const;
    [[nodiscard]] std::string full(const std::string& key) const;
    double parse_number(const std::string& key, const YAML::Node& n, Range range) const;

    YAML::Node node_;
    std::string path_;
    std::shared_ptr<const YamlSource> source_;
    std::set<std::string> used_;
};

}  // namespace leakd::common
