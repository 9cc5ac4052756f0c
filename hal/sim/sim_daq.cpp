#include "leakd/hal/sim_daq.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>

#include "leakd/hal/valve_outputs.hpp"

namespace leakd::hal {

SimDaq::SimDaq(const common::DaqConfig& daq, const plant::PlantConfig& plant,
               plant::Scenario scenario, double sample_period_s)
    : daq_(daq),
      sim_(daq.settings<SimSettings>()),
      plant_config_(plant),
      scenario_(std::move(scenario)),
      dt_(sample_period_s) {
    if (daq_.outputs.size() > max_outputs)
        throw DaqError("sim: " + std::to_string(daq_.outputs.size()) +
                       " outputs configured; at most " + std::to_string(max_outputs));
}

void SimDaq::configure() {
    try {
        plant_ = std::make_unique<plant::Plant>(plant_config_, scenario_);
    } catch (const plant::PlantError& e) {
        throw DaqError("sim: the plant cannot be simulated: " + e.key() + ": " + e.what());
    }
    const auto maxdata = static_cast<std::uint32_t>((std::uint64_t{1} << daq_.board.bits) - 1);
    adc_ = LinearConverter(maxdata, daq_.ai_span.min_v, daq_.ai_span.max_v);
    dac_ = LinearConverter(maxdata, daq_.ao_span.min_v, daq_.ao_span.max_v);
    outputs_ = daq_.outputs.size();
    for (std::size_t i = 0; i < outputs_; ++i) {
        const auto idx = plant_->valve_index(daq_.outputs[i].valve);
        if (!idx)
            throw DaqError("sim: output " + std::to_string(i) + " drives valve '" +
                           daq_.outputs[i].valve + "', which the plant does not have");
        valve_[i] = *idx;
    }
    cycle_ = 0;
    lost_ = false;
    counters_ = {};
    error_.clear();
}

bool SimDaq::lost_at(std::uint64_t c) const noexcept {
    const auto& f = sim_;
    if (f.lost_at_cycle < 0) return false;
    const auto from = static_cast<std::uint64_t>(f.lost_at_cycle);
    return c >= from && c < from + static_cast<std::uint64_t>(f.lost_for_cycles);
}

bool SimDaq::error_at(std::uint64_t c) const noexcept {
    // The last `error_burst` reads of every block of `error_every_n` fail: with a burst of
    // one, exactly every n-th read.
    const auto& f = sim_;
    if (f.error_every_n <= 0) return false;
    const auto from = static_cast<std::uint64_t>(f.errors_from_cycle);
    if (c < from) return false;
    const auto n = static_cast<std::uint64_t>(f.error_every_n);
    return (c - from) % n >= n - static_cast<std::uint64_t>(f.error_burst);
}

bool SimDaq::slow_at(std::uint64_t c) const noexcept {
    const auto& f = sim_;
    if (f.slow_from_cycle < 0 || !(f.slow_read_s > 0.0)) return false;
    const auto from = static_cast<std::uint64_t>(f.slow_from_cycle);
    return c >= from && c < from + static_cast<std::uint64_t>(f.slow_cycles);
}

void SimDaq::activate(const OutputFrame& safe) {
    if (!plant_) throw DaqError("sim: activate() before configure()");
    const IoResult r = write(safe);
    if (!r.ok()) throw DaqError("sim: writing the safe outputs: " + error_.str());
}

void SimDaq::deactivate(const OutputFrame& safe) noexcept {
    if (plant_ && !lost_) (void)write(safe);
}

IoResult SimDaq::read(InputFrame& in) noexcept {
    ++counters_.reads;
    in.engineering = false;
    in.t_s = std::numeric_limits<double>::quiet_NaN();
    if (!plant_) {
        ++counters_.read_failures;
        error_.set("sim: read before configure()");
        return {IoStatus::device_lost, ENODEV};
    }
    // The world runs on whatever the board does: one sample period per cycle.
    const std::uint64_t c = cycle_++;
    if (c > 0) plant_->advance(dt_);
    if (slow_at(c)) {
        // A transfer that takes too long: the cycle overruns its period (relative sleep, as a
        // slow board would hold the read).
        const auto ns = static_cast<std::int64_t>(sim_.slow_read_s * 1e9);
        timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
        while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) == EINTR) {
        }
    }
    if (lost_at(c)) lost_ = true;
    if (lost_) {
        ++counters_.read_failures;
        error_.set("sim: the device is gone (injected at cycle %lld for %lld cycles)",
                   static_cast<long long>(sim_.lost_at_cycle),
                   static_cast<long long>(sim_.lost_for_cycles));
        return {IoStatus::device_lost, ENODEV};
    }
    if (error_at(c)) {
        ++counters_.read_failures;
        error_.set("sim: injected read error at cycle %llu", static_cast<unsigned long long>(c));
        return {IoStatus::failed, EIO};
    }
    const plant::SensorFrame s = plant_->sensors();
    for (std::size_t i = 0; i < input_count; ++i) {
        const auto& ch = daq_.inputs[i];
        const std::uint32_t counts =
            adc_.to_counts(ch.offset_v + ch.volts_per_ma * s.current_ma[i]);
        in.counts[i] = static_cast<std::int32_t>(counts);
        in.volts[i] = adc_.to_volts(counts);
    }
    encode_temperatures(daq_, adc_, s, in);
    return {};
}

