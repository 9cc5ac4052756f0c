// Scenario files (docs/configuration.md "Scenario files"; src/scenario/src/scenario_loader.cpp):
// the shipped scenarios and every class of bad input, each naming file, line and key.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"
#include "leakd/scenario/scenario.hpp"

using leakd::common::ConfigError;
using leakd::common::load_scenario;
using leakd::common::parse_scenario;
using leakd::plant::Channel;
using leakd::plant::FaultKind;
using testing::HasSubstr;

namespace {

const leakd::common::Config& sim_config() {
    static const auto c =
        leakd::common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml");
    return c;
}

std::string scenario_path(const std::string& name) {
    return std::string(LEAKD_SOURCE_DIR) + "/config/scenarios/" + name;
}

const std::string base = R"(duration_s: 1200
seed: 4
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
)";

int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    if (pos == std::string::npos) return -1;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

ConfigError error_of(const std::string& text) {
    try {
        (void)parse_scenario(text, "s.yaml", sim_config());
    } catch (const ConfigError& e) {
        return e;
    }
    ADD_FAILURE() << "expected a ConfigError for:\n" << text;
    return ConfigError({}, "", "none");
}

/// The error's key, and that it is located on the line holding `needle`.
void expect_error(const std::string& text, const std::string& key, const std::string& needle,
                  const std::string& words) {
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.where().line, line_of(text, needle)) << e.what();
    EXPECT_GT(e.where().column, 0) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("s.yaml:" + std::to_string(line_of(text, needle))));
    EXPECT_THAT(e.what(), HasSubstr(words));
}

TEST(Scenarios, EveryShippedScenarioLoads) {
    int n = 0;
    for (const auto& f : std::filesystem::directory_iterator(scenario_path(""))) {
        if (f.path().extension() != ".yaml") continue;
        EXPECT_NO_THROW((void)load_scenario(f.path().string(), sim_config())) << f.path();
        ++n;
    }
    EXPECT_GE(n, 6);
}

TEST(Scenarios, ExperimentOne) {
    const auto s = load_scenario(scenario_path("experiment1.yaml"), sim_config());
    EXPECT_DOUBLE_EQ(s.duration_s, 1200.0);
    ASSERT_EQ(s.pump.size(), 2u);
    EXPECT_DOUBLE_EQ(s.pump[0].speed, 0.80);
    EXPECT_DOUBLE_EQ(s.pump[1].t_s, 200.0);
    EXPECT_DOUBLE_EQ(s.pump[1].speed, 0.86);
    ASSERT_EQ(s.leaks.size(), 1u);
    EXPECT_DOUBLE_EQ(s.leaks[0].t_s, 600.0);
    EXPECT_DOUBLE_EQ(*s.leaks[0].position_m, 20.0);
    EXPECT_DOUBLE_EQ(*s.leaks[0].flow_m3s, 1.0e-4);
    EXPECT_DOUBLE_EQ(s.leaks[0].opening_s, 30.0);
    ASSERT_TRUE(s.plant.has_value());
    EXPECT_EQ(s.plant->reaches, 68);
}

TEST(Scenarios, LeakFreeDay) {
    const auto s = load_scenario(scenario_path("leak-free-day.yaml"), sim_config());
    EXPECT_DOUBLE_EQ(s.duration_s, 86400.0);
    EXPECT_TRUE(s.leaks.empty());
    ASSERT_EQ(s.pump.size(), 144u);
    for (std::size_t i = 0; i < s.pump.size(); ++i) {
        EXPECT_DOUBLE_EQ(s.pump[i].t_s, 600.0 * static_cast<double>(i));
        EXPECT_GE(s.pump[i].speed, 0.70);
        EXPECT_LE(s.pump[i].speed, 1.00);
    }
}

TEST(Scenarios, FaultAndValveLeaks) {
    const auto f = load_scenario(scenario_path("fault-h-out-open-loop.yaml"), sim_config());
    ASSERT_EQ(f.faults.size(), 1u);
    EXPECT_EQ(f.faults[0].channel, Channel::h_out);
    EXPECT_EQ(f.faults[0].kind, FaultKind::open_loop);
    EXPECT_DOUBLE_EQ(f.faults[0].duration_s, 120.0);
    for (int v = 1; v <= 3; ++v) {
        const auto s =
            load_scenario(scenario_path("leak-v" + std::to_string(v) + ".yaml"), sim_config());
        ASSERT_EQ(s.leaks.size(), 1u);
        EXPECT_EQ(s.leaks[0].valve, "V-" + std::to_string(v));
        EXPECT_DOUBLE_EQ(s.leaks[0].open_percent, 100.0);
    }
}

