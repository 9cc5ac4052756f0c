// The optional water-temperature inputs daq.inputs.t_in, t_out, end to end through the HAL:
// their configuration and its errors, 4–20 mA → °C with the NAMUR classes (a failed reading is
// NaN, never an engine channel's fault), SimDaq's encoding from the plant's transmitters,
// ReplayDaq's optional t_in_c, t_out_c columns, and the recording format's two columns.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config_error_of.hpp"
#include "hal_test_support.hpp"
#include "leakd/hal/input_conversion.hpp"
#include "leakd/hal/linear_converter.hpp"
#include "leakd/hal/replay_daq.hpp"
#include "leakd/hal/sim_daq.hpp"
#include "leakd/hal/valve_outputs.hpp"
#include "leakd/recording/recording_format.hpp"
#include "leakd/recording/recording_reader.hpp"
#include "leakd/scenario/scenario.hpp"

namespace {

using leakd::test::error_of;
using leakd::test::line_of;

using leakd::common::ConfigError;
using leakd::common::DaqConfig;
using leakd::common::DaqInputConfig;
using leakd::common::parse_config;
using leakd::core::ChannelStatus;
using leakd::hal::ConvertedInput;
using leakd::hal::InputConversion;
using leakd::hal::InputFrame;
using leakd::hal::IoStatus;
using leakd::hal::LinearConverter;
using leakd::hal::ReplayDaq;
using leakd::hal::SimDaq;
using leakd::hal::TemperatureInput;
using leakd::test::prototype_with_daq;
using testing::HasSubstr;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double dt = 0.118;

const std::string outputs_ok =
    "  outputs:\n"
    "    - {valve: V-1, channel: 0}\n"
    "    - {valve: V-2, channel: 1}\n";

/// The prototype's board (comedi, 16 AI) with `inputs` (lines under "  inputs:").
std::string comedi_with_inputs(const std::string& inputs) {
    return prototype_with_daq("daq:\n  driver: comedi\n  inputs:\n" + inputs + outputs_ok);
}

const std::string both =
    "    t_in:  {channel: 4, shunt_ohms: 250, at_4ma: 0.0, at_20ma: 50.0}\n"
    "    t_out: {channel: 5, volts_per_ma: 0.25, offset_v: 0.0, at_4ma: -10.0, at_20ma: 60.0}\n";

/// The simulated board with both temperature inputs, 0–50 °C and −10–60 °C.
leakd::common::Config sim_with_temperatures() {
    return parse_config(prototype_with_daq("daq:\n  driver: sim\n  inputs:\n" + both), "sim.yaml");
}

// --- configuration -------------------------------------------------------------------------

TEST(TemperatureConfig, AbsentMeansNotMeasuredAndTheFourAreUnchanged) {
    const auto c = leakd::test::prototype_config();
    EXPECT_FALSE(c.daq.temperature_inputs[0].has_value());
    EXPECT_FALSE(c.daq.temperature_inputs[1].has_value());
    EXPECT_FALSE(c.daq.measures_temperature());
    const auto s = parse_config(prototype_with_daq("daq: {driver: sim}\n"), "sim.yaml");
    EXPECT_FALSE(s.daq.measures_temperature());
}

TEST(TemperatureConfig, TInAndTOutTakeTheKeysOfTheFour) {
    const auto c = parse_config(comedi_with_inputs(both), "test.yaml");
    ASSERT_TRUE(c.daq.measures_temperature());
    ASSERT_TRUE(c.daq.temperature_inputs[0].has_value());
    ASSERT_TRUE(c.daq.temperature_inputs[1].has_value());
    const DaqInputConfig& t_in = *c.daq.temperature_inputs[0];
    const DaqInputConfig& t_out = *c.daq.temperature_inputs[1];
    EXPECT_EQ(t_in.channel, 4);
    EXPECT_DOUBLE_EQ(t_in.volts_per_ma, 0.25);
    EXPECT_DOUBLE_EQ(t_in.at_4ma, 0.0);
    EXPECT_DOUBLE_EQ(t_in.at_20ma, 50.0);
    EXPECT_EQ(t_out.channel, 5);
    EXPECT_DOUBLE_EQ(t_out.at_4ma, -10.0);
    EXPECT_DOUBLE_EQ(t_out.at_20ma, 60.0);
    // The four keep their defaults.
    const auto p = leakd::test::prototype_config();
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(c.daq.inputs[i].channel, p.daq.inputs[i].channel);
        EXPECT_DOUBLE_EQ(c.daq.inputs[i].at_20ma, p.daq.inputs[i].at_20ma);
    }
    // One alone is fine too.
    const auto one = parse_config(
        comedi_with_inputs("    t_out: {channel: 7, at_4ma: 0, at_20ma: 100}\n"), "test.yaml");
    EXPECT_FALSE(one.daq.temperature_inputs[0].has_value());
    ASSERT_TRUE(one.daq.temperature_inputs[1].has_value());
    EXPECT_EQ(one.daq.temperature_inputs[1]->channel, 7);
    EXPECT_TRUE(one.daq.measures_temperature());
}

