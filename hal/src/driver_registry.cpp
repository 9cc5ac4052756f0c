// The registered DAQ drivers (driver_registry.hpp).

#include "leakd/hal/driver_registry.hpp"

#include <utility>
#include <vector>

#include "leakd/config/config_error.hpp"

namespace leakd::hal {
namespace {

std::vector<Driver>& drivers() {
    static std::vector<Driver> d;
    return d;
}

}  // namespace

void register_driver(Driver driver) {
    common::register_daq_driver(driver.settings);
    for (auto& d : drivers()) {
        if (d.settings.name == driver.settings.name) {
            d = std::move(driver);
            return;
        }
    }
    drivers().push_back(std::move(driver));
}

const Driver* find_driver(std::string_view name) {
    for (const auto& d : drivers())
        if (d.settings.name == name) return &d;
    return nullptr;
}

std::unique_ptr<Daq> make_daq(const common::Config& config) {
    const Driver* d = find_driver(config.daq.driver);
    if (!d || !d->create)
        throw common::ConfigError(
            {config.path, 0, 0}, "daq.driver",
            "the " + config.daq.driver + " driver is not linked into this program");
    return d->create(config);
}

std::string describe_driver(const common::Config& config) {
    const Driver* d = find_driver(config.daq.driver);
    return d && d->describe ? d->describe(config) : std::string();
}

}  // namespace leakd::hal