TEST(Scenarios, EverySection) {
    const std::string text = base + R"(leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4}
  - {t_s: 700, valve: V-2, open_percent: 50}
  - {t_s: 800, position_m: 64.5, emitter_coeff: 2.0e-5, opening_s: 0.5}
sensors:
  q_in: {noise_std: 2.0e-5, bias: 1.0e-6, gain_error: -0.02}
faults:
  - {t_s: 300, channel: h_out, kind: open_loop}
  - {t_s: 310, channel: q_in, kind: short, current_ma: 24.0, duration_s: 5}
  - {t_s: 320, channel: q_out, kind: spike, amplitude: 0.001, width_s: 0.2, interval_s: 2}
  - {t_s: 330, channel: h_in, kind: drift, rate: 1.0e-4}
  - {t_s: 340, channel: h_in, kind: stuck, duration_s: 30}
valve_commands:
  - {t_s: 900, valve: V-1, open_percent: 100}
plant:
  reaches: 34
  numerics: {friction_table_points: 4096}
)";
    const auto s = parse_scenario(text, "s.yaml", sim_config());
    EXPECT_EQ(s.seed, 4u);
    ASSERT_EQ(s.leaks.size(), 3u);
    EXPECT_DOUBLE_EQ(s.leaks[0].opening_s, 30.0);  // plant.leak_opening_s
    EXPECT_EQ(s.leaks[1].valve, "V-2");
    EXPECT_DOUBLE_EQ(s.leaks[1].open_percent, 50.0);
    EXPECT_DOUBLE_EQ(*s.leaks[2].emitter_coeff, 2.0e-5);
    EXPECT_FALSE(s.leaks[2].flow_m3s.has_value());
    ASSERT_EQ(s.faults.size(), 5u);
    EXPECT_TRUE(std::isinf(s.faults[0].duration_s));
    EXPECT_DOUBLE_EQ(s.faults[1].current_ma, 24.0);
    EXPECT_EQ(s.faults[2].kind, FaultKind::spike);
    EXPECT_DOUBLE_EQ(s.faults[3].rate, 1.0e-4);
    EXPECT_TRUE(std::isnan(s.faults[3].amplitude));
    ASSERT_EQ(s.valve_commands.size(), 1u);
    EXPECT_EQ(s.valve_commands[0].valve, "V-1");
    EXPECT_EQ(s.plant->reaches, 34);
    EXPECT_EQ(s.plant->numerics.friction_table_points, 4096);
    EXPECT_DOUBLE_EQ(s.plant->sensors.channels[0].noise_std, 2.0e-5);
    EXPECT_DOUBLE_EQ(s.plant->sensors.channels[0].bias, 1.0e-6);
    EXPECT_DOUBLE_EQ(s.plant->sensors.channels[0].gain_error, -0.02);
    EXPECT_DOUBLE_EQ(s.plant->sensors.channels[1].noise_std, 1.0e-5);  // untouched
    // The configuration's own plant is not changed by a scenario.
    EXPECT_EQ(sim_config().plant->reaches, 68);
}

TEST(Scenarios, TextbookPlantOverride) {
    const std::string text = R"(duration_s: 60
plant:
  reaches: 51
  pipe: {wave_speed_ms: 360.0, gravity_ms2: 9.8}
  friction: {model: constant, f: 0.021}
  upstream: {type: reservoir, head_m: 5.0}
  downstream: {type: valve, flow_m3s: 0.0046,
               closure: {t_s: 1.0, duration_s: 1.0, law: linear_flow}}
)";
    const auto s = parse_scenario(text, "s.yaml", sim_config());
    const auto& p = *s.plant;
    EXPECT_EQ(p.reaches, 51);
    EXPECT_DOUBLE_EQ(*p.pipe.wave_speed_ms, 360.0);
    EXPECT_DOUBLE_EQ(p.pipe.gravity_ms2, 9.8);
    EXPECT_EQ(p.friction.model, leakd::plant::FrictionSpec::Model::constant);
    EXPECT_EQ(p.upstream.kind, leakd::plant::UpstreamSpec::Kind::reservoir);
    EXPECT_EQ(p.downstream.kind, leakd::plant::DownstreamSpec::Kind::valve);
    EXPECT_EQ(p.downstream.closure.law, leakd::plant::ClosureSpec::Law::linear_flow);
    EXPECT_TRUE(s.pump.empty());  // a reservoir needs no pump
}

