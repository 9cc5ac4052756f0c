#pragma once
// A number as the log and the replies spell it: shortest of %g ("0.118", "300").

#include <cstdio>
#include <string>

namespace leakd::daemon {

inline std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

}  // namespace leakd::daemon
