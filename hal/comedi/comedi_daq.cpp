#include "leakd/hal/comedi_daq.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace leakd::hal {
namespace {

std::string comedi_error() {
    const int e = comedi_errno();
    return std::string(comedi_strerror(e)) + " (errno " + std::to_string(e) + ")";
}

unsigned aref_code(common::AnalogReference a) {
    switch (a) {
        case common::AnalogReference::ground:
            return AREF_GROUND;
        case common::AnalogReference::common:
            return AREF_COMMON;
        case common::AnalogReference::diff:
            return AREF_DIFF;
        case common::AnalogReference::other:
            return AREF_OTHER;
    }
    return AREF_GROUND;
}

int aref_flag(common::AnalogReference a) {
    switch (a) {
        case common::AnalogReference::ground:
            return SDF_GROUND;
        case common::AnalogReference::common:
            return SDF_COMMON;
        case common::AnalogReference::diff:
            return SDF_DIFF;
        case common::AnalogReference::other:
            return SDF_OTHER;
    }
    return SDF_GROUND;
}

/// The ranges a channel offers, for messages ("[-10, 10] V, [-5, 5] V").
std::string ranges_of(comedi_t* dev, unsigned subdev, unsigned chan) {
    std::ostringstream s;
    const int n = comedi_get_n_ranges(dev, subdev, chan);
    for (int r = 0; r < n; ++r) {
        const comedi_range* cr = comedi_get_range(dev, subdev, chan, static_cast<unsigned>(r));
        if (!cr) continue;
        s << (r ? ", " : "") << '[' << cr->min << ", " << cr->max << ']'
          << (cr->unit == UNIT_volt ? " V"
              : cr->unit == UNIT_mA ? " mA"
                                    : "");
    }
    return n > 0 ? s.str() : std::string("none");
}

/// comedilib's parsed calibration file, released on scope exit.
struct Calibration {
    comedi_calibration_t* cal = nullptr;
    std::string path;
    ~Calibration() {
        if (cal) comedi_cleanup_calibration(cal);
    }
};

/// The calibration file: the configured one, else comedilib's default path for the device.
void load_calibration(comedi_t* dev, const ComediSettings& c, Calibration& out) {
    if (!c.calibration_file.empty()) {
        out.path = c.calibration_file;
    } else if (char* p = comedi_get_default_calibration_path(dev)) {
        out.path = p;
        std::free(p);
    }
    if (out.path.empty() || ::access(out.path.c_str(), R_OK) != 0) return;
    out.cal = comedi_parse_calibration_file(out.path.c_str());
    if (!out.cal)
        throw DaqError("comedi: " + c.device + ": the calibration file " + out.path +
                       " cannot be parsed: " + comedi_error());
}

/// Polynomial evaluation as comedi_to_physical does it, for the AO direction, where the
/// result must be rounded and clipped to the DAC's codes before it becomes an lsampl_t.
double evaluate(const comedi_polynomial_t& p, double x) {
    double sum = 0.0, term = 1.0;
    for (unsigned i = 0; i <= p.order && i < COMEDI_MAX_NUM_POLYNOMIAL_COEFFICIENTS; ++i) {
        sum += p.coefficients[i] * term;
        term *= x - p.expansion_origin;
    }
    return sum;
}

}  // namespace

ComediDaq::ComediDaq(const common::DaqConfig& config)
    : config_(config), settings_(config.settings<ComediSettings>()) {
    if (config_.outputs.size() > max_outputs)
        throw DaqError("comedi: " + std::to_string(config_.outputs.size()) +
                       " outputs configured; at most " + std::to_string(max_outputs));
}

ComediDaq::~ComediDaq() {
    close();
}

void ComediDaq::close() noexcept {
    if (!dev_) return;
    // comedi_close releases the locks too.
    comedi_close(dev_);
    dev_ = nullptr;
}

bool ComediDaq::is_lost(int err) noexcept {
    // The driver detached (module unloaded, device unplugged or unconfigured).
    return err == ENODEV || err == ENXIO || err == EBADF || err == ESHUTDOWN;
}