TEST(TemperatureConfig, AChannelOfOneOfTheFourIsNamed) {
    // h_in is not listed: it keeps AI 2.
    const std::string text = comedi_with_inputs("    t_in: {channel: 2, at_4ma: 0, at_20ma: 50}\n");
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("AI channel 2 is already used by h_in"));
    EXPECT_EQ(e.key(), "daq.inputs.t_in.channel");
    EXPECT_EQ(e.where().line, line_of(text, "t_in: {channel: 2"));
}

TEST(TemperatureConfig, TInAndTOutOnOneChannelAreNamed) {
    const std::string text = comedi_with_inputs(
        "    t_in:  {channel: 6, at_4ma: 0, at_20ma: 50}\n"
        "    t_out: {channel: 6, at_4ma: 0, at_20ma: 50}\n");
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("AI channel 6 is already used by t_in"));
    EXPECT_EQ(e.key(), "daq.inputs.t_out.channel");
    EXPECT_EQ(e.where().line, line_of(text, "t_out: {channel: 6"));
}

TEST(TemperatureConfig, AChannelBeyondTheBoardIsNamed) {
    const auto e =
        error_of(comedi_with_inputs("    t_out: {channel: 16, at_4ma: 0, at_20ma: 50}\n"));
    EXPECT_THAT(e.what(), HasSubstr("16 is out of range: it must be in [0, 15]"));
    EXPECT_EQ(e.key(), "daq.inputs.t_out.channel");
}

TEST(TemperatureConfig, ChannelAndRangeAreRequired) {
    auto e = error_of(comedi_with_inputs("    t_in: {at_4ma: 0, at_20ma: 50}\n"));
    EXPECT_THAT(e.what(), HasSubstr("the key 'channel' is missing (daq.inputs.t_in.channel)"));
    EXPECT_EQ(e.key(), "daq.inputs.t_in");
    e = error_of(comedi_with_inputs("    t_out: {channel: 5, at_4ma: 0}\n"));
    EXPECT_THAT(e.what(), HasSubstr("the key 'at_20ma' is missing (daq.inputs.t_out.at_20ma)"));
    EXPECT_EQ(e.key(), "daq.inputs.t_out");
}

TEST(TemperatureConfig, ABadRangeIsNamed) {
    auto e = error_of(comedi_with_inputs("    t_out: {channel: 5, at_4ma: 20, at_20ma: 20}\n"));
    EXPECT_THAT(e.what(), HasSubstr("range over 4–20 mA is empty"));
    EXPECT_EQ(e.key(), "daq.inputs.t_out.at_20ma");
    // Below absolute zero: a typing error (or the wrong unit).
    e = error_of(comedi_with_inputs("    t_in: {channel: 4, at_4ma: -300, at_20ma: 50}\n"));
    EXPECT_THAT(e.what(), HasSubstr("-300"));
    EXPECT_EQ(e.key(), "daq.inputs.t_in.at_4ma");
    // A span that cannot hold the NAMUR currents, as for the four.
    const std::string text =
        comedi_with_inputs("    t_in: {channel: 4, shunt_ohms: 500, at_4ma: 0, at_20ma: 50}\n");
    e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("cannot hold 3.6–21 mA through 500 Ω"));
    EXPECT_EQ(e.key(), "daq.inputs.t_in.shunt_ohms");
    EXPECT_EQ(e.where().line, line_of(text, "t_in: {channel: 4"));
}

