#pragma once
// One client of the socket: its credentials, the lines it sends (bounded in length: a longer
// line is answered with an error and skipped to its end, never a reason to disconnect), and a
// bounded queue of what leakd sends it, written without ever blocking. When the queue is full
// events are dropped and counted, and the client is told how many once there is room again;
// replies are never dropped: instead leakd stops reading from a client that lets replies pile
// up unread. A client that closes its sending end (shutdown(SHUT_WR), as `socat` does at the end
// of its input) still gets the replies to what it sent, and then the connection is closed.

#include <cstdint>
#include <deque>
#include <string>
#include <sys/types.h>
#include <vector>

#include "leakd/daemon/peer_credentials.hpp"
#include "leakd/protocol/protocol.hpp"

namespace leakd::daemon {

class ClientConnection {
  public:
    ClientConnection(int fd, std::uint64_t id, PeerCredentials peer, std::size_t max_line,
                     std::size_t queue_limit);
    ~ClientConnection();
    ClientConnection(const ClientConnection&) = delete;
    ClientConnection& operator=(const ClientConnection&) = delete;

    enum class ReadStatus { open, closed };
    /// An over-long line: where it came among the lines (its reply goes before that of
    /// lines[before], so that replies keep the order of the requests) and its length so far.
    struct Overlong {
        std::size_t before = 0;
        std::size_t bytes = 0;
    };
    /// Reads what is there (at most `budget` bytes); complete lines go to `lines`, and each
    /// over-long line gives one entry in `overlong`.
    ReadStatus read_available(std::size_t budget, std::vector<std::string>& lines,
                              std::vector<Overlong>& overlong);

    /// Queues a message (its body serialised once for every client; seq and t_s added here).
    /// Events are dropped when the queue is full; replies and notices never are.
    bool send_event(std::string_view body, double t_s);
    void send_always(const protocol::json& message, double t_s);

    /// Writes as much as the socket takes now. False when the peer is gone.
    bool flush();
    [[nodiscard]] bool wants_write() const { return !queue_.empty(); }
    /// The peer closed its sending end: nothing more is read from it, no more events are
    /// queued for it, and it is closed once what is queued (its replies) has been written.
    void mark_peer_closed() { peer_closed_ = true; }
    [[nodiscard]] bool peer_closed() const { return peer_closed_; }
    /// Half-closed and nothing more owed: no reply queued, none waiting for the loop (a
    /// valve, ack or rearm command's reply comes a cycle later).
    [[nodiscard]] bool finished() const { return peer_closed_ && queue_.empty() && in_flight == 0; }
    /// The client does not read its replies: stop reading its commands for now. Events never
    /// fill the queue beyond its limit, so only unread replies get it past the allowance.
    [[nodiscard]] bool input_paused() const {
        return queue_.size() >= queue_limit_ + reply_allowance;
    }
    static constexpr std::size_t reply_allowance = 64;

    [[nodiscard]] int fd() const { return fd_; }
    [[nodiscard]] std::uint64_t id() const { return id_; }
    [[nodiscard]] const PeerCredentials& peer() const { return peer_; }
    /// For the log: "uid 1000 pid 4242 (client 17)".
    [[nodiscard]] std::string who() const;
    [[nodiscard]] std::uint64_t dropped_total() const { return dropped_total_; }
    [[nodiscard]] std::uint64_t sent_messages() const { return sent_; }
    [[nodiscard]] std::size_t queued() const { return queue_.size(); }

    // Subscriptions and commands in flight (managed by the command desk).
    protocol::TopicMask topics = 0;
    int decimation = 1;
    int in_flight = 0;      ///< commands waiting for the real-time loop
    bool epollout = false;  ///< EPOLLOUT is armed
    bool epollin = true;    ///< EPOLLIN is armed

  private:
    void maybe_tell_dropped(double t_s);

    int fd_;
    std::uint64_t id_;
    PeerCredentials peer_;
    std::size_t max_line_;
    std::size_t queue_limit_;
    std::string in_;
    bool discarding_ = false;  ///< inside an over-long line, until its newline
    bool peer_closed_ = false;
    std::size_t discarded_ = 0;
    std::deque<std::string> queue_;
    std::size_t front_sent_ = 0;  ///< bytes of queue_.front() already written
    std::uint64_t seq_ = 0;
    std::uint64_t dropped_pending_ = 0, dropped_total_ = 0, sent_ = 0;
};

}  // namespace leakd::daemon
