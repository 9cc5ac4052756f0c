// The `daq:` section: the prototype's values, the defaults that `daq: {driver: sim}` gets, and
// every validation error naming file, line and key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config_error_of.hpp"
#include "hal_test_support.hpp"
#include "leakd/hal/comedi_settings.hpp"
#include "leakd/hal/replay_settings.hpp"
#include "leakd/hal/sim_settings.hpp"

namespace {

using leakd::test::error_of;
using leakd::test::line_of;

using leakd::common::ConfigError;
using leakd::common::parse_config;
using leakd::hal::ComediSettings;
using leakd::hal::ReplaySettings;
using leakd::hal::SimSettings;
using leakd::test::prototype_with_daq;
using testing::HasSubstr;

const std::string inputs_ok =
    "  inputs:\n"
    "    q_in:  {channel: 0, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.006}\n"
    "    q_out: {channel: 1, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 0.006}\n"
    "    h_in:  {channel: 2, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 7.0}\n"
    "    h_out: {channel: 3, shunt_ohms: 250.0, at_4ma: 0.0, at_20ma: 7.0}\n";
const std::string outputs_ok =
    "  outputs:\n"
    "    - {valve: V-1, channel: 0}\n"
    "    - {valve: V-2, channel: 1}\n";

TEST(DaqConfig, ThePrototypeIsThePci6014OnComedi) {
    const auto c = leakd::test::prototype_config();
    const auto& d = c.daq;
    EXPECT_EQ(d.driver, "comedi");
    EXPECT_EQ(d.settings<ComediSettings>().device, "/dev/comedi0");
    EXPECT_EQ(d.board.ai_channels, 16);
    EXPECT_EQ(d.board.ao_channels, 2);
    EXPECT_DOUBLE_EQ(d.ai_span.min_v, -10.0);
    EXPECT_DOUBLE_EQ(d.ai_span.max_v, 10.0);
    EXPECT_TRUE(d.settings<ComediSettings>().lock);
    EXPECT_TRUE(d.settings<ComediSettings>().require_calibration);
    EXPECT_EQ(d.inputs[2].channel, 2);
    EXPECT_DOUBLE_EQ(d.inputs[0].volts_per_ma, 0.25);
    EXPECT_DOUBLE_EQ(d.inputs[0].at_20ma, 0.006);
    EXPECT_DOUBLE_EQ(d.inputs[3].at_20ma, 7.0);
    EXPECT_DOUBLE_EQ(d.namur.open_loop_below_ma, 3.6);
    EXPECT_DOUBLE_EQ(d.namur.short_above_ma, 21.0);
    ASSERT_EQ(d.outputs.size(), 2u);
    EXPECT_EQ(d.outputs[0].valve, "V-1");
    EXPECT_EQ(d.outputs[1].channel, 1);
    EXPECT_EQ(d.output_for("V-3"), nullptr);
    EXPECT_EQ(d.read_retries, 1);
    EXPECT_EQ(d.max_consecutive_failures, 10);
}

TEST(DaqConfig, SimAloneGetsTheDefaults) {
    const auto c = parse_config(prototype_with_daq("daq: {driver: sim}\n"), "sim.yaml");
    const auto& d = c.daq;
    EXPECT_EQ(d.driver, "sim");
    EXPECT_EQ(d.board.ao_channels, 8);
    EXPECT_EQ(d.inputs[0].channel, 0);
    EXPECT_EQ(d.inputs[3].channel, 3);
    EXPECT_DOUBLE_EQ(d.inputs[1].at_20ma, 0.006);
    EXPECT_DOUBLE_EQ(d.inputs[2].at_20ma, 7.0);
    ASSERT_EQ(d.outputs.size(), 3u);  // every valve, AO 0, 1, 2
    EXPECT_EQ(d.outputs[2].valve, "V-3");
    EXPECT_EQ(d.outputs[2].channel, 2);
}

TEST(DaqConfig, NoSectionMeansTheSimulatedBoard) {
    std::string text = prototype_with_daq("");
    const auto c = parse_config(text, "none.yaml");
    EXPECT_EQ(c.daq.driver, "sim");
    EXPECT_EQ(c.daq.outputs.size(), 3u);
}

TEST(DaqConfig, SimScenarioAndFaultsAreReadAndPathsResolvedAgainstTheConfig) {
    const auto c = parse_config(
        prototype_with_daq("daq:\n  driver: sim\n  sim:\n    scenario: scenarios/x.yaml\n"
                           "    faults: {error_every_n: 50, error_burst: 3, lost_at_cycle: 100,"
                           " lost_for_cycles: 20}\n"),
        "/etc/leakd/leakd.yaml");
    EXPECT_EQ(c.daq.settings<SimSettings>().scenario, "/etc/leakd/scenarios/x.yaml");
    EXPECT_EQ(c.daq.settings<SimSettings>().error_every_n, 50);
    EXPECT_EQ(c.daq.settings<SimSettings>().error_burst, 3);
    EXPECT_EQ(c.daq.settings<SimSettings>().lost_at_cycle, 100);
    EXPECT_EQ(c.daq.settings<SimSettings>().lost_for_cycles, 20);
}

TEST(DaqConfig, AChannelUsedTwiceIsNamed) {
    const std::string daq = "daq:\n  driver: comedi\n" +
                            std::string(
                                "  inputs:\n"
                                "    q_in:  {channel: 0}\n"
                                "    q_out: {channel: 0}\n") +
                            outputs_ok;
    const std::string text = prototype_with_daq(daq);
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("AI channel 0 is already used by q_in"));
    EXPECT_EQ(e.key(), "daq.inputs.q_out.channel");
    EXPECT_EQ(e.where().file, "test.yaml");
    EXPECT_EQ(e.where().line, line_of(text, "q_out: {channel: 0}"));
}

