#pragma once
// The listening Unix socket: created with the configured mode and group, refused when
// another leakd answers on the same path, a stale socket file replaced, removed on close.

#include <string>
#include <sys/types.h>

#include "leakd/config/daemon_config.hpp"

namespace leakd::daemon {

class UnixListener {
  public:
    /// Binds and listens (non-blocking, close-on-exec). Throws std::runtime_error naming the
    /// path and the reason.
    explicit UnixListener(const common::SocketConfig& config);
    ~UnixListener();
    UnixListener(const UnixListener&) = delete;
    UnixListener& operator=(const UnixListener&) = delete;

    [[nodiscard]] int fd() const { return fd_; }
    [[nodiscard]] const std::string& path() const { return path_; }
    /// Closes the socket and removes its file (idempotent).
    void close();

  private:
    std::string path_;
    int fd_ = -1;
    dev_t dev_ = 0;
    ino_t ino_ = 0;
};

}  // namespace leakd::daemon
