#pragma once
// The clients' commands (docs/protocol.md "Commands"): parsed, checked (the configuration's
// permission for valve tests, the peer's credentials for valve, ack and rearm), queued to the
// real-time loop, and answered when the loop's result comes back. Exactly one reply per
// request: at once for status, subscribe, unsubscribe and every refusal; a cycle later for a
// command the loop applies. Other front ends (the Modbus server, docs/scada.md "Commands") hand
// their valve, ack and rearm commands to the same desk (submit): the same checks, the same log
// lines with the requester's identity, the same queue to the loop.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <vector>

#include "leakd/config/config.hpp"
#include "leakd/daemon/client_connection.hpp"
#include "leakd/daemon/client_hub.hpp"
#include "leakd/daemon/rt_loop.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::daemon {

/// How a front end's command ended (submit's callback).
enum class RemoteOutcome : std::uint8_t {
    done,           ///< the loop applied it
    not_permitted,  ///< the front end's permission or daemon.valve_tests.allowed
    invalid,        ///< no such valve, or opening "all"
    refused,        ///< the loop refused it (its reason in the text), or too many in flight
};

/// A command from a front end other than the socket.
// A std::function member makes the moves not noexcept; made and moved on the supervisor
// thread only.
struct RemoteRequest {          // NOLINT(bugprone-exception-escape)
    std::string who;            ///< for the log: "modbus client 192.0.2.10:50122"
    std::string not_permitted;  ///< the front end's refusal (empty: it permits the command)
    /// Called once, on the supervisor thread, with the outcome and its text.
    std::function<void(RemoteOutcome, const std::string& text)> done;
};

class CommandDesk {
  public:
    /// What the desk asks of the rest of the supervisor.
    struct Sources {
        std::function<protocol::json(bool histograms)> status;  ///< the status reply's result
        std::function<core::EngineState()> state;  ///< told to a new `state` subscriber
    };

    /// `config`: the supervisor's running configuration (a reload applies at once);
    /// `valves`: the output names in output order.
    CommandDesk(const common::Config& config, RtLoop& loop, ClientHub& hub,
                std::vector<std::string> valves, Sources sources);

    /// One request line of a client.
    void handle(ClientConnection& c, const std::string& line);
    /// Answers the commands the loop has applied or refused.
    void drain_results();
    /// After a reload: the operator group is looked up again.
    void reconfigure();
    /// A front end's valve command (`v.valve`: a name or "all") and ack or rearm.
    void submit(RemoteRequest r, const protocol::ValveCommand& v);
    void submit(RemoteRequest r, RtCommandKind alarm_kind);

  private:
    // nlohmann::json's moves are not noexcept, hence the check; a Pending is made and moved by
    // the supervisor thread only, never on the real-time path.
    struct Pending {  // NOLINT(bugprone-exception-escape)
        std::uint64_t client = 0;
        protocol::json id;
        std::string what;  ///< for the log: "valve V-1 open 100 % for 300 s"
        double duration_s = 0.0;
        bool capped = false;
        std::string valve;
        double open_percent = 0.0;
        /// A front end's command: its outcome goes here rather than to a socket client.
        std::function<void(RemoteOutcome, const std::string&)> remote;
    };

    /// Whoever asks, the socket's client or another front end: who it is, whether it may
    /// (false: refused, logged and answered), how a refusal is answered and how the command
    /// is posted.
    struct Requester {
        std::string who;
        std::function<bool(const std::string& what)> permit;
        std::function<void(RemoteOutcome, const std::string& error)> refuse;
        std::function<void(RtCommand, Pending)> post;
    };
    [[nodiscard]] Requester socket_requester(ClientConnection& c, const protocol::json& id);
    [[nodiscard]] Requester remote_requester(RemoteRequest r);

    void subscribe(ClientConnection& c, const protocol::json& id,
                   const protocol::SubscribeCommand& sub);
    void valve(const Requester& r, const protocol::ValveCommand& v);
    void alarm_command(const Requester& r, RtCommandKind kind);
    /// The tail every loop command shares: the bound on commands in flight, the queue, the
    /// bookkeeping of the reply to come.
    void post(ClientConnection& c, const protocol::json& id, RtCommand cmd, Pending p);
    bool check_operator(ClientConnection& c, const protocol::json& id, std::string_view what);
    void send(ClientConnection& c, const protocol::json& message) { hub_.send(c, message); }

    const common::Config& config_;
    RtLoop& loop_;
    ClientHub& hub_;
    std::vector<std::string> valves_;
    Sources sources_;
    std::optional<gid_t> operator_gid_;
    std::map<std::uint64_t, Pending> pending_;
    std::uint64_t next_token_ = 1;
};

}  // namespace leakd::daemon
