#pragma once
// ComediDaq: an NI PCI-6014-class board through libcomedi (docs/algorithm.md "The prototype").
//
// configure(): opens the device, finds the AI and AO subdevices by type, picks each channel's
// range with comedi_find_range for the configured span, takes the calibrated converter
// (comedi_get_softcal_converter for SDF_SOFT_CALIBRATED subdevices, with their calibration
// file; comedi_get_hardcal_converter otherwise, after applying comedi_calibrate's file to the
// caldacs when there is one), locks the subdevices and builds the two instruction lists.
// read()/write(): one comedi_do_insnlist each, nothing else (no allocation, no logging).
// The optional temperature inputs (daq.inputs.t_in, t_out) are set up and read like the four,
// in the same instruction list, after them.

#include <array>
#include <cstdint>
#include <string>

#include <comedilib.h>

#include "leakd/config/daq_config.hpp"
#include "leakd/hal/comedi_settings.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/error_text.hpp"

namespace leakd::hal {

class ComediDaq final : public Daq {
  public:
    explicit ComediDaq(const common::DaqConfig& config);
    ~ComediDaq() override;
    ComediDaq(const ComediDaq&) = delete;
    ComediDaq& operator=(const ComediDaq&) = delete;

    [[nodiscard]] std::string_view driver() const noexcept override { return "comedi"; }
    void configure() override;
    void activate(const OutputFrame& safe) override;
    void deactivate(const OutputFrame& safe) noexcept override;
    IoResult read(InputFrame& in) noexcept override;
    IoResult write(const OutputFrame& out) noexcept override;
    bool reopen() override;
    [[nodiscard]] std::string last_error() const override { return error_.str(); }
    [[nodiscard]] std::string_view error_text() const noexcept override { return error_.view(); }
    [[nodiscard]] std::vector<std::string> claims() const override;
    [[nodiscard]] DaqCounters counters() const noexcept override { return counters_; }

    /// What configure() found, for `leakd --check-config` and the logs: subdevices, ranges,
    /// calibration used.
    [[nodiscard]] const std::string& description() const noexcept { return description_; }
    [[nodiscard]] bool is_open() const noexcept { return dev_ != nullptr; }

  private:
    struct Channel {
        unsigned chan = 0;
        unsigned range = 0;
        unsigned aref = 0;
        lsampl_t maxdata = 0;
        comedi_polynomial_t poly{};  ///< counts → volts (AI) or volts → counts (AO)
    };

    void close() noexcept;
    void build_read_list();
    void build_write_list();
    IoResult fail(IoResult r, const char* what) noexcept;
    [[nodiscard]] static bool is_lost(int err) noexcept;

    common::DaqConfig config_;
    ComediSettings settings_;  ///< daq's comedi keys (device, settling, lock, calibration)
    comedi_t* dev_ = nullptr;
    int ai_subdev_ = -1;
    int ao_subdev_ = -1;
    /// Per AI input: the four (Channel order), then t_in, t_out (used when configured).
    std::array<Channel, max_ai_inputs> ai_{};
    std::array<bool, max_ai_inputs> ai_used_{};
    std::array<Channel, max_outputs> ao_{};
    std::size_t ao_count_ = 0;

    // One read per input used; with a settling time a dummy read (selects the multiplexer), a
    // wait and the real read.
    std::array<comedi_insn, 3 * max_ai_inputs> read_insns_{};
    std::array<lsampl_t, max_ai_inputs> read_data_{};
    std::array<lsampl_t, max_ai_inputs> dummy_data_{};
    lsampl_t wait_ns_ = 0;
    comedi_insnlist read_list_{};
    std::array<std::size_t, max_ai_inputs> data_insn_{};  ///< which insn holds each input's value

    std::array<comedi_insn, max_outputs> write_insns_{};
    std::array<lsampl_t, max_outputs> write_data_{};
    comedi_insnlist write_list_{};

    OutputFrame safe_;
    bool active_ = false;
    DaqCounters counters_;
    ErrorText error_;
    std::string description_;
};

}  // namespace leakd::hal
