#pragma once
// The DAQ drivers a program is linked with, by the name `daq.driver` gives. Each driver's folder
// (hal/comedi, hal/sim, hal/replay) provides its entry: its name, the reader of its own keys of
// `daq:` and its factory. A program registers its drivers once, before it reads a
// configuration, with register_linked_drivers(): generated for each program by
// leakd_register_drivers() (hal/driver_registration.cmake) from the list in hal/CMakeLists.txt,
// so that no driver depends on a static initialiser the linker may drop.

#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "leakd/config/config.hpp"
#include "leakd/config/daq_drivers.hpp"
#include "leakd/hal/daq.hpp"

namespace leakd::hal {

struct Driver {
    /// Its name, its board's default size and the reader of its keys of `daq:`.
    common::DaqDriverReader settings;
    /// Builds the driver for a loaded configuration (Daq::configure() not yet called). Throws
    /// ConfigError when the configuration lacks what the driver needs (a scenario, a recording).
    std::function<std::unique_ptr<Daq>(const common::Config&)> create;
    /// What `leakd --print-config` adds after the driver's name (", device /dev/comedi0");
    /// empty: nothing.
    std::function<std::string(const common::Config&)> describe;
    /// Sets the file the driver plays, given on the command line (leakd --scenario for sim,
    /// leaksim replay --input for replay); empty: the driver plays no file.
    std::function<void(common::Config&, const std::string& path)> set_input;
};

/// Registers a driver, and its keys with the configuration loader; one of the same name is
/// replaced. Not synchronised: register before any thread or configuration exists.
void register_driver(Driver driver);
/// The registered driver of that name, or nullptr.
[[nodiscard]] const Driver* find_driver(std::string_view name);
/// The driver config.daq.driver names, built but not configured. Throws ConfigError (key
/// daq.driver) when this program was not linked with it, and the driver's own ConfigError.
std::unique_ptr<Daq> make_daq(const common::Config& config);
/// The driver's part of the configuration report (Driver::describe), empty when it has none.
[[nodiscard]] std::string describe_driver(const common::Config& config);

/// Registers the drivers the program is linked with; defined by the source that
/// leakd_register_drivers() generates for the program.
void register_linked_drivers();

}  // namespace leakd::hal
