#pragma once
// A connection to leakd's socket for the HIL tests. The socket file appears at bind(), a moment
// before listen(): a connect is refused until then (a sanitizer build widens the moment), so a
// refusal is retried.

#include <cerrno>
#include <chrono>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <thread>
#include <unistd.h>

namespace leakd::hil {

/// A connected stream socket (close-on-exec), or -1.
inline int connect_unix(const std::string& path, double timeout_s = 10.0) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path.copy(a.sun_path, sizeof a.sun_path - 1);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        if (errno != ECONNREFUSED || std::chrono::steady_clock::now() > end) {
            ::close(fd);
            return -1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return fd;
}

}  // namespace leakd::hil
