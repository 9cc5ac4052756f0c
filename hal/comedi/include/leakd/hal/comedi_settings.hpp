#pragma once
// The comedi driver's own keys of `daq:` (docs/configuration.md): the device, the settling time
// between selecting a channel and converting, locking and calibration.

#include <string>

#include "leakd/config/daq_drivers.hpp"

namespace leakd::hal {

struct ComediSettings {
    static constexpr const char* driver = "comedi";

    std::string device = "/dev/comedi0";
    double settle_s = 0.0;  ///< wait between selecting a channel and converting (0 = none)
    bool lock = true;       ///< comedi_lock the subdevices used
    /// Comedi calibration file (comedi_calibrate / comedi_soft_calibrate); empty: comedilib's
    /// default path for the device. Soft-calibrated subdevices always need it; for
    /// hardware-calibrated ones it is applied when present, and required when
    /// `require_calibration` is set (docs/operations.md, "Calibrating the DAQ board").
    std::string calibration_file;
    bool require_calibration = false;
};

/// The reader of these keys, with the PCI-6014's size as the default board.
[[nodiscard]] common::DaqDriverReader comedi_settings_reader();

}  // namespace leakd::hal