TEST(TemperatureConfig, UnknownKeysAreRefused) {
    EXPECT_THAT(
        error_of(comedi_with_inputs("    t_in: {channel: 4, at_4ma: 0, at_20ma: 50, unit: C}\n"))
            .what(),
        HasSubstr("daq.inputs.t_in.unit: unknown key"));
    EXPECT_THAT(
        error_of(comedi_with_inputs("    t_inlet: {channel: 4, at_4ma: 0, at_20ma: 50}\n")).what(),
        HasSubstr("daq.inputs.t_inlet: unknown key"));
}

// --- conversion ----------------------------------------------------------------------------

TEST(TemperatureConversion, FourTwelveAndTwentyMilliampsAreTheRangeEndsAndMiddle) {
    const auto c = sim_with_temperatures();
    const InputConversion conv(c.daq);
    EXPECT_TRUE(conv.measures(TemperatureInput::t_in));
    EXPECT_TRUE(conv.measures(TemperatureInput::t_out));
    EXPECT_DOUBLE_EQ(conv.ma_to_value(TemperatureInput::t_in, 4.0), 0.0);
    EXPECT_DOUBLE_EQ(conv.ma_to_value(TemperatureInput::t_in, 12.0), 25.0);
    EXPECT_DOUBLE_EQ(conv.ma_to_value(TemperatureInput::t_in, 20.0), 50.0);
    EXPECT_DOUBLE_EQ(conv.ma_to_value(TemperatureInput::t_out, 4.0), -10.0);
    EXPECT_DOUBLE_EQ(conv.ma_to_value(TemperatureInput::t_out, 12.0), 25.0);
    EXPECT_DOUBLE_EQ(conv.ma_to_value(TemperatureInput::t_out, 20.0), 60.0);
    EXPECT_DOUBLE_EQ(conv.value_to_ma(TemperatureInput::t_out, 25.0), 12.0);
    EXPECT_DOUBLE_EQ(conv.ma_to_volts(TemperatureInput::t_in, 20.0), 5.0);
    EXPECT_DOUBLE_EQ(conv.volts_to_ma(TemperatureInput::t_in, 1.0), 4.0);

    // Through a frame: 250 Ω, so 4 / 12 / 20 mA are 1 / 3 / 5 V.
    ConvertedInput out;
    for (const auto& [volts, t_in, t_out] :
         {std::tuple{1.0, 0.0, -10.0}, std::tuple{3.0, 25.0, 25.0}, std::tuple{5.0, 50.0, 60.0}}) {
        InputFrame f;
        f.volts = {3.0, 3.0, 3.0, 3.0};
        f.temperature_present = {true, true};
        f.temperature_volts = {volts, volts};
        conv.convert(f, 1.0, out);
        EXPECT_NEAR(out.sample.t_in_c, t_in, 1e-12) << volts << " V";
        EXPECT_NEAR(out.sample.t_out_c, t_out, 1e-12) << volts << " V";
        EXPECT_NEAR(out.temperature_ma[0], (volts / 0.25), 1e-12);
        EXPECT_EQ(out.temperature_status[0], ChannelStatus::ok);
        EXPECT_EQ(out.temperature_status[1], ChannelStatus::ok);
        EXPECT_TRUE(out.temperature_present[0]);
    }
    EXPECT_EQ(out.temperature_failures[0], 0u);
}

