#include "leakd/config/yaml_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace leakd::common {
namespace {

SourceLocation at(const std::shared_ptr<const YamlSource>& src, const YAML::Mark& m) {
    SourceLocation loc{src->file, 0, 0};
    if (m.line >= 0) loc.line = m.line + 1;
    if (m.column >= 0) loc.column = m.column + 1;
    return loc;
}

std::string shown(const YAML::Node& n) {
    if (n.IsScalar()) {
        std::string s = n.Scalar();
        if (s.size() > 40) s = s.substr(0, 40) + "...";
        return "'" + s + "'";
    }
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

YamlMap from_root(const YAML::Node& root, const std::string& name) {
    auto src = std::make_shared<const YamlSource>(YamlSource{name});
    if (!root.IsMap()) {
        throw ConfigError(at(src, root.Mark()), "",
                          root.IsNull()
                              ? "the document is empty; a mapping of sections is expected"
                              : "the document must be a mapping of sections, not " + shown(root));
    }
    return YamlMap(root, "", src);
}

}  // namespace

bool Range::contains(double v) const {
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
}

std::string Range::describe() const {
    const bool has_lo = std::isfinite(lo);
    const bool has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
        return std::string("in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
               (hi_open ? ")" : "]");
    if (has_lo) return std::string(lo_open ? "greater than " : "at least ") + fmt(lo);
    if (has_hi) return std::string(hi_open ? "less than " : "at most ") + fmt(hi);
    return "a finite number";
}

YamlMap YamlMap::load_file(const std::string& path) {
    return load_file(path, {});
}

YamlMap YamlMap::load_file(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path);
    if (!in) throw ConfigError({path, 0, 0}, "", "cannot open the file");
    std::stringstream text;
    text << in.rdbuf();
    if (in.bad()) throw ConfigError({path, 0, 0}, "", "cannot read the file");
    YAML::Node root;
    try {
        root = YAML::Load(text.str());
    } catch (const YAML::Exception& e) {
        auto src = std::make_shared<const YamlSource>(YamlSource{path});
        throw ConfigError(at(src, e.mark), "", "YAML syntax error: " + e.msg);
    }
    // Overrides go into a mapping: an empty file becomes one, but a file that is a list or a
    // scalar is refused as it would be without them (not replaced by the overrides).
    if (!overrides.empty() && !root.IsMap()) {
        if (root.IsDefined() && !root.IsNull()) (void)from_root(root, path);
        root = YAML::Node(YAML::NodeType::Map);
    }
    for (const std::string& o : overrides) {
        const auto eq = o.find('=');
        const std::string key = o.substr(0, eq);
        std::string origin = path;
        origin += " (--set ";
        origin += o;
        origin += ")";
        const SourceLocation where{origin, 0, 0};
        if (eq == std::string::npos || key.empty() || key.front() == '.' || key.back() == '.')
            throw ConfigError(where, key, "an override is written dotted.key=value");
        YAML::Node value;
        try {
            value = YAML::Load(o.substr(eq + 1));
        } catch (const YAML::Exception& e) {
            throw ConfigError(where, key, "YAML syntax error in the value: " + e.msg);
        }
        YAML::Node node = root;
        std::size_t from = 0;
        for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', from)) {
            const std::string part = key.substr(from, dot - from);
            YAML::Node child = node[part];
            if (!child.IsDefined() || child.IsNull()) {
                node[part] = YAML::Node(YAML::NodeType::Map);
            } else if (!child.IsMap()) {
                throw ConfigError(where, key.substr(0, dot), "is not a section, so it has no keys");
            }
            // Node assignment would overwrite the referenced value: rebind instead.
            YAML::Node next = node[part];
            node.reset(next);
            from = dot + 1;
        }
        node[key.substr(from)] = value;
    }
    return from_root(root, path);
}

YamlMap YamlMap::load_string(const std::string& text, const std::string& name) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        auto src = std::make_shared<const YamlSource>(YamlSource{name});
        throw ConfigError(at(src, e.mark), "", "YAML syntax error: " + e.msg);
    }
    return from_root(root, name);
}

YamlMap::YamlMap(const YAML::Node& node, std::string path, std::shared_ptr<const YamlSource> source)
    : node_(node), path_(std::move(path)), source_(std::move(source)) {
    // yaml-cpp keeps duplicate keys; a second value would be silently ignored, so refuse it.
    std::set<std::string> seen;
    for (const auto& kv : node_) {
        if (!kv.first.IsScalar()) {
            throw ConfigError(at(source_, kv.first.Mark()), path_, "keys must be plain names");
        }
        if (!seen.insert(kv.first.Scalar()).second) {
            throw ConfigError(at(source_, kv.first.Mark()), full(kv.first.Scalar()),
                              "the key appears twice");
        }
    }
}

