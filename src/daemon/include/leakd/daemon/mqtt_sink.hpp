#pragma once
// The MQTT publisher as a snapshot sink (docs/fleet.md): each snapshot's events become messages
// on `<prefix>/<site>/<pipeline>/<kind>`, their payloads the socket protocol's events
// (EventPublisher, docs/protocol.md "Events") with the site and pipeline added. On the
// supervisor thread it only encodes and hands over; the broker is MqttPublisher's thread's.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "leakd/daemon/event_publisher.hpp"
#include "leakd/daemon/mqtt_publisher.hpp"
#include "leakd/daemon/mqtt_spool.hpp"
#include "leakd/daemon/snapshot_sink.hpp"

namespace leakd::daemon {

class MqttSink final : public SnapshotSink {
  public:
    /// `status`: the status reply's result, for the retained `status` topic.
    MqttSink(const common::Config& config, std::vector<std::string> valves,
             std::function<protocol::json()> status);
    ~MqttSink() override;

    void on_snapshot(const Snapshot& s) override;
    void tick(double wall_s) override;
    void close() override;
    void report(protocol::json& status) const override;

    /// `<prefix>/<site>/<pipeline>/<kind>`.
    [[nodiscard]] std::string topic(const char* kind) const;

  private:
    /// The framed event (seq, t_s) with site, pipeline and the wall clock's time added.
    std::string payload(const std::string& body, double t_s);
    std::string status_payload(bool online, const char* reason);

    common::MqttConfig config_;
    std::function<protocol::json()> status_;
    EventPublisher publisher_;
    std::vector<Event> events_;
    std::unique_ptr<MqttSpool> spool_;
    std::unique_ptr<MqttPublisher> client_;
    std::uint64_t seq_ = 0;
    double next_estimate_t_s_ = 0.0;
    double next_status_wall_s_ = 0.0;
    bool have_snapshot_ = false;
    bool closed_ = false;
};

}  // namespace leakd::daemon
