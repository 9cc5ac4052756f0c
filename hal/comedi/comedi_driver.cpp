// The comedi driver's registry entry (comedi_driver.hpp).

#include "leakd/hal/comedi_driver.hpp"

#include "leakd/hal/comedi_daq.hpp"
#include "leakd/hal/comedi_settings.hpp"

namespace leakd::hal {

Driver comedi_driver() {
    return {comedi_settings_reader(),
            [](const common::Config& c) { return std::make_unique<ComediDaq>(c.daq); },
            [](const common::Config& c) {
                return ", device " + c.daq.settings<ComediSettings>().device;
            },
            {}};
}

}  // namespace leakd::hal
