#include "leakd/daemon/mqtt_sink.hpp"

#include <chrono>

#include <spdlog/spdlog.h>

namespace leakd::daemon {
namespace {

using protocol::bit;
using protocol::Topic;

double unix_time_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

}  // namespace

MqttSink::MqttSink(const common::Config& config, std::vector<std::string> valves,
                   std::function<protocol::json()> status)
    : config_(config.mqtt), status_(std::move(status)), publisher_(std::move(valves)) {
    spool_ = std::make_unique<MqttSpool>(config_.spool_dir, config_.spool_max_bytes,
                                         config_.spool_fsync);
    client_ = std::make_unique<MqttPublisher>(config_, *spool_, topic("status"),
                                              status_payload(false, "connection lost"));
    spdlog::info("MQTT: publishing {}/# to {}:{}",
                 config_.topic_prefix + "/" + config_.site + "/" + config_.pipeline, config_.host,
                 config_.port);
}

MqttSink::~MqttSink() {
    close();
}

std::string MqttSink::topic(const char* kind) const {
    return config_.topic_prefix + "/" + config_.site + "/" + config_.pipeline + "/" + kind;
}

std::string MqttSink::payload(const std::string& body, double t_s) {
    std::string framed = protocol::frame_message(body, seq_++, t_s);
    if (!framed.empty() && framed.back() == '\n') framed.pop_back();
    // framed is "{...}": the additions go first, before seq.
    return "{\"site\":" + protocol::json(config_.site).dump() +
           ",\"pipeline\":" + protocol::json(config_.pipeline).dump() +
           ",\"unix_time\":" + protocol::number(unix_time_s()).dump() + "," + framed.substr(1);
}

std::string MqttSink::status_payload(bool online, const char* reason) {
    protocol::json j = online ? status_() : protocol::json::object();
    j["type"] = "status";
    j["site"] = config_.site;
    j["pipeline"] = config_.pipeline;
    j["online"] = online;
    j["unix_time"] = protocol::number(unix_time_s());
    if (reason) j["reason"] = reason;
    return protocol::encode_body(j);
}

void MqttSink::on_snapshot(const Snapshot& s) {
    if (closed_) return;
    have_snapshot_ = true;
    events_.clear();
    publisher_.events(s, events_);
    for (const auto& e : events_) {
        // One MQTT topic per event: the isolation result on `isolation`, the rest of the alarm
        // life cycle (alarm, acknowledged, rearmed) on `alarm`; valve set points are the
        // socket's only (docs/fleet.md "Topics").
        if (e.topics & bit(Topic::state))
            client_->publish_retained(0, topic("state"), payload(e.body, e.t_s));
        else if (e.topics & bit(Topic::isolation))
            client_->publish_durable(topic("isolation"), payload(e.body, e.t_s));
        else if (e.topics & bit(Topic::alarm))
            client_->publish_durable(topic("alarm"), payload(e.body, e.t_s));
        else if (e.topics & bit(Topic::fault))
            client_->publish_durable(topic("fault"), payload(e.body, e.t_s));
    }
    if (config_.estimate_period_s > 0 && s.t_s + 1e-9 >= next_estimate_t_s_) {
        next_estimate_t_s_ = s.t_s + config_.estimate_period_s;
        client_->publish_estimate(topic("estimate"),
                                  payload(protocol::encode_body(publisher_.estimate(s)), s.t_s));
    }
}

void MqttSink::tick(double wall_s) {
    if (closed_ || !have_snapshot_ || wall_s < next_status_wall_s_) return;
    next_status_wall_s_ = wall_s + config_.status_period_s;
    client_->publish_retained(1, topic("status"), status_payload(true, nullptr));
}

void MqttSink::close() {
    if (closed_) return;
    closed_ = true;
    client_->stop(status_payload(false, "stopped"));
}

void MqttSink::report(protocol::json& status) const {
    status["mqtt"] = client_->report();
}

}  // namespace leakd::daemon
