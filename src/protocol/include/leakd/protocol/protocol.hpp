#pragma once
// The socket protocol of leakd (docs/protocol.md): newline-delimited JSON,
// shared by leakd (which serves it) and leakctl (which speaks it), so both sides agree on
// every name. Like gpsd's protocol, every message is an object with a `type`.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "leakd/core/estimate.hpp"

namespace leakd::protocol {

using json = nlohmann::json;

inline constexpr int version = 1;
inline constexpr const char* default_socket_path = "/run/leakd/leakd.sock";

/// What a client can subscribe to. Each event type belongs to one topic: `alarm` carries the
/// whole alarm life cycle (alarm, isolation, acknowledged, rearmed), `isolation` the isolation
/// results alone (for clients that want only those).
enum class Topic : std::uint8_t { estimate, alarm, isolation, fault, state, valve, log };
inline constexpr std::size_t topic_count = 7;
using TopicMask = std::uint32_t;
inline constexpr TopicMask bit(Topic t) {
    return 1u << static_cast<unsigned>(t);
}
inline constexpr TopicMask all_topics = (1u << topic_count) - 1;

std::string_view topic_name(Topic t);
std::optional<Topic> topic_from_name(std::string_view name);

// ---- client → leakd ------------------------------------------------------------------------

struct StatusCommand {
    bool histogram = false;  ///< include the non-empty latency histogram bins
};
struct SubscribeCommand {
    TopicMask topics = 0;
    int decimation = 0;  ///< estimate: every n-th cycle; 0 = the daemon's default
};
struct UnsubscribeCommand {
    TopicMask topics = all_topics;
};
/// A valve set point. `valve` is a configured name, or "all" (closing only).
struct ValveCommand {
    std::string valve;
    double open_percent = 0.0;
    std::optional<double> duration_s;  ///< absent: the configured default
};
struct AckCommand {};
struct RearmCommand {};

using Command = std::variant<StatusCommand, SubscribeCommand, UnsubscribeCommand, ValveCommand,
                             AckCommand, RearmCommand>;

std::string_view command_name(const Command& c);

struct Request {
    json id;  ///< echoed in the reply; null when the client gave none
    Command command;
};

/// A line that is not a valid request: the reply to send (its id when one could be read).
struct RequestError {
    json id;
    std::string message;
};

/// Deepest nesting of arrays and objects a request may have. A request needs 2; the bound
/// keeps an echoed id from exhausting the stack in nlohmann::json's recursive copy and dump.
inline constexpr int max_request_depth = 64;

/// Parses one line (without its newline). Strict: an unknown key, a wrong type or a value out
/// of range is an error naming the key, so that a typo never does something else. Never
/// throws: a line that is not JSON, has a number beyond a double or nests deeper than
/// max_request_depth is a RequestError too.
std::variant<Request, RequestError> parse_request(std::string_view line);

/// One request line, newline included.
std::string encode_request(const json& id, const Command& command);

// ---- leakd → client ------------------------------------------------------------------------

/// Adds the fields every message has (`seq`, `t_s`) and serialises it as one line, newline
/// included. NaN and infinities are written as null.
std::string encode_message(const json& message, std::uint64_t seq, double t_s);
/// The same in two steps, so that one event is serialised once for many clients:
/// `encode_body` once, then `frame_message` per client with its own `seq`.
std::string encode_body(const json& message);
std::string frame_message(std::string_view body, std::uint64_t seq, double t_s);

json hello_message(const json& details);
json reply_ok(const json& id, json result = json::object());
json reply_error(const json& id, std::string_view error);
/// The notice a slow client gets once its queue has room again.
json dropped_message(std::uint64_t count, std::uint64_t total);

/// Event bodies from an engine estimate. Fields are named as the recording's columns.
json estimate_event(const core::Estimate& e);
json alarm_event(const core::Estimate& e);
json isolation_event(const core::Estimate& e);
json acknowledged_event(const core::Estimate& e);
json rearmed_event(const core::Estimate& e);
json state_event(core::EngineState state, core::EngineState previous, std::string_view reason);
/// A signal or the DAQ failed (`active`) or recovered. `channel` is q_in..h_out, or "daq".
json fault_event(std::string_view channel, std::string_view kind, bool active);
json valve_event(std::string_view valve, double open_percent, double expires_t_s,
                 std::string_view reason);
json log_event(std::string_view level, std::string_view message);

/// A number for JSON: null when not finite (JSON has no NaN).
json number(double v);

// ---- reading leakd's messages (leakctl) ----------------------------------------------------

/// Parses one message line; nullopt when it is not a JSON object with a string `type`.
std::optional<json> parse_message(std::string_view line);

}  // namespace leakd::protocol
