#include "leakd/ctl/connection.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <sys/un.h>
#include <system_error>
#include <unistd.h>

namespace leakd::ctl {
namespace {

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

std::string socket_path(const std::string& option) {
    if (!option.empty()) return option;
    if (const char* env = std::getenv("LEAKD_SOCKET"); env && *env) return env;
    return protocol::default_socket_path;
}

std::string instance_socket_path(const std::string& name) {
    const bool ok = !name.empty() && name[0] != '.' && name.size() <= 64 &&
                    std::all_of(name.begin(), name.end(), [](char c) {
                        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                               (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
                    });
    if (!ok)
        throw std::invalid_argument("'" + name +
                                    "' is not an instance name (letters, digits, '-', '_', '.'; "
                                    "at most 64; the NAME of leakd@NAME.service)");
    // leakd@.service's RuntimeDirectory=leakd-%i and --socket (packaging/systemd).
    return "/run/leakd-" + name + "/leakd.sock";
}

Connection::Connection(const std::string& socket_path, double timeout_s) : path_(socket_path) {
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (path_.size() >= sizeof a.sun_path)
        throw Unreachable("leakd is not reachable: the socket path " + path_ + " is too long");
    std::memcpy(a.sun_path, path_.c_str(), path_.size() + 1);
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0)
        throw Unreachable(std::string("socket(): ") + std::system_category().message(errno));
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        const int e = errno;
        ::close(fd_);
        fd_ = -1;
        std::string hint;
        if (e == ENOENT || e == ECONNREFUSED) hint = " (is leakd running?)";
        if (e == EACCES) hint = " (permission: are you in the socket's group?)";
        throw Unreachable("leakd is not running or not reachable at " + path_ + ": " +
                          std::system_category().message(e) + hint);
    }
    const auto h = next(timeout_s);
    if (!h)
        throw Unreachable("leakd at " + path_ + " sent no hello within " +
                          std::to_string(timeout_s) + " s");
    if ((*h)["type"] == "refused")
        throw Unreachable("leakd at " + path_ + " refused the connection: " +
                          h->value("reason", std::string("no reason given")));
    if ((*h)["type"] != "hello")
        throw Unreachable("leakd at " + path_ + " did not greet with hello but " + last_line_);
    hello_ = *h;
}

Connection::~Connection() {
    if (fd_ >= 0) ::close(fd_);
}

void Connection::send(const std::string& line) {
    std::size_t done = 0;
    while (done < line.size()) {
        const ssize_t n = ::send(fd_, line.data() + done, line.size() - done, MSG_NOSIGNAL);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw Unreachable("leakd at " + path_ +
                              " closed the connection: " + std::system_category().message(errno));
        }
        done += static_cast<std::size_t>(n);
    }
}

std::optional<protocol::json> Connection::next(double timeout_s) {
    const double deadline = now_s() + timeout_s;
    for (;;) {
        const auto nl = buffer_.find('\n');
        if (nl != std::string::npos) {
            last_line_ = buffer_.substr(0, nl);
            buffer_.erase(0, nl + 1);
            if (auto m = protocol::parse_message(last_line_)) return m;
            continue;  // not a message: skipped
        }
        int wait_ms = -1;
        if (timeout_s >= 0) {
            const double left = deadline - now_s();
            if (left <= 0) return std::nullopt;
            wait_ms = static_cast<int>(left * 1000) + 1;
        }
        pollfd p{fd_, POLLIN, 0};
        const int rc = ::poll(&p, 1, wait_ms);
        if (rc < 0) {
            if (errno == EINTR) continue;
            throw Unreachable(std::string("poll: ") + std::system_category().message(errno));
        }
        if (rc == 0) continue;  // the deadline check above ends it
        char buf[65536];
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw Unreachable("leakd at " + path_ + " closed the connection");
        buffer_.append(buf, static_cast<std::size_t>(n));
    }
}

protocol::json Connection::request(const protocol::Command& command, double timeout_s) {
    const int id = next_id_++;
    send(protocol::encode_request(id, command));
    const double deadline = now_s() + timeout_s;
    for (;;) {
        const double left = deadline - now_s();
        auto m = left > 0 ? next(left) : std::nullopt;
        if (!m)
            throw Unreachable("leakd at " + path_ + " did not answer '" +
                              std::string(protocol::command_name(command)) + "' within " +
                              std::to_string(static_cast<int>(timeout_s)) + " s");
        if ((*m)["type"] == "reply" && (*m)["id"] == id) return *m;
    }
}

}  // namespace leakd::ctl