TEST(ScenarioErrors, UnknownKey) {
    const std::string text = base + "leaks:\n  - {t_s: 600, positon_m: 20.0, flow_m3s: 1.0e-4}\n";
    // Neither position_m nor valve is given; the misspelt key is what the message names.
    const auto e = error_of(text);
    EXPECT_EQ(e.where().line, line_of(text, "positon_m"));
    const std::string text2 =
        base + "leaks:\n  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, size: 2}\n";
    expect_error(text2, "leaks[0].size", "size", "unknown key");
    expect_error(base + "colour: blue\n", "colour", "colour", "unknown key");
}

TEST(ScenarioErrors, AnotherKindsParameterIsUnknown) {
    const std::string text =
        base + "faults:\n  - {t_s: 300, channel: h_out, kind: open_loop, rate: 1.0}\n";
    expect_error(text, "faults[0].rate", "rate", "unknown key");
}

TEST(ScenarioErrors, WrongType) {
    expect_error("duration_s: long\npump:\n  - {t_s: 0, speed: 0.8}\n", "duration_s", "long",
                 "number");
    expect_error(base + "leaks: {t_s: 600}\n", "leaks", "t_s: 600", "list");
    expect_error(base + "faults:\n  - {t_s: 300, channel: h_mid, kind: open_loop}\n",
                 "faults[0].channel", "h_mid", "not one of");
}

TEST(ScenarioErrors, Missing) {
    const auto e = error_of("seed: 3\npump:\n  - {t_s: 0, speed: 0.8}\n");
    EXPECT_THAT(e.what(), HasSubstr("duration_s"));
    EXPECT_THAT(error_of("duration_s: 100\n").what(), HasSubstr("pump"));
    expect_error(base + "leaks:\n  - {position_m: 20.0, flow_m3s: 1.0e-4}\n", "leaks[0]",
                 "position_m", "t_s");
    expect_error(base + "leaks:\n  - {t_s: 600, position_m: 20.0}\n", "leaks[0]", "position_m",
                 "flow_m3s or emitter_coeff");
}

TEST(ScenarioErrors, OutOfRange) {
    const std::string text = base + "  - {t_s: 300, speed: 3.0}\n";
    expect_error(text, "pump[2].speed", "speed: 3.0", "out of range");
    expect_error(base + "leaks:\n  - {t_s: 1300, position_m: 20.0, flow_m3s: 1.0e-4}\n",
                 "leaks[0].t_s", "1300", "out of range");
    expect_error(base + "valve_commands:\n  - {t_s: 10, valve: V-1, open_percent: 120}\n",
                 "valve_commands[0].open_percent", "open_percent: 120", "out of range");
}

TEST(ScenarioErrors, LeakAtAValveThatDoesNotExist) {
    const std::string text = base + "leaks:\n  - {t_s: 600, valve: V-4}\n";
    expect_error(text, "leaks[0].valve", "V-4", "no valve named 'V-4'");
    expect_error(base + "valve_commands:\n  - {t_s: 10, valve: V-0, open_percent: 100}\n",
                 "valve_commands[0].valve", "V-0", "no valve named");
}

TEST(ScenarioErrors, LeakBeyondThePipe) {
    const std::string text = base + "leaks:\n  - {t_s: 600, position_m: 85.5, flow_m3s: 1.0e-4}\n";
    expect_error(text, "leaks[0].position_m", "85.5", "beyond the pipe");
}

TEST(ScenarioErrors, TimesGoingBackwards) {
    expect_error("duration_s: 100\npump:\n  - {t_s: 50, speed: 0.8}\n  - {t_s: 40, speed: 0.9}\n",
                 "pump[1].t_s", "t_s: 40", "backwards");
    expect_error("duration_s: 100\npump:\n  - {t_s: 0, speed: 0.8}\n  - {t_s: 0, speed: 0.9}\n",
                 "pump[1].t_s", "t_s: 0, speed: 0.9", "backwards");
    const std::string leaks = base +
                              "leaks:\n  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4}\n"
                              "  - {t_s: 500, valve: V-1}\n";
    expect_error(leaks, "leaks[1].t_s", "t_s: 500", "backwards");
    const std::string faults = base +
                               "faults:\n  - {t_s: 300, channel: h_out, kind: stuck}\n"
                               "  - {t_s: 200, channel: h_in, kind: stuck}\n";
    expect_error(faults, "faults[1].t_s", "t_s: 200, channel", "backwards");
}

