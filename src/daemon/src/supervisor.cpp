#include "leakd/daemon/supervisor.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <signal.h>
#include <stdexcept>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/timerfd.h>
#include <system_error>
#include <thread>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "leakd/config/config_error.hpp"
#include "leakd/daemon/config_fingerprint.hpp"
#include "leakd/daemon/status_report.hpp"

namespace leakd::daemon {
namespace {

using protocol::json;

/// Tags in epoll_event.data.u64 for the fixed descriptors; clients use their id (>= 16).
constexpr std::uint64_t tag_listener = 1, tag_signal = 2, tag_timer = 3, tag_control = 4;
constexpr std::size_t read_budget = std::size_t{256} * 1024;  // per client per wake-up: fairness
constexpr double max_drain_s = 0.005;  // per tick: the socket is served in between

std::string fmt_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace

void apply_overrides(common::Config& config, const Overrides& o) {
    if (o.socket_path) config.daemon.socket.path = *o.socket_path;
    if (o.record_dir) config.recording.dir = *o.record_dir;
}

Supervisor::Supervisor(common::Config config, Overrides overrides, RtLoop& loop, hal::Daq& daq,
                       Recorder& recorder, Logging& logging, std::shared_ptr<LogTap> tap,
                       SystemdNotifier& notifier, int control_fd)
    : config_(std::move(config)),
      overrides_(std::move(overrides)),
      loop_(loop),
      daq_(daq),
      recorder_(recorder),
      logging_(logging),
      tap_(std::move(tap)),
      notifier_(notifier),
      publisher_([&] {
          std::vector<std::string> names;
          for (std::size_t i = 0; i < loop.outputs().count(); ++i)
              names.push_back(loop.outputs().output(i).valve);
          return names;
      }()),
      control_fd_(control_fd) {
    for (std::size_t i = 0; i < loop_.outputs().count(); ++i)
        valves_.push_back(loop_.outputs().output(i).valve);
    operator_gid_ = group_id(config_.daemon.operator_group);
    if (!operator_gid_)
        spdlog::warn(
            "operator group '{}' (daemon.operator_group) does not exist: only root may "
            "send valve, ack and rearm commands",
            config_.daemon.operator_group);
    start_wall_s_ = monotonic_s();
    running_sections_ = restart_sections(config_.path);
}

Supervisor::~Supervisor() {
    clients_.clear();
    for (int fd : {epoll_fd_, signal_fd_, timer_fd_})
        if (fd >= 0) ::close(fd);
}

void Supervisor::open_socket() {
    listener_ = std::make_unique<UnixListener>(config_.daemon.socket);
}

double Supervisor::now_t_s() const {
    return have_latest_ ? latest_.t_s : 0.0;
}

std::string Supervisor::who(const ClientConnection& c) const {
    return "uid " + std::to_string(c.peer().uid) + " pid " + std::to_string(c.peer().pid) +
           " (client " + std::to_string(c.id()) + ")";
}

json Supervisor::hello() const {
    json valves = json::array();
    for (const auto& v : valves_)
        valves.push_back(v);
    json topics = json::array();
    for (std::size_t i = 0; i < protocol::topic_count; ++i)
        topics.push_back(std::string(protocol::topic_name(static_cast<protocol::Topic>(i))));
    return protocol::hello_message({{"daemon", "leakd"},
                                    {"daemon_version", LEAKD_VERSION},
                                    {"driver", std::string(daq_.driver())},
                                    {"config", config_.path},
                                    {"sample_period_s", loop_.period_s()},
                                    {"simulated_clock", loop_.options().simulated_clock},
                                    {"time_scale", loop_.options().time_scale},
                                    {"reaches", core::validate(config_.engine).reaches},
                                    {"valves", valves},
                                    {"topics", topics},
                                    {"valve_tests", config_.daemon.valve_tests.allowed},
                                    {"max_line_bytes", config_.daemon.clients.max_line_bytes}});
}

int Supervisor::run() {
    if (!listener_) open_socket();
    epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
    if (epoll_fd_ < 0)
        throw std::runtime_error(std::string("epoll_create1: ") +
                                 std::system_category().message(errno));

    sigset_t mask;
    sigemptyset(&mask);
    for (int s : {SIGTERM, SIGINT, SIGHUP})
        sigaddset(&mask, s);
    pthread_sigmask(SIG_BLOCK, &mask, nullptr);
    signal_fd_ = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    if (signal_fd_ < 0)
        throw std::runtime_error(std::string("signalfd: ") + std::system_category().message(errno));

    // The tick: often enough that the snapshot ring never fills (8192 snapshots) and that
    // events leave within a fraction of a period.
    timer_fd_ = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    const double wall_period =
        loop_.options().simulated_clock ? 0.0 : loop_.period_s() / loop_.options().time_scale;
    const double tick_s =
        loop_.options().simulated_clock ? 0.002 : std::clamp(wall_period / 4, 0.001, 0.02);
    const auto tick_ns = static_cast<long>(tick_s * 1e9);
    itimerspec its{};
    its.it_interval.tv_nsec = tick_ns;
    its.it_value.tv_nsec = tick_ns;
    timerfd_settime(timer_fd_, 0, &its, nullptr);

    auto add = [&](int fd, std::uint64_t tag) {
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.u64 = tag;
        if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) != 0)
            throw std::runtime_error(std::string("epoll_ctl: ") +
                                     std::system_category().message(errno));
    };
    add(listener_->fd(), tag_listener);
    add(signal_fd_, tag_signal);
    add(timer_fd_, tag_timer);
    if (control_fd_ >= 0) add(control_fd_, tag_control);
    spdlog::info("listening on {} (mode {:04o}{}{})", listener_->path(), config_.daemon.socket.mode,
                 config_.daemon.socket.group.empty() ? "" : ", group ",
                 config_.daemon.socket.group);

