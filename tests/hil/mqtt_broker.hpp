#pragma once
// A real MQTT broker and subscriber for the MQTT tests (docs/fleet.md "Tests"): Debian's
// mosquitto started by the test on a free loopback port with a configuration of its own in a
// temporary directory (never a system service), stopped and started again on the same port
// with its persistence (so that a persistent session outlives the restart); and a subscriber
// on libmosquitto that keeps every message it gets.

#include <functional>
#include <mutex>
#include <string>
#include <sys/types.h>
#include <vector>

#include <nlohmann/json.hpp>

struct mosquitto;
struct mosquitto_message;

namespace leakd::hil {

/// A free TCP port on 127.0.0.1 (bound and released: free at the time of the call).
int free_port();

class Broker {
  public:
    /// Writes `dir`/mosquitto.conf; starts the broker unless `start_now` is false. `security`:
    /// the listener's TLS and authentication lines (cafile, password_file, allow_anonymous
    /// false...); empty: plain TCP, anonymous.
    explicit Broker(const std::string& dir, bool start_now = true,
                    const std::string& security = "");
    ~Broker();
    Broker(const Broker&) = delete;
    Broker& operator=(const Broker&) = delete;

    /// Starts it and waits until it accepts connections (false: it did not within 10 s).
    bool start();
    /// SIGTERM (it saves its persistence) and waits for it to exit.
    void stop();
    [[nodiscard]] bool running() const { return pid_ > 0; }
    [[nodiscard]] int port() const { return port_; }
    [[nodiscard]] pid_t pid() const { return pid_; }
    std::string dir, log;

  private:
    int port_;
    pid_t pid_ = -1;
};

struct MqttMessage {
    std::string topic;
    std::string payload;
    bool retained = false;
    nlohmann::json json;       ///< the payload parsed (null when it is not JSON)
    double received_unix = 0;  ///< when it arrived (wall clock)
};

/// A subscriber's credentials and TLS (empty: none; a CA file turns TLS on).
struct SubscriberAuth {
    std::string username{}, password{}, ca_file{}, cert_file{}, key_file{};
};

class Subscriber {
  public:
    /// Connects (and reconnects, whenever the broker is back) to 127.0.0.1:`port` and
    /// subscribes to `pattern` at QoS 1. `clean_session` false: a persistent session, whose
    /// QoS 1 messages the broker keeps while the subscriber is away.
    Subscriber(int port, std::string pattern, std::string client_id = "", bool clean_session = true,
               const SubscriberAuth& auth = {});
    ~Subscriber();
    Subscriber(const Subscriber&) = delete;
    Subscriber& operator=(const Subscriber&) = delete;

    /// Waits until `pred` holds for the messages received so far (false after `timeout_s`).
    bool wait_for(const std::function<bool(const std::vector<MqttMessage>&)>& pred,
                  double timeout_s);
    [[nodiscard]] std::vector<MqttMessage> messages() const;
    [[nodiscard]] bool subscribed() const;
    /// The last CONNACK code (-1 before any): 0 accepted, 5 not authorised...
    [[nodiscard]] int connack() const;

  private:
    static void on_connect(mosquitto*, void* self, int rc);
    static void on_subscribe(mosquitto*, void* self, int mid, int count, const int* qos);
    static void on_message(mosquitto*, void* self, const mosquitto_message* m);

    std::string pattern_;
    mosquitto* mosq_ = nullptr;
    mutable std::mutex mutex_;
    std::vector<MqttMessage> messages_;
    bool subscribed_ = false;
    int connack_ = -1;
};

/// The messages on a topic ending in `/kind` for pipeline `pipeline` ("" any).
std::vector<MqttMessage> of_kind(const std::vector<MqttMessage>& all, const std::string& kind,
                                 const std::string& pipeline = "");

}  // namespace leakd::hil