TEST(ScenarioErrors, WhatOnlyThePlantCanJudgeIsLocatedToo) {
    // A valve discharging against a head above the pipe's: no initial flow through it.
    const std::string text = R"(duration_s: 60
plant:
  upstream: {type: reservoir, head_m: 5.0}
  downstream: {type: valve, flow_m3s: 0.0046, downstream_head_m: 10.0}
)";
    expect_error(text, "plant.downstream.downstream_head_m", "downstream_head_m", "positive head");
}

TEST(ScenarioErrors, SyntaxError) {
    const auto e = error_of("duration_s: [1200\n");
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
    EXPECT_GT(e.where().line, 0);
}

}  // namespace

// A duration the runners' cycle count cannot hold (1e300 s ran no cycle at all) is refused.
TEST(ScenarioErrors, DurationBeyondAHundredMillionSeconds) {
    expect_error("duration_s: 1.0e300\n", "duration_s", "duration_s", "out of range");
    expect_error("duration_s: 1.5e8\n", "duration_s", "duration_s", "(0, 100000000]");
    std::string longest = base;
    longest.replace(longest.find("1200"), 4, "1.0e8");
    EXPECT_NO_THROW((void)parse_scenario(longest, "s.yaml", sim_config()));
}

// The instrument models and the water's temperature (issue 12 part 5; docs/plant.md §5).
namespace {

/// config/prototype-sim.yaml with the DAQ's temperature inputs t_in and t_out.
const leakd::common::Config& sim_config_with_temperatures() {
    static const auto c = [] {
        std::ifstream in(std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml");
        std::stringstream ss;
        ss << in.rdbuf();
        std::string text = ss.str();
        const std::string driver = "  driver: sim\n";
        const auto pos = text.find(driver);
        text.insert(pos + driver.size(),
                    "  inputs:\n"
                    "    t_in:  {channel: 4, at_4ma: 0.0, at_20ma: 50.0}\n"
                    "    t_out: {channel: 5, at_4ma: 0.0, at_20ma: 50.0}\n");
        return leakd::common::parse_config(
            text, std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml");
    }();
    return c;
}

TEST(ScenarioInstruments, TemperatureProfile) {
    const std::string text = base + R"(temperature:
  - {t_s: 0, celsius: 20.0}
  - {t_s: 3600, celsius: 22.0}
)";
    const auto s = parse_scenario(text, "s.yaml", sim_config());
    ASSERT_EQ(s.temperature.size(), 2u);
    EXPECT_DOUBLE_EQ(s.temperature[0].t_s, 0.0);
    EXPECT_DOUBLE_EQ(s.temperature[0].celsius, 20.0);
    EXPECT_DOUBLE_EQ(s.temperature[1].t_s, 3600.0);  // beyond duration_s: it shapes the ramp
    EXPECT_DOUBLE_EQ(s.temperature[1].celsius, 22.0);
    EXPECT_TRUE(parse_scenario(base, "s.yaml", sim_config()).temperature.empty());
    // The flow form of the brief.
    const auto f = parse_scenario(
        base + "temperature: [{t_s: 0, celsius: 20.0}, {t_s: 3600, celsius: 22.0}]\n", "s.yaml",
        sim_config());
    EXPECT_EQ(f.temperature.size(), 2u);
}

TEST(ScenarioInstruments, TemperatureProfileErrors) {
    expect_error(
        base + "temperature:\n  - {t_s: 100, celsius: 20.0}\n  - {t_s: 50, celsius: 21.0}\n",
        "temperature[1].t_s", "t_s: 50", "a profile's points need increasing times");
    expect_error(base + "temperature:\n  - {t_s: 0, celsius: 120.0}\n", "temperature[0].celsius",
                 "celsius: 120.0", "out of range");
    expect_error(base + "temperature:\n  - {t_s: 0, celsius: -3}\n", "temperature[0].celsius",
                 "celsius: -3", "[0, 100]");
    expect_error(base + "temperature:\n  - {t_s: 0}\n", "temperature[0]", "t_s: 0}", "celsius");
    expect_error(base + "temperature:\n  - {t_s: 0, celsius: 20, kelvin: 293}\n",
                 "temperature[0].kelvin", "kelvin", "unknown key");
    expect_error(base + "temperature:\n  - {t_s: -1, celsius: 20}\n", "temperature[0].t_s",
                 "t_s: -1", "out of range");
    expect_error(base + "temperature: {t_s: 0, celsius: 20}\n", "temperature", "celsius: 20}",
                 "list");
}

TEST(ScenarioInstruments, SensorKeys) {
    const std::string text = base + R"(sensors:
  q_in:  {time_constant_s: 2.0, quantum: 1.0e-5, hold_s: 0.354, noise_std: 5.0e-5}
  h_in:  {time_constant_s: 0.03}
  h_out: {quantum: 0.01, noise_std: 3.0e-2, slow_noise_std: 2.0e-3}
)";
    const auto s = parse_scenario(text, "s.yaml", sim_config());
    const auto& c = s.plant->sensors.channels;
    EXPECT_DOUBLE_EQ(c[0].time_constant_s, 2.0);
    EXPECT_DOUBLE_EQ(c[0].rise_time_s, 0.0);
    EXPECT_DOUBLE_EQ(c[0].quantum, 1.0e-5);
    EXPECT_DOUBLE_EQ(c[0].hold_s, 0.354);
    EXPECT_DOUBLE_EQ(c[0].noise_std, 5.0e-5);  // five times the nominal
    // The scenario's time constant replaces the configured rise time: no conflict.
    EXPECT_DOUBLE_EQ(c[2].time_constant_s, 0.03);
    EXPECT_DOUBLE_EQ(c[2].rise_time_s, 0.0);
    EXPECT_DOUBLE_EQ(c[3].rise_time_s, 0.06);  // untouched
    EXPECT_DOUBLE_EQ(c[3].quantum, 0.01);
    EXPECT_DOUBLE_EQ(c[3].noise_std, 3.0e-2);  // ten times the nominal
}

TEST(ScenarioInstruments, SensorKeyErrors) {
    expect_error(base + "sensors:\n  q_in: {rise_time_s: 1.0, time_constant_s: 2.0}\n",
                 "sensors.q_in.time_constant_s", "time_constant_s: 2.0", "not both");
    expect_error(base + "sensors:\n  h_out: {quantum: 7.5}\n", "sensors.h_out.quantum",
                 "quantum: 7.5", "exceeds the instrument's span (7)");
    expect_error(base + "sensors:\n  q_out: {hold_s: -1}\n", "sensors.q_out.hold_s", "hold_s: -1",
                 "out of range");
    expect_error(base + "sensors:\n  q_out: {gain_error: 0.7}\n", "sensors.q_out.gain_error",
                 "gain_error: 0.7", "out of range");
    expect_error(base + "sensors:\n  q_out: {holds: 0.354}\n", "sensors.q_out.holds", "holds",
                 "unknown key");
    expect_error(base + "sensors:\n  t_in: {noise_std: 0.05}\n", "sensors.t_in", "t_in",
                 "daq.inputs.t_in is not configured");
}

TEST(ScenarioInstruments, TemperatureTransmitters) {
    const std::string text =
        base + R"(temperature: [{t_s: 0, celsius: 20.0}, {t_s: 3600, celsius: 22.0}]
sensors:
  t_in:  {noise_std: 0.05, quantum: 0.1}
  t_out: {rise_time_s: 2.0}
)";
    const auto s = parse_scenario(text, "s.yaml", sim_config_with_temperatures());
    ASSERT_TRUE(s.plant->sensors.temperatures[0].has_value());
    EXPECT_DOUBLE_EQ(s.plant->sensors.temperatures[0]->noise_std, 0.05);
    EXPECT_DOUBLE_EQ(s.plant->sensors.temperatures[0]->quantum, 0.1);
    EXPECT_DOUBLE_EQ(s.plant->sensors.temperatures[0]->range_max, 50.0);
    EXPECT_DOUBLE_EQ(s.plant->sensors.temperatures[1]->rise_time_s, 2.0);
    EXPECT_DOUBLE_EQ(s.plant->sensors.temperatures[1]->time_constant_s, 0.0);
    leakd::plant::Plant p(*s.plant, s);
    p.advance_to(1800.0);
    EXPECT_NEAR(p.truth().temperature_c, 21.0, 1e-3);
    const auto f = p.sensors();
    EXPECT_TRUE(f.temperatures);
    EXPECT_NEAR(f.temperature_measured_c[0], 21.0, 0.3);
    EXPECT_NEAR(std::remainder(f.temperature_measured_c[0], 0.1), 0.0, 1e-9);
}

