// SimDaq: the plant's instruments through the simulated board and the whole conversion chain,
// valves driven by the AO volts, and the injected faults (errors every n-th read, bursts, the
// device gone for a while) leading the engine to FAULT and back.

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal_test_support.hpp"
#include "leakd/core/engine.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/hal/sim_settings.hpp"
#include "leakd/hal/valve_outputs.hpp"
#include "leakd/scenario/scenario.hpp"

namespace {

using leakd::core::EngineState;
using leakd::hal::InputFrame;
using leakd::hal::IoStatus;
using leakd::hal::OutputFrame;
using leakd::hal::SimDaq;
using testing::HasSubstr;

leakd::common::Config sim_config() {
    auto c = leakd::common::parse_config(leakd::test::prototype_with_daq("daq: {driver: sim}\n"),
                                         "sim.yaml");
    return c;
}

leakd::plant::Scenario steady(double duration_s) {
    leakd::plant::Scenario s;
    s.duration_s = duration_s;
    s.seed = 3;
    s.pump = {{0.0, 0.8}};
    return s;
}

SimDaq make(const leakd::common::Config& c, double duration_s = 600.0) {
    return SimDaq(c.daq, leakd::common::configured_plant(c), steady(duration_s),
                  c.engine.sample_period_s);
}

TEST(SimDaq, ReadsThePlantsInstrumentsThroughTheWholeChain) {
    const auto c = sim_config();
    auto daq = make(c);
    EXPECT_EQ(daq.driver(), "sim");
    daq.configure();
    const leakd::hal::InputConversion conv(c.daq);
    const leakd::hal::ValveOutputs valves(c.daq);
    daq.activate(valves.safe());
    InputFrame in;
    leakd::hal::ConvertedInput s;
    for (int k = 0; k < 50; ++k) {
        ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
        EXPECT_FALSE(in.engineering);
        conv.convert(in, k * c.engine.sample_period_s, s);
        const auto frame = daq.plant().sensors();
        for (std::size_t i = 0; i < 4; ++i) {
            const auto ch = static_cast<leakd::core::Channel>(i);
            // One LSB of the 16-bit ±10 V ADC, in engineering units, plus the plant's own
            // quantisation on the same grid.
            const double lsb =
                20.0 / 65535 / 0.25 / 16.0 * (c.daq.inputs[i].at_20ma - c.daq.inputs[i].at_4ma);
            EXPECT_NEAR(s.sample.value(ch), conv.ma_to_value(ch, frame.current_ma[i]), lsb)
                << "channel " << i << " cycle " << k;
            EXPECT_EQ(s.sample.status[i], leakd::core::ChannelStatus::ok);
        }
        ASSERT_TRUE(daq.write(valves.safe()).ok());
    }
    EXPECT_NEAR(daq.plant().time_s(), 49 * c.engine.sample_period_s, 0.01);
    EXPECT_GT(s.sample.q_in_m3s, 0.003);  // the pump runs
    EXPECT_GT(s.sample.h_in_m, s.sample.h_out_m);
}

TEST(SimDaq, TheAnalogOutputOpensThePlantsValveOverItsStroke) {
    const auto c = sim_config();
    auto daq = make(c);
    daq.configure();
    const leakd::hal::ValveOutputs valves(c.daq);
    daq.activate(valves.safe());
    const auto v1 = *daq.plant().valve_index("V-1");
    OutputFrame out;
    std::array<double, leakd::hal::max_outputs> pct{};
    pct[valves.index_of("V-1")] = 100.0;
    valves.fill(out, pct);
    InputFrame in;
    const int half = static_cast<int>(std::lround(15.0 / c.engine.sample_period_s));
    for (int k = 0; k < half; ++k) {
        ASSERT_TRUE(daq.read(in).ok());
        ASSERT_TRUE(daq.write(out).ok());
    }
    // 30 s stroke: about half open after 15 s, fully open after 30 s.
    EXPECT_NEAR(daq.plant().truth().valve_opening[v1], 0.5, 0.02);
    for (int k = 0; k < half + 10; ++k) {
        ASSERT_TRUE(daq.read(in).ok());
        ASSERT_TRUE(daq.write(out).ok());
    }
    EXPECT_NEAR(daq.plant().truth().valve_opening[v1], 1.0, 1e-9);
    EXPECT_GT(daq.plant().truth().valve_flow_m3s[v1], 5e-5);
    // The other valves stayed shut.
    EXPECT_EQ(daq.plant().truth().valve_opening[*daq.plant().valve_index("V-2")], 0.0);
}

TEST(SimDaq, ReadErrorsEveryNthCycleInBursts) {
    auto c = sim_config();
    c.daq.settings<leakd::hal::SimSettings>().error_every_n = 10;
    c.daq.settings<leakd::hal::SimSettings>().error_burst = 3;
    c.daq.settings<leakd::hal::SimSettings>().errors_from_cycle = 20;
    auto daq = make(c);
    daq.configure();
    InputFrame in;
    std::string pattern;
    for (int k = 0; k < 50; ++k) {
        const auto r = daq.read(in);
        pattern += r.ok() ? '.' : (r.status == IoStatus::failed ? 'x' : '?');
    }
    EXPECT_EQ(pattern,
              "...................."
              ".......xxx"
              ".......xxx"
              ".......xxx");
    EXPECT_EQ(daq.counters().read_failures, 9u);
    EXPECT_THAT(daq.last_error(), HasSubstr("injected read error at cycle 49"));
    // The plant ran on through the failed reads.
    EXPECT_NEAR(daq.plant().time_s(), 49 * c.engine.sample_period_s, 0.01);
}

TEST(SimDaq, TheDeviceGoneForAWhile) {
    auto c = sim_config();
    c.daq.settings<leakd::hal::SimSettings>().lost_at_cycle = 5;
    c.daq.settings<leakd::hal::SimSettings>().lost_for_cycles = 4;
    auto daq = make(c);
    daq.configure();
    InputFrame in;
    for (int k = 0; k < 5; ++k)
        EXPECT_TRUE(daq.read(in).ok());
    for (int k = 5; k < 9; ++k) {
        EXPECT_EQ(daq.read(in).status, IoStatus::device_lost) << k;
        EXPECT_EQ(daq.write(OutputFrame{}).status, IoStatus::device_lost);
        if (k < 8) {
            EXPECT_FALSE(daq.reopen()) << k;
        }
    }
    EXPECT_THAT(daq.last_error(), HasSubstr("gone"));
    // Lost until reopened, as a real handle on a vanished board.
    EXPECT_TRUE(daq.reopen());
    EXPECT_TRUE(daq.read(in).ok());
    EXPECT_EQ(daq.counters().reopens, 1u);
}

TEST(SimDaq, InjectedFaultsLeadTheEngineToFaultAndBack) {
    auto c = sim_config();
    // Cycles 984–999 (116.1–117.9 s): sixteen failed reads, more than
    // detector.max_gap_samples (12) bridges.
    c.daq.settings<leakd::hal::SimSettings>().error_every_n = 1000;
    c.daq.settings<leakd::hal::SimSettings>().error_burst = 16;
    auto daq = make(c);
    daq.configure();
    const leakd::hal::InputConversion conv(c.daq);
    const leakd::hal::ValveOutputs valves(c.daq);
    leakd::core::Engine engine(c.engine);
    daq.activate(valves.safe());
    InputFrame in;
    leakd::hal::ConvertedInput s;
    bool monitoring_before = false, fault = false, alarm = false;
    EngineState last = EngineState::starting;
    const double dt = c.engine.sample_period_s;
    for (int k = 0; k < 1400; ++k) {  // 165 s
        if (daq.read(in).ok())
            conv.convert(in, k * dt, s);
        else
            leakd::hal::InputConversion::mark_failed(k * dt, s);
        const auto e = engine.step(s.sample);
        (void)daq.write(valves.safe());
        if (k == 980) monitoring_before = e.state == EngineState::monitoring;
        if (k >= 984 && k < 1000) {
            fault = fault || e.state == EngineState::fault;
            for (auto st : e.status)
                EXPECT_EQ(st, leakd::core::ChannelStatus::daq_error);
        }
        alarm = alarm || (e.events & leakd::core::event::alarm);
        last = e.state;
    }
    EXPECT_TRUE(monitoring_before);
    EXPECT_TRUE(fault) << "ten failed reads did not put the engine in FAULT";
    EXPECT_FALSE(alarm) << "a DAQ fault raised a leak alarm";
    EXPECT_EQ(last, EngineState::monitoring) << "no recovery after the faults cleared";
}

TEST(SimDaq, APlantItCannotSimulateIsADaqError) {
    auto c = sim_config();
    auto p = leakd::common::configured_plant(c);
    p.reaches = 0;
    SimDaq daq(c.daq, p, steady(10.0), c.engine.sample_period_s);
    EXPECT_THROW(daq.configure(), leakd::hal::DaqError);
    InputFrame in;
    EXPECT_EQ(daq.read(in).status, IoStatus::device_lost);  // no crash before configure
}

}  // namespace
