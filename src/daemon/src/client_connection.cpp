#include "leakd/daemon/client_connection.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <sys/socket.h>
#include <unistd.h>

namespace leakd::daemon {

ClientConnection::ClientConnection(int fd, std::uint64_t id, PeerCredentials peer,
                                   std::size_t max_line, std::size_t queue_limit)
    : fd_(fd), id_(id), peer_(std::move(peer)), max_line_(max_line), queue_limit_(queue_limit) {}

ClientConnection::~ClientConnection() {
    if (fd_ >= 0) ::close(fd_);
}

std::string ClientConnection::who() const {
    return "uid " + std::to_string(peer_.uid) + " pid " + std::to_string(peer_.pid) + " (client " +
           std::to_string(id_) + ")";
}

ClientConnection::ReadStatus ClientConnection::read_available(std::size_t budget,
                                                              std::vector<std::string>& lines,
                                                              std::vector<Overlong>& overlong) {
    std::array<char, 16384> buf;  // NOLINT(cppcoreguidelines-pro-type-member-init): read() fills it
    std::size_t got = 0;
    while (got < budget) {
        const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
        if (n == 0) return ReadStatus::closed;
        if (n < 0) {
            if (errno == EINTR) continue;
            if (errno == EAGAIN || errno == EWOULDBLOCK) break;
            return ReadStatus::closed;
        }
        got += static_cast<std::size_t>(n);
        std::size_t start = 0;
        const std::size_t len = static_cast<std::size_t>(n);
        while (start < len) {
            const char* nl =
                static_cast<const char*>(std::memchr(buf.data() + start, '\n', len - start));
            const std::size_t end = nl ? static_cast<std::size_t>(nl - buf.data()) : len;
            if (discarding_) {
                discarded_ += end - start;
                if (nl) {
                    discarding_ = false;
                    discarded_ = 0;
                }
            } else {
                in_.append(buf.data() + start, end - start);
                if (in_.size() > max_line_) {
                    // Too long: answered once, then skipped to its newline.
                    overlong.push_back({lines.size(), in_.size()});
                    in_.clear();
                    in_.shrink_to_fit();
                    discarding_ = !nl;
                } else if (nl) {
                    if (!in_.empty() && in_.back() == '\r') in_.pop_back();
                    if (!in_.empty()) lines.push_back(std::move(in_));
                    in_.clear();
                }
            }
            start = end + 1;
        }
    }
    return ReadStatus::open;
}

bool ClientConnection::send_event(std::string_view body, double t_s) {
    if (peer_closed_) return false;  // it has said goodbye: its replies only
    if (queue_.size() >= queue_limit_) {
        ++dropped_pending_;
        ++dropped_total_;
        return false;
    }
    maybe_tell_dropped(t_s);
    queue_.push_back(protocol::frame_message(body, ++seq_, t_s));
    return true;
}

void ClientConnection::send_always(const protocol::json& message, double t_s) {
    queue_.push_back(protocol::encode_message(message, ++seq_, t_s));
}

void ClientConnection::maybe_tell_dropped(double t_s) {
    if (dropped_pending_ == 0 || queue_.size() >= queue_limit_) return;
    queue_.push_back(protocol::encode_message(
        protocol::dropped_message(dropped_pending_, dropped_total_), ++seq_, t_s));
    dropped_pending_ = 0;
}

bool ClientConnection::flush() {
    while (!queue_.empty()) {
        const std::string& m = queue_.front();
        const ssize_t n = ::send(fd_, m.data() + front_sent_, m.size() - front_sent_,
                                 MSG_DONTWAIT | MSG_NOSIGNAL);
        if (n < 0) {
            if (errno == EINTR) continue;
            if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
            return false;
        }
        front_sent_ += static_cast<std::size_t>(n);
        if (front_sent_ == m.size()) {
            queue_.pop_front();
            front_sent_ = 0;
            ++sent_;
        }
    }
    return true;
}

}  // namespace leakd::daemon
