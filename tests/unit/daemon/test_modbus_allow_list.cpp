// Who may write the coils: addresses and prefixes, IPv4, IPv6 and IPv4 on an IPv6 socket.

#include <arpa/inet.h>
#include <cstring>
#include <netinet/in.h>

#include <gtest/gtest.h>

#include "leakd/daemon/modbus_allow_list.hpp"

using leakd::daemon::address_text;
using leakd::daemon::ModbusAllowList;

namespace {

sockaddr_storage v4(const char* a, int port = 502) {
    sockaddr_storage s{};
    auto& in = reinterpret_cast<sockaddr_in&>(s);
    in.sin_family = AF_INET;
    in.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, a, &in.sin_addr);
    return s;
}

sockaddr_storage v6(const char* a, int port = 502) {
    sockaddr_storage s{};
    auto& in = reinterpret_cast<sockaddr_in6&>(s);
    in.sin6_family = AF_INET6;
    in.sin6_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET6, a, &in.sin6_addr);
    return s;
}

TEST(ModbusAllowList, AddressesAndPrefixes) {
    const ModbusAllowList list({"192.0.2.10", "10.1.0.0/16", "172.16.0.0/12", "2001:db8::/32"});
    EXPECT_TRUE(list.allows(v4("192.0.2.10")));
    EXPECT_FALSE(list.allows(v4("192.0.2.11")));
    EXPECT_TRUE(list.allows(v4("10.1.255.3")));
    EXPECT_FALSE(list.allows(v4("10.2.0.1")));
    EXPECT_TRUE(list.allows(v4("172.31.0.1")));  // /12: a prefix that is not whole bytes
    EXPECT_FALSE(list.allows(v4("172.32.0.1")));
    EXPECT_TRUE(list.allows(v6("2001:db8:1::5")));
    EXPECT_FALSE(list.allows(v6("2001:db9::5")));
    EXPECT_TRUE(list.allows(v6("::ffff:10.1.2.3")));  // IPv4 on a dual-stack socket
    EXPECT_FALSE(list.allows(v6("::ffff:10.2.2.3")));
}

TEST(ModbusAllowList, EmptyAllowsNobody) {
    const ModbusAllowList list({});
    EXPECT_TRUE(list.empty());
    EXPECT_FALSE(list.allows(v4("127.0.0.1")));
    EXPECT_TRUE(ModbusAllowList({"0.0.0.0/0"}).allows(v4("203.0.113.9")));
}

TEST(ModbusAllowList, AddressText) {
    EXPECT_EQ(address_text(v4("192.0.2.10", 50122)), "192.0.2.10:50122");
    EXPECT_EQ(address_text(v6("2001:db8::1", 7)), "[2001:db8::1]:7");
    EXPECT_EQ(address_text(v6("::ffff:10.1.2.3", 9)), "10.1.2.3:9");
}

}  // namespace