TEST(DaqConfig, AChannelClashingWithADefaultIsNamed) {
    // h_in is not listed: it keeps AI 2, which q_in now claims too.
    const std::string text = prototype_with_daq(
        "daq:\n  driver: comedi\n  inputs:\n    q_in: {channel: 2}\n" + outputs_ok);
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("AI channel 2 is already used by"));
    EXPECT_THAT(e.key(), HasSubstr("daq.inputs.q_in"));
}

TEST(DaqConfig, AnAnalogOutputChannelTwiceIsNamed) {
    const std::string text = prototype_with_daq(
        "daq:\n  driver: comedi\n  outputs:\n    - {valve: V-1, channel: 0}\n"
        "    - {valve: V-2, channel: 0}\n");
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("AO channel 0 already drives V-1"));
    EXPECT_EQ(e.key(), "daq.outputs[1].channel");
    EXPECT_EQ(e.where().line, line_of(text, "- {valve: V-2, channel: 0}"));
}

TEST(DaqConfig, AValveNotInValvesIsNamed) {
    const std::string text =
        prototype_with_daq("daq:\n  driver: comedi\n  outputs:\n    - {valve: V-9, channel: 0}\n");
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("'V-9' is not in valves: (V-1, V-2, V-3)"));
    EXPECT_EQ(e.key(), "daq.outputs[0].valve");
    EXPECT_EQ(e.where().line, line_of(text, "- {valve: V-9"));
}

TEST(DaqConfig, AnOutputChannelBeyondTheBoardIsNamed) {
    const std::string text = prototype_with_daq(
        "daq:\n  driver: comedi\n  board: {ai_channels: 16, ao_channels: 2}\n"
        "  outputs:\n    - {valve: V-3, channel: 2}\n");
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("AO channel 2 is beyond the board (2 AO channels: 0–1)"));
    EXPECT_EQ(e.key(), "daq.outputs[0].channel");
}

TEST(DaqConfig, AnInputChannelBeyondTheBoardIsNamed) {
    const std::string text = prototype_with_daq(
        "daq:\n  driver: comedi\n  inputs:\n    h_out: {channel: 16}\n" + outputs_ok);
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("16 is out of range: it must be in [0, 15]"));
    EXPECT_EQ(e.key(), "daq.inputs.h_out.channel");
}

TEST(DaqConfig, ThreeValvesOnTwoOutputsNeedAnExplicitList) {
    const auto e = error_of(prototype_with_daq("daq: {driver: comedi}\n"));
    EXPECT_THAT(e.what(), HasSubstr("3 valves but the board has 2 AO channels"));
}

TEST(DaqConfig, ARangeThatCannotHoldTheLoopCurrentIsNamed) {
    // 500 Ω: 21 mA is 10.5 V, beyond the ±10 V span.
    const std::string text = prototype_with_daq(
        "daq:\n  driver: comedi\n  inputs:\n    h_in: {channel: 2, shunt_ohms: 500}\n" +
        outputs_ok);
    const auto e = error_of(text);
    EXPECT_THAT(e.what(), HasSubstr("cannot hold 3.6–21 mA through 500 Ω"));
    EXPECT_EQ(e.key(), "daq.inputs.h_in.shunt_ohms");
    EXPECT_EQ(e.where().line, line_of(text, "h_in: {channel: 2"));
}