    std::vector<epoll_event> ready(64);
    while (!stopping_) {
        const int n = epoll_wait(epoll_fd_, ready.data(), static_cast<int>(ready.size()), -1);
        if (n < 0) {
            if (errno == EINTR) continue;
            spdlog::error("epoll_wait: {}", std::system_category().message(errno));
            break;
        }
        for (int i = 0; i < n && !stopping_; ++i) {
            const std::uint64_t tag = ready[static_cast<std::size_t>(i)].data.u64;
            const std::uint32_t ev = ready[static_cast<std::size_t>(i)].events;
            if (tag == tag_listener) {
                accept_clients();
            } else if (tag == tag_signal) {
                signalfd_siginfo si{};
                while (::read(signal_fd_, &si, sizeof si) == sizeof si) {
                    if (si.ssi_signo == SIGHUP) {
                        spdlog::info("SIGHUP from pid {}: reopening files, re-reading {}",
                                     si.ssi_pid, config_.path);
                        reload();
                    } else {
                        // sigabbrev_np, not strsignal: thread-safe ("TERM", "INT").
                        const char* name = sigabbrev_np(static_cast<int>(si.ssi_signo));
                        spdlog::info("SIG{} from pid {}: stopping", name ? name : "?", si.ssi_pid);
                        stopping_ = true;
                    }
                }
            } else if (tag == tag_timer) {
                std::uint64_t expirations = 0;
                (void)::read(timer_fd_, &expirations, sizeof expirations);
                tick();
            } else if (tag == tag_control) {
                std::uint64_t v = 0;
                if (::read(control_fd_, &v, sizeof v) == sizeof v) {
                    if (v >= request_reload) reload();
                    if ((v & 0xffffffffu) != 0) stopping_ = true;
                }
            } else if (auto it = clients_.find(tag); it != clients_.end()) {
                on_client(*it->second, ev);
            }
        }
    }
    shutdown();
    return input_error_ ? 1 : 0;
}

// ---- the tick ------------------------------------------------------------------------------