void ComediDaq::configure() {
    close();
    const std::string& path = settings_.device;
    dev_ = comedi_open(path.c_str());
    if (!dev_) throw DaqError("comedi: cannot open " + path + ": " + comedi_error());
    // From here, a failure closes the device again.
    struct Closer {
        ComediDaq* d = nullptr;
        bool armed = true;
        ~Closer() {
            if (armed) d->close();
        }
    } closer{this};

    std::ostringstream desc;
    desc << path << ": " << comedi_get_driver_name(dev_) << " / " << comedi_get_board_name(dev_);

    ai_subdev_ = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AI, 0);
    if (ai_subdev_ < 0)
        throw DaqError("comedi: " + path + " (" + comedi_get_board_name(dev_) +
                       ") has no analog-input subdevice");
    ao_subdev_ = -1;
    if (!config_.outputs.empty()) {
        ao_subdev_ = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AO, 0);
        if (ao_subdev_ < 0)
            throw DaqError("comedi: " + path + " (" + comedi_get_board_name(dev_) +
                           ") has no analog-output subdevice, but " +
                           std::to_string(config_.outputs.size()) +
                           " valve outputs are configured");
    }

    Calibration cal;
    bool cal_loaded = false;
    auto setup = [&](int subdev, const char* kind, unsigned chan, const std::string& what,
                     const common::VoltageSpan& span, common::AnalogReference aref,
                     comedi_conversion_direction dir, Channel& ch) {
        const auto sd = static_cast<unsigned>(subdev);
        const std::string where = std::string(kind) + " subdevice " + std::to_string(subdev) +
                                  " channel " + std::to_string(chan) + " (" + what + ")";
        const int n = comedi_get_n_channels(dev_, sd);
        if (n < 0 || chan >= static_cast<unsigned>(n))
            throw DaqError("comedi: " + path + ": " + where +
                           " does not exist: the subdevice has " + std::to_string(std::max(n, 0)) +
                           " channels (0–" + std::to_string(std::max(n, 1) - 1) + ")");
        const int flags = comedi_get_subdevice_flags(dev_, sd);
        if (flags < 0) throw DaqError("comedi: " + path + ": " + where + ": " + comedi_error());
        if (!(flags & aref_flag(aref)))
            throw DaqError("comedi: " + path + ": " + where + " does not support aref " +
                           common::aref_name(aref));
        const int range = comedi_find_range(dev_, sd, chan, UNIT_volt, span.min_v, span.max_v);
        if (range < 0) {
            std::ostringstream s;
            s << "comedi: " << path << ": " << where << ": no range holds the configured span ["
              << span.min_v << ", " << span.max_v
              << "] V; the board offers: " << ranges_of(dev_, sd, chan);
            throw DaqError(s.str());
        }
        ch.chan = chan;
        ch.range = static_cast<unsigned>(range);
        ch.aref = aref_code(aref);
        ch.maxdata = comedi_get_maxdata(dev_, sd, chan);
        if (ch.maxdata == 0) throw DaqError("comedi: " + path + ": " + where + ": maxdata is 0");
        if (!cal_loaded) {
            load_calibration(dev_, settings_, cal);
            cal_loaded = true;
        }
        if (flags & SDF_SOFT_CALIBRATED) {
            // M-series style: the board is not trimmed; the host applies the polynomial.
            if (!cal.cal)
                throw DaqError("comedi: " + path + ": " + where +
                               " is soft-calibrated but there is no calibration file" +
                               (cal.path.empty() ? std::string() : " at " + cal.path) +
                               ": run comedi_soft_calibrate (docs/operations.md)");
            if (comedi_get_softcal_converter(sd, chan, ch.range, dir, cal.cal, &ch.poly) < 0)
                throw DaqError("comedi: " + path + ": " + where + ": " + cal.path +
                               " has no calibration for range " + std::to_string(ch.range) + ": " +
                               comedi_error());
        } else {
            // E-series style (PCI-6014): the caldacs trim the board; comedi_calibrate saved
            // their settings, which are lost at power-up, so they are written back here.
            if (cal.cal) {
                if (comedi_apply_parsed_calibration(dev_, sd, chan, ch.range, ch.aref, cal.cal) < 0)
                    throw DaqError("comedi: " + path + ": " + where + ": applying " + cal.path +
                                   " failed: " + comedi_error());
            } else if (settings_.require_calibration) {
                throw DaqError("comedi: " + path + ": no calibration file" +
                               (cal.path.empty() ? std::string() : " at " + cal.path) +
                               " and daq.require_calibration is set: run comedi_calibrate " +
                               "(docs/operations.md)");
            }
            if (comedi_get_hardcal_converter(dev_, sd, chan, ch.range, dir, &ch.poly) < 0)
                throw DaqError("comedi: " + path + ": " + where + ": " + comedi_error());
        }
        const comedi_range* cr = comedi_get_range(dev_, sd, chan, ch.range);
        desc << "\n  " << where << ": range " << ch.range << " [" << (cr ? cr->min : 0.0) << ", "
             << (cr ? cr->max : 0.0) << "] V, " << ch.maxdata + 1ull << " codes, aref "
             << common::aref_name(aref) << ", "
             << (flags & SDF_SOFT_CALIBRATED ? "soft calibration " + cal.path
                 : cal.cal                   ? "hardware calibration " + cal.path
                                             : std::string("uncalibrated (no calibration file)"));
    };

    for (std::size_t i = 0; i < max_ai_inputs; ++i) {
        const bool temperature = i >= input_count;
        const common::DaqInputConfig* in = nullptr;
        if (!temperature)
            in = &config_.inputs[i];
        else if (const auto& t = config_.temperature_inputs[i - input_count])
            in = &*t;
        ai_used_[i] = in != nullptr;
        if (!in) continue;
        const std::string what(
            temperature ? temperature_input_name(static_cast<TemperatureInput>(i - input_count))
                        : core::channel_name(static_cast<core::Channel>(i)));
        setup(ai_subdev_, "AI", static_cast<unsigned>(in->channel), what, config_.ai_span,
              config_.ai_aref, COMEDI_TO_PHYSICAL, ai_[i]);
    }
    ao_count_ = config_.outputs.size();
    for (std::size_t i = 0; i < ao_count_; ++i) {
        const auto& o = config_.outputs[i];
        setup(ao_subdev_, "AO", static_cast<unsigned>(o.channel), o.valve, config_.ao_span,
              config_.ao_aref, COMEDI_FROM_PHYSICAL, ao_[i]);
    }

    if (settings_.lock) {
        if (comedi_lock(dev_, static_cast<unsigned>(ai_subdev_)) < 0)
            throw DaqError("comedi: " + path + ": cannot lock AI subdevice " +
                           std::to_string(ai_subdev_) +
                           " (another program uses it?): " + comedi_error());
        if (ao_subdev_ >= 0 && comedi_lock(dev_, static_cast<unsigned>(ao_subdev_)) < 0)
            throw DaqError("comedi: " + path + ": cannot lock AO subdevice " +
                           std::to_string(ao_subdev_) +
                           " (another program uses it?): " + comedi_error());
    }

    build_read_list();
    build_write_list();
    error_.clear();
    description_ = desc.str();
    closer.armed = false;
}

