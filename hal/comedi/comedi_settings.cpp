// The comedi driver's keys of `daq:` (comedi_settings.hpp).

#include "leakd/hal/comedi_settings.hpp"

#include <sstream>

namespace leakd::hal {
namespace {

/// Comedi's INSN_WAIT refuses waits of 100 µs or more (comedi_fops.c, parse_insn).
constexpr double max_settle_s = 100e-6;

void read(common::YamlMap& m, common::DaqConfig& daq, const common::DaqReadContext& context) {
    ComediSettings s;
    s.device = m.string("device", s.device);
    if (s.device.empty()) m.fail("device", "must not be empty");
    s.settle_s = m.number("settle_s", 0.0, common::Range{0.0, max_settle_s, false, true});
    if (s.settle_s >= context.sample_period_s) {
        std::ostringstream period;
        period.precision(6);
        period << context.sample_period_s;
        m.fail("settle_s", "must be shorter than the sample period " + period.str() + " s");
    }
    s.lock = m.boolean("lock", true);
    s.calibration_file =
        common::resolve_config_path(context.config_file, m.string("calibration_file", ""));
    s.require_calibration = m.boolean("require_calibration", false);
    daq.driver_settings[ComediSettings::driver] = s;
}

}  // namespace

common::DaqDriverReader comedi_settings_reader() {
    return {ComediSettings::driver, common::BoardConfig{}, read, {}};
}

}  // namespace leakd::hal
