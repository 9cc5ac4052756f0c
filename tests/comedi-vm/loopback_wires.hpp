#pragma once
// The plant's side of the comedi_test loopback: its own comedi handle on the same board,
// writing AO channels (the sensor signals, which the kernel driver returns on the AI channels
// of the same number) and reading AI channels (the valve drives leakd wrote to the AO channels
// of the same number). Converters and ranges as ComediDaq finds them, so both sides agree on
// what a count means.

#include <array>
#include <string>
#include <vector>

#include <comedilib.h>

namespace leakd::comedi_vm {

class LoopbackWires {
  public:
    /// Opens `device`; `write_channels` are AO channels, `read_channels` AI channels, both
    /// with ranges for [min_v, max_v]. Throws std::runtime_error naming what failed.
    LoopbackWires(const std::string& device, std::vector<unsigned> write_channels,
                  std::vector<unsigned> read_channels, double min_v, double max_v);
    ~LoopbackWires();
    LoopbackWires(const LoopbackWires&) = delete;
    LoopbackWires& operator=(const LoopbackWires&) = delete;

    /// One comedi_do_insnlist for all the writes; false on failure (errno in error()).
    bool write(const double* volts);
    /// One comedi_do_insnlist for all the reads.
    bool read(double* volts);
    /// Raw codes, for the fidelity check.
    bool write_codes(const lsampl_t* codes);
    bool read_codes(lsampl_t* codes);
    [[nodiscard]] lsampl_t ao_maxdata() const { return ao_maxdata_; }
    [[nodiscard]] double to_volts_ai(lsampl_t c) const { return comedi_to_physical(c, &ai_poly_); }
    [[nodiscard]] lsampl_t to_code_ao(double v) const;
    [[nodiscard]] double lsb_v() const { return lsb_v_; }
    [[nodiscard]] std::string error() const;

  private:
    comedi_t* dev_ = nullptr;
    unsigned ai_ = 0, ao_ = 0;
    std::vector<unsigned> wch_, rch_;
    unsigned ai_range_ = 0, ao_range_ = 0;
    lsampl_t ai_maxdata_ = 0, ao_maxdata_ = 0;
    comedi_polynomial_t ai_poly_{}, ao_poly_{};
    double lsb_v_ = 0.0;
    std::vector<comedi_insn> winsn_, rinsn_;
    std::vector<lsampl_t> wdata_, rdata_;
    comedi_insnlist wlist_{}, rlist_{};
};

}  // namespace leakd::comedi_vm
