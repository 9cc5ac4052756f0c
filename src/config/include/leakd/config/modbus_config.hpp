#pragma once
// The `modbus:` section: leakd's Modbus TCP server for SCADA and HMIs (docs/scada.md). Off by
// default; every key has the default written here. Loaded by src/config/src/modbus_config.cpp.

#include <cstdint>
#include <string>
#include <vector>

namespace leakd::common {

/// How a float32 is split over two 16-bit registers.
enum class FloatWordOrder : std::uint8_t {
    high_first,  ///< "big": the high word at the lower address (ABCD, Modbus' own order)
    low_first,   ///< "little": the low word first (CDAB, "word swapped")
};

struct ModbusConfig {
    bool enabled = false;
    std::string listen = "127.0.0.1";  ///< a numeric IPv4 or IPv6 address
    int port = 1502;                   ///< 0: any free port (tests); 502 needs the capability
    int unit_id = 1;                   ///< the unit identifier answered (and 255)
    int max_clients = 8;               ///< beyond: accepted and closed at once
    double idle_timeout_s = 60.0;      ///< a client without a complete request this long: closed
    FloatWordOrder float_word_order = FloatWordOrder::high_first;
    /// The image is flagged stale when its newest cycle is older than this many periods.
    double stale_after_periods = 3.0;
    bool allow_commands = false;  ///< coil writes (ack, rearm, valve tests) at all
    /// Client addresses or prefixes ("192.0.2.10", "10.1.0.0/16", "::1") that may write coils.
    std::vector<std::string> allow_from;
    bool allow_valve_tests = false;  ///< the valve test coils (and daemon.valve_tests.allowed)
};

}  // namespace leakd::common
