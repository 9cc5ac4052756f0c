// The `plant:` section (src/config/src/plant_config.cpp) and config/prototype-sim.yaml.

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"
#include "leakd/scenario/scenario.hpp"

using leakd::common::ConfigError;
using leakd::common::load_config;
using leakd::common::parse_config;
using testing::HasSubstr;

namespace {

std::string read(const std::string& relative) {
    std::ifstream in(std::string(LEAKD_SOURCE_DIR) + "/" + relative);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A top-level section's text: from its key to the next top-level key, trailing blank and
/// comment lines dropped.
std::string section(const std::string& text, const std::string& key) {
    std::istringstream in(text);
    std::string line;
    std::string out;
    bool inside = false;
    while (std::getline(in, line)) {
        const bool top = !line.empty() && line[0] != ' ' && line[0] != '#';
        if (top) inside = line.rfind(key + ":", 0) == 0;
        if (inside) out += line + "\n";
    }
    while (true) {
        const auto last = out.find_last_of('\n', out.size() - 2);
        const std::string tail = out.substr(last + 1);
        if (out.size() < 2 || !(tail == "\n" || tail[0] == '#')) break;
        out.erase(last + 1);
    }
    return out;
}

std::string sim_text() {
    return read("config/prototype-sim.yaml");
}

/// prototype-sim.yaml with its first line matching `pattern` replaced.
std::string with_line(const std::string& pattern, const std::string& replacement) {
    std::string text = sim_text();
    const std::regex re(pattern);
    std::smatch m;
    if (!std::regex_search(text, m, re)) throw std::runtime_error("pattern not found: " + pattern);
    return text.substr(0, m.position(0)) + replacement + text.substr(m.position(0) + m.length(0));
}

int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    if (pos == std::string::npos) return -1;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

ConfigError error_of(const std::string& text) {
    try {
        (void)parse_config(text, "sim.yaml");
    } catch (const ConfigError& e) {
        return e;
    }
    ADD_FAILURE() << "expected a ConfigError";
    return ConfigError({}, "", "none");
}

TEST(PlantConfig, SimConfigSharesPipeValvesAndDetectorWithThePrototype) {
    const std::string real = read("config/prototype.yaml");
    const std::string sim = sim_text();
    for (const char* key : {"pipe", "valves", "detector"}) {
        const std::string a = section(real, key);
        EXPECT_GT(a.size(), 20u) << key;
        EXPECT_EQ(a, section(sim, key)) << "section " << key << " differs";
    }
}

TEST(PlantConfig, SimConfigLoadsThePrototypePlant) {
    const auto c = load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype-sim.yaml");
    ASSERT_TRUE(c.plant.has_value());
    const leakd::plant::PlantConfig& p = *c.plant;
    const leakd::plant::PlantConfig defaults;
    EXPECT_EQ(p.reaches, 68);
    EXPECT_EQ(p.friction.model, leakd::plant::FrictionSpec::Model::swamee_jain);
    EXPECT_DOUBLE_EQ(p.friction.roughness_m, defaults.friction.roughness_m);
    EXPECT_EQ(p.upstream.kind, leakd::plant::UpstreamSpec::Kind::pump);
    EXPECT_DOUBLE_EQ(p.upstream.pump.suction_head_m, defaults.upstream.pump.suction_head_m);
    EXPECT_DOUBLE_EQ(p.upstream.pump.shutoff_head_m, defaults.upstream.pump.shutoff_head_m);
    EXPECT_DOUBLE_EQ(p.upstream.pump.quadratic_coeff, defaults.upstream.pump.quadratic_coeff);
    EXPECT_DOUBLE_EQ(p.upstream.pump.acceleration_time_s,
                     defaults.upstream.pump.acceleration_time_s);
    EXPECT_DOUBLE_EQ(p.downstream.tank_head_m, defaults.downstream.tank_head_m);
    EXPECT_DOUBLE_EQ(p.downstream.loss_coeff, defaults.downstream.loss_coeff);
    ASSERT_EQ(p.valves.size(), 3u);
    EXPECT_EQ(p.valves[1].name, "V-2");
    EXPECT_DOUBLE_EQ(p.valves[1].position_m, 42.0);
    EXPECT_DOUBLE_EQ(p.valves[1].stroke_time_s, 30.0);
    EXPECT_DOUBLE_EQ(p.valves[1].emitter_coeff, 5.0e-5);
    // The pipe is the detector's, the encoding the DAQ's.
    EXPECT_DOUBLE_EQ(p.pipe.length_m, 85.0);
    EXPECT_DOUBLE_EQ(p.pipe.wall_modulus_pa, 1.38e9);
    EXPECT_DOUBLE_EQ(p.sensors.channels[0].range_max, 0.006);
    EXPECT_DOUBLE_EQ(p.sensors.channels[3].range_max, 7.0);
    EXPECT_DOUBLE_EQ(p.sensors.channels[2].rise_time_s, 0.06);
    EXPECT_DOUBLE_EQ(p.sensors.channels[1].update_period_s, 0.05);
    EXPECT_DOUBLE_EQ(p.sensors.daq.volts_per_ma[2], 0.25);
    EXPECT_EQ(p.sensors.daq.bits, 16);
    EXPECT_DOUBLE_EQ(p.sensors.faults.short_ma, 25.0);
    EXPECT_EQ(p.numerics.friction_table_points, 8192);
}

TEST(PlantConfig, TheRealBoardsConfigHasNoPlant) {
    const auto c = load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    EXPECT_FALSE(c.plant.has_value());
    const auto p = leakd::common::configured_plant(c);  // the prototype's plant on its pipe
    EXPECT_EQ(p.reaches, 68);
    EXPECT_EQ(p.valves.size(), 3u);
}

TEST(PlantConfig, UnknownKeyNamesKeyAndLine) {
    const std::string text = with_line("    roughness_m: 4.4e-5", "    roughnes_m: 4.4e-5");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.friction.roughnes_m");
    EXPECT_EQ(e.where().line, line_of(text, "roughnes_m"));
    EXPECT_THAT(e.what(), HasSubstr("sim.yaml:" + std::to_string(e.where().line)));
    EXPECT_THAT(e.what(), HasSubstr("unknown key"));
}

TEST(PlantConfig, KeysOfAnotherModelAreUnknown) {
    // roughness_m means nothing to a constant friction factor: refused, not ignored.
    // The detector's friction_law has a model: swamee_jain line too; this is the plant's.
    const std::string text = with_line("    model: swamee_jain        # swamee_jain",
                                       "    model: constant           # swamee_jain");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.friction.roughness_m");
}

TEST(PlantConfig, WrongTypeNamesKeyAndLine) {
    const std::string text = with_line("  reaches: 68 ", "  reaches: many ");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.reaches");
    EXPECT_EQ(e.where().line, line_of(text, "reaches: many"));
    EXPECT_THAT(e.what(), HasSubstr("integer"));
}

TEST(PlantConfig, OutOfRangeNamesKeyAndLine) {
    const std::string text = with_line("    shutoff_head_m: 9.0", "    shutoff_head_m: -9.0");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.upstream.shutoff_head_m");
    EXPECT_EQ(e.where().line, line_of(text, "shutoff_head_m: -9.0"));
    EXPECT_THAT(e.what(), HasSubstr("out of range"));
}

TEST(PlantConfig, UnknownValveNamesKeyAndLine) {
    const std::string text = with_line("  # valves: \\{V-2: \\{emitter_coeff: 5.0e-5\\}\\}.*",
                                       "  valves: {V-9: {emitter_coeff: 5.0e-5}}");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.valves.V-9");
    EXPECT_EQ(e.where().line, line_of(text, "V-9"));
    EXPECT_THAT(e.what(), HasSubstr("no valve named"));
}

TEST(PlantConfig, PerValveCoefficient) {
    const std::string text = with_line("  # valves: \\{V-2: \\{emitter_coeff: 5.0e-5\\}\\}.*",
                                       "  valves: {V-2: {emitter_coeff: 7.0e-5}}");
    const auto c = parse_config(text, "sim.yaml");
    EXPECT_DOUBLE_EQ(c.plant->valves[0].emitter_coeff, 5.0e-5);
    EXPECT_DOUBLE_EQ(c.plant->valves[1].emitter_coeff, 7.0e-5);
}

TEST(PlantConfig, SaturationOrderIsChecked) {
    const std::string text =
        with_line("    saturation_high_ma: 20.5", "    saturation_high_ma: 3.0");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.sensors.saturation_high_ma");
    EXPECT_EQ(e.where().line, line_of(text, "saturation_high_ma: 3.0"));
}

}  // namespace

// The instrument models and the water temperature (issue 12 part 5; docs/plant.md §5).
namespace {

const char* const h_in_line = "    h_in:  \\{rise_time_s: 0.06.*\\}";

/// prototype-sim.yaml with the DAQ's two temperature inputs (°C over 4–20 mA).
std::string with_temperature_inputs(const std::string& text) {
    const std::string driver = "  driver: sim\n";
    const auto pos = text.find(driver);
    if (pos == std::string::npos) throw std::runtime_error("no daq.driver line");
    return text.substr(0, pos) + driver +
           "  inputs:\n"
           "    t_in:  {channel: 4, at_4ma: 0.0, at_20ma: 50.0}\n"
           "    t_out: {channel: 5, at_4ma: -10.0, at_20ma: 60.0, volts_per_ma: 0.4}\n" +
           text.substr(pos + driver.size());
}

TEST(PlantConfigInstruments, QuantumHoldAndTimeConstant) {
    std::string text = with_line(h_in_line,
                                 "    h_in:  {time_constant_s: 0.03, quantum: 0.01, hold_s: 0.354, "
                                 "noise_std: 3.0e-2, slow_noise_std: 2.0e-3}");
    const auto c = parse_config(text, "sim.yaml");
    const auto& h = c.plant->sensors.channels[2];
    EXPECT_DOUBLE_EQ(h.time_constant_s, 0.03);
    EXPECT_DOUBLE_EQ(h.rise_time_s, 0.0);  // replaced, not combined
    EXPECT_DOUBLE_EQ(h.quantum, 0.01);
    EXPECT_DOUBLE_EQ(h.hold_s, 0.354);
    EXPECT_DOUBLE_EQ(h.noise_std, 3.0e-2);  // ten times the nominal: accepted
    const auto& q = c.plant->sensors.channels[0];
    EXPECT_DOUBLE_EQ(q.quantum, 0.0);  // defaults: none
    EXPECT_DOUBLE_EQ(q.hold_s, 0.0);
    EXPECT_DOUBLE_EQ(q.time_constant_s, 0.0);
    EXPECT_DOUBLE_EQ(c.plant->fluid_temperature_c, 20.0);
    EXPECT_FALSE(c.plant->sensors.temperatures[0].has_value());
    EXPECT_FALSE(c.plant->sensors.temperatures[1].has_value());
}

TEST(PlantConfigInstruments, BothLagsNameKeyAndLine) {
    const std::string text =
        with_line(h_in_line, "    h_in:  {rise_time_s: 0.06, time_constant_s: 0.03}");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.sensors.h_in.time_constant_s");
    EXPECT_EQ(e.where().line, line_of(text, "time_constant_s: 0.03"));
    EXPECT_THAT(e.what(), HasSubstr("give either rise_time_s"));
    EXPECT_THAT(e.what(), HasSubstr("not both"));
}

TEST(PlantConfigInstruments, BadValuesNameKeyAndValue) {
    auto text = with_line(h_in_line, "    h_in:  {quantum: 8.0}");
    auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.sensors.h_in.quantum");
    EXPECT_EQ(e.where().line, line_of(text, "quantum: 8.0"));
    EXPECT_THAT(e.what(), HasSubstr("exceeds the instrument's span"));
    EXPECT_THAT(e.what(), HasSubstr("a quantum of 8 exceeds"));
    text = with_line(h_in_line, "    h_in:  {hold_s: -0.354}");
    e = error_of(text);
    EXPECT_EQ(e.key(), "plant.sensors.h_in.hold_s");
    EXPECT_THAT(e.what(), HasSubstr("out of range"));
    EXPECT_THAT(e.what(), HasSubstr("-0.354"));
    text = with_line(h_in_line, "    h_in:  {quantum: -0.01}");
    EXPECT_EQ(error_of(text).key(), "plant.sensors.h_in.quantum");
    text = with_line(h_in_line, "    h_in:  {time_constant_s: fast}");
    e = error_of(text);
    EXPECT_EQ(e.key(), "plant.sensors.h_in.time_constant_s");
    EXPECT_THAT(e.what(), HasSubstr("number"));
    text = with_line("  reaches: 68 ", "  fluid_temperature_c: 120.0\n  reaches: 68 ");
    e = error_of(text);
    EXPECT_EQ(e.key(), "plant.fluid_temperature_c");
    EXPECT_EQ(e.where().line, line_of(text, "fluid_temperature_c: 120.0"));
    EXPECT_THAT(e.what(), HasSubstr("out of range"));
}

TEST(PlantConfigInstruments, FluidTemperature) {
    const auto text = with_line("  reaches: 68 ", "  fluid_temperature_c: 12.5\n  reaches: 68 ");
    const auto c = parse_config(text, "sim.yaml");
    EXPECT_DOUBLE_EQ(c.plant->fluid_temperature_c, 12.5);
    EXPECT_DOUBLE_EQ(c.plant->pipe.kinematic_viscosity_m2s, 1.0e-6);  // unchanged
}

TEST(PlantConfigInstruments, TemperatureTransmitterWithoutItsInput) {
    const std::string text = with_line("    saturation_low_ma: 3.8",
                                       "    t_in: {noise_std: 0.05}\n    saturation_low_ma: 3.8");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "plant.sensors.t_in");
    EXPECT_EQ(e.where().line, line_of(text, "t_in:"));
    EXPECT_THAT(e.what(), HasSubstr("daq.inputs.t_in is not configured"));
}

TEST(PlantConfigInstruments, TemperatureTransmittersFromTheDaqInputs) {
    const std::string text = with_temperature_inputs(
        with_line("    saturation_low_ma: 3.8",
                  "    t_out: {noise_std: 0.05, time_constant_s: 20.0, quantum: 0.1}\n"
                  "    saturation_low_ma: 3.8"));
    const auto c = parse_config(text, "sim.yaml");
    ASSERT_TRUE(c.plant->sensors.temperatures[0].has_value());
    ASSERT_TRUE(c.plant->sensors.temperatures[1].has_value());
    const auto& t_in = *c.plant->sensors.temperatures[0];
    const auto& t_out = *c.plant->sensors.temperatures[1];
    const auto defaults = leakd::plant::temperature_transmitter();
    EXPECT_DOUBLE_EQ(t_in.range_min, 0.0);  // the daq input's at_4ma, at_20ma
    EXPECT_DOUBLE_EQ(t_in.range_max, 50.0);
    EXPECT_DOUBLE_EQ(t_in.noise_std, defaults.noise_std);
    EXPECT_DOUBLE_EQ(t_in.time_constant_s, defaults.time_constant_s);
    EXPECT_DOUBLE_EQ(t_out.range_min, -10.0);
    EXPECT_DOUBLE_EQ(t_out.range_max, 60.0);
    EXPECT_DOUBLE_EQ(t_out.noise_std, 0.05);
    EXPECT_DOUBLE_EQ(t_out.time_constant_s, 20.0);
    EXPECT_DOUBLE_EQ(t_out.quantum, 0.1);
    EXPECT_DOUBLE_EQ(c.plant->sensors.daq.temperature_volts_per_ma[1], 0.4);
    // The plant built on it measures them.
    leakd::plant::Scenario s;
    s.pump = {{0.0, 0.8}};
    const leakd::plant::Plant p(*c.plant, s);
    const auto f = p.sensors();
    EXPECT_TRUE(f.temperatures);
    EXPECT_NEAR(f.temperature_measured_c[1], 20.0, 0.2);
    EXPECT_NEAR(f.temperature_current_ma[1], 4.0 + 16.0 * 30.0 / 70.0, 0.1);
}

}  // namespace
