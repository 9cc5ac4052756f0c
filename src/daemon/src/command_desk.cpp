#include "leakd/daemon/command_desk.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "leakd/daemon/number_text.hpp"
#include "leakd/daemon/peer_credentials.hpp"

namespace leakd::daemon {

using protocol::json;

CommandDesk::CommandDesk(const common::Config& config, RtLoop& loop, ClientHub& hub,
                         std::vector<std::string> valves, Sources sources)
    : config_(config),
      loop_(loop),
      hub_(hub),
      valves_(std::move(valves)),
      sources_(std::move(sources)) {
    operator_gid_ = group_id(config_.daemon.operator_group);
    if (!operator_gid_)
        spdlog::warn(
            "operator group '{}' (daemon.operator_group) does not exist: only root may "
            "send valve, ack and rearm commands",
            config_.daemon.operator_group);
}

void CommandDesk::reconfigure() {
    operator_gid_ = group_id(config_.daemon.operator_group);
}

void CommandDesk::handle(ClientConnection& c, const std::string& line) {
    auto parsed = protocol::parse_request(line);
    if (auto* err = std::get_if<protocol::RequestError>(&parsed)) {
        send(c, protocol::reply_error(err->id, err->message));
        return;
    }
    auto& req = std::get<protocol::Request>(parsed);
    spdlog::debug("{} from {}", protocol::command_name(req.command), c.who());

    if (auto* st = std::get_if<protocol::StatusCommand>(&req.command)) {
        send(c, protocol::reply_ok(req.id, sources_.status(st->histogram)));
    } else if (auto* sub = std::get_if<protocol::SubscribeCommand>(&req.command)) {
        subscribe(c, req.id, *sub);
    } else if (auto* un = std::get_if<protocol::UnsubscribeCommand>(&req.command)) {
        c.topics &= ~un->topics;
        send(c, protocol::reply_ok(req.id));
    } else if (auto* v = std::get_if<protocol::ValveCommand>(&req.command)) {
        valve(socket_requester(c, req.id), *v);
    } else if (std::holds_alternative<protocol::AckCommand>(req.command)) {
        alarm_command(socket_requester(c, req.id), RtCommandKind::ack);
    } else if (std::holds_alternative<protocol::RearmCommand>(req.command)) {
        alarm_command(socket_requester(c, req.id), RtCommandKind::rearm);
    }
}

CommandDesk::Requester CommandDesk::socket_requester(ClientConnection& c, const json& id) {
    Requester r;
    r.who = c.who();
    r.permit = [this, &c, &id](const std::string& what) { return check_operator(c, id, what); };
    r.refuse = [this, &c, &id](RemoteOutcome, const std::string& error) {
        send(c, protocol::reply_error(id, error));
    };
    r.post = [this, &c, &id](RtCommand cmd, Pending p) { post(c, id, cmd, std::move(p)); };
    return r;
}

CommandDesk::Requester CommandDesk::remote_requester(RemoteRequest rq) {
    Requester r;
    r.who = rq.who;
    r.permit = [refusal = rq.not_permitted, done = rq.done](const std::string& what) {
        if (refusal.empty()) return true;
        spdlog::warn("{} refused: {}", what, refusal);
        done(RemoteOutcome::not_permitted, refusal);
        return false;
    };
    r.refuse = [done = rq.done](RemoteOutcome o, const std::string& error) { done(o, error); };
    r.post = [this, done = std::move(rq.done)](RtCommand cmd, Pending p) {
        // The same bound as the socket's commands (post below).
        if (pending_.size() >= loop_.command_capacity())
            return done(RemoteOutcome::refused, "busy: too many commands in flight, retry");
        cmd.token = next_token_++;
        p.remote = done;
        if (!loop_.post(cmd)) return done(RemoteOutcome::refused, "busy: retry");
        pending_.emplace(cmd.token, std::move(p));
    };
    return r;
}

void CommandDesk::submit(RemoteRequest r, const protocol::ValveCommand& v) {
    valve(remote_requester(std::move(r)), v);
}

void CommandDesk::submit(RemoteRequest r, RtCommandKind alarm_kind) {
    alarm_command(remote_requester(std::move(r)), alarm_kind);
}

void CommandDesk::subscribe(ClientConnection& c, const json& id,
                            const protocol::SubscribeCommand& sub) {
    c.topics |= sub.topics;
    if (sub.decimation > 0) c.decimation = sub.decimation;
    json topics = json::array();
    for (std::size_t i = 0; i < protocol::topic_count; ++i)
        if (c.topics & (1u << i))
            topics.push_back(std::string(protocol::topic_name(static_cast<protocol::Topic>(i))));
    send(c, protocol::reply_ok(id, {{"topics", topics}, {"decimation", c.decimation}}));
    // A new subscriber of `state` learns the current one at once: before the first snapshot
    // is in, that is the engine's first state, and the transition out of it follows as an
    // event.
    if (sub.topics & protocol::bit(protocol::Topic::state)) {
        const core::EngineState now = sources_.state();
        send(c, protocol::state_event(now, now, "subscribed"));
    }
}

bool CommandDesk::check_operator(ClientConnection& c, const json& id, std::string_view what) {
    if (may_operate(c.peer(), operator_gid_)) return true;
    spdlog::warn("{} refused for {}: neither root nor in the operator group '{}'", what, c.who(),
                 config_.daemon.operator_group);
    send(c, protocol::reply_error(id, "permission denied: uid " + std::to_string(c.peer().uid) +
                                          " is neither root nor in the operator group '" +
                                          config_.daemon.operator_group + "'"));
    return false;
}

void CommandDesk::valve(const Requester& r, const protocol::ValveCommand& v) {
    const bool opening = v.open_percent > 0.0;
    std::string what =
        "valve " + v.valve + " " +
        (opening ? "open " + number_text(v.open_percent) + " %" : std::string("close")) +
        " requested by " + r.who;
    spdlog::info("{}", what);
    const auto& vt = config_.daemon.valve_tests;
    if (!vt.allowed) {
        spdlog::warn("{}: refused, valve tests are not allowed", what);
        return r.refuse(RemoteOutcome::not_permitted,
                        "valve tests are not allowed by the configuration "
                        "(daemon.valve_tests.allowed is false in " +
                            config_.path + ")");
    }
    if (!r.permit(what)) return;

    RtCommand cmd;
    cmd.kind = RtCommandKind::valve;
    cmd.open_percent = v.open_percent;
    if (v.valve == "all") {
        if (opening) return r.refuse(RemoteOutcome::invalid, "only closing applies to all valves");
        cmd.all_outputs = true;
    } else {
        const auto it = std::find(valves_.begin(), valves_.end(), v.valve);
        if (it == valves_.end()) {
            std::string names;
            for (const auto& n : valves_) {
                if (!names.empty()) names += ", ";
                names += n;
            }
            const bool configured = config_.valve(v.valve) != nullptr;
            return r.refuse(RemoteOutcome::invalid,
                            configured ? "valve " + v.valve +
                                             " is not driven by any output of the board "
                                             "(daq.outputs)"
                                       : "unknown valve '" + v.valve + "' (valves: " +
                                             (names.empty() ? "none" : names) + ", all)");
        }
        cmd.output = static_cast<std::uint8_t>(it - valves_.begin());
    }
    Pending p;
    p.valve = v.valve;
    p.open_percent = v.open_percent;
    if (opening) {
        const double want = v.duration_s.value_or(vt.default_duration_s);
        p.duration_s = std::min(want, vt.max_duration_s);
        p.capped = want > vt.max_duration_s;
        cmd.duration_cycles =
            static_cast<std::uint64_t>(std::ceil(p.duration_s / loop_.period_s() - 1e-9));
        what += " for " + number_text(p.duration_s) + " s" + (p.capped ? " (capped)" : "");
    }
    p.what = std::move(what);
    r.post(cmd, std::move(p));
}

void CommandDesk::alarm_command(const Requester& r, RtCommandKind kind) {
    std::string what =
        std::string(kind == RtCommandKind::ack ? "ack" : "rearm") + " requested by " + r.who;
    spdlog::info("{}", what);
    if (!r.permit(what)) return;
    RtCommand cmd;
    cmd.kind = kind;
    Pending p;
    p.what = std::move(what);
    r.post(cmd, std::move(p));
}

void CommandDesk::post(ClientConnection& c, const json& id, RtCommand cmd, Pending p) {
    // One bound, on all the commands in flight: it is the queue's capacity, so a post within
    // it cannot fail for want of room. (A client's own count is part of it and never reaches
    // it first: a per-client check would add nothing.)
    if (pending_.size() >= loop_.command_capacity())
        return send(c, protocol::reply_error(id, "busy: too many commands in flight, retry"));
    cmd.token = next_token_++;
    p.client = c.id();
    p.id = id;
    if (!loop_.post(cmd)) return send(c, protocol::reply_error(id, "busy: retry"));
    ++c.in_flight;
    pending_.emplace(cmd.token, std::move(p));
}

void CommandDesk::drain_results() {
    RtResult r;
    while (loop_.pop_result(r)) {
        auto it = pending_.find(r.token);
        if (it == pending_.end()) continue;
        Pending p = std::move(it->second);
        pending_.erase(it);
        std::string outcome;
        if (r.ok) {
            outcome = "done";
        } else {
            outcome = std::string(refusal_text(r.refusal));
            if (r.refusal == RtRefusal::outputs_safe)
                outcome += std::string(" (") + std::string(safe_reason_name(r.safe_reason)) + ")";
        }
        spdlog::info("{}: {} at t = {:.2f} s", p.what, r.ok ? "done" : "refused: " + outcome,
                     r.t_s);
        if (p.remote) {
            p.remote(r.ok ? RemoteOutcome::done : RemoteOutcome::refused, outcome);
            continue;
        }
        ClientConnection* client = hub_.find(p.client);
        if (!client) continue;
        --client->in_flight;
        if (!r.ok) {
            send(*client, protocol::reply_error(p.id, outcome));
            continue;
        }
        json result = json::object();
        if (r.kind == RtCommandKind::valve) {
            result = {{"valve", p.valve}, {"open_percent", p.open_percent}, {"applied_t_s", r.t_s}};
            if (p.open_percent > 0.0) {
                result["duration_s"] = p.duration_s;
                result["capped"] = p.capped;
                result["expires_t_s"] = protocol::number(r.expires_t_s);
            }
        } else {
            result = {{"applied_t_s", r.t_s}};
        }
        send(*client, protocol::reply_ok(p.id, std::move(result)));
    }
}

}  // namespace leakd::daemon
