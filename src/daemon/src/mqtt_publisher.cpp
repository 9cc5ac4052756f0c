#include "leakd/daemon/mqtt_publisher.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mosquitto.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <system_error>
#include <unistd.h>

#include <spdlog/spdlog.h>

namespace leakd::daemon {
namespace {

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

std::string mosq_error(int rc) {
    if (rc == MOSQ_ERR_ERRNO) return std::system_category().message(errno);
    return mosquitto_strerror(rc);
}

void init_library() {
    static const int rc = mosquitto_lib_init();
    (void)rc;
}

}  // namespace

MqttPublisher::MqttPublisher(const common::MqttConfig& config, MqttSpool& spool,
                             std::string will_topic, std::string will_payload)
    : config_(config),
      spool_(spool),
      will_topic_(std::move(will_topic)),
      will_payload_(std::move(will_payload)) {
    init_library();
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    thread_ = std::thread([this] { run(); });
}

MqttPublisher::~MqttPublisher() {
    if (thread_.joinable()) {
        stop_ = true;
        wake();
        thread_.join();
    }
    if (wake_fd_ >= 0) ::close(wake_fd_);
}

void MqttPublisher::wake() {
    const std::uint64_t one = 1;
    if (wake_fd_ >= 0) (void)!::write(wake_fd_, &one, sizeof one);
}

bool MqttPublisher::publish_durable(const std::string& topic, const std::string& payload) {
    const bool ok = spool_.append(topic, payload);
    if (!ok) {
        ++durable_refused_;
        spdlog::error("MQTT: a message to {} could not be spooled: {}", topic, spool_.last_error());
    }
    wake();
    return ok;
}

void MqttPublisher::publish_retained(int slot, const std::string& topic,
                                     const std::string& payload) {
    {
        const std::scoped_lock lock(mutex_);
        retained_[slot] = {topic, payload, true};
    }
    wake();
}

void MqttPublisher::publish_estimate(const std::string& topic, const std::string& payload) {
    if (!connected_) {
        ++estimates_dropped_;
        return;
    }
    {
        const std::scoped_lock lock(mutex_);
        if (estimates_.size() >= static_cast<std::size_t>(config_.estimate_queue)) {
            estimates_.pop_front();
            ++estimates_dropped_;
        }
        estimates_.emplace_back(topic, payload);
    }
    wake();
}

void MqttPublisher::stop(const std::string& final_payload, double timeout_s) {
    if (!thread_.joinable()) return;
    {
        const std::scoped_lock lock(mutex_);
        final_payload_ = final_payload;
    }
    stop_timeout_s_ = timeout_s;
    stop_ = true;
    wake();
    thread_.join();
}

double MqttPublisher::backoff_s() const {
    const double b = config_.reconnect_min_s * std::pow(2.0, std::max(0, failures_ - 1));
    return std::min(b, config_.reconnect_max_s);
}

// ---- the thread ----------------------------------------------------------------------------

void MqttPublisher::connect_cb(mosquitto*, void* self, int rc) {
    static_cast<MqttPublisher*>(self)->on_connect(rc);
}

void MqttPublisher::disconnect_cb(mosquitto*, void* self, int rc) {
    auto* p = static_cast<MqttPublisher*>(self);
    if (rc != 0 && p->refused_.empty()) p->refused_ = "the connection closed";
}

void MqttPublisher::publish_cb(mosquitto*, void* self, int mid) {
    static_cast<MqttPublisher*>(self)->on_publish(mid);
}

void MqttPublisher::log_cb(mosquitto*, void* self, int level, const char* text) {
    // The library says why a TLS handshake failed only here ("OpenSSL Error[0]: error:0A000086:
    // SSL routines::certificate verify failed"); its return code says "A TLS error occurred".
    if ((level & MOSQ_LOG_ERR) != 0 && text != nullptr)
        static_cast<MqttPublisher*>(self)->lib_error_ = text;
}

std::string MqttPublisher::explain(int rc) const {
    std::string why = mosq_error(rc);
    if (rc != MOSQ_ERR_TLS) return why;
    std::string detail = lib_error_;
    if (const auto colon = detail.find("]: ");
        detail.rfind("OpenSSL Error[", 0) == 0 && colon != std::string::npos)
        detail.erase(0, colon + 3);
    why = "TLS error" + (detail.empty() ? std::string() : ": " + detail);
    if (detail.find("certificate verify failed") != std::string::npos)
        why += "; the broker's certificate is not signed by mqtt.tls.ca_file (" +
               config_.tls.ca_file + ") or does not name " + config_.host;
    return why;
}

void MqttPublisher::connect() {
    refused_.clear();
    lib_error_.clear();
    mosq_ = mosquitto_new(config_.client_id.c_str(), true, this);
    if (!mosq_) {
        drop("mosquitto_new failed: " + std::system_category().message(errno));
        return;
    }
    mosquitto_connect_callback_set(mosq_, connect_cb);
    mosquitto_disconnect_callback_set(mosq_, disconnect_cb);
    mosquitto_publish_callback_set(mosq_, publish_cb);
    mosquitto_log_callback_set(mosq_, log_cb);
    mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1);
    // Ours is the only in-flight window (max_inflight): the library's would queue behind it.
    mosquitto_max_inflight_messages_set(mosq_, 0);
    int rc = MOSQ_ERR_SUCCESS;
    if (!config_.username.empty())
        rc = mosquitto_username_pw_set(
            mosq_, config_.username.c_str(),
            config_.password.empty() ? nullptr : config_.password.c_str());
    if (rc == MOSQ_ERR_SUCCESS && !config_.tls.ca_file.empty())
        rc = mosquitto_tls_set(
            mosq_, config_.tls.ca_file.c_str(), nullptr,
            config_.tls.cert_file.empty() ? nullptr : config_.tls.cert_file.c_str(),
            config_.tls.key_file.empty() ? nullptr : config_.tls.key_file.c_str(), nullptr);
    if (rc == MOSQ_ERR_SUCCESS)
        rc = mosquitto_will_set(mosq_, will_topic_.c_str(), static_cast<int>(will_payload_.size()),
                                will_payload_.data(), 1, true);
    if (rc == MOSQ_ERR_SUCCESS)
        rc =
            mosquitto_connect_async(mosq_, config_.host.c_str(), config_.port, config_.keepalive_s);
    if (rc != MOSQ_ERR_SUCCESS) {
        drop(explain(rc));
        return;
    }
    attempt_deadline_s_ = now_s() + config_.connect_timeout_s;
}

