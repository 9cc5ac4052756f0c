#pragma once
// The fleet view (docs/fleet.md "The fleet view"): every pipeline that publishes to a broker,
// from its retained `state` and `status` messages alone: state, last alarm, position with its
// interval, last seen. FleetTable is pure (topics and payloads in, rows out); the broker is
// fleet_subscriber.hpp's.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "leakd/protocol/protocol.hpp"

namespace leakd::ctl {

struct FleetRow {  // NOLINT(bugprone-exception-escape): json members; moved, not thrown across
    std::string site, pipeline;
    std::string state;          ///< from `state`; empty when none was seen
    bool online = false;        ///< from `status`
    std::string reason;         ///< why it is offline ("connection lost", "stopped")
    protocol::json alarm;       ///< the status's `alarm` (null: none)
    protocol::json isolation;   ///< the status's `isolation` (null: none)
    double last_seen_unix = 0;  ///< the latest `unix_time` of its messages
};

class FleetTable {
  public:
    /// `prefix`: the topics' first level (mqtt.topic_prefix).
    explicit FleetTable(std::string prefix) : prefix_(std::move(prefix)) {}
    /// One message; those not `<prefix>/<site>/<pipeline>/state|status` with a JSON object are
    /// ignored.
    void add(const std::string& topic, const std::string& payload);
    /// By site, then pipeline.
    [[nodiscard]] std::vector<FleetRow> rows() const;

  private:
    std::string prefix_;
    std::map<std::pair<std::string, std::string>, FleetRow> rows_;
};

/// The rows as a table for a person; `now_unix` for "last seen … ago".
std::string fleet_text(const std::vector<FleetRow>& rows, double now_unix);
/// The rows as a JSON array (`leakctl fleet --json`).
protocol::json fleet_json(const std::vector<FleetRow>& rows);

}  // namespace leakd::ctl