void ComediDaq::build_read_list() {
    const bool settle = settings_.settle_s > 0.0;
    wait_ns_ = static_cast<lsampl_t>(std::lround(settings_.settle_s * 1e9));
    std::size_t k = 0;
    for (std::size_t i = 0; i < max_ai_inputs; ++i) {
        if (!ai_used_[i]) continue;
        const Channel& ch = ai_[i];
        auto read_insn = [&](lsampl_t* data) {
            comedi_insn& insn = read_insns_[k++];
            insn = {};
            insn.insn = INSN_READ;
            insn.n = 1;
            insn.data = data;
            insn.subdev = static_cast<unsigned>(ai_subdev_);
            insn.chanspec = CR_PACK(ch.chan, ch.range, ch.aref);
        };
        if (settle) {
            // The multiplexer switches on the first read; the wait lets the input settle.
            read_insn(&dummy_data_[i]);
            comedi_insn& wait = read_insns_[k++];
            wait = {};
            wait.insn = INSN_WAIT;
            wait.n = 1;
            wait.data = &wait_ns_;
        }
        data_insn_[i] = k;
        read_insn(&read_data_[i]);
    }
    read_list_.n_insns = static_cast<unsigned>(k);
    read_list_.insns = read_insns_.data();
}

void ComediDaq::build_write_list() {
    for (std::size_t i = 0; i < ao_count_; ++i) {
        comedi_insn& insn = write_insns_[i];
        insn = {};
        insn.insn = INSN_WRITE;
        insn.n = 1;
        insn.data = &write_data_[i];
        insn.subdev = static_cast<unsigned>(ao_subdev_);
        insn.chanspec = CR_PACK(ao_[i].chan, ao_[i].range, ao_[i].aref);
    }
    write_list_.n_insns = static_cast<unsigned>(ao_count_);
    write_list_.insns = write_insns_.data();
}

void ComediDaq::activate(const OutputFrame& safe) {
    if (!dev_) throw DaqError("comedi: " + settings_.device + ": activate() before configure()");
    safe_ = safe;
    const IoResult r = write(safe);
    if (!r.ok())
        throw DaqError("comedi: " + settings_.device +
                       ": writing the safe outputs: " + error_.str());
    active_ = true;
}

