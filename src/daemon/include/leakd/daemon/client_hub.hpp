#pragma once
// The socket's clients: the listening socket, accepting (within daemon.clients.max_clients,
// the others told why and closed), reading their lines (each handed to the line handler, an
// over-long one answered here), writing without blocking, closing, and the one broadcast of
// an event to every subscribed client. What a line means is the command desk's business
// (command_desk.hpp), what the events are the socket sink's (socket_sink.hpp).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "leakd/config/config.hpp"
#include "leakd/daemon/client_connection.hpp"
#include "leakd/daemon/event_loop.hpp"
#include "leakd/daemon/unix_listener.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::daemon {

class ClientHub {
  public:
    using LineHandler = std::function<void(ClientConnection&, const std::string&)>;
    using HelloMaker = std::function<protocol::json()>;
    using BodyMaker = std::function<std::string()>;

    /// `config` is the supervisor's running configuration (its client limits apply at once
    /// after a reload).
    ClientHub(const common::Config& config, EventLoop& loop);
    ~ClientHub();
    ClientHub(const ClientHub&) = delete;
    ClientHub& operator=(const ClientHub&) = delete;

    /// Binds the socket; throws std::runtime_error naming the path.
    void open();
    /// Serves through `loop` from now on: each client is greeted with `hello()` and each of
    /// its lines goes to `on_line`.
    void start(HelloMaker hello, LineHandler on_line);

    /// Queues an event for every client subscribed to any of `topics`. With `sample_index`
    /// (the estimate of a cycle), only for those whose decimation takes that sample. `body`
    /// is made at most once, and only when some client takes it.
    void broadcast(protocol::TopicMask topics, double t_s, const BodyMaker& body,
                   std::optional<std::uint64_t> sample_index = std::nullopt);
    void broadcast(protocol::TopicMask topics, double t_s, const std::string& body) {
        broadcast(topics, t_s, [&] { return body; });
    }
    /// A reply or notice for one client (never dropped), stamped with the plant time.
    void send(ClientConnection& c, const protocol::json& message);
    /// nullptr when that client has gone.
    ClientConnection* find(std::uint64_t id);

    /// Writes what the clients' queues hold and closes those that are gone or done.
    void flush_all();
    /// Shutdown: what is queued goes out (as far as the sockets take it), the clients are
    /// closed and the socket file removed.
    void close();

    /// The plant time of the latest snapshot: the t_s of replies and notices.
    void set_plant_time(double t_s) { plant_t_s_ = t_s; }
    [[nodiscard]] double plant_time() const { return plant_t_s_; }
    [[nodiscard]] std::size_t count() const { return clients_.size(); }
    [[nodiscard]] std::uint64_t served() const { return served_; }
    [[nodiscard]] std::uint64_t dropped() const;
    [[nodiscard]] const std::string& path() const;

  private:
    void accept_clients();
    void on_client(std::uint64_t id, std::uint32_t events);
    void update_epoll(ClientConnection& c);
    void close_client(std::uint64_t id, const char* why);

    const common::Config& config_;
    EventLoop& loop_;
    std::unique_ptr<UnixListener> listener_;
    HelloMaker hello_;
    LineHandler on_line_;
    std::map<std::uint64_t, std::unique_ptr<ClientConnection>> clients_;
    std::uint64_t next_client_ = 1, served_ = 0, refused_ = 0;
    double last_refusal_log_s_ = -1e300;
    double plant_t_s_ = 0.0;
};

}  // namespace leakd::daemon
