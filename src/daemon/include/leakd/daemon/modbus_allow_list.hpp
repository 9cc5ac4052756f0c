#pragma once
// Who may write the Modbus coils (docs/scada.md "Commands"): client addresses and prefixes
// (`modbus.allow_from`), IPv4 and IPv6; an IPv4 client on an IPv6 socket (::ffff:a.b.c.d) is
// matched as IPv4.

#include <array>
#include <cstdint>
#include <string>
#include <sys/socket.h>
#include <vector>

namespace leakd::daemon {

class ModbusAllowList {
  public:
    /// The entries as the configuration reader checked them ("10.1.0.0/16", "::1"); an entry
    /// that does not parse is left out (the reader refuses it first).
    explicit ModbusAllowList(const std::vector<std::string>& entries);
    [[nodiscard]] bool allows(const sockaddr_storage& peer) const;
    [[nodiscard]] bool empty() const { return prefixes_.empty(); }

  private:
    struct Prefix {
        bool v6 = false;
        std::array<std::uint8_t, 16> bytes{};
        int bits = 0;
    };
    std::vector<Prefix> prefixes_;
};

/// "192.0.2.10:50122" or "[2001:db8::1]:50122", for the log.
std::string address_text(const sockaddr_storage& peer);

}  // namespace leakd::daemon