void ComediDaq::deactivate(const OutputFrame& safe) noexcept {
    if (dev_) (void)write(safe);
    active_ = false;
    close();
}

IoResult ComediDaq::fail(IoResult r, const char* what) noexcept {
    const char* text = comedi_strerror(r.error);
    error_.set("comedi: %s: %s failed: %s (errno %d)", settings_.device.c_str(), what,
               text ? text : "unknown error", r.error);
    return r;
}

IoResult ComediDaq::read(InputFrame& in) noexcept {
    ++counters_.reads;
    in.engineering = false;
    in.t_s = std::numeric_limits<double>::quiet_NaN();
    if (!dev_) {
        ++counters_.read_failures;
        error_.set("comedi: %s: not open", settings_.device.c_str());
        return {IoStatus::device_lost, ENODEV};
    }
    int err = 0;
    for (int attempt = 0; attempt <= config_.read_retries; ++attempt) {
        if (attempt > 0) ++counters_.read_retries;
        const int done = comedi_do_insnlist(dev_, &read_list_);
        if (done == static_cast<int>(read_list_.n_insns)) {
            for (std::size_t i = 0; i < input_count; ++i) {
                const lsampl_t c = read_data_[i];
                in.counts[i] = static_cast<std::int32_t>(c);
                in.volts[i] = comedi_to_physical(c, &ai_[i].poly);
            }
            for (std::size_t t = 0; t < temperature_input_count; ++t) {
                const std::size_t i = input_count + t;
                in.temperature_present[t] = ai_used_[i];
                const lsampl_t c = ai_used_[i] ? read_data_[i] : 0;
                in.temperature_counts[t] = static_cast<std::int32_t>(c);
                in.temperature_volts[t] = ai_used_[i] ? comedi_to_physical(c, &ai_[i].poly)
                                                      : std::numeric_limits<double>::quiet_NaN();
            }
            return {};
        }
        err = done < 0 ? comedi_errno() : EIO;  // a partial list is a failed read too
        if (is_lost(err)) break;                // retrying a vanished device cannot help
    }
    ++counters_.read_failures;
    // Failed or lost for this call only: the limit on failed cycles in a row is the loop's
    // (daemon::Cycle), so that its daq_failures reason is reported.
    return fail({is_lost(err) ? IoStatus::device_lost : IoStatus::failed, err}, "read");
}

IoResult ComediDaq::write(const OutputFrame& out) noexcept {
    ++counters_.writes;
    if (!dev_) {
        ++counters_.write_failures;
        error_.set("comedi: %s: not open", settings_.device.c_str());
        return {IoStatus::device_lost, ENODEV};
    }
    if (ao_count_ == 0) return {};
    const std::size_t n = std::min(out.count, ao_count_);
    for (std::size_t i = 0; i < ao_count_; ++i) {
        // Outputs missing from the frame keep the safe value rather than an arbitrary one.
        const double v = i < n ? out.volts[i] : safe_.volts[i];
        const double code =
            std::nearbyint(evaluate(ao_[i].poly, std::isfinite(v) ? v : safe_.volts[i]));
        write_data_[i] =
            static_cast<lsampl_t>(std::clamp(code, 0.0, static_cast<double>(ao_[i].maxdata)));
    }
    const int done = comedi_do_insnlist(dev_, &write_list_);
    if (done == static_cast<int>(write_list_.n_insns)) return {};
    ++counters_.write_failures;
    const int err = done < 0 ? comedi_errno() : EIO;
    return fail({is_lost(err) ? IoStatus::device_lost : IoStatus::failed, err}, "write");
}

bool ComediDaq::reopen() {
    close();
    try {
        configure();
    } catch (const DaqError& e) {
        error_.set("%s", e.what());
        return false;
    }
    ++counters_.reopens;
    // Until the loop writes again, the valves get their safe values.
    if (active_) (void)write(safe_);
    return true;
}

std::vector<std::string> ComediDaq::claims() const {
    // The board's first AI and AO subdevices (configure() finds them so): a channel of each is
    // named by the device, the kind and its number.
    std::vector<std::string> out;
    for (const auto& in : config_.inputs)
        out.push_back(settings_.device + " AI " + std::to_string(in.channel));
    for (const auto& t : config_.temperature_inputs)
        if (t) out.push_back(settings_.device + " AI " + std::to_string(t->channel));
    for (const auto& o : config_.outputs)
        out.push_back(settings_.device + " AO " + std::to_string(o.channel));
    return out;
}

}  // namespace leakd::hal
