#pragma once
// `leakctl fleet`'s broker side: subscribes to the retained `state` and `status` of every
// pipeline and gathers them into a FleetTable (docs/fleet.md "The fleet view").

#include <stdexcept>
#include <string>

#include "leakd/ctl/fleet.hpp"

namespace leakd::ctl {

struct BrokerOptions {
    std::string host = "localhost";
    int port = 1883;
    std::string prefix = "leakd";
    std::string username, password, ca_file;
    double timeout_s = 5.0;  ///< to connect and to receive the retained messages
    double quiet_s = 0.5;    ///< after the subscription, this long without a message ends it
};

struct BrokerError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Parses "HOST[:PORT]" into `o` (host, port). Throws std::invalid_argument.
void parse_broker(const std::string& text, BrokerOptions& o);
/// The retained messages the broker holds under the prefix. Throws BrokerError when it cannot
/// connect or is refused, naming the broker.
FleetTable read_fleet(const BrokerOptions& o);

}  // namespace leakd::ctl