void MqttPublisher::on_connect(int rc) {
    if (rc != 0) {
        refused_ = std::string("refused: ") + mosquitto_connack_string(rc);
        // 4: bad user name or password; 5: not authorised (mosquitto's answer to either).
        if (rc == 4 || rc == 5)
            refused_ += config_.username.empty()
                            ? " (the broker wants mqtt.username and mqtt.password)"
                            : " (check mqtt.username '" + config_.username +
                                  "' and its password, and the broker's ACL)";
        return;
    }
    session_up_ = true;
    connected_ = true;
    failures_ = 0;
    ++connections_;
    {
        const std::scoped_lock lock(mutex_);
        for (auto& r : retained_)
            r.dirty = !r.topic.empty();
        last_error_.clear();
    }
    spdlog::info("MQTT: connected to {}:{} as {} ({} message(s) spooled)", config_.host,
                 config_.port, config_.client_id, spool_.pending());
}

void MqttPublisher::on_publish(int mid) {
    if (mid == final_mid_) final_acked_ = true;
    for (auto& f : inflight_)
        if (f.mid == mid) f.acked = true;
    bool advanced = false;
    while (!inflight_.empty() && inflight_.front().acked) {
        acked_offset_ = inflight_.front().end;
        inflight_.pop_front();
        ++delivered_;
        advanced = true;
    }
    if (advanced && spool_.acknowledged(acked_offset_)) read_offset_ = acked_offset_ = 0;
}

void MqttPublisher::drop(const std::string& why) {
    if (mosq_) {
        mosquitto_destroy(mosq_);
        mosq_ = nullptr;
    }
    const bool was_up = session_up_;
    session_up_ = false;
    connected_ = false;
    // Unacknowledged messages go again, from the first of them, on the next connection.
    inflight_.clear();
    read_offset_ = acked_offset_;
    ++failures_;
    next_attempt_s_ = now_s() + backoff_s();
    {
        const std::scoped_lock lock(mutex_);
        last_error_ = why;
        estimates_dropped_ += estimates_.size();
        estimates_.clear();
    }
    // Once per outage, not once per attempt.
    if (was_up)
        spdlog::warn(
            "MQTT: connection to {}:{} lost ({}); alarm, isolation and fault messages "
            "are spooled until it is back",
            config_.host, config_.port, why);
    else if (failures_ == 1)
        spdlog::warn("MQTT: cannot connect to {}:{} ({}); retrying every {}-{} s", config_.host,
                     config_.port, why, config_.reconnect_min_s, config_.reconnect_max_s);
}