TEST(TemperatureConversion, ANamurFailureIsNaNAndCountedButNotAnEngineChannelFault) {
    const auto c = sim_with_temperatures();
    const InputConversion conv(c.daq);
    ConvertedInput out;
    InputFrame f;
    f.volts = {3.0, 3.0, 3.0, 3.0};  // the four: 12 mA, fine
    f.temperature_present = {true, true};
    // Open loop (0 mA) and a short (25 mA).
    f.temperature_volts = {0.0, 25.0 * 0.25};
    conv.convert(f, 1.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::open_loop);
    EXPECT_EQ(out.temperature_status[1], ChannelStatus::short_circuit);
    EXPECT_NEAR(out.temperature_ma[1], 25.0, 1e-12);  // the current is kept, for diagnosis
    for (auto s : out.sample.status)
        EXPECT_EQ(s, ChannelStatus::ok);
    EXPECT_NEAR(out.sample.q_in_m3s, 0.003, 1e-12);
    // Saturated (3.7 mA, 20.7 mA): not a measurement either.
    f.temperature_volts = {3.7 * 0.25, 20.7 * 0.25};
    conv.convert(f, 2.0, out);
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::saturated);
    EXPECT_EQ(out.temperature_status[1], ChannelStatus::saturated);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    // No reading at all (NaN volts: the driver had none).
    f.temperature_volts = {nan, 3.0};
    conv.convert(f, 3.0, out);
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::not_finite);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_NEAR(out.sample.t_out_c, 25.0, 1e-12);
    EXPECT_EQ(out.temperature_failures[0], 3u);
    EXPECT_EQ(out.temperature_failures[1], 2u);
    // The edges of the measuring range are measurements (NAMUR: 3.8 and 20.5 mA).
    f.temperature_volts = {3.8 * 0.25, 20.5 * 0.25};
    conv.convert(f, 4.0, out);
    EXPECT_NEAR(out.sample.t_in_c, -0.2 / 16.0 * 50.0, 1e-12);
    EXPECT_NEAR(out.sample.t_out_c, -10.0 + 16.5 / 16.0 * 70.0, 1e-12);
}

TEST(TemperatureConversion, NotConfiguredIsNotMeasured) {
    const auto cfg = leakd::test::prototype_config().daq;
    const InputConversion conv(cfg);
    EXPECT_FALSE(conv.measures(TemperatureInput::t_in));
    EXPECT_TRUE(std::isnan(conv.ma_to_value(TemperatureInput::t_in, 12.0)));
    InputFrame f;
    f.volts = {3.0, 3.0, 3.0, 3.0};
    f.temperature_present = {true, true};  // a driver's reading without a configured scaling
    f.temperature_volts = {3.0, 3.0};
    ConvertedInput out;
    conv.convert(f, 1.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_FALSE(out.temperature_present[0]);
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::ok);  // nothing failed
    EXPECT_EQ(out.temperature_failures[0], 0u);
    // A default frame (a driver that knows nothing of temperatures) is the same.
    InputFrame plain;
    plain.volts = {3.0, 3.0, 3.0, 3.0};
    const InputConversion with(sim_with_temperatures().daq);
    with.convert(plain, 1.0, out);
    EXPECT_FALSE(out.temperature_present[0]);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
}

TEST(TemperatureConversion, EngineeringFramesAndFailedReads) {
    const InputConversion conv(leakd::test::prototype_config().daq);
    InputFrame f;
    f.engineering = true;
    f.t_s = 5.0;
    f.values = {0.0046, 0.0045, 4.5, 1.2};
    f.temperature_present = {true, true};
    f.temperature_values = {18.25, nan};
    ConvertedInput out;
    conv.convert(f, 0.0, out);
    // Replayed temperatures pass as they are, whatever the configuration.
    EXPECT_DOUBLE_EQ(out.sample.t_in_c, 18.25);
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::ok);
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_EQ(out.temperature_status[1], ChannelStatus::not_finite);
    EXPECT_TRUE(std::isnan(out.temperature_ma[0]));
    for (auto s : out.sample.status)
        EXPECT_EQ(s, ChannelStatus::ok);

    InputConversion::mark_failed(6.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::daq_error);
    ConvertedInput fresh;
    InputConversion::mark_failed(6.0, fresh);
    EXPECT_EQ(fresh.temperature_status[0], ChannelStatus::ok);  // never measured
    EXPECT_TRUE(std::isnan(fresh.sample.t_in_c));
}

