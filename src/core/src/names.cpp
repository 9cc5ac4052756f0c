#include <array>

#include "leakd/core/estimate.hpp"
#include "leakd/core/sample.hpp"

namespace leakd::core {

std::string_view status_name(ChannelStatus s) {
    constexpr std::array<std::string_view, 9> names{"ok",    "saturated",    "open_loop",
                                                    "short", "daq_error",    "stuck",
                                                    "spike", "out_of_range", "not_finite"};
    const auto i = static_cast<std::size_t>(s);
    return i < names.size() ? names[i] : "unknown";
}

std::string_view state_name(EngineState s) {
    constexpr std::array<std::string_view, 5> names{"STARTING", "MONITORING", "LEAK", "ISOLATED",
                                                    "FAULT"};
    const auto i = static_cast<std::size_t>(s);
    return i < names.size() ? names[i] : "UNKNOWN";
}

}  // namespace leakd::core
