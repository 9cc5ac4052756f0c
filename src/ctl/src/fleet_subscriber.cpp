#include "leakd/ctl/fleet_subscriber.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <mosquitto.h>
#include <mutex>
#include <system_error>
#include <thread>

namespace leakd::ctl {
namespace {

using clock_type = std::chrono::steady_clock;

struct State {
    std::mutex mutex;
    FleetTable* table = nullptr;
    int connack = -1;
    bool subscribed = false;
    clock_type::time_point last = clock_type::now();
};

void on_connect(mosquitto*, void* p, int rc) {
    auto* s = static_cast<State*>(p);
    const std::scoped_lock lock(s->mutex);
    s->connack = rc;
}

void on_subscribe(mosquitto*, void* p, int, int, const int*) {
    auto* s = static_cast<State*>(p);
    const std::scoped_lock lock(s->mutex);
    s->subscribed = true;
    s->last = clock_type::now();
}

void on_message(mosquitto*, void* p, const mosquitto_message* m) {
    auto* s = static_cast<State*>(p);
    if (!m->retain) return;  // the fleet view is the retained messages
    const std::scoped_lock lock(s->mutex);
    s->table->add(m->topic, std::string(static_cast<const char*>(m->payload),
                                        static_cast<std::size_t>(std::max(m->payloadlen, 0))));
    s->last = clock_type::now();
}

}  // namespace

void parse_broker(const std::string& text, BrokerOptions& o) {
    const auto colon = text.rfind(':');
    std::string host = text;
    if (colon != std::string::npos && text.find(']') == std::string::npos) {
        host = text.substr(0, colon);
        const std::string port = text.substr(colon + 1);
        std::size_t used = 0;
        int p = 0;
        try {
            p = std::stoi(port, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != port.size() || p < 1 || p > 65535)
            throw std::invalid_argument("'" + port + "' is not a port (1-65535)");
        o.port = p;
    }
    if (host.empty()) throw std::invalid_argument("no host in '" + text + "'");
    o.host = host;
}

FleetTable read_fleet(const BrokerOptions& o) {
    FleetTable table(o.prefix);
    State s;
    s.table = &table;
    mosquitto_lib_init();
    mosquitto* m = mosquitto_new(nullptr, true, &s);
    if (!m) throw BrokerError("mosquitto_new failed");
    struct Guard {
        mosquitto* m;
        ~Guard() {
            mosquitto_disconnect(m);
            mosquitto_loop_stop(m, true);
            mosquitto_destroy(m);
        }
    } guard{m};
    mosquitto_connect_callback_set(m, on_connect);
    mosquitto_subscribe_callback_set(m, on_subscribe);
    mosquitto_message_callback_set(m, on_message);
    const std::string where = o.host + ":" + std::to_string(o.port);
    if (!o.username.empty())
        mosquitto_username_pw_set(m, o.username.c_str(),
                                  o.password.empty() ? nullptr : o.password.c_str());
    if (!o.ca_file.empty() && mosquitto_tls_set(m, o.ca_file.c_str(), nullptr, nullptr, nullptr,
                                                nullptr) != MOSQ_ERR_SUCCESS)
        throw BrokerError("the CA file " + o.ca_file + " cannot be used");
    int rc = mosquitto_connect(m, o.host.c_str(), o.port, 30);
    if (rc != MOSQ_ERR_SUCCESS)
        throw BrokerError("the broker " + where + " is not reachable: " +
                          (rc == MOSQ_ERR_ERRNO ? std::system_category().message(errno)
                                                : std::string(mosquitto_strerror(rc))));
    mosquitto_loop_start(m);
    const auto end = clock_type::now() + std::chrono::duration_cast<clock_type::duration>(
                                             std::chrono::duration<double>(o.timeout_s));
    bool asked = false;
    const auto quiet =
        std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(o.quiet_s));
    for (;;) {
        {
            const std::scoped_lock lock(s.mutex);
            if (s.connack > 0)
                throw BrokerError("the broker " + where + " refused the connection: " +
                                  mosquitto_connack_string(s.connack));
            if (s.connack == 0 && !asked) {
                for (const char* kind : {"state", "status"})
                    mosquitto_subscribe(m, nullptr, (o.prefix + "/+/+/" + kind).c_str(), 1);
                asked = true;
            }
            if (s.subscribed && clock_type::now() - s.last > quiet) break;
        }
        if (clock_type::now() > end) {
            if (!asked) throw BrokerError("the broker " + where + " did not answer in time");
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return table;
}

}  // namespace leakd::ctl
