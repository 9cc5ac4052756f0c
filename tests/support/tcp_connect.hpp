#pragma once
// A raw TCP connection to a server on the loopback, for the tests that speak to leakd's Modbus
// server byte by byte (the libmodbus client would not send what they send).

#include <arpa/inet.h>
#include <cstdint>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace leakd::test {

/// A connected socket to 127.0.0.1:`port`, or -1. `rcvbuf` > 0: its receive buffer, set before
/// the connection so that the window stays that small (a client that reads slowly).
inline int tcp_connect_loopback(int port, int rcvbuf = 0) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return -1;
    if (rcvbuf > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

}  // namespace leakd::test