void Supervisor::tick() {
    drain_snapshots();
    drain_results();

    for (auto& line : tap_ ? tap_->take() : std::vector<LogLine>{}) {
        const std::string body =
            protocol::encode_body(protocol::log_event(line.level, line.message));
        for (auto& [id, c] : clients_)
            if (c->topics & protocol::bit(protocol::Topic::log)) c->send_event(body, now_t_s());
    }

    std::vector<std::uint64_t> gone;
    for (auto& [id, c] : clients_) {
        if ((c->wants_write() && !c->epollout && !c->flush()) || c->finished())
            gone.push_back(id);
        else
            update_epoll(*c);
    }
    for (auto id : gone)
        close_client(id, "the peer closed its end");

    const double now = monotonic_s();
    recorder_.tick(now);
    if (recorder_.last_error() != reported_recorder_error_) {
        const bool was_failing = !reported_recorder_error_.empty();
        reported_recorder_error_ = recorder_.last_error();
        const bool failing = !reported_recorder_error_.empty();
        if (failing)
            spdlog::error("{}", reported_recorder_error_);
        else
            spdlog::info("recording {}: rows are written again ({} rows lost so far)",
                         recorder_.path(), recorder_.rows_lost());
        // Detection goes on without the recording; the operator hears of it as of a signal.
        if (failing != was_failing) {
            const std::string body =
                protocol::encode_body(protocol::fault_event("recording", "write_failed", failing));
            for (auto& [id, c] : clients_)
                if (c->topics & protocol::bit(protocol::Topic::fault))
                    c->send_event(body, now_t_s());
        }
    }
    notifier_.watchdog(now, loop_.heartbeat());
    if (ready_sent_ && now - last_status_s_ >= config_.daemon.status_period_s) {
        last_status_s_ = now;
        notifier_.status(systemd_status(have_latest_ ? &latest_ : nullptr, loop_));
    }
    // Once a second of plant time: once a wall-clock second at the plant's pace, and as often
    // per cycle with a faster or simulated clock (so that a simulated outage lasts as long in
    // cycles whatever the clock). Counted in the loop's own periods, not the drained
    // snapshots' time, which lags by up to the ring (8192 cycles) with the simulated clock;
    // the simulated loop waits for each attempt (RtLoop::reopen_tried).
    if (loop_.daq_parked() &&
        (loop_.period_index() >= next_reopen_period_ || loop_.waiting_for_reopen())) {
        next_reopen_period_ = loop_.period_index() +
                              static_cast<std::uint64_t>(std::ceil(1.0 / loop_.period_s() - 1e-9));
        reopen_daq();
        loop_.reopen_tried(next_reopen_period_);
    }
    if (loop_.finished() && !stopping_) {
        drain_snapshots();
        spdlog::info("the real-time loop has ended{}", input_error_ ? " on bad input" : "");
        stopping_ = true;
    }
}

void Supervisor::drain_snapshots() {
    // Bounded in time, not count: with the simulated clock the ring is always full, and the
    // clients' commands must not wait behind it.
    const double until = monotonic_s() + max_drain_s;
    Snapshot s;
    for (std::size_t n = 0; loop_.pop_snapshot(s); ++n) {
        on_snapshot(s);
        if (n % 64 == 63 && monotonic_s() > until) break;
    }
}

