#include "leakd/daemon/modbus_allow_list.hpp"

#include <algorithm>
#include <arpa/inet.h>
#include <cstdio>
#include <cstring>
#include <netinet/in.h>

namespace leakd::daemon {
namespace {

/// The peer's address bytes (4 or 16) and family; v4-mapped IPv6 as IPv4.
bool peer_bytes(const sockaddr_storage& peer, bool& v6, std::array<std::uint8_t, 16>& out) {
    if (peer.ss_family == AF_INET) {
        const auto& a = reinterpret_cast<const sockaddr_in&>(peer);
        v6 = false;
        std::memcpy(out.data(), &a.sin_addr, 4);
        return true;
    }
    if (peer.ss_family == AF_INET6) {
        const auto& a = reinterpret_cast<const sockaddr_in6&>(peer);
        if (IN6_IS_ADDR_V4MAPPED(&a.sin6_addr)) {
            v6 = false;
            std::memcpy(out.data(), a.sin6_addr.s6_addr + 12, 4);
        } else {
            v6 = true;
            std::memcpy(out.data(), a.sin6_addr.s6_addr, 16);
        }
        return true;
    }
    return false;
}

}  // namespace

ModbusAllowList::ModbusAllowList(const std::vector<std::string>& entries) {
    for (const auto& entry : entries) {
        const auto slash = entry.find('/');
        const std::string address = entry.substr(0, slash);
        Prefix p;
        if (::inet_pton(AF_INET, address.c_str(), p.bytes.data()) == 1) {
            p.v6 = false;
            p.bits = 32;
        } else if (::inet_pton(AF_INET6, address.c_str(), p.bytes.data()) == 1) {
            p.v6 = true;
            p.bits = 128;
        } else {
            continue;
        }
        if (slash != std::string::npos) {
            const std::string bits = entry.substr(slash + 1);
            if (bits.empty() || bits.size() > 3 ||
                bits.find_first_not_of("0123456789") != std::string::npos)
                continue;
            p.bits = std::min(p.bits, std::stoi(bits));
        }
        prefixes_.push_back(p);
    }
}

bool ModbusAllowList::allows(const sockaddr_storage& peer) const {
    bool v6 = false;
    std::array<std::uint8_t, 16> bytes{};
    if (!peer_bytes(peer, v6, bytes)) return false;
    for (const auto& p : prefixes_) {
        if (p.v6 != v6) continue;
        const int whole = p.bits / 8;
        const int rest = p.bits % 8;
        if (!std::equal(bytes.begin(), bytes.begin() + whole, p.bytes.begin())) continue;
        if (rest != 0) {
            const auto mask = static_cast<std::uint8_t>(0xff << (8 - rest));
            if ((bytes[whole] & mask) != (p.bytes[whole] & mask)) continue;
        }
        return true;
    }
    return false;
}

std::string address_text(const sockaddr_storage& peer) {
    // snprintf, not string concatenation: g++ 12's -Wrestrict misfires on the latter here.
    char text[INET6_ADDRSTRLEN] = {};
    char out[INET6_ADDRSTRLEN + 16] = "?";
    if (peer.ss_family == AF_INET) {
        const auto& a = reinterpret_cast<const sockaddr_in&>(peer);
        ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
        std::snprintf(out, sizeof out, "%s:%u", text, unsigned{ntohs(a.sin_port)});
    } else if (peer.ss_family == AF_INET6) {
        const auto& a = reinterpret_cast<const sockaddr_in6&>(peer);
        const bool v4 = IN6_IS_ADDR_V4MAPPED(&a.sin6_addr);
        if (v4)
            ::inet_ntop(AF_INET, a.sin6_addr.s6_addr + 12, text, sizeof text);
        else
            ::inet_ntop(AF_INET6, &a.sin6_addr, text, sizeof text);
        std::snprintf(out, sizeof out, v4 ? "%s:%u" : "[%s]:%u", text,
                      unsigned{ntohs(a.sin6_port)});
    }
    return out;
}

}  // namespace leakd::daemon
