// The `modbus:` section (docs/scada.md "Configuration"): off by default, every key read, and
// errors that name the key.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "config_error_of.hpp"
#include "leakd/config/config.hpp"

using leakd::common::FloatWordOrder;
using leakd::common::parse_config;
using leakd::test::error_of;
using testing::HasSubstr;

namespace {

std::string config_with(const std::string& extra) {
    YAML::Node root = YAML::LoadFile(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    root.remove("modbus");
    YAML::Emitter out;
    out << root;
    return std::string(out.c_str()) + "\n" + extra;
}

TEST(ModbusConfig, AbsentIsOffWithTheDefaults) {
    const auto c = parse_config(config_with(""), "t.yaml");
    EXPECT_FALSE(c.modbus.enabled);
    EXPECT_EQ(c.modbus.listen, "127.0.0.1");
    EXPECT_EQ(c.modbus.port, 1502);
    EXPECT_EQ(c.modbus.unit_id, 1);
    EXPECT_EQ(c.modbus.float_word_order, FloatWordOrder::high_first);
    EXPECT_FALSE(c.modbus.allow_commands);
    EXPECT_TRUE(c.modbus.allow_from.empty());
    EXPECT_FALSE(c.modbus.allow_valve_tests);
    EXPECT_DOUBLE_EQ(c.modbus.stale_after_periods, 3.0);
}

TEST(ModbusConfig, EveryKeyIsRead) {
    const auto c = parse_config(config_with(R"(modbus:
  enabled: true
  listen: "::"
  port: 502
  unit_id: 17
  max_clients: 3
  idle_timeout_s: 5
  float_word_order: little
  stale_after_periods: 10
  allow_commands: true
  allow_from: [192.0.2.10, 10.1.0.0/16, "::1"]
  allow_valve_tests: true
)"),
                                "t.yaml");
    EXPECT_TRUE(c.modbus.enabled);
    EXPECT_EQ(c.modbus.listen, "::");
    EXPECT_EQ(c.modbus.port, 502);
    EXPECT_EQ(c.modbus.unit_id, 17);
    EXPECT_EQ(c.modbus.max_clients, 3);
    EXPECT_DOUBLE_EQ(c.modbus.idle_timeout_s, 5.0);
    EXPECT_EQ(c.modbus.float_word_order, FloatWordOrder::low_first);
    EXPECT_DOUBLE_EQ(c.modbus.stale_after_periods, 10.0);
    EXPECT_TRUE(c.modbus.allow_commands);
    EXPECT_EQ(c.modbus.allow_from, (std::vector<std::string>{"192.0.2.10", "10.1.0.0/16", "::1"}));
    EXPECT_TRUE(c.modbus.allow_valve_tests);
}

TEST(ModbusConfig, ErrorsNameTheKey) {
    auto e = error_of(config_with("modbus: {port: 70000}\n"));
    EXPECT_EQ(e.key(), "modbus.port");
    EXPECT_GT(e.where().line, 1);
    EXPECT_EQ(error_of(config_with("modbus: {listen: localhost}\n")).key(), "modbus.listen");
    EXPECT_EQ(error_of(config_with("modbus: {unit_id: 0}\n")).key(), "modbus.unit_id");
    EXPECT_THAT(error_of(config_with("modbus: {float_word_order: middle}\n")).message(),
                HasSubstr("big, little"));
    e = error_of(config_with("modbus: {allow_from: [10.0.0.0/33]}\n"));
    EXPECT_EQ(e.key(), "modbus.allow_from");
    EXPECT_THAT(e.message(), HasSubstr("entry 1"));
    EXPECT_THAT(error_of(config_with("modbus: {allow_from: [127.0.0.1, plc.example]}\n")).message(),
                HasSubstr("entry 2: 'plc.example'"));
    EXPECT_EQ(error_of(config_with("modbus: {allow_from: 127.0.0.1}\n")).key(),
              "modbus.allow_from");
    EXPECT_EQ(error_of(config_with("modbus: {allow_command: true}\n")).key(),
              "modbus.allow_command");  // a typo is not silently ignored
}

}  // namespace