std::string YamlMap::full(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

YAML::Node YamlMap::child(const std::string& key) const {
    for (const auto& kv : node_) {
        if (kv.first.Scalar() == key) return kv.second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
}

bool YamlMap::has(const std::string& key) const {
    const YAML::Node n = child(key);
    return n.IsDefined() && !n.IsNull();
}

SourceLocation YamlMap::location_of(const std::string& key) const {
    for (const auto& kv : node_) {
        if (kv.first.Scalar() == key) return at(source_, kv.second.Mark());
    }
    return location();
}

SourceLocation YamlMap::location() const {
    return at(source_, node_.Mark());
}

void YamlMap::fail(const std::string& key, const std::string& message) const {
    throw ConfigError(location_of(key), full(key), message);
}

void YamlMap::fail_here(const std::string& message) const {
    throw ConfigError(location(), path_, message);
}

double YamlMap::parse_number(const std::string& key, const YAML::Node& n, Range range) const {
    if (!n.IsScalar()) fail(key, "expected a number, got " + shown(n));
    const std::string& s = n.Scalar();
    const char* begin = s.c_str();
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (s.empty() || end != begin + s.size() || !std::isfinite(v))
        fail(key, "expected a finite number, got " + shown(n));
    if (!range.contains(v)) fail(key, fmt(v) + " is out of range: it must be " + range.describe());
    return v;
}

double YamlMap::number(const std::string& key, Range range) {
    used_.insert(key);
    const YAML::Node n = child(key);
    if (!n.IsDefined()) fail_here("the key '" + key + "' is missing (" + full(key) + ")");
    if (n.IsNull()) fail(key, "has no value; a number is expected");
    return parse_number(key, n, range);
}

double YamlMap::number(const std::string& key, double fallback, Range range) {
    used_.insert(key);
    if (!child(key).IsDefined()) return fallback;
    return number(key, range);
}

std::optional<double> YamlMap::optional_number(const std::string& key, Range range) {
    used_.insert(key);
    if (!has(key)) return std::nullopt;
    return number(key, range);
}

std::int64_t YamlMap::integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
    used_.insert(key);
    const YAML::Node n = child(key);
    if (!n.IsDefined()) fail_here("the key '" + key + "' is missing (" + full(key) + ")");
    if (!n.IsScalar()) fail(key, "expected an integer, got " + shown(n));
    const std::string& s = n.Scalar();
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
        fail(key, "expected an integer, got " + shown(n));
    if (v < lo || v > hi)
        fail(key, std::to_string(v) + " is out of range: it must be in [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "]");
    return v;
}

std::int64_t YamlMap::integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                              std::int64_t hi) {
    used_.insert(key);
    if (!child(key).IsDefined()) return fallback;
    return integer(key, lo, hi);
}

bool YamlMap::boolean(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = child(key);
    if (!n.IsDefined()) fail_here("the key '" + key + "' is missing (" + full(key) + ")");
    if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false"))
        return n.Scalar() == "true";
    fail(key, "expected true or false, got " + shown(n));
}

bool YamlMap::boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    if (!child(key).IsDefined()) return fallback;
    return boolean(key);
}

std::string YamlMap::string(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = child(key);
    if (!n.IsDefined()) fail_here("the key '" + key + "' is missing (" + full(key) + ")");
    if (!n.IsScalar()) fail(key, "expected a text value, got " + shown(n));
    return n.Scalar();
}

std::string YamlMap::string(const std::string& key, const std::string& fallback) {
    used_.insert(key);
    if (!child(key).IsDefined()) return fallback;
    return string(key);
}

YamlMap YamlMap::map(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = child(key);
    if (!n.IsDefined()) fail_here("the section '" + key + "' is missing (" + full(key) + ")");
    if (!n.IsMap()) fail(key, "expected a mapping, got " + shown(n));
    return YamlMap(n, full(key), source_);
}

std::optional<YamlMap> YamlMap::optional_map(const std::string& key) {
    used_.insert(key);
    if (!has(key)) return std::nullopt;
    return map(key);
}

std::vector<YamlMap> YamlMap::list(const std::string& key, bool required) {
    used_.insert(key);
    const YAML::Node n = child(key);
    std::vector<YamlMap> out;
    if (!n.IsDefined() || n.IsNull()) {
        if (required) fail_here("the list '" + key + "' is missing (" + full(key) + ")");
        return out;
    }
    if (!n.IsSequence()) fail(key, "expected a list, got " + shown(n));
    std::size_t i = 0;
    for (const auto& item : n) {
        const std::string p = full(key) + "[" + std::to_string(i++) + "]";
        if (!item.IsMap())
            throw ConfigError(at(source_, item.Mark()), p,
                              "expected a mapping, got " + shown(item));
        out.emplace_back(item, p, source_);
    }
    return out;
}

std::vector<double> YamlMap::numbers(const std::string& key, Range range) {
    used_.insert(key);
    const YAML::Node n = child(key);
    if (!n.IsDefined()) fail_here("the list '" + key + "' is missing (" + full(key) + ")");
    if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + shown(n));
    std::vector<double> out;
    std::size_t i = 0;
    for (const auto& item : n) {
        const std::string p = key + "[" + std::to_string(i++) + "]";
        if (!item.IsScalar())
            throw ConfigError(at(source_, item.Mark()), full(p),
                              "expected a number, got " + shown(item));
        out.push_back(parse_number(key, item, range));
    }
    return out;
}

std::vector<std::string> YamlMap::keys() const {
    std::vector<std::string> out;
    for (const auto& kv : node_)
        out.push_back(kv.first.Scalar());
    return out;
}

void YamlMap::ignore(const std::string& key) {
    used_.insert(key);
}

void YamlMap::finish() {
    for (const auto& kv : node_) {
        const std::string& k = kv.first.Scalar();
        if (!used_.contains(k)) {
            std::string known;
            for (const auto& u : used_)
                known += (known.empty() ? "" : ", ") + u;
            throw ConfigError(
                at(source_, kv.first.Mark()), full(k),
                "unknown key" + (known.empty() ? std::string() : " (known here: " + known + ")"));
        }
    }
}

}  // namespace leakd::common
