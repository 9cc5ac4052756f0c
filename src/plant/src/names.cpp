// Names of the plant's enumerations, as written in scenarios.

#include "leakd/plant/scenario.hpp"

namespace leakd::plant {

std::string_view fault_kind_name(FaultKind k) {
    switch (k) {
        case FaultKind::none:
            return "none";
        case FaultKind::open_loop:
            return "open_loop";
        case FaultKind::short_circuit:
            return "short";
        case FaultKind::stuck:
            return "stuck";
        case FaultKind::spike:
            return "spike";
        case FaultKind::drift:
            return "drift";
    }
    return "?";
}

}  // namespace leakd::plant