TEST(ScenarioInstruments, FluidTemperatureOverride) {
    const auto s =
        parse_scenario(base + "plant: {fluid_temperature_c: 8.0}\n", "s.yaml", sim_config());
    EXPECT_DOUBLE_EQ(s.plant->fluid_temperature_c, 8.0);
    expect_error(base + "plant: {fluid_temperature_c: 101}\n", "plant.fluid_temperature_c",
                 "fluid_temperature_c", "out of range");
}

TEST(ScenarioInstruments, EveryInstrumentsScenarioLoads) {
    int n = 0;
    for (const auto& f : std::filesystem::directory_iterator(scenario_path("instruments"))) {
        if (f.path().extension() != ".yaml") continue;
        EXPECT_NO_THROW((void)load_scenario(f.path().string(), sim_config())) << f.path();
        ++n;
    }
    // Eleven instrument cases, each as a leak template and leak-free for 6 h, and three after an
    // hour leak-free (warming-1h, warming-1h-stops, combined-1h).
    EXPECT_EQ(n, 25);
}

TEST(ScenarioInstruments, TheMeterScenariosGiveTheOutletMeterItsSpanError) {
    const auto span =
        load_scenario(scenario_path("instruments/meter-span-error.yaml"), sim_config());
    EXPECT_DOUBLE_EQ(span.plant->sensors.channels[1].gain_error, 0.03);
    EXPECT_DOUBLE_EQ(span.plant->sensors.channels[0].gain_error, 0.0);
    const auto bench = load_scenario(
        scenario_path("instruments/bench-like-meters-leak-free-6h.yaml"), sim_config());
    EXPECT_DOUBLE_EQ(bench.plant->sensors.channels[1].gain_error, -0.126);
    EXPECT_DOUBLE_EQ(bench.plant->sensors.channels[1].bias, 5.4e-4);
    EXPECT_TRUE(bench.leaks.empty());
}

