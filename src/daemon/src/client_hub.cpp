#include "leakd/daemon/client_hub.hpp"

#include <cerrno>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <system_error>
#include <unistd.h>
#include <vector>

#include <spdlog/spdlog.h>

#include "leakd/daemon/recorder.hpp"

namespace leakd::daemon {
namespace {

constexpr std::size_t read_budget = std::size_t{256} * 1024;  // per client per wake-up: fairness

}  // namespace

ClientHub::ClientHub(const common::Config& config, EventLoop& loop)
    : config_(config), loop_(loop) {}

ClientHub::~ClientHub() {
    clients_.clear();
}

void ClientHub::open() {
    listener_ = std::make_unique<UnixListener>(config_.daemon.socket);
}

void ClientHub::start(HelloMaker hello, LineHandler on_line) {
    if (!listener_) open();
    hello_ = std::move(hello);
    on_line_ = std::move(on_line);
    loop_.watch(listener_->fd(), [this] { accept_clients(); });
    loop_.on_tagged([this](std::uint64_t id, std::uint32_t events) { on_client(id, events); });
}

const std::string& ClientHub::path() const {
    static const std::string none;
    return listener_ ? listener_->path() : none;
}

std::uint64_t ClientHub::dropped() const {
    std::uint64_t n = 0;
    for (const auto& [id, c] : clients_)
        n += c->dropped_total();
    return n;
}

ClientConnection* ClientHub::find(std::uint64_t id) {
    auto it = clients_.find(id);
    return it == clients_.end() ? nullptr : it->second.get();
}

void ClientHub::broadcast(protocol::TopicMask topics, double t_s, const BodyMaker& body,
                          std::optional<std::uint64_t> sample_index) {
    std::string made;
    bool have = false;
    for (auto& [id, c] : clients_) {
        if (!(c->topics & topics)) continue;
        if (sample_index && *sample_index % static_cast<std::uint64_t>(c->decimation) != 0)
            continue;
        if (!have) {
            made = body();
            have = true;
        }
        c->send_event(made, t_s);
    }
}

void ClientHub::send(ClientConnection& c, const protocol::json& message) {
    c.send_always(message, plant_t_s_);
}

void ClientHub::flush_all() {
    std::vector<std::uint64_t> gone;
    for (auto& [id, c] : clients_) {
        if ((c->wants_write() && !c->epollout && !c->flush()) || c->finished())
            gone.push_back(id);
        else
            update_epoll(*c);
    }
    for (auto id : gone)
        close_client(id, "the peer closed its end");
}

void ClientHub::close() {
    for (auto& [id, c] : clients_)
        (void)c->flush();
    clients_.clear();
    if (listener_) {
        listener_->close();
        spdlog::info("socket {} removed", listener_->path());
    }
}

void ClientHub::accept_clients() {
    const auto& limits = config_.daemon.clients;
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
        if (static_cast<int>(clients_.size()) >= limits.max_clients || !peer) {
            // Told why, best effort, then closed: the limit protects everyone else.
            const std::string why = peer ? "too many clients (daemon.clients.max_clients = " +
                                               std::to_string(limits.max_clients) + ")"
                                         : "the peer's credentials cannot be read";
            const std::string line =
                protocol::encode_message({{"type", "refused"}, {"reason", why}}, 1, plant_t_s_);
            (void)::send(fd, line.data(), line.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
            ::close(fd);
            ++refused_;
            if (monotonic_s() - last_refusal_log_s_ > 10.0) {  // a storm must not flood the log
                last_refusal_log_s_ = monotonic_s();
                spdlog::warn("client refused: {} ({} refused so far)", why, refused_);
            }
            continue;
        }
        const std::uint64_t id = EventLoop::first_tag + next_client_++;
        auto c = std::make_unique<ClientConnection>(
            fd, id, std::move(*peer), static_cast<std::size_t>(limits.max_line_bytes),
            static_cast<std::size_t>(limits.queue_messages));
        c->decimation = config_.daemon.estimate_decimation;
        if (const int b = limits.socket_buffer_bytes; b > 0)
            setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &b, sizeof b);
        if (!loop_.add(fd, id, EPOLLIN | EPOLLRDHUP)) {
            spdlog::warn("epoll_ctl for a client: {}", std::system_category().message(errno));
            continue;
        }
        ++served_;
        spdlog::debug("client {} connected: {}", id, c->who());
        send(*c, hello_());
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

void ClientHub::on_client(std::uint64_t id, std::uint32_t events) {
    auto it = clients_.find(id);
    if (it == clients_.end()) return;
    ClientConnection& c = *it->second;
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
            on_line_(c, lines[i]);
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

void ClientHub::update_epoll(ClientConnection& c) {
    const bool want_out = c.wants_write();
    const bool want_in = !c.input_paused() && !c.peer_closed();
    if (want_out == c.epollout && want_in == c.epollin) return;
    const std::uint32_t events =
        (want_in ? (EPOLLIN | EPOLLRDHUP) : 0u) | (want_out ? EPOLLOUT : 0u);
    if (loop_.modify(c.fd(), c.id(), events)) {
        c.epollout = want_out;
        c.epollin = want_in;
    }
}

void ClientHub::close_client(std::uint64_t id, const char* why) {
    auto it = clients_.find(id);
    if (it == clients_.end()) return;
    spdlog::debug("client {} closed: {} ({} messages sent, {} dropped)", id, why,
                  it->second->sent_messages(), it->second->dropped_total());
    loop_.remove(it->second->fd());
    clients_.erase(it);
}

}  // namespace leakd::daemon
