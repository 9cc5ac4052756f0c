#pragma once
// The socket's events as a snapshot sink: each snapshot's estimate (to the clients whose
// decimation takes it) and then its events (EventPublisher), broadcast through the client
// hub, each serialised once (docs/protocol.md "Events").

#include <string>
#include <vector>

#include "leakd/daemon/client_hub.hpp"
#include "leakd/daemon/event_publisher.hpp"
#include "leakd/daemon/snapshot_sink.hpp"

namespace leakd::daemon {

class SocketSink final : public SnapshotSink {
  public:
    /// `valves`: the output names in output order.
    SocketSink(ClientHub& hub, std::vector<std::string> valves);

    void on_snapshot(const Snapshot& s) override;

  private:
    ClientHub& hub_;
    EventPublisher publisher_;
    std::vector<Event> events_;  ///< reused: one snapshot's events
};

}  // namespace leakd::daemon