TEST(ScenarioInstruments, TheInstrumentsScenariosSayWhatTheyAre) {
    const auto held = load_scenario(scenario_path("instruments/held.yaml"), sim_config());
    for (const auto& c : held.plant->sensors.channels)
        EXPECT_DOUBLE_EQ(c.hold_s, 0.354);
    ASSERT_EQ(held.leaks.size(), 1u);
    EXPECT_DOUBLE_EQ(held.leaks[0].t_s, 600.0);
    const auto warm = load_scenario(scenario_path("instruments/warming.yaml"), sim_config());
    ASSERT_EQ(warm.temperature.size(), 2u);
    EXPECT_DOUBLE_EQ(warm.temperature[1].celsius - warm.temperature[0].celsius,
                     2.0 * (warm.temperature[1].t_s - warm.temperature[0].t_s) / 3600.0);
    const auto comb = load_scenario(scenario_path("instruments/combined.yaml"), sim_config());
    EXPECT_DOUBLE_EQ(comb.plant->sensors.channels[2].noise_std, 0.02);
    EXPECT_DOUBLE_EQ(comb.plant->sensors.channels[3].quantum, 0.01);
    EXPECT_DOUBLE_EQ(comb.plant->sensors.channels[1].time_constant_s, 2.0);
    EXPECT_DOUBLE_EQ(comb.plant->sensors.channels[0].hold_s, 0.354);
    EXPECT_FALSE(comb.temperature.empty());
    const auto free6 =
        load_scenario(scenario_path("instruments/combined-leak-free-6h.yaml"), sim_config());
    EXPECT_DOUBLE_EQ(free6.duration_s, 21600.0);
    EXPECT_TRUE(free6.leaks.empty());
    for (std::size_t i = 0; i < free6.pump.size(); ++i) {
        EXPECT_GE(free6.pump[i].speed, 0.75);
        EXPECT_LE(free6.pump[i].speed, 0.90);
        if (i > 0) {  // set points 30 to 60 minutes apart
            EXPECT_GE(free6.pump[i].t_s - free6.pump[i - 1].t_s, 1800.0);
            EXPECT_LE(free6.pump[i].t_s - free6.pump[i - 1].t_s, 3600.0);
        }
    }
}

}  // namespace
