#pragma once
// SimDaq: the DAQ board with the simulated plant (leakd::plant::Plant) behind it. Each read()
// advances the plant by one sample period and returns its instruments as the board would:
// loop current → volts through the configured I→V converter → counts of the simulated ADC
// (board.bits over the AI span) → volts, so the whole conversion chain runs. write() turns
// the AO volts (quantised by the simulated DAC) back into mA and an opening, and commands the
// plant's valve, whose actuator then moves over its stroke time. The configured temperature
// inputs (daq.inputs.t_in, t_out) are encoded the same way from the plant's temperature
// transmitters; a plant without them gives no reading (NaN volts: a failed temperature).
//
// Fault injection (daq.sim.faults): reads that fail every n-th cycle, in bursts, the device
// gone for a while (device_lost; reopen() refused until the window has passed), and slow reads
// (the read sleeps: an overrun storm). A cycle is one read() call, or one cycle the loop ran
// without reading a parked device (cycles_unread): the plant runs on while the device is
// failed or gone.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "leakd/config/daq_config.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/error_text.hpp"
#include "leakd/hal/linear_converter.hpp"
#include "leakd/hal/sim_settings.hpp"
#include "leakd/plant/plant.hpp"

namespace leakd::hal {

class SimDaq final : public Daq {
  public:
    /// The plant `plant` runs `scenario` (from common::load_scenario, whose Scenario::plant,
    /// when set, is used instead); `sample_period_s` is the configured Δt.
    SimDaq(const common::DaqConfig& daq, const plant::PlantConfig& plant, plant::Scenario scenario,
           double sample_period_s);

    [[nodiscard]] std::string_view driver() const noexcept override { return "sim"; }
    /// Builds the plant in its initial steady state (throws DaqError for a plant it cannot
    /// simulate) and maps each output to the plant's valve of the same name.
    void configure() override;
    void activate(const OutputFrame& safe) override;
    void deactivate(const OutputFrame& safe) noexcept override;
    IoResult read(InputFrame& in) noexcept override;
    IoResult write(const OutputFrame& out) noexcept override;
    /// False while the injected absence lasts; then true, with the plant as it ran on.
    bool reopen() override;
    /// The plant runs on by `cycles` sample periods, as if they had been read.
    void cycles_unread(std::uint64_t cycles) noexcept override;
    [[nodiscard]] std::string last_error() const override { return error_.str(); }
    [[nodiscard]] std::string_view error_text() const noexcept override { return error_.view(); }
    [[nodiscard]] DaqCounters counters() const noexcept override { return counters_; }

    /// The plant, for truth and scoring (leaksim, HIL tests). Valid after configure().
    [[nodiscard]] const plant::Plant& plant() const { return *plant_; }
    [[nodiscard]] std::uint64_t cycle() const noexcept { return cycle_; }
    [[nodiscard]] const plant::Scenario& scenario() const noexcept { return scenario_; }

    /// The temperature part of read(): for each configured temperature input, the plant's
    /// loop current (SensorFrame::temperature_current_ma) through the I→V converter and
    /// `adc`, or NaN volts when the plant has no temperature transmitters; inputs not
    /// configured are not present. Real-time safe.
    static void encode_temperatures(const common::DaqConfig& daq, const LinearConverter& adc,
                                    const plant::SensorFrame& s, InputFrame& in) noexcept;

  private:
    [[nodiscard]] bool lost_at(std::uint64_t cycle) const noexcept;
    [[nodiscard]] bool error_at(std::uint64_t cycle) const noexcept;
    [[nodiscard]] bool slow_at(std::uint64_t cycle) const noexcept;

    common::DaqConfig daq_;
    SimSettings sim_;  ///< daq.sim: the faults to inject
    plant::PlantConfig plant_config_;
    plant::Scenario scenario_;
    double dt_;
    std::unique_ptr<plant::Plant> plant_;
    LinearConverter adc_, dac_;
    std::array<std::size_t, max_outputs> valve_{};  ///< plant valve index per output
    std::size_t outputs_ = 0;
    std::uint64_t cycle_ = 0;  ///< reads so far
    bool lost_ = false;
    DaqCounters counters_;
    ErrorText error_;
};

}  // namespace leakd::hal
