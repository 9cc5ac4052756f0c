#include "mqtt_broker.hpp"

#include <arpa/inet.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mosquitto.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace leakd::hil {
namespace {

using clock_type = std::chrono::steady_clock;

bool accepts(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    return ok;
}

}  // namespace

int free_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    ::close(fd);
    return ntohs(a.sin_port);
}

Broker::Broker(const std::string& d, bool start_now, const std::string& security)
    : dir(d), log(d + "/mosquitto.log"), port_(free_port()) {
    std::ofstream(dir + "/mosquitto.conf")
        << "listener " << port_ << " 127.0.0.1\n"
        << (security.empty() ? std::string("allow_anonymous true\n") : security)
        << "persistence true\npersistence_location " << dir << "/\n"
        << "autosave_interval 1\n"
        // As root, mosquitto would switch to the user `mosquitto`, who cannot write here.
        << (::geteuid() == 0 ? "user root\n" : "") << "log_dest file " << log << "\n"
        << "log_type all\n";
    if (start_now) (void)start();
}

Broker::~Broker() {
    stop();
}

bool Broker::start() {
    if (pid_ > 0) return true;
    pid_ = ::fork();
    if (pid_ == 0) {
        const std::string conf = dir + "/mosquitto.conf";
        // Its own output (a warning about running as root) in its log, not the test's.
        if (!std::freopen((dir + "/mosquitto.out").c_str(), "w", stderr)) std::_Exit(126);
        ::execlp("mosquitto", "mosquitto", "-c", conf.c_str(), static_cast<char*>(nullptr));
        std::_Exit(127);
    }
    const auto end = clock_type::now() + std::chrono::seconds(10);
    while (clock_type::now() < end) {
        if (accepts(port_)) return true;
        if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
            pid_ = -1;
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

void Broker::stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
}

Subscriber::Subscriber(int port, std::string pattern, std::string client_id, bool clean_session,
                       const SubscriberAuth& auth)
    : pattern_(std::move(pattern)) {
    mosquitto_lib_init();
    mosq_ = mosquitto_new(client_id.empty() ? nullptr : client_id.c_str(), clean_session, this);
    if (!auth.username.empty())
        mosquitto_username_pw_set(mosq_, auth.username.c_str(),
                                  auth.password.empty() ? nullptr : auth.password.c_str());
    if (!auth.ca_file.empty())
        mosquitto_tls_set(mosq_, auth.ca_file.c_str(), nullptr,
                          auth.cert_file.empty() ? nullptr : auth.cert_file.c_str(),
                          auth.key_file.empty() ? nullptr : auth.key_file.c_str(), nullptr);
    mosquitto_connect_callback_set(mosq_, on_connect);
    mosquitto_subscribe_callback_set(mosq_, on_subscribe);
    mosquitto_message_callback_set(mosq_, on_message);
    mosquitto_reconnect_delay_set(mosq_, 1, 1, false);
    mosquitto_connect_async(mosq_, "127.0.0.1", port, 30);
    mosquitto_loop_start(mosq_);
}

Subscriber::~Subscriber() {
    mosquitto_disconnect(mosq_);
    mosquitto_loop_stop(mosq_, true);
    mosquitto_destroy(mosq_);
}

void Subscriber::on_connect(mosquitto* m, void* self, int rc) {
    {
        auto* s = static_cast<Subscriber*>(self);
        const std::scoped_lock lock(s->mutex_);
        s->connack_ = rc;
    }
    if (rc == 0)
        mosquitto_subscribe(m, nullptr, static_cast<Subscriber*>(self)->pattern_.c_str(), 1);
}

void Subscriber::on_subscribe(mosquitto*, void* self, int, int, const int*) {
    auto* s = static_cast<Subscriber*>(self);
    const std::scoped_lock lock(s->mutex_);
    s->subscribed_ = true;
}

void Subscriber::on_message(mosquitto*, void* self, const mosquitto_message* m) {
    auto* s = static_cast<Subscriber*>(self);
    MqttMessage msg;
    msg.topic = m->topic;
    msg.payload.assign(static_cast<const char*>(m->payload),
                       static_cast<std::size_t>(m->payloadlen));
    msg.retained = m->retain;
    msg.received_unix =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    msg.json = nlohmann::json::parse(msg.payload, nullptr, false);
    if (msg.json.is_discarded()) msg.json = nullptr;
    const std::scoped_lock lock(s->mutex_);
    s->messages_.push_back(std::move(msg));
}

bool Subscriber::wait_for(const std::function<bool(const std::vector<MqttMessage>&)>& pred,
                          double timeout_s) {
    const auto end = clock_type::now() + std::chrono::duration_cast<clock_type::duration>(
                                             std::chrono::duration<double>(timeout_s));
    for (;;) {
        if (pred(messages())) return true;
        if (clock_type::now() > end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

std::vector<MqttMessage> Subscriber::messages() const {
    const std::scoped_lock lock(mutex_);
    return messages_;
}

bool Subscriber::subscribed() const {
    const std::scoped_lock lock(mutex_);
    return subscribed_;
}

int Subscriber::connack() const {
    const std::scoped_lock lock(mutex_);
    return connack_;
}

std::vector<MqttMessage> of_kind(const std::vector<MqttMessage>& all, const std::string& kind,
                                 const std::string& pipeline) {
    std::vector<MqttMessage> out;
    const std::string tail = "/" + kind;
    for (const auto& m : all) {
        if (m.topic.size() < tail.size() ||
            m.topic.compare(m.topic.size() - tail.size(), tail.size(), tail) != 0)
            continue;
        if (!pipeline.empty() && (!m.json.is_object() || m.json.value("pipeline", "") != pipeline))
            continue;
        out.push_back(m);
    }
    return out;
}

}  // namespace leakd::hil
