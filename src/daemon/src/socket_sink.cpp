#include "leakd/daemon/socket_sink.hpp"

namespace leakd::daemon {

SocketSink::SocketSink(ClientHub& hub, std::vector<std::string> valves)
    : hub_(hub), publisher_(std::move(valves)) {}

void SocketSink::on_snapshot(const Snapshot& s) {
    hub_.broadcast(
        protocol::bit(protocol::Topic::estimate), s.t_s,
        [&] { return protocol::encode_body(publisher_.estimate(s)); }, s.estimate.sample_index);
    events_.clear();
    publisher_.events(s, events_);
    for (const auto& e : events_)
        hub_.broadcast(e.topics, e.t_s, e.body);
}

}  // namespace leakd::daemon
