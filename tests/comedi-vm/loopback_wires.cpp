#include "loopback_wires.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace leakd::comedi_vm {
namespace {

std::string cerr_text() {
    return comedi_strerror(comedi_errno());
}

double evaluate(const comedi_polynomial_t& p, double x) {
    double sum = 0.0, term = 1.0;
    for (unsigned i = 0; i <= p.order && i < COMEDI_MAX_NUM_POLYNOMIAL_COEFFICIENTS; ++i) {
        sum += p.coefficients[i] * term;
        term *= x - p.expansion_origin;
    }
    return sum;
}

}  // namespace

LoopbackWires::LoopbackWires(const std::string& device, std::vector<unsigned> write_channels,
                             std::vector<unsigned> read_channels, double min_v, double max_v)
    : wch_(std::move(write_channels)), rch_(std::move(read_channels)) {
    dev_ = comedi_open(device.c_str());
    if (!dev_) throw std::runtime_error("plant wires: cannot open " + device + ": " + cerr_text());
    const int ai = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AI, 0);
    const int ao = comedi_find_subdevice_by_type(dev_, COMEDI_SUBD_AO, 0);
    if (ai < 0 || ao < 0) throw std::runtime_error("plant wires: no AI or AO subdevice");
    ai_ = static_cast<unsigned>(ai);
    ao_ = static_cast<unsigned>(ao);
    const int air = comedi_find_range(dev_, ai_, 0, UNIT_volt, min_v, max_v);
    const int aor = comedi_find_range(dev_, ao_, 0, UNIT_volt, min_v, max_v);
    if (air < 0 || aor < 0) throw std::runtime_error("plant wires: no range for the span");
    ai_range_ = static_cast<unsigned>(air);
    ao_range_ = static_cast<unsigned>(aor);
    ai_maxdata_ = comedi_get_maxdata(dev_, ai_, 0);
    ao_maxdata_ = comedi_get_maxdata(dev_, ao_, 0);
    if (comedi_get_hardcal_converter(dev_, ai_, 0, ai_range_, COMEDI_TO_PHYSICAL, &ai_poly_) < 0 ||
        comedi_get_hardcal_converter(dev_, ao_, 0, ao_range_, COMEDI_FROM_PHYSICAL, &ao_poly_) < 0)
        throw std::runtime_error("plant wires: no converter: " + cerr_text());
    lsb_v_ = to_volts_ai(1) - to_volts_ai(0);

    winsn_.resize(wch_.size());
    wdata_.resize(wch_.size());
    for (std::size_t i = 0; i < wch_.size(); ++i) {
        winsn_[i] = {};
        winsn_[i].insn = INSN_WRITE;
        winsn_[i].n = 1;
        winsn_[i].data = &wdata_[i];
        winsn_[i].subdev = ao_;
        winsn_[i].chanspec = CR_PACK(wch_[i], ao_range_, AREF_GROUND);
    }
    rinsn_.resize(rch_.size());
    rdata_.resize(rch_.size());
    for (std::size_t i = 0; i < rch_.size(); ++i) {
        rinsn_[i] = {};
        rinsn_[i].insn = INSN_READ;
        rinsn_[i].n = 1;
        rinsn_[i].data = &rdata_[i];
        rinsn_[i].subdev = ai_;
        rinsn_[i].chanspec = CR_PACK(rch_[i], ai_range_, AREF_GROUND);
    }
    wlist_.n_insns = static_cast<unsigned>(winsn_.size());
    wlist_.insns = winsn_.data();
    rlist_.n_insns = static_cast<unsigned>(rinsn_.size());
    rlist_.insns = rinsn_.data();
}

LoopbackWires::~LoopbackWires() {
    if (dev_) comedi_close(dev_);
}

lsampl_t LoopbackWires::to_code_ao(double v) const {
    const double c = std::nearbyint(evaluate(ao_poly_, v));
    return static_cast<lsampl_t>(std::clamp(c, 0.0, static_cast<double>(ao_maxdata_)));
}

bool LoopbackWires::write_codes(const lsampl_t* codes) {
    std::copy(codes, codes + wdata_.size(), wdata_.begin());
    return wdata_.empty() || comedi_do_insnlist(dev_, &wlist_) == static_cast<int>(wlist_.n_insns);
}

bool LoopbackWires::write(const double* volts) {
    for (std::size_t i = 0; i < wdata_.size(); ++i)
        wdata_[i] = to_code_ao(volts[i]);
    return wdata_.empty() || comedi_do_insnlist(dev_, &wlist_) == static_cast<int>(wlist_.n_insns);
}

bool LoopbackWires::read_codes(lsampl_t* codes) {
    if (!rdata_.empty() && comedi_do_insnlist(dev_, &rlist_) != static_cast<int>(rlist_.n_insns))
        return false;
    std::copy(rdata_.begin(), rdata_.end(), codes);
    return true;
}

bool LoopbackWires::read(double* volts) {
    if (!rdata_.empty() && comedi_do_insnlist(dev_, &rlist_) != static_cast<int>(rlist_.n_insns))
        return false;
    for (std::size_t i = 0; i < rdata_.size(); ++i)
        volts[i] = to_volts_ai(rdata_[i]);
    return true;
}

std::string LoopbackWires::error() const {
    return cerr_text();
}

}  // namespace leakd::comedi_vm