void Supervisor::on_snapshot(const Snapshot& s) {
    recorder_.append(s);
    events_.clear();
    publisher_.events(s, events_);

    // The estimate is serialised once, and only when a client wants this cycle's.
    std::string estimate_body;
    for (auto& [id, c] : clients_) {
        if (!(c->topics & protocol::bit(protocol::Topic::estimate))) continue;
        if (s.estimate.sample_index % static_cast<std::uint64_t>(c->decimation) != 0) continue;
        if (estimate_body.empty()) estimate_body = protocol::encode_body(publisher_.estimate(s));
        c->send_event(estimate_body, s.t_s);
    }
    for (const auto& e : events_)
        for (auto& [id, c] : clients_)
            if (c->topics & e.topics) c->send_event(e.body, e.t_s);

    // The log tells what the socket tells, for operators reading the journal.
    const auto& est = s.estimate;
    if (est.events & core::event::alarm)
        spdlog::warn(
            "LEAK ALARM at t = {:.2f} s: phi = {:.3g} below {:.3g}, friction frozen at {:.5f}",
            est.alarm_t_s, est.phi_at_alarm, est.threshold, est.friction_frozen);
    // The position with its 95 % half-width; a solution outside the pipe is no position.
    const bool outside_now =
        est.position_outside && (!have_latest_ || !latest_.estimate.position_outside);
    if (est.position_outside && ((est.events & core::event::isolated) || outside_now))
        spdlog::error(
            "leak placed outside the pipe (the equations give {:.1f} m +- {:.1f} m on a "
            "{:.1f} m pipe): check the instruments",
            est.position_unclamped_m, est.position_ci95_m, config_.engine.pipe.length_m);
    else if (est.events & core::event::isolated)
        spdlog::warn(
            "leak isolated at {:.2f} m (equivalent; {:.2f} m real) +- {:.2f} m (95 %), {:.3g} m3/s",
            est.position_mean_m, est.position_real_m,
            std::isfinite(est.position_ci95_m) ? est.position_ci95_m : 1.96 * est.position_std_m,
            est.leak_flow_m3s);
    if (have_latest_ && s.safe_reason != latest_.safe_reason) {
        if (s.safe_reason == SafeReason::none)
            spdlog::info("outputs follow the commands again");
        else
            spdlog::error(
                "outputs to their safe values: {}{}", safe_reason_name(s.safe_reason),
                s.daq_error ? " (" + std::string(s.daq_error_message()) + ")" : std::string());
    }
    if (have_latest_ && est.state != latest_.estimate.state)
        spdlog::info("state {} -> {}", core::state_name(latest_.estimate.state),
                     core::state_name(est.state));
    for (std::size_t i = 0; i < s.valve_count && i < valves_.size(); ++i)
        if (s.valve_change[i] == ValveChange::expired)
            spdlog::info("valve {}: the test's time is up, closed", valves_[i]);
    if (s.input_error) {
        input_error_ = true;
        spdlog::error("input: {}", s.daq_error_message());
    }

    latest_ = s;
    have_latest_ = true;
    if (!ready_sent_) {
        ready_sent_ = true;
        last_status_s_ = monotonic_s();
        notifier_.ready(systemd_status(&latest_, loop_));
        spdlog::info("ready: the first cycle ran ({} driver, period {} s{})", daq_.driver(),
                     fmt_number(loop_.period_s()),
                     loop_.options().simulated_clock ? ", simulated clock" : "");
    }
}

void Supervisor::drain_results() {
    RtResult r;
    while (loop_.pop_result(r)) {
        auto it = pending_.find(r.token);
        if (it == pending_.end()) continue;
        Pending p = std::move(it->second);
        pending_.erase(it);
        auto c = clients_.find(p.client);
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
        if (c == clients_.end()) continue;
        ClientConnection& client = *c->second;
        --client.in_flight;
        if (!r.ok) {
            send(client, protocol::reply_error(p.id, outcome));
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
        send(client, protocol::reply_ok(p.id, std::move(result)));
    }
}

// ---- clients -------------------------------------------------------------------------------

void Supervisor::accept_clients() {
    for (;;) {
        const int fd = ::accept4(listener_->fd(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            if (errno == EINTR) continue;
            if (errno != EAGAIN && errno != EWOULDBLOCK)
                spdlog::warn("accept on {}: {}", listener_->path(),
                             std::system_category().message(errno));
            return;
        }
        auto peer = peer_credentials(fd);
        if (static_cast<int>(clients_.size()) >= config_.daemon.clients.max_clients || !peer) {
            // Told why, best effort, then closed: the limit protects everyone else.
            const std::string why = peer ? "too many clients (daemon.clients.max_clients = " +
                                               std::to_string(config_.daemon.clients.max_clients) +
                                               ")"
                                         : "the peer's credentials cannot be read";
            const std::string line =
                protocol::encode_message({{"type", "refused"}, {"reason", why}}, 1, now_t_s());
            (void)::send(fd, line.data(), line.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
            ::close(fd);
            ++clients_refused_;
            if (monotonic_s() - last_refusal_log_s_ > 10.0) {  // a storm must not flood the log
                last_refusal_log_s_ = monotonic_s();
                spdlog::warn("client refused: {} ({} refused so far)", why, clients_refused_);
            }
            continue;
        }
        const std::uint64_t id = 16 + next_client_++;
        auto c = std::make_unique<ClientConnection>(
            fd, id, std::move(*peer),
            static_cast<std::size_t>(config_.daemon.clients.max_line_bytes),
            static_cast<std::size_t>(config_.daemon.clients.queue_messages));
        c->decimation = config_.daemon.estimate_decimation;
        if (const int b = config_.daemon.clients.socket_buffer_bytes; b > 0)
            setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &b, sizeof b);
        epoll_event ev{};
        ev.events = EPOLLIN | EPOLLRDHUP;
        ev.data.u64 = id;
        if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) != 0) {
            spdlog::warn("epoll_ctl for a client: {}", std::system_category().message(errno));
            continue;
        }
        ++clients_served_;
        spdlog::debug("client {} connected: {}", id, who(*c));
        send(*c, hello());
        // The hello leaves now, not at the next tick (up to 20 ms later).
        ClientConnection& client = *c;
        clients_.emplace(id, std::move(c));
        if (!client.flush()) {
            close_client(id, "the peer closed its end");
            continue;
        }
        update_epoll(client);
    }
}