void SimDaq::encode_temperatures(const common::DaqConfig& daq, const LinearConverter& adc,
                                 const plant::SensorFrame& s, InputFrame& in) noexcept {
    static_assert(plant::temperature_count == temperature_input_count);
    for (std::size_t i = 0; i < temperature_input_count; ++i) {
        const auto& ch = daq.temperature_inputs[i];
        in.temperature_present[i] = ch.has_value();
        in.temperature_counts[i] = 0;
        in.temperature_volts[i] = std::numeric_limits<double>::quiet_NaN();
        if (!ch || !s.temperatures) continue;
        const std::uint32_t counts =
            adc.to_counts(ch->offset_v + ch->volts_per_ma * s.temperature_current_ma[i]);
        in.temperature_counts[i] = static_cast<std::int32_t>(counts);
        in.temperature_volts[i] = adc.to_volts(counts);
    }
}

IoResult SimDaq::write(const OutputFrame& out) noexcept {
    ++counters_.writes;
    if (!plant_ || lost_) {
        ++counters_.write_failures;
        error_.set("sim: write to a device that is %s", plant_ ? "gone" : "not configured");
        return {IoStatus::device_lost, ENODEV};
    }
    const std::size_t n = std::min(out.count, outputs_);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& o = daq_.outputs[i];
        const double v = dac_.to_volts(dac_.to_counts(out.volts[i]));
        const double ma = (v - o.offset_v) / o.volts_per_ma;
        plant_->command_valve(valve_[i], ValveOutputs::ma_to_percent(ma));
    }
    return {};
}

void SimDaq::cycles_unread(std::uint64_t cycles) noexcept {
    if (!plant_) return;
    for (std::uint64_t i = 0; i < cycles; ++i) {
        const std::uint64_t c = cycle_++;
        if (c > 0) plant_->advance(dt_);
        if (lost_at(c)) lost_ = true;
    }
}

bool SimDaq::reopen() {
    if (!plant_) {
        configure();
        return true;
    }
    if (lost_at(cycle_)) {
        error_.set("sim: the device is still gone (until cycle %lld, now %llu)",
                   static_cast<long long>(sim_.lost_at_cycle) +
                       static_cast<long long>(sim_.lost_for_cycles),
                   static_cast<unsigned long long>(cycle_));
        return false;
    }
    lost_ = false;
    ++counters_.reopens;
    return true;
}

}  // namespace leakd::hal
