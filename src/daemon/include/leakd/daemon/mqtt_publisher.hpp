#pragma once
// The MQTT client of leakd, in a thread of its own that alone touches libmosquitto: a broker
// that is slow, away or refusing never holds up the supervisor, and never the real-time loop
// (docs/fleet.md "Nothing lost, nothing blocked"). The supervisor hands it messages:
//   - durable ones (alarm, isolation, fault): into the spool (MqttSpool), published QoS 1 in
//     order, removed once acknowledged, delivered again after a reconnect or a restart;
//   - retained ones (state, status): the latest of each, published again on every connection;
//   - estimates: a bounded queue, dropped (and counted) while the broker is away.
// One connection is one mosquitto client, made afresh on each attempt, so that the library
// never resends on its own: the spool's order is the only order.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "leakd/config/mqtt_config.hpp"
#include "leakd/daemon/mqtt_spool.hpp"
#include "leakd/protocol/protocol.hpp"

struct mosquitto;

namespace leakd::daemon {

class MqttPublisher {
  public:
    /// Starts the thread. `will_topic` and `will_payload`: the last will (retained, QoS 1),
    /// which the broker publishes when the connection dies without a goodbye.
    MqttPublisher(const common::MqttConfig& config, MqttSpool& spool, std::string will_topic,
                  std::string will_payload);
    ~MqttPublisher();
    MqttPublisher(const MqttPublisher&) = delete;
    MqttPublisher& operator=(const MqttPublisher&) = delete;

    /// A message that must arrive: spooled first, then published when the broker is there.
    /// False when the spool refused it (full, or a write failure; logged).
    bool publish_durable(const std::string& topic, const std::string& payload);
    /// The latest retained value of `slot` (0 state, 1 status) replaces an unsent one.
    void publish_retained(int slot, const std::string& topic, const std::string& payload);
    /// An estimate: dropped and counted when the broker is away or the queue is full.
    void publish_estimate(const std::string& topic, const std::string& payload);
    /// Shutdown: publishes `final_payload` retained on the will's topic (when connected),
    /// disconnects cleanly and joins the thread, waiting at most `timeout_s`.
    void stop(const std::string& final_payload, double timeout_s = 2.0);

    /// The status reply's `mqtt` object (docs/protocol.md "status").
    [[nodiscard]] protocol::json report() const;

  private:
    struct Inflight {
        int mid = 0;
        std::uint64_t end = 0;
        bool acked = false;
    };
    struct Retained {
        std::string topic, payload;
        bool dirty = false;
    };

    void run();
    void connect();
    void drop(const std::string& why);
    void send_pending();
    void on_connect(int rc);
    void on_publish(int mid);
    /// What went wrong, for the log and `last_error`: libmosquitto's code, the TLS library's
    /// own words (logged through the log callback) and what to check in the configuration.
    [[nodiscard]] std::string explain(int rc) const;
    void wake();
    [[nodiscard]] double backoff_s() const;

    static void connect_cb(mosquitto*, void* self, int rc);
    static void disconnect_cb(mosquitto*, void* self, int rc);
    static void publish_cb(mosquitto*, void* self, int mid);
    static void log_cb(mosquitto*, void* self, int level, const char* text);

    common::MqttConfig config_;
    MqttSpool& spool_;
    std::string will_topic_, will_payload_;
    int wake_fd_ = -1;

    // Shared with the supervisor, under mutex_.
    mutable std::mutex mutex_;
    std::deque<std::pair<std::string, std::string>> estimates_;
    Retained retained_[2];
    std::optional<std::string> final_payload_;
    std::string last_error_;
    std::atomic<bool> stop_{false};
    std::atomic<bool> connected_{false};
    std::atomic<std::uint64_t> delivered_{0};  ///< durable messages acknowledged
    std::atomic<std::uint64_t> estimates_published_{0};
    std::atomic<std::uint64_t> estimates_dropped_{0};
    std::atomic<std::uint64_t> durable_refused_{0};
    std::atomic<std::uint64_t> connections_{0};
    std::atomic<double> stop_timeout_s_{2.0};

    // The thread's own.
    mosquitto* mosq_ = nullptr;
    bool session_up_ = false;  ///< CONNACK accepted on this connection
    std::string refused_;      ///< set by a callback: the connection is to be dropped
    std::string lib_error_;    ///< libmosquitto's last error message on this connection
    double attempt_deadline_s_ = 0.0;
    double next_attempt_s_ = 0.0;
    int failures_ = 0;
    std::deque<Inflight> inflight_;
    std::uint64_t read_offset_ = 0;
    std::uint64_t acked_offset_ = 0;
    int final_mid_ = -1;
    bool final_acked_ = false;
    std::thread thread_;
};

}  // namespace leakd::daemon