TEST(DaqConfig, ANarrowSpanIsCheckedForSignalsNotListedToo) {
    const auto e =
        error_of(prototype_with_daq("daq:\n  driver: comedi\n  ai: {min_v: -5, max_v: 5}\n"
                                    "  inputs:\n    q_in: {channel: 0, volts_per_ma: 0.25}\n" +
                                    outputs_ok));
    EXPECT_THAT(e.what(), HasSubstr("cannot hold"));
    EXPECT_THAT(e.what(), HasSubstr("5.25 V"));
}

TEST(DaqConfig, AnOutputSpanThatCannotHoldTheDriveIsNamed) {
    const auto e = error_of(prototype_with_daq(
        "daq:\n  driver: comedi\n  outputs:\n    - {valve: V-1, channel: 0, volts_per_ma: 0.6}\n"));
    EXPECT_THAT(e.what(), HasSubstr("cannot hold 4–20 mA through 0.6 V/mA"));
    EXPECT_EQ(e.key(), "daq.outputs[0].volts_per_ma");
}

TEST(DaqConfig, ShuntAndGainTogetherAreRefused) {
    const auto e = error_of(prototype_with_daq(
        "daq:\n  driver: comedi\n  inputs:\n    q_in: {shunt_ohms: 250, volts_per_ma: 0.25}\n" +
        outputs_ok));
    EXPECT_THAT(e.what(), HasSubstr("either shunt_ohms or volts_per_ma"));
}

TEST(DaqConfig, TheReplaysResamplingAndLongestGapHaveDefaultsAndRanges) {
    const auto plain = parse_config(
        prototype_with_daq("daq: {driver: replay, replay: {input: a.csv}}\n"), "r.yaml");
    EXPECT_FALSE(plain.daq.settings<ReplaySettings>().resample);
    EXPECT_DOUBLE_EQ(plain.daq.settings<ReplaySettings>().max_gap_s, 3600.0);
    const auto set = parse_config(
        prototype_with_daq(
            "daq: {driver: replay, replay: {input: a.csv, resample: true, max_gap_s: 60}}\n"),
        "r.yaml");
    EXPECT_TRUE(set.daq.settings<ReplaySettings>().resample);
    EXPECT_DOUBLE_EQ(set.daq.settings<ReplaySettings>().max_gap_s, 60.0);
    EXPECT_THAT(error_of(prototype_with_daq(
                             "daq: {driver: replay, replay: {input: a.csv, max_gap_s: 0}}\n"))
                    .what(),
                HasSubstr("daq.replay.max_gap_s"));
    EXPECT_THAT(error_of(prototype_with_daq(
                             "daq: {driver: replay, replay: {input: a.csv, resample: maybe}}\n"))
                    .what(),
                HasSubstr("daq.replay.resample"));
}

TEST(DaqConfig, StrictnessAndRanges) {
    EXPECT_THAT(error_of(prototype_with_daq("daq: {driver: sim, devcie: /dev/x}\n")).what(),
                HasSubstr("daq.devcie: unknown key"));
    EXPECT_THAT(error_of(prototype_with_daq("daq: {driver: ni}\n")).what(),
                HasSubstr("'ni' is not one of: comedi, sim, replay"));
    EXPECT_THAT(error_of(prototype_with_daq("daq: {driver: sim, settle_s: 0.001}\n")).what(),
                HasSubstr("daq.settle_s"));
    EXPECT_THAT(
        error_of(prototype_with_daq("daq: {driver: sim, ai: {min_v: 5, max_v: -5}}\n")).what(),
        HasSubstr("is empty"));
    EXPECT_THAT(
        error_of(prototype_with_daq("daq: {driver: sim, namur: {measure_min_ma: 4.5}}\n")).what(),
        HasSubstr("must be at most 4 mA"));
    EXPECT_THAT(error_of(prototype_with_daq(
                             "daq: {driver: sim, inputs: {q_in: {at_4ma: 1, at_20ma: 1}}}\n"))
                    .what(),
                HasSubstr("range over 4–20 mA is empty"));
    EXPECT_THAT(
        error_of(prototype_with_daq("daq:\n  driver: sim\n  outputs:\n"
                                    "    - {valve: V-1, channel: 0, safe_open_percent: 120}\n"))
            .what(),
        HasSubstr("daq.outputs[0].safe_open_percent"));
    EXPECT_THAT(error_of(prototype_with_daq("daq:\n  driver: sim\n  sim:\n"
                                            "    faults: {error_every_n: 3, error_burst: 3}\n"))
                    .what(),
                HasSubstr("no read would succeed"));
}

}  // namespace
