#pragma once
// The clients' commands (docs/protocol.md "Commands"): parsed, checked (the configuration's
// permission for valve tests, the peer's credentials for valve, ack and rearm), queued to the
// real-time loop, and answered when the loop's result comes back. Exactly one reply per
// request: at once for status, subscribe, unsubscribe and every refusal; a cycle later for a
// command the loop applies.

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
    };

    void subscribe(ClientConnection& c, const protocol::json& id,
                   const protocol::SubscribeCommand& sub);
    void valve(ClientConnection& c, const protocol::json& id, const protocol::ValveCommand& v);
    void alarm_command(ClientConnection& c, const protocol::json& id, RtCommandKind kind);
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
