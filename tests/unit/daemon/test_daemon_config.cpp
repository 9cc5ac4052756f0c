// The `daemon:` and `recording:` sections: defaults, values, and errors that name the place.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "config_error_of.hpp"
#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"

using leakd::common::ConfigError;
using leakd::common::parse_config;
using testing::HasSubstr;

namespace {

using leakd::test::error_of;

/// The prototype without its daemon and recording sections, plus `extra`.
std::string config_with(const std::string& extra) {
    YAML::Node root = YAML::LoadFile(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    root.remove("daemon");
    root.remove("recording");
    YAML::Emitter out;
    out << root;
    return std::string(out.c_str()) + "\n" + extra;
}

TEST(DaemonConfig, AbsentSectionsGiveTheDefaults) {
    const auto c = parse_config(config_with(""), "t.yaml");
    EXPECT_EQ(c.daemon.socket.path, "/run/leakd/leakd.sock");
    EXPECT_EQ(c.daemon.socket.mode, 0660u);
    EXPECT_FALSE(c.daemon.valve_tests.allowed);
    EXPECT_EQ(c.daemon.rt.priority, 80);
    EXPECT_EQ(c.daemon.clients.max_line_bytes, 65536);
    EXPECT_TRUE(c.recording.enabled);
    EXPECT_DOUBLE_EQ(c.recording.flush_period_s, 1.0);
}

TEST(DaemonConfig, EveryKeyIsRead) {
    const auto c = parse_config(config_with(R"(daemon:
  socket: {path: /tmp/x.sock, mode: "0600", group: ""}
  operator_group: ops
  valve_tests: {allowed: true, max_duration_s: 120, default_duration_s: 60}
  rt: {priority: 70, required: true, cpus: [1], lock_memory: false, stack_prefault_bytes: 4096,
       max_consecutive_misses: 3, histogram_bins: 2000}
  clients: {max_clients: 10, max_line_bytes: 1024, queue_messages: 16}
  estimate_decimation: 5
  status_period_s: 2
  log_file: /tmp/leakd.log
  log_level: debug
recording: {enabled: false, dir: /tmp/rec, max_file_bytes: 100000, max_file_age_s: 3600,
            flush_period_s: 0.5, max_files: 7}
)"),
                                "t.yaml");
    EXPECT_EQ(c.daemon.socket.path, "/tmp/x.sock");
    EXPECT_EQ(c.daemon.socket.mode, 0600u);
    EXPECT_EQ(c.daemon.operator_group, "ops");
    EXPECT_TRUE(c.daemon.valve_tests.allowed);
    EXPECT_DOUBLE_EQ(c.daemon.valve_tests.max_duration_s, 120);
    EXPECT_DOUBLE_EQ(c.daemon.valve_tests.default_duration_s, 60);
    EXPECT_EQ(c.daemon.rt.priority, 70);
    EXPECT_TRUE(c.daemon.rt.required);
    EXPECT_EQ(c.daemon.rt.cpus, std::vector<int>{1});
    EXPECT_FALSE(c.daemon.rt.lock_memory);
    EXPECT_EQ(c.daemon.rt.max_consecutive_misses, 3);
    EXPECT_EQ(c.daemon.rt.histogram_bins, 2000);
    EXPECT_EQ(c.daemon.clients.max_clients, 10);
    EXPECT_EQ(c.daemon.clients.queue_messages, 16);
    EXPECT_EQ(c.daemon.estimate_decimation, 5);
    EXPECT_EQ(c.daemon.log_level, "debug");
    EXPECT_FALSE(c.recording.enabled);
    EXPECT_EQ(c.recording.dir, "/tmp/rec");
    EXPECT_EQ(c.recording.max_files, 7);
}

TEST(DaemonConfig, ErrorsNameFileLineColumnAndKey) {
    const std::string text = config_with("daemon:\n  rt: {priority: 150}\n");
    const auto e = error_of(text);
    EXPECT_EQ(e.key(), "daemon.rt.priority");
    EXPECT_THAT(e.what(), HasSubstr("test.yaml:"));
    EXPECT_GT(e.where().line, 1);
    EXPECT_THAT(e.message(), HasSubstr("[1, 99]"));

    EXPECT_EQ(error_of(config_with("daemon:\n  valve_test: {allowed: true}\n")).key(),
              "daemon.valve_test");  // a typo is not silently ignored
    EXPECT_THAT(error_of(config_with("daemon:\n  socket: {mode: 660}\n")).message(),
                HasSubstr("leading zero"));
    EXPECT_THAT(error_of(config_with("daemon:\n  socket: {mode: \"0689\"}\n")).message(),
                HasSubstr("octal"));
    EXPECT_THAT(
        error_of(
            config_with("daemon:\n  valve_tests: {max_duration_s: 10, default_duration_s: 20}\n"))
            .message(),
        HasSubstr("max_duration_s"));
    EXPECT_EQ(error_of(config_with("daemon:\n  log_level: loud\n")).key(), "daemon.log_level");
    EXPECT_EQ(error_of(config_with("recording: {flush_period_s: 0}\n")).key(),
              "recording.flush_period_s");
    EXPECT_EQ(error_of(config_with("recording: {dir: \"\"}\n")).key(), "recording.dir");
}

TEST(DaemonConfig, ThePrototypeCarriesItsDaemonSection) {
    const auto c =
        leakd::common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    EXPECT_EQ(c.daemon.socket.path, "/run/leakd/leakd.sock");
    EXPECT_EQ(c.daemon.socket.group, "leakd");
    EXPECT_EQ(c.recording.dir, "/var/lib/leakd/recordings");
}

}  // namespace
