#pragma once
// A test double of the DAQ board for the daemon's tests: it serves the volts of a steady,
// leak-free pipe (Darcy–Weisbach flows for fixed end heads, with a small deterministic wobble so
// that the stuck-signal check sees a live signal), and a leak's flows while the first output's
// valve is open (the valve test of the operator's workflow). It records every write, and can
// fail reads, lose the device, stall or be slow, on request from the test thread. Its read()
// and write() allocate nothing and make no system call unless told to sleep.

#include <atomic>
#include <cmath>
#include <ctime>
#include <numbers>
#include <sys/syscall.h>
#include <unistd.h>

#include "leakd/config/config.hpp"
#include "leakd/hal/daq.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/valve_outputs.hpp"

namespace leakd::test {

class FakeDaq final : public hal::Daq {
  public:
    explicit FakeDaq(const common::Config& c) : conv_(c.daq), outputs_(c.daq) {
        const auto& p = c.engine.pipe;
        const double a = std::numbers::pi * p.diameter_m * p.diameter_m / 4.0;
        const double k = 1.0 / (2.0 * p.gravity_ms2 * p.diameter_m * a * a);
        q_ = std::sqrt((h_in_ - h_out_) / (k * 0.019 * p.length_m));
    }

    [[nodiscard]] std::string_view driver() const noexcept override { return "fake"; }
    void configure() override { configured = true; }
    void activate(const hal::OutputFrame& safe) override {
        last_write = safe;
        activations.fetch_add(1);
    }
    void deactivate(const hal::OutputFrame& safe) noexcept override {
        last_write = safe;
        deactivated = true;
    }

    hal::IoResult read(hal::InputFrame& in) noexcept override {
        const std::uint64_t k = reads.fetch_add(1);
        while (stall.load(std::memory_order_acquire)) {
            // The loop stops cycling (watchdog tests): spin gently.
            const timespec ts{0, 1'000'000};
            nanosleep(&ts, nullptr);
        }
        if (const long ns = slow_read_ns.load(); ns > 0) {
            const timespec ts{ns / 1'000'000'000, ns % 1'000'000'000};
            nanosleep(&ts, nullptr);
        }
        if (syscall_in_read.load()) (void)::syscall(SYS_getppid);  // a driver's I/O, for the tests
        if (lost.load()) return {hal::IoStatus::device_lost, 19};
        if (fail_reads.load() > 0) {
            fail_reads.fetch_sub(1);
            return {hal::IoStatus::failed, 5};
        }
        const double w = 2e-7 * std::sin(0.7 * static_cast<double>(k));
        const double opening = valve_open_fraction();
        const double q_in = q_ + w + opening * leak_in_m3s;
        const double q_out = q_ + w - opening * leak_out_m3s;
        const double values[4] = {q_in, q_out, h_in_ + 1e3 * w, h_out_ + 1e3 * w};
        for (std::size_t i = 0; i < hal::input_count; ++i) {
            const auto c = static_cast<core::Channel>(i);
            in.volts[i] = conv_.ma_to_volts(c, conv_.value_to_ma(c, values[i]));
            in.counts[i] = 0;
        }
        if (open_loop_h_out.load()) in.volts[3] = 0.0;  // 0 mA: a broken wire
        in.engineering = false;
        in.t_s = std::numeric_limits<double>::quiet_NaN();
        return {};
    }

    hal::IoResult write(const hal::OutputFrame& out) noexcept override {
        last_write = out;
        writes.fetch_add(1);
        if (lost.load()) return {hal::IoStatus::device_lost, 19};
        return {};
    }

    bool reopen() override {
        if (refuse_reopen.load()) return false;
        lost = false;
        reopens.fetch_add(1);
        return true;
    }
    [[nodiscard]] std::string last_error() const override { return "fake: injected"; }

    /// Opening (0..1) of output `i` as last written.
    [[nodiscard]] double percent(std::size_t i) const {
        return hal::ValveOutputs::ma_to_percent(outputs_.volts_to_ma(i, last_write.volts[i]));
    }
    [[nodiscard]] double safe_percent(std::size_t i) const { return outputs_.safe_percent(i); }

    // Knobs (set from the test thread).
    std::atomic<int> fail_reads{0};
    std::atomic<bool> lost{false};
    std::atomic<bool> refuse_reopen{false};
    std::atomic<bool> stall{false};
    std::atomic<bool> open_loop_h_out{false};
    std::atomic<long> slow_read_ns{0};
    std::atomic<bool> syscall_in_read{false};
    double leak_in_m3s = 6e-5;  ///< at full opening of the first valve
    double leak_out_m3s = 4e-5;

    // What happened.
    std::atomic<std::uint64_t> reads{0}, writes{0}, reopens{0};
    std::atomic<int> activations{0};
    bool configured = false;
    bool deactivated = false;
    hal::OutputFrame last_write;

  private:
    [[nodiscard]] double valve_open_fraction() const {
        if (outputs_.count() == 0) return 0.0;
        return percent(0) / 100.0;
    }

    hal::InputConversion conv_;
    hal::ValveOutputs outputs_;
    double h_in_ = 5.0, h_out_ = 2.0;
    double q_ = 0.0;
};

}  // namespace leakd::test
