// The registered drivers' readers of `daq:` (daq_drivers.hpp).

#include "leakd/config/daq_drivers.hpp"

#include <filesystem>
#include <utility>

namespace leakd::common {
namespace {

std::vector<DaqDriverReader>& readers() {
    static std::vector<DaqDriverReader> r;
    return r;
}

}  // namespace

void register_daq_driver(DaqDriverReader reader) {
    for (auto& r : readers()) {
        if (r.name == reader.name) {
            r = std::move(reader);
            return;
        }
    }
    readers().push_back(std::move(reader));
}

const std::vector<DaqDriverReader>& daq_driver_readers() {
    return readers();
}

std::string resolve_config_path(const std::string& config_file, const std::string& p) {
    if (p.empty()) return p;
    const std::filesystem::path path(p);
    if (path.is_absolute()) return p;
    return (std::filesystem::path(config_file).parent_path() / path).lexically_normal().string();
}

}  // namespace leakd::common
