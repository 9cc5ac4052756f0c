#pragma once
// leakctl's side of the socket: connect, read the hello, send requests, read messages one line
// at a time with a timeout. Every failure to reach leakd is an Unreachable naming the socket.

#include <optional>
#include <stdexcept>
#include <string>

#include "leakd/protocol/protocol.hpp"

namespace leakd::ctl {

/// leakd cannot be reached (exit code 3): the message names the socket path.
class Unreachable : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class Connection {
  public:
    /// Connects and reads the hello. Throws Unreachable.
    Connection(const std::string& socket_path, double timeout_s);
    ~Connection();
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;

    [[nodiscard]] const protocol::json& hello() const { return hello_; }
    [[nodiscard]] const std::string& path() const { return path_; }

    void send(const std::string& line);
    /// The next message; nullopt when none came within `timeout_s` (negative: wait forever).
    /// Throws Unreachable when leakd closed the connection.
    std::optional<protocol::json> next(double timeout_s);
    /// The raw line of the last message next() returned (for --json).
    [[nodiscard]] const std::string& last_line() const { return last_line_; }
    /// Sends a command and waits for its reply (events meanwhile are skipped). Throws
    /// Unreachable on timeout or when the connection closes.
    protocol::json request(const protocol::Command& command, double timeout_s);

  private:
    std::string path_;
    int fd_ = -1;
    std::string buffer_;
    std::string last_line_;
    protocol::json hello_;
    int next_id_ = 1;
};

/// The socket leakctl uses: --socket, else $LEAKD_SOCKET, else the default of docs/protocol.md.
std::string socket_path(const std::string& option);
/// The socket of the instance `name` of leakd@.service: /run/leakd-NAME/leakd.sock
/// (docs/fleet.md "Instances"). Throws std::invalid_argument for a name that is not one path
/// component of letters, digits, '-', '_' and '.' (and not beginning with '.').
std::string instance_socket_path(const std::string& name);

}  // namespace leakd::ctl
