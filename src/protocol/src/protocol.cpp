// Encoding and strict decoding of the socket protocol (docs/protocol.md).

#include "leakd/protocol/protocol.hpp"

#include <array>
#include <cmath>
#include <set>

namespace leakd::protocol {
namespace {

constexpr std::array<std::string_view, topic_count> topic_names{
    "estimate", "alarm", "isolation", "fault", "state", "valve", "log"};

/// Thrown inside the parser only; becomes a RequestError.
struct BadRequest {
    std::string message;
};

/// Thrown by the parser's callback when a line nests deeper than max_request_depth.
struct TooDeep {};

void only_keys(const json& obj, std::initializer_list<const char*> allowed) {
    for (const auto& [key, value] : obj.items()) {
        bool ok = key == "cmd" || key == "id";
        for (const char* a : allowed)
            ok = ok || key == a;
        if (!ok) {
            std::string names;
            for (const char* a : allowed) {
                if (!names.empty()) names += ", ";
                names += a;
            }
            throw BadRequest{
                "unknown key '" + key + "' for command '" + obj["cmd"].get<std::string>() + "'" +
                (names.empty() ? std::string(" (it takes none)") : " (it takes: " + names + ")")};
        }
    }
}

TopicMask read_topics(const json& obj, const char* key, TopicMask fallback) {
    if (!obj.contains(key)) return fallback;
    const json& t = obj[key];
    if (!t.is_array()) throw BadRequest{std::string("'") + key + "' must be a list of topic names"};
    TopicMask mask = 0;
    for (const auto& item : t) {
        if (!item.is_string()) throw BadRequest{std::string("'") + key + "' holds a non-string"};
        const auto name = item.get<std::string>();
        if (name == "all") {
            mask |= all_topics;
            continue;
        }
        const auto topic = topic_from_name(name);
        if (!topic) {
            std::string names;
            for (auto n : topic_names) {
                if (!names.empty()) names += ", ";
                names += n;
            }
            std::string message = "unknown topic '";
            message += name;
            message += "' (topics: ";
            message += names;
            message += ", all)";
            throw BadRequest{message};
        }
        mask |= bit(*topic);
    }
    return mask;
}

double read_number(const json& obj, const char* key) {
    const json& v = obj[key];
    if (!v.is_number()) throw BadRequest{std::string("'") + key + "' must be a number"};
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw BadRequest{std::string("'") + key + "' must be finite"};
    return d;
}

Command parse_command(const json& obj, const std::string& cmd) {
    if (cmd == "status") {
        only_keys(obj, {"histogram"});
        StatusCommand c;
        if (obj.contains("histogram")) {
            if (!obj["histogram"].is_boolean())
                throw BadRequest{"'histogram' must be true or false"};
            c.histogram = obj["histogram"].get<bool>();
        }
        return c;
    }
    if (cmd == "subscribe") {
        only_keys(obj, {"topics", "decimation"});
        SubscribeCommand c;
        c.topics = read_topics(obj, "topics", all_topics & ~bit(Topic::log));
        if (obj.contains("decimation")) {
            const json& d = obj["decimation"];
            if (!d.is_number_integer() || d.get<std::int64_t>() < 1 ||
                d.get<std::int64_t>() > 100'000'000)
                throw BadRequest{"'decimation' must be an integer from 1 to 100000000"};
            c.decimation = static_cast<int>(d.get<std::int64_t>());
        }
        return c;
    }
    if (cmd == "unsubscribe") {
        only_keys(obj, {"topics"});
        return UnsubscribeCommand{read_topics(obj, "topics", all_topics)};
    }
    if (cmd == "valve") {
        only_keys(obj, {"valve", "open_percent", "duration_s"});
        ValveCommand c;
        if (!obj.contains("valve") || !obj["valve"].is_string())
            throw BadRequest{"'valve' (a valve name, or \"all\") is required"};
        c.valve = obj["valve"].get<std::string>();
        if (!obj.contains("open_percent"))
            throw BadRequest{"'open_percent' (0 to 100) is required"};
        c.open_percent = read_number(obj, "open_percent");
        if (c.open_percent < 0.0 || c.open_percent > 100.0)
            throw BadRequest{"'open_percent' must be in [0, 100], got " +
                             obj["open_percent"].dump()};
        if (obj.contains("duration_s")) {
            const double d = read_number(obj, "duration_s");
            if (!(d > 0.0)) throw BadRequest{"'duration_s' must be positive"};
            c.duration_s = d;
        }
        return c;
    }
    if (cmd == "ack") {
        only_keys(obj, {});
        return AckCommand{};
    }
    if (cmd == "rearm") {
        only_keys(obj, {});
        return RearmCommand{};
    }
    throw BadRequest{"unknown command '" + cmd +
                     "' (commands: status, subscribe, unsubscribe, valve, ack, rearm)"};
}

}  // namespace

std::string_view topic_name(Topic t) {
    return topic_names[static_cast<std::size_t>(t)];
}

std::optional<Topic> topic_from_name(std::string_view name) {
    for (std::size_t i = 0; i < topic_count; ++i)
        if (topic_names[i] == name) return static_cast<Topic>(i);
    return std::nullopt;
}

std::string_view command_name(const Command& c) {
    struct Name {
        std::string_view operator()(const StatusCommand&) const { return "status"; }
        std::string_view operator()(const SubscribeCommand&) const { return "subscribe"; }
        std::string_view operator()(const UnsubscribeCommand&) const { return "unsubscribe"; }
        std::string_view operator()(const ValveCommand&) const { return "valve"; }
        std::string_view operator()(const AckCommand&) const { return "ack"; }
        std::string_view operator()(const RearmCommand&) const { return "rearm"; }
    };
    return std::visit(Name{}, c);
}

std::variant<Request, RequestError> parse_request(std::string_view line) {
    json obj;
    try {
        // `depth` counts the arrays and objects around the one starting.
        obj = json::parse(line, [](int depth, json::parse_event_t event, json&) {
            if ((event == json::parse_event_t::object_start ||
                 event == json::parse_event_t::array_start) &&
                depth >= max_request_depth)
                throw TooDeep{};
            return true;
        });
    } catch (const TooDeep&) {
        return RequestError{nullptr,
                            "nested deeper than " + std::to_string(max_request_depth) + " levels"};
    } catch (const json::parse_error& e) {
        return RequestError{nullptr, "not JSON: syntax error at byte " + std::to_string(e.byte)};
    } catch (const json::out_of_range&) {
        // The parser reports a number beyond a double's range (1e400) so, not as a parse_error.
        return RequestError{nullptr, "not JSON: a number beyond the range of a double"};
    }
    if (!obj.is_object()) return RequestError{nullptr, "a request must be a JSON object"};
    json id = obj.contains("id") ? obj["id"] : json(nullptr);
    if (!obj.contains("cmd") || !obj["cmd"].is_string())
        return RequestError{id, "'cmd' (a command name) is required"};
    try {
        return Request{id, parse_command(obj, obj["cmd"].get<std::string>())};
    } catch (const BadRequest& e) {
        return RequestError{id, e.message};
    }
}

std::string encode_request(const json& id, const Command& command) {
    json m = {{"cmd", std::string(command_name(command))}, {"id", id}};
    auto topic_list = [](TopicMask mask) {
        json list = json::array();
        for (std::size_t i = 0; i < topic_count; ++i)
            if (mask & (1u << i)) list.push_back(std::string(topic_names[i]));
        return list;
    };
    if (const auto* s = std::get_if<StatusCommand>(&command)) {
        if (s->histogram) m["histogram"] = true;
    } else if (const auto* sub = std::get_if<SubscribeCommand>(&command)) {
        m["topics"] = topic_list(sub->topics);
        if (sub->decimation > 0) m["decimation"] = sub->decimation;
    } else if (const auto* un = std::get_if<UnsubscribeCommand>(&command)) {
        m["topics"] = topic_list(un->topics);
    } else if (const auto* v = std::get_if<ValveCommand>(&command)) {
        m["valve"] = v->valve;
        m["open_percent"] = v->open_percent;
        if (v->duration_s) m["duration_s"] = *v->duration_s;
    }
    return m.dump() + "\n";
}

std::string encode_body(const json& message) {
    // Invalid UTF-8 (echoed from a client's garbage) is replaced, never thrown.
    return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string frame_message(std::string_view body, std::uint64_t seq, double t_s) {
    std::string out = "{\"seq\":" + std::to_string(seq) + ",\"t_s\":" + number(t_s).dump();
    // body is a serialised object: "{...}"; its fields follow seq and t_s.
    if (body.size() > 2) {
        out += ',';
        out.append(body.substr(1));
    } else {
        out += '}';
    }
    out += '\n';
    return out;
}

std::string encode_message(const json& message, std::uint64_t seq, double t_s) {
    return frame_message(encode_body(message), seq, t_s);
}

json number(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

json hello_message(const json& details) {
    json m = {{"type", "hello"}, {"version", version}};
    for (const auto& [k, v] : details.items())
        m[k] = v;
    return m;
}

json reply_ok(const json& id, json result) {
    json m = {{"type", "reply"}, {"id", id}, {"ok", true}};
    if (!result.empty()) m["result"] = std::move(result);
    return m;
}

json reply_error(const json& id, std::string_view error) {
    return {{"type", "reply"}, {"id", id}, {"ok", false}, {"error", std::string(error)}};
}

json dropped_message(std::uint64_t count, std::uint64_t total) {
    return {{"type", "dropped"}, {"count", count}, {"total", total}};
}

json estimate_event(const core::Estimate& e) {
    json status = json::object();
    for (std::size_t i = 0; i < core::channel_count; ++i)
        status[std::string(core::channel_name(static_cast<core::Channel>(i)))] =
            std::string(core::status_name(e.status[i]));
    return {{"type", "estimate"},
            {"k", e.sample_index},
            {"state", std::string(core::state_name(e.state))},
            {"q_in_m3s", number(e.q_in_m3s)},
            {"q_out_m3s", number(e.q_out_m3s)},
            {"h_in_m", number(e.h_in_m)},
            {"h_out_m", number(e.h_out_m)},
            {"q_in_hat_m3s", number(e.q_in_hat_m3s)},
            {"q_out_hat_m3s", number(e.q_out_hat_m3s)},
            {"r_in_m3s", number(e.r_in_m3s)},
            {"r_out_m3s", number(e.r_out_m3s)},
            {"phi", number(e.phi)},
            {"threshold", number(e.threshold)},
            {"friction", number(e.friction)},
            {"friction_in", number(e.friction_in)},
            {"friction_out", number(e.friction_out)},
            {"friction_frozen", number(e.friction_frozen)},
            {"position_m", number(e.position_m)},
            {"position_mean_m", number(e.position_mean_m)},
            {"position_std_m", number(e.position_std_m)},
            {"position_ci95_m", number(e.position_ci95_m)},
            {"position_outside", e.position_outside},
            {"leak_flow_m3s", number(e.leak_flow_m3s)},
            {"learning_held", e.learning_held},
            {"acknowledged", e.acknowledged},
            {"fault_mask", e.fault_mask},
            {"status", status}};
}

json alarm_event(const core::Estimate& e) {
    return {{"type", "alarm"},
            {"alarm_t_s", number(e.alarm_t_s)},
            {"phi", number(e.phi_at_alarm)},
            {"threshold", number(e.threshold)},
            {"friction_frozen", number(e.friction_frozen)}};
}

json isolation_event(const core::Estimate& e) {
    return {{"type", "isolation"},
            {"alarm_t_s", number(e.alarm_t_s)},
            {"position_m", number(e.position_mean_m)},
            {"position_std_m", number(e.position_std_m)},
            {"position_ci95_m", number(e.position_ci95_m)},
            {"position_real_m", number(e.position_real_m)},
            {"position_outside", e.position_outside},
            {"position_unclamped_m", number(e.position_unclamped_m)},
            {"leak_flow_m3s", number(e.leak_flow_m3s)},
            {"leak_flow_balance_m3s", number(e.leak_flow_balance_m3s)},
            {"friction_frozen", number(e.friction_frozen)}};
}

json acknowledged_event(const core::Estimate& e) {
    return {{"type", "acknowledged"}, {"alarm_t_s", number(e.alarm_t_s)}};
}

json rearmed_event(const core::Estimate& e) {
    return {{"type", "rearmed"}, {"state", std::string(core::state_name(e.state))}};
}

json state_event(core::EngineState state, core::EngineState previous, std::string_view reason) {
    return {{"type", "state"},
            {"state", std::string(core::state_name(state))},
            {"previous", std::string(core::state_name(previous))},
            {"reason", std::string(reason)}};
}

json fault_event(std::string_view channel, std::string_view kind, bool active) {
    return {{"type", "fault"},
            {"channel", std::string(channel)},
            {"kind", std::string(kind)},
            {"active", active}};
}

json valve_event(std::string_view valve, double open_percent, double expires_t_s,
                 std::string_view reason) {
    return {{"type", "valve"},
            {"valve", std::string(valve)},
            {"open_percent", number(open_percent)},
            {"expires_t_s", number(expires_t_s)},
            {"reason", std::string(reason)}};
}

json log_event(std::string_view level, std::string_view message) {
    return {{"type", "log"}, {"level", std::string(level)}, {"message", std::string(message)}};
}

std::optional<json> parse_message(std::string_view line) {
    json m = json::parse(line, nullptr, false);
    if (m.is_discarded() || !m.is_object() || !m.contains("type") || !m["type"].is_string())
        return std::nullopt;
    return m;
}

}  // namespace leakd::protocol
