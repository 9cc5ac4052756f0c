#pragma once
// The `mqtt:` section: the MQTT publisher of a pipeline's state, alarms and estimates to a
// broker (docs/fleet.md). Loaded by src/config/src/mqtt_config.cpp; optional, off by default;
// every key has the default written here (docs/configuration.md "mqtt").

#include <cstdint>
#include <string>

namespace leakd::common {

/// TLS towards the broker: a CA file turns it on; a client certificate and key are optional.
struct MqttTlsConfig {
    std::string ca_file;    ///< empty: no TLS
    std::string cert_file;  ///< client certificate (PEM); with key_file
    std::string key_file;
};

struct MqttConfig {
    bool enabled = false;
    std::string host = "localhost";
    int port = 1883;
    /// Topics are `<topic_prefix>/<site>/<pipeline>/<kind>`; site and pipeline are one topic
    /// level each (no '/', '+', '#'), required when enabled: two pipelines never share a name.
    std::string topic_prefix = "leakd";
    std::string site;
    std::string pipeline;
    std::string client_id;      ///< empty: leakd-<site>-<pipeline>
    std::string username;       ///< empty: no authentication
    std::string password;       ///< from `password` or the first line of `password_file`
    std::string password_file;  ///< empty: none; read when the configuration is read
    MqttTlsConfig tls;
    int keepalive_s = 30;
    double connect_timeout_s = 10.0;  ///< a connection not accepted by then is retried
    double reconnect_min_s = 1.0;     ///< first retry after a failure; doubles up to max
    double reconnect_max_s = 30.0;
    double estimate_period_s = 1.0;  ///< plant time between estimates; 0: none published
    double status_period_s = 10.0;   ///< wall time between retained status messages
    int estimate_queue = 64;         ///< estimates waiting in memory; beyond: dropped, counted
    int max_inflight = 16;           ///< alarm/isolation/fault messages awaiting their PUBACK
    /// Alarm, isolation and fault messages wait here until the broker acknowledges them.
    std::string spool_dir = "/var/lib/leakd/mqtt";
    std::int64_t spool_max_bytes = std::int64_t{64} * 1024 * 1024;
    bool spool_fsync = true;  ///< fdatasync after each spooled message
};

}  // namespace leakd::common
