#pragma once
// Turns the stream of snapshots into the socket's events (docs/protocol.md): state changes,
// alarms, isolation results, acknowledgements, faults of the signals and of the DAQ, valve
// set points; and the `estimate` event of a cycle. Each event is serialised once; the
// supervisor frames it for every subscribed client.

#include <array>
#include <string>
#include <vector>

#include "leakd/daemon/snapshot.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::daemon {

struct Event {
    protocol::TopicMask topics = 0;  ///< delivered to a client subscribed to any of them
    std::string body;                ///< serialised without seq and t_s
    double t_s = 0.0;
};

class EventPublisher {
  public:
    /// `valves`: the output names, in output order.
    explicit EventPublisher(std::vector<std::string> valves);

    /// Appends this snapshot's events (not the estimate) to `out`.
    void events(const Snapshot& s, std::vector<Event>& out);
    /// The estimate event of a snapshot, with the daemon's additions (raw values, loop
    /// currents, valve set points, outputs).
    [[nodiscard]] protocol::json estimate(const Snapshot& s) const;

  private:
    std::vector<std::string> valves_;
    bool first_ = true;
    core::EngineState state_ = core::EngineState::starting;
    std::array<core::ChannelStatus, core::channel_count> status_{};
    SafeReason safe_ = SafeReason::none;
};

/// "normal" or the safe reason's name.
std::string outputs_name(SafeReason r);

}  // namespace leakd::daemon