void Supervisor::on_client(ClientConnection& c, std::uint32_t events) {
    const std::uint64_t id = c.id();
    if (events & EPOLLOUT) {
        if (!c.flush()) return close_client(id, "the peer closed its end");
    }
    if (events & (EPOLLIN | EPOLLRDHUP | EPOLLHUP | EPOLLERR)) {
        std::vector<std::string> lines;
        std::vector<ClientConnection::Overlong> overlong;
        const auto status = c.input_paused() ? ClientConnection::ReadStatus::open
                                             : c.read_available(read_budget, lines, overlong);
        // One reply per line in the order of the lines: a client that sends ids as null (or
        // none) pairs replies with requests by their order.
        std::size_t next_overlong = 0;
        auto answer_overlong = [&](std::size_t before) {
            for (; next_overlong < overlong.size() && overlong[next_overlong].before <= before;
                 ++next_overlong)
                send(c, protocol::reply_error(
                            nullptr, "line too long: more than " +
                                         std::to_string(config_.daemon.clients.max_line_bytes) +
                                         " bytes without a newline (" +
                                         std::to_string(overlong[next_overlong].bytes) +
                                         " so far); skipped to its end"));
        };
        for (std::size_t i = 0; i < lines.size(); ++i) {
            answer_overlong(i);
            handle_line(c, lines[i]);
        }
        answer_overlong(lines.size());
        if (events & (EPOLLHUP | EPOLLERR)) {
            // Both directions are gone: whatever is queued cannot be delivered any more.
            return close_client(id, "disconnected");
        }
        // End of its input (a half-close, or a close whose other half we have not seen yet):
        // the replies to what it sent still go out, then the connection is closed.
        if (status == ClientConnection::ReadStatus::closed) c.mark_peer_closed();
    }
    if (c.wants_write() && !c.flush()) return close_client(id, "the peer closed its end");
    if (c.finished()) return close_client(id, "disconnected");
    update_epoll(c);
}

void Supervisor::update_epoll(ClientConnection& c) {
    const bool want_out = c.wants_write();
    const bool want_in = !c.input_paused() && !c.peer_closed();
    if (want_out == c.epollout && want_in == c.epollin) return;
    epoll_event ev{};
    ev.events = (want_in ? (EPOLLIN | EPOLLRDHUP) : 0u) | (want_out ? EPOLLOUT : 0u);
    ev.data.u64 = c.id();
    if (epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, c.fd(), &ev) == 0) {
        c.epollout = want_out;
        c.epollin = want_in;
    }
}

void Supervisor::close_client(std::uint64_t id, const char* why) {
    auto it = clients_.find(id);
    if (it == clients_.end()) return;
    spdlog::debug("client {} closed: {} ({} messages sent, {} dropped)", id, why,
                  it->second->sent_messages(), it->second->dropped_total());
    epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, it->second->fd(), nullptr);
    clients_.erase(it);
}

void Supervisor::send(ClientConnection& c, const json& message) {
    c.send_always(message, now_t_s());
}

// ---- commands ------------------------------------------------------------------------------