// --- SimDaq --------------------------------------------------------------------------------

TEST(TemperatureSimDaq, EncodesThePlantsTransmittersThroughTheAdc) {
    const auto c = sim_with_temperatures();
    const LinearConverter adc(65535, c.daq.ai_span.min_v, c.daq.ai_span.max_v);
    const InputConversion conv(c.daq);
    leakd::plant::SensorFrame s;
    s.temperatures = true;
    s.temperature_measured_c = {25.0, 60.0};
    s.temperature_current_ma = {12.0, 20.0};
    InputFrame in;
    in.volts = {3.0, 3.0, 3.0, 3.0};
    SimDaq::encode_temperatures(c.daq, adc, s, in);
    EXPECT_TRUE(in.temperature_present[0]);
    EXPECT_TRUE(in.temperature_present[1]);
    EXPECT_EQ(static_cast<std::uint32_t>(in.temperature_counts[0]), adc.to_counts(3.0));
    ConvertedInput out;
    conv.convert(in, 0.0, out);
    // One LSB of the 16-bit ±10 V ADC in °C: 20 V / 65535 / 0.25 V/mA / 16 mA · span.
    const double lsb_in = 20.0 / 65535 / 0.25 / 16.0 * 50.0;
    const double lsb_out = 20.0 / 65535 / 0.25 / 16.0 * 70.0;
    EXPECT_NEAR(out.sample.t_in_c, 25.0, lsb_in);
    EXPECT_NEAR(out.sample.t_out_c, 60.0, lsb_out);

    // A transmitter's open loop reaches the board as such.
    s.temperature_current_ma = {0.0, 12.0};
    SimDaq::encode_temperatures(c.daq, adc, s, in);
    conv.convert(in, 0.0, out);
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::open_loop);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));

    // A plant without temperature transmitters: no reading (NaN), the four unaffected.
    s.temperatures = false;
    SimDaq::encode_temperatures(c.daq, adc, s, in);
    EXPECT_TRUE(in.temperature_present[0]);
    EXPECT_TRUE(std::isnan(in.temperature_volts[0]));
    conv.convert(in, 0.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_EQ(out.temperature_status[1], ChannelStatus::not_finite);
    for (auto st : out.sample.status)
        EXPECT_EQ(st, ChannelStatus::ok);

    // Not configured: not present, whatever the plant has.
    const auto plain = parse_config(prototype_with_daq("daq: {driver: sim}\n"), "sim.yaml");
    s.temperatures = true;
    SimDaq::encode_temperatures(plain.daq, adc, s, in);
    EXPECT_FALSE(in.temperature_present[0]);
    EXPECT_FALSE(in.temperature_present[1]);
}

TEST(TemperatureSimDaq, ReadGivesThePlantsTemperatures) {
    const auto c = sim_with_temperatures();
    leakd::plant::Scenario scenario;
    scenario.duration_s = 60.0;
    scenario.seed = 3;
    scenario.pump = {{0.0, 0.8}};
    SimDaq daq(c.daq, leakd::common::configured_plant(c), scenario, c.engine.sample_period_s);
    daq.configure();
    const InputConversion conv(c.daq);
    const leakd::hal::ValveOutputs valves(c.daq);
    daq.activate(valves.safe());
    InputFrame in;
    ConvertedInput out;
    for (int k = 0; k < 20; ++k) {
        ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
        conv.convert(in, k * dt, out);
        const auto frame = daq.plant().sensors();
        for (auto st : out.sample.status)
            EXPECT_EQ(st, ChannelStatus::ok);
        // configured_plant gives the plant a transmitter per configured temperature input.
        EXPECT_TRUE(frame.temperatures);
        if (frame.temperatures) {
            const double lsb = 20.0 / 65535 / 0.25 / 16.0 * 70.0;
            EXPECT_NEAR(out.sample.t_in_c,
                        conv.ma_to_value(TemperatureInput::t_in, frame.temperature_current_ma[0]),
                        lsb);
            EXPECT_NEAR(out.sample.t_out_c,
                        conv.ma_to_value(TemperatureInput::t_out, frame.temperature_current_ma[1]),
                        lsb);
            EXPECT_EQ(out.temperature_status[1], ChannelStatus::ok);
        } else {
            EXPECT_TRUE(std::isnan(out.sample.t_in_c));
            EXPECT_TRUE(std::isnan(out.sample.t_out_c));
        }
        ASSERT_TRUE(daq.write(valves.safe()).ok());
    }
}