void MqttPublisher::send_pending() {
    Retained retained[2];
    std::deque<std::pair<std::string, std::string>> estimates;
    {
        const std::scoped_lock lock(mutex_);
        for (int i = 0; i < 2; ++i) {
            if (!retained_[i].dirty) continue;
            retained[i] = retained_[i];
            retained_[i].dirty = false;
        }
        estimates.swap(estimates_);
    }
    for (const auto& r : retained) {
        if (!r.dirty) continue;
        const int rc =
            mosquitto_publish(mosq_, nullptr, r.topic.c_str(), static_cast<int>(r.payload.size()),
                              r.payload.data(), 1, true);
        if (rc != MOSQ_ERR_SUCCESS) return drop("publish: " + mosq_error(rc));
    }
    while (inflight_.size() < static_cast<std::size_t>(config_.max_inflight)) {
        auto rec = spool_.read_at(read_offset_);
        if (!rec) break;
        int mid = 0;
        const int rc =
            mosquitto_publish(mosq_, &mid, rec->topic.c_str(),
                              static_cast<int>(rec->payload.size()), rec->payload.data(), 1, false);
        if (rc != MOSQ_ERR_SUCCESS) return drop("publish: " + mosq_error(rc));
        inflight_.push_back({mid, rec->end, false});
        read_offset_ = rec->end;
    }
    for (const auto& [topic, payload] : estimates) {
        const int rc =
            mosquitto_publish(mosq_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                              payload.data(), 0, false);
        if (rc != MOSQ_ERR_SUCCESS) {
            ++estimates_dropped_;
            return drop("publish: " + mosq_error(rc));
        }
        ++estimates_published_;
    }
}

void MqttPublisher::run() {
    while (!stop_) {
        double now = now_s();
        if (!mosq_ && now >= next_attempt_s_) connect();
        if (mosq_ && session_up_) send_pending();
        pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {-1, 0, 0}};
        int timeout_ms = 1000;
        if (mosq_) {
            fds[1] = {mosquitto_socket(mosq_),
                      static_cast<short>(POLLIN | (mosquitto_want_write(mosq_) ? POLLOUT : 0)), 0};
            if (!session_up_)
                timeout_ms = std::min(
                    timeout_ms,
                    static_cast<int>(std::max(0.0, (attempt_deadline_s_ - now) * 1000) + 1));
        } else {
            timeout_ms =
                static_cast<int>(std::clamp((next_attempt_s_ - now) * 1000, 0.0, 1000.0)) + 1;
        }
        (void)::poll(fds, fds[1].fd >= 0 ? 2 : 1, timeout_ms);
        if (fds[0].revents & POLLIN) {
            std::uint64_t v = 0;
            (void)!::read(wake_fd_, &v, sizeof v);
        }
        if (!mosq_) continue;
        int rc = MOSQ_ERR_SUCCESS;
        if (fds[1].revents & (POLLIN | POLLERR | POLLHUP)) rc = mosquitto_loop_read(mosq_, 1);
        if (rc == MOSQ_ERR_SUCCESS && mosquitto_want_write(mosq_))
            rc = mosquitto_loop_write(mosq_, 1);
        if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_loop_misc(mosq_);
        now = now_s();
        if (!refused_.empty())
            drop(refused_);
        else if (rc != MOSQ_ERR_SUCCESS)
            drop(explain(rc));
        else if (!session_up_ && now > attempt_deadline_s_)
            drop("no answer within mqtt.connect_timeout_s");
    }
    // Shutdown: the final word (retained), then a clean DISCONNECT, so that the will is not
    // published; unacknowledged messages stay in the spool for the next start.
    if (mosq_ && session_up_) {
        std::string final_payload;
        {
            const std::scoped_lock lock(mutex_);
            final_payload = final_payload_.value_or("");
        }
        send_pending();
        if (mosq_ && !final_payload.empty() &&
            mosquitto_publish(mosq_, &final_mid_, will_topic_.c_str(),
                              static_cast<int>(final_payload.size()), final_payload.data(), 1,
                              true) == MOSQ_ERR_SUCCESS) {
            const double until = now_s() + stop_timeout_s_;
            while (mosq_ && !final_acked_ && now_s() < until)
                if (mosquitto_loop(mosq_, 50, 1) != MOSQ_ERR_SUCCESS) break;
        }
        if (mosq_) {
            mosquitto_disconnect(mosq_);
            (void)mosquitto_loop_write(mosq_, 1);
        }
    }
    if (mosq_) {
        mosquitto_destroy(mosq_);
        mosq_ = nullptr;
    }
    connected_ = false;
}

protocol::json MqttPublisher::report() const {
    protocol::json j = {{"broker", config_.host + ":" + std::to_string(config_.port)},
                        {"client_id", config_.client_id},
                        {"connected", connected_.load()},
                        {"connections", connections_.load()},
                        {"delivered", delivered_.load()},
                        {"spooled", spool_.pending()},
                        {"spool", spool_.path()},
                        {"spool_on_disk", spool_.on_disk()},
                        {"spool_refused", durable_refused_.load()},
                        {"estimates_published", estimates_published_.load()},
                        {"estimates_dropped", estimates_dropped_.load()}};
    const std::scoped_lock lock(mutex_);
    j["last_error"] = last_error_;
    return j;
}

}  // namespace leakd::daemon