void Supervisor::handle_line(ClientConnection& c, const std::string& line) {
    auto parsed = protocol::parse_request(line);
    if (auto* err = std::get_if<protocol::RequestError>(&parsed)) {
        send(c, protocol::reply_error(err->id, err->message));
        return;
    }
    auto& req = std::get<protocol::Request>(parsed);
    spdlog::debug("{} from {}", protocol::command_name(req.command), who(c));

    if (auto* st = std::get_if<protocol::StatusCommand>(&req.command)) {
        std::uint64_t dropped = 0;
        for (const auto& [id, other] : clients_)
            dropped += other->dropped_total();
        StatusSources src{config_,
                          have_latest_ ? &latest_ : nullptr,
                          loop_,
                          rt_thread_ ? &rt_thread_->setup() : nullptr,
                          daq_,
                          recorder_,
                          notifier_,
                          valves_,
                          clients_.size(),
                          clients_served_,
                          dropped,
                          monotonic_s() - start_wall_s_,
                          listener_->path()};
        send(c, protocol::reply_ok(req.id, status_report(src, st->histogram)));
    } else if (auto* sub = std::get_if<protocol::SubscribeCommand>(&req.command)) {
        c.topics |= sub->topics;
        if (sub->decimation > 0) c.decimation = sub->decimation;
        json topics = json::array();
        for (std::size_t i = 0; i < protocol::topic_count; ++i)
            if (c.topics & (1u << i))
                topics.push_back(
                    std::string(protocol::topic_name(static_cast<protocol::Topic>(i))));
        send(c, protocol::reply_ok(req.id, {{"topics", topics}, {"decimation", c.decimation}}));
        // A new subscriber of `state` learns the current one at once: before the first
        // snapshot is in, that is the engine's first state, and the transition out of it
        // follows as an event.
        if (sub->topics & protocol::bit(protocol::Topic::state)) {
            const core::EngineState now =
                have_latest_ ? latest_.estimate.state : core::EngineState::starting;
            send(c, protocol::state_event(now, now, "subscribed"));
        }
    } else if (auto* un = std::get_if<protocol::UnsubscribeCommand>(&req.command)) {
        c.topics &= ~un->topics;
        send(c, protocol::reply_ok(req.id));
    } else if (auto* v = std::get_if<protocol::ValveCommand>(&req.command)) {
        handle_valve(c, req.id, *v);
    } else if (std::holds_alternative<protocol::AckCommand>(req.command)) {
        handle_alarm_command(c, req.id, RtCommandKind::ack);
    } else if (std::holds_alternative<protocol::RearmCommand>(req.command)) {
        handle_alarm_command(c, req.id, RtCommandKind::rearm);
    }
}

bool Supervisor::check_operator(ClientConnection& c, const json& id, std::string_view what) {
    if (may_operate(c.peer(), operator_gid_)) return true;
    spdlog::warn("{} refused for {}: neither root nor in the operator group '{}'", what, who(c),
                 config_.daemon.operator_group);
    send(c, protocol::reply_error(id, "permission denied: uid " + std::to_string(c.peer().uid) +
                                          " is neither root nor in the operator group '" +
                                          config_.daemon.operator_group + "'"));
    return false;
}

void Supervisor::handle_valve(ClientConnection& c, const json& id,
                              const protocol::ValveCommand& v) {
    const bool opening = v.open_percent > 0.0;
    std::string what =
        "valve " + v.valve + " " +
        (opening ? "open " + fmt_number(v.open_percent) + " %" : std::string("close")) +
        " requested by " + who(c);
    spdlog::info("{}", what);
    const auto& vt = config_.daemon.valve_tests;
    if (!vt.allowed) {
        spdlog::warn("{}: refused, valve tests are not allowed", what);
        return send(c, protocol::reply_error(id,
                                             "valve tests are not allowed by the configuration "
                                             "(daemon.valve_tests.allowed is false in " +
                                                 config_.path + ")"));
    }
    if (!check_operator(c, id, what)) return;

    RtCommand cmd;
    cmd.kind = RtCommandKind::valve;
    cmd.open_percent = v.open_percent;
    if (v.valve == "all") {
        if (opening)
            return send(c, protocol::reply_error(id, "only closing applies to all valves"));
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
            return send(c, protocol::reply_error(
                               id, configured ? "valve " + v.valve +
                                                    " is not driven by any output "
                                                    "of the board (daq.outputs)"
                                              : "unknown valve '" + v.valve + "' (valves: " +
                                                    (names.empty() ? "none" : names) + ", all)"));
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
        what += " for " + fmt_number(p.duration_s) + " s" + (p.capped ? " (capped)" : "");
    }
    if (c.in_flight >= static_cast<int>(loop_.command_capacity()) ||
        pending_.size() >= loop_.command_capacity())
        return send(c, protocol::reply_error(id, "busy: too many commands in flight, retry"));
    cmd.token = next_token_++;
    p.client = c.id();
    p.id = id;
    p.what = what;
    if (!loop_.post(cmd)) return send(c, protocol::reply_error(id, "busy: retry"));
    ++c.in_flight;
    pending_.emplace(cmd.token, std::move(p));
}