// --- ReplayDaq and the recording's columns -------------------------------------------------

std::string replay_csv(const std::string& header, const std::string& temperatures_row, int n) {
    std::ostringstream s;
    s.precision(12);
    s << header << "\n";
    for (int k = 0; k < n; ++k) {
        s << k * dt << ",0.0046,0.0045,4.5,1.2";
        if (!temperatures_row.empty()) s << "," << temperatures_row;
        s << "\n";
    }
    return s.str();
}

TEST(TemperatureReplay, WithoutTheColumnsTheTemperaturesAreNotMeasured) {
    leakd::test::TempDir d;
    ReplayDaq daq(d.write("a.csv", replay_csv("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m", "", 3)), dt);
    daq.configure();
    InputFrame in;
    ASSERT_TRUE(daq.read(in).ok());
    EXPECT_FALSE(in.temperature_present[0]);
    EXPECT_FALSE(in.temperature_present[1]);
    ConvertedInput out;
    InputConversion(sim_with_temperatures().daq).convert(in, 0.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::ok);
}

TEST(TemperatureReplay, TheColumnsGiveTheTemperaturesEmptyOrNanIsAFailedReading) {
    leakd::test::TempDir d;
    std::ostringstream s;
    s << "t_s,t_out_c,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_in_c\n"
      << "0,21.5,0.0046,0.0045,4.5,1.2,18.125\n"
      << "0.118,,0.0046,0.0045,4.5,1.2,nan\n"
      << "0.236, 22 ,0.0046,0.0045,4.5,1.2,\n";
    ReplayDaq daq(d.write("b.csv", s.str()), dt);
    daq.configure();
    const InputConversion conv(leakd::test::prototype_config().daq);  // none configured
    InputFrame in;
    ConvertedInput out;
    ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
    EXPECT_TRUE(in.temperature_present[0]);
    EXPECT_TRUE(in.temperature_present[1]);
    conv.convert(in, 0.0, out);
    EXPECT_DOUBLE_EQ(out.sample.t_in_c, 18.125);
    EXPECT_DOUBLE_EQ(out.sample.t_out_c, 21.5);
    ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
    conv.convert(in, 0.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_TRUE(std::isnan(out.sample.t_out_c));
    EXPECT_EQ(out.temperature_status[0], ChannelStatus::not_finite);
    ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
    conv.convert(in, 0.0, out);
    EXPECT_TRUE(std::isnan(out.sample.t_in_c));
    EXPECT_DOUBLE_EQ(out.sample.t_out_c, 22.0);
    EXPECT_EQ(out.temperature_failures[0], 2u);
    for (auto st : out.sample.status)
        EXPECT_EQ(st, ChannelStatus::ok);
}

TEST(TemperatureReplay, OneColumnAloneAndABadCellNamedByLineAndColumn) {
    leakd::test::TempDir d;
    const std::string header = "t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_out_c";
    std::string text = replay_csv(header, "20.0", 15);  // beyond the reader's lookahead
    text += "1.77,0.0046,0.0045,4.5,1.2,warm\n";
    ReplayDaq daq(d.write("c.csv", text), dt);
    daq.configure();
    InputFrame in;
    for (int k = 0; k < 15; ++k) {
        ASSERT_TRUE(daq.read(in).ok()) << daq.last_error();
        EXPECT_FALSE(in.temperature_present[0]);
        EXPECT_TRUE(in.temperature_present[1]);
        EXPECT_DOUBLE_EQ(in.temperature_values[1], 20.0);
    }
    EXPECT_EQ(daq.read(in).status, IoStatus::bad_input);
    EXPECT_THAT(daq.last_error(), HasSubstr(":17:6: t_out_c: 'warm' is not a number"));

    // Infinity is no reading either.
    const auto p = d.write("inf.csv", replay_csv(header, "inf", 3));
    try {
        leakd::common::RecordingReader r(p, dt);
        FAIL() << "accepted inf";
    } catch (const leakd::common::RecordingError& e) {
        EXPECT_THAT(e.what(), HasSubstr("t_out_c: 'inf' is not finite"));
    }
}

TEST(TemperatureReplay, TheTemperatureColumnsAreNotStatusColumns) {
    leakd::test::TempDir d;
    const auto p = d.write("e.csv", replay_csv("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_in_c,"
                                               "t_out_c",
                                               "18,19", 3));
    leakd::common::RecordingReader r(p, dt);
    EXPECT_FALSE(r.has_status());
    EXPECT_TRUE(r.has_temperature(0));
    EXPECT_TRUE(r.has_temperature(1));
    EXPECT_FALSE(r.has_temperature(2));
    const auto q = d.write("f.csv", replay_csv("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,"
                                               "h_out_status",
                                               "ok", 3));
    leakd::common::RecordingReader r2(q, dt);
    EXPECT_TRUE(r2.has_status());
    EXPECT_FALSE(r2.has_temperature(0));
}

TEST(TemperatureRecording, TheColumnsAreWrittenOnlyWhenConfiguredAndReadBackExactly) {
    const leakd::common::RecordingFormat without({"V-1"});
    EXPECT_FALSE(without.temperatures());
    EXPECT_EQ(without.header().find("t_in_c"), std::string::npos);
    EXPECT_EQ(without.header().rfind("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,q_in_ma,", 0), 0u);

    const leakd::common::RecordingFormat with({"V-1"}, true);
    EXPECT_EQ(
        with.header().rfind("t_s,q_in_m3s,q_out_m3s,h_in_m,h_out_m,t_in_c,t_out_c,q_in_ma,", 0),
        0u);
    // The same columns otherwise.
    std::string rest = with.header();
    rest.erase(rest.find(",t_in_c,t_out_c"), std::string(",t_in_c,t_out_c").size());
    EXPECT_EQ(rest, without.header());

    leakd::test::TempDir d;
    std::string text = with.header();
    std::string row;
    const double t_in = 18.123456789012345;
    for (int k = 0; k < 12; ++k) {
        leakd::core::Sample s;
        s.t_s = k * dt;
        s.q_in_m3s = 0.0046;
        s.q_out_m3s = 0.0045;
        s.h_in_m = 4.5;
        s.h_out_m = 1.2;
        s.t_in_c = t_in + k;
        s.t_out_c = k == 5 ? nan : 20.0;  // a failed reading
        const std::array<double, 4> ma{12, 12, 12, 12};
        const std::array<double, 1> valve{0.0};
        leakd::core::Estimate e;
        row.clear();
        with.append_row(s, ma, e, valve, row);
        EXPECT_LE(row.size(), with.max_row_length());
        text += row;
    }
    leakd::common::RecordingReader r(d.write("rec.csv", text), dt);
    EXPECT_TRUE(r.has_temperature(0));
    leakd::common::RecordingRow got;
    int k = 0;
    while (r.next(got)) {
        EXPECT_EQ(got.t_in_c, t_in + k);  // 17 digits: bit-exact
        if (k == 5)
            EXPECT_TRUE(std::isnan(got.t_out_c));
        else
            EXPECT_EQ(got.t_out_c, 20.0);
        ++k;
    }
    EXPECT_EQ(k, 12);
}

}  // namespace
