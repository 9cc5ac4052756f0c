// The per-cycle HAL path allocates nothing: ReplayDaq::read/write (the recording reader's next()
// included), SimDaq::read/write (the plant's advance included, faults injected),
// InputConversion::convert and ValveOutputs, counted with a replaced operator new; with the
// optional temperature inputs too.
// (ComediDaq's cycle is counted the same way inside the comedi-vm test, against the kernel.)

#include <atomic>
#include <cstdlib>
#include <new>
#include <sstream>

#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "hal_test_support.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/replay_daq.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/hal/sim_settings.hpp"
#include "leakd/hal/valve_outputs.hpp"
#include "leakd/scenario/scenario.hpp"

namespace {

TEST(HalAllocation, TheCounterCounts) {
    g_allocations = 0;
    g_counting = true;
    auto* p = new int(3);
    g_counting = false;
    delete p;
    EXPECT_EQ(g_allocations.load(), 1);
}

TEST(HalAllocation, ReplayAndConversionCyclesAllocateNothing) {
    leakd::test::TempDir d;
    std::ostringstream s;
    s.precision(12);
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,comment\n";
    for (int k = 0; k < 5000; ++k)
        s << k * 0.118 << ",0.0046,0.0045," << 4.5 + 1e-4 * (k % 7) << ",1.2,some text here\n";
    const auto cfg = leakd::test::prototype_config().daq;
    leakd::hal::ReplayDaq daq(d.write("a.csv", s.str()), 0.118);
    daq.configure();
    const leakd::hal::InputConversion conv(cfg);
    const leakd::hal::ValveOutputs outputs(cfg);
    daq.activate(outputs.safe());

    leakd::hal::InputFrame in;
    leakd::hal::ConvertedInput sample;
    leakd::hal::OutputFrame out;
    std::array<double, leakd::hal::max_outputs> percent{};
    long cycles = 0;
    g_allocations = 0;
    g_counting = true;
    while (!daq.exhausted()) {
        if (!daq.read(in).ok()) break;
        conv.convert(in, 0.0, sample);
        percent[0] = static_cast<double>(cycles % 101);
        outputs.fill(out, percent);
        outputs.set(out, 1, 50.0);
        (void)daq.write(out);
        ++cycles;
    }
    // A failed read past the end, on the error path, allocates nothing either.
    (void)daq.read(in);
    leakd::hal::InputConversion::mark_failed(1.0, sample);
    g_counting = false;
    EXPECT_EQ(cycles, 5000);
    EXPECT_EQ(g_allocations.load(), 0) << "the HAL cycle allocated";
}

// Resampled (docs/recording.md, "Another sample period"): a file at a simulator's step, read on
// the configured grid, with a gap of the file, allocates nothing either.
TEST(HalAllocation, AResampledReplayAllocatesNothing) {
    leakd::test::TempDir d;
    std::ostringstream s;
    s.precision(12);
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m\n";
    for (int k = 0; k < 20000; ++k)
        if (k < 9000 || k > 9500)
            s << k * 0.01 << ",0.0046,0.0045," << 4.5 + 1e-4 * (k % 7) << ",1.2\n";
    leakd::hal::ReplayDaq daq(d.write("fast.csv", s.str()), 0.118, true);
    daq.configure();
    leakd::hal::InputFrame in;
    long cycles = 0;
    g_allocations = 0;
    g_counting = true;
    while (!daq.exhausted()) {
        if (!daq.read(in).ok()) break;
        ++cycles;
    }
    g_counting = false;
    EXPECT_EQ(cycles, 1695);  // 0 … 199.99 s on the 0.118 s grid: 1695 samples, 43 of them missing
    EXPECT_EQ(daq.counters().missing_samples, 43u);
    EXPECT_EQ(g_allocations.load(), 0) << "the resampled replay allocated";
}

TEST(HalAllocation, SimDaqCyclesAllocateNothingWithFaultsInjected) {
    auto cfg = leakd::common::parse_config(leakd::test::prototype_with_daq("daq: {driver: sim}\n"),
                                           "sim.yaml");
    cfg.daq.settings<leakd::hal::SimSettings>().error_every_n = 50;
    cfg.daq.settings<leakd::hal::SimSettings>().error_burst = 2;
    cfg.daq.settings<leakd::hal::SimSettings>().lost_at_cycle = 300;
    cfg.daq.settings<leakd::hal::SimSettings>().lost_for_cycles = 20;
    leakd::plant::Scenario scenario;
    scenario.duration_s = 120.0;
    scenario.pump = {{0.0, 0.8}, {30.0, 0.9}};
    leakd::hal::SimDaq daq(cfg.daq, leakd::common::configured_plant(cfg), scenario,
                           cfg.engine.sample_period_s);
    daq.configure();
    const leakd::hal::InputConversion conv(cfg.daq);
    const leakd::hal::ValveOutputs outputs(cfg.daq);
    daq.activate(outputs.safe());
    leakd::hal::InputFrame in;
    leakd::hal::ConvertedInput sample;
    leakd::hal::OutputFrame out;
    std::array<double, leakd::hal::max_outputs> percent{};
    long failed = 0, lost = 0;
    g_allocations = 0;
    g_counting = true;
    for (long k = 0; k < 1000; ++k) {
        const auto r = daq.read(in);
        if (r.ok())
            conv.convert(in, 0.0, sample);
        else
            leakd::hal::InputConversion::mark_failed(0.0, sample);
        failed += r.status == leakd::hal::IoStatus::failed;
        lost += r.status == leakd::hal::IoStatus::device_lost;
        percent[0] = k > 500 ? 100.0 : 0.0;
        outputs.fill(out, percent);
        (void)daq.write(out);
        if (r.status == leakd::hal::IoStatus::device_lost) {
            g_counting = false;  // reopen() is not on the real-time path
            (void)daq.reopen();
            g_counting = true;
        }
    }
    g_counting = false;
    EXPECT_GT(failed, 10);
    EXPECT_EQ(lost, 20);
    EXPECT_EQ(g_allocations.load(), 0) << "SimDaq's cycle allocated";
}

TEST(HalAllocation, TemperatureInputsAllocateNothing) {
    // Replay with the t_in_c, t_out_c columns (a failed reading among them).
    leakd::test::TempDir d;
    std::ostringstream s;
    s.precision(12);
    s << "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_in_c,t_out_c\n";
    for (int k = 0; k < 2000; ++k)
        s << k * 0.118 << ",0.0046,0.0045,4.5,1.2," << (k % 10 == 0 ? "" : "18.5") << ",nan\n";
    auto cfg = leakd::common::parse_config(
        leakd::test::prototype_with_daq("daq:\n  driver: sim\n  inputs:\n"
                                        "    t_in: {channel: 4, at_4ma: 0, at_20ma: 50}\n"
                                        "    t_out: {channel: 5, at_4ma: 0, at_20ma: 50}\n"),
        "sim.yaml");
    const leakd::hal::InputConversion conv(cfg.daq);
    leakd::hal::InputFrame in;
    leakd::hal::ConvertedInput sample;
    leakd::hal::ReplayDaq replay(d.write("t.csv", s.str()), 0.118);
    replay.configure();
    long cycles = 0;
    g_allocations = 0;
    g_counting = true;
    while (!replay.exhausted()) {
        if (!replay.read(in).ok()) break;
        conv.convert(in, 0.0, sample);
        ++cycles;
    }
    g_counting = false;
    EXPECT_EQ(cycles, 2000);
    EXPECT_EQ(g_allocations.load(), 0) << "the replay cycle with temperatures allocated";
    EXPECT_EQ(sample.temperature_failures[1], 2000u);

    // SimDaq with both configured.
    leakd::plant::Scenario scenario;
    scenario.duration_s = 60.0;
    scenario.pump = {{0.0, 0.8}};
    leakd::hal::SimDaq daq(cfg.daq, leakd::common::configured_plant(cfg), scenario,
                           cfg.engine.sample_period_s);
    daq.configure();
    g_allocations = 0;
    g_counting = true;
    for (long k = 0; k < 300; ++k) {
        if (daq.read(in).ok())
            conv.convert(in, 0.0, sample);
        else
            leakd::hal::InputConversion::mark_failed(0.0, sample);
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << "SimDaq's cycle with temperatures allocated";
}

}  // namespace