void Supervisor::handle_alarm_command(ClientConnection& c, const json& id, RtCommandKind kind) {
    const std::string what =
        std::string(kind == RtCommandKind::ack ? "ack" : "rearm") + " requested by " + who(c);
    spdlog::info("{}", what);
    if (!check_operator(c, id, what)) return;
    if (pending_.size() >= loop_.command_capacity())
        return send(c, protocol::reply_error(id, "busy: too many commands in flight, retry"));
    RtCommand cmd;
    cmd.kind = kind;
    cmd.token = next_token_++;
    Pending p;
    p.client = c.id();
    p.id = id;
    p.what = what;
    if (!loop_.post(cmd)) return send(c, protocol::reply_error(id, "busy: retry"));
    ++c.in_flight;
    pending_.emplace(cmd.token, std::move(p));
}

// ---- reload, DAQ, shutdown -----------------------------------------------------------------

void Supervisor::reload() {
    logging_.reopen(config_.daemon);
    recorder_.reopen();
    common::Config fresh;
    try {
        fresh = common::load_config(config_.path, overrides_.set);
    } catch (const common::ConfigError& e) {
        spdlog::error("reload: {}; the running configuration stays", e.what());
        return;
    } catch (const std::exception& e) {
        spdlog::error("reload of {}: {}; the running configuration stays", config_.path, e.what());
        return;
    }
    apply_overrides(fresh, overrides_);
    for (const auto& section : changed_sections(running_sections_, restart_sections(config_.path)))
        spdlog::warn("reload: section {} changed; it applies when leakd restarts", section);
    // What applies at once: permissions, limits, logging, recording.
    config_.daemon.operator_group = fresh.daemon.operator_group;
    config_.daemon.valve_tests = fresh.daemon.valve_tests;
    config_.daemon.clients = fresh.daemon.clients;
    config_.daemon.estimate_decimation = fresh.daemon.estimate_decimation;
    config_.daemon.status_period_s = fresh.daemon.status_period_s;
    config_.daemon.log_file = fresh.daemon.log_file;
    config_.daemon.log_level = fresh.daemon.log_level;
    config_.recording = fresh.recording;
    operator_gid_ = group_id(config_.daemon.operator_group);
    logging_.reopen(config_.daemon);
    recorder_.reconfigure(config_.recording);
    spdlog::info("reload: {} applied (valve tests {}, operator group '{}')", config_.path,
                 config_.daemon.valve_tests.allowed ? "allowed" : "not allowed",
                 config_.daemon.operator_group);
}

void Supervisor::reopen_daq() {
    daq_.cycles_unread(loop_.take_unread_cycles());
    try {
        if (!daq_.reopen()) return;
        daq_.activate(loop_.outputs().safe());
    } catch (const std::exception& e) {
        spdlog::warn("DAQ reopen failed: {}", e.what());
        return;
    }
    spdlog::info("DAQ ({}) reopened; the outputs are at their safe values", daq_.driver());
    loop_.unpark();
}

void Supervisor::shutdown() {
    notifier_.stopping("stopping: valves to their safe values");
    // The loop finishes its cycle (the simulated clock's waits for room in the ring: keep
    // draining), then the thread is joined; the recording gets every cycle.
    loop_.stop();
    Snapshot s;
    while (!loop_.finished()) {
        if (loop_.pop_snapshot(s))
            on_snapshot(s);
        else
            std::this_thread::yield();
    }
    if (rt_thread_) rt_thread_->join();
    while (loop_.pop_snapshot(s))
        on_snapshot(s);
    drain_results();
    // Outputs to their safe values, whoever owned the DAQ last (the loop has ended).
    daq_.deactivate(loop_.outputs().safe());
    spdlog::info("valves at their safe values");
    recorder_.close();
    if (recorder_.enabled())
        spdlog::info("recording {} closed ({} rows)", recorder_.path(), recorder_.rows());
    for (auto& [id, c] : clients_)
        (void)c->flush();
    clients_.clear();
    if (listener_) {
        listener_->close();
        spdlog::info("socket {} removed", listener_->path());
    }
}

}  // namespace leakd::daemon
