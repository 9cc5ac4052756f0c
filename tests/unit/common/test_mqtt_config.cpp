// The `mqtt:` section (docs/configuration.md "mqtt"): its defaults, and a site or pipeline that
// is not one MQTT topic level refused with file, line, key and value.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config_error_of.hpp"
#include "leakd/config/config.hpp"

using leakd::common::parse_config;
using leakd::test::error_of;
using leakd::test::line_of;
using testing::HasSubstr;

namespace {

std::string prototype_with(const std::string& tail) {
    std::ifstream in(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
    std::stringstream s;
    s << in.rdbuf();
    return s.str() + tail;
}

TEST(MqttConfig, OffByDefaultAndEveryKeyHasItsDefault) {
    const auto c = parse_config(prototype_with(""), "test.yaml").mqtt;
    EXPECT_FALSE(c.enabled);
    EXPECT_EQ(c.port, 1883);
    EXPECT_EQ(c.topic_prefix, "leakd");
    EXPECT_DOUBLE_EQ(c.estimate_period_s, 1.0);
    EXPECT_TRUE(c.spool_fsync);
    EXPECT_EQ(c.spool_dir, "/var/lib/leakd/mqtt");
}

TEST(MqttConfig, TheClientIdDefaultsToSiteAndPipeline) {
    const auto c = parse_config(prototype_with("mqtt:\n  enabled: true\n  site: north\n"
                                               "  pipeline: main-2\n  port: 8883\n"
                                               "  tls: {ca_file: /etc/ssl/ca.pem}\n"),
                                "test.yaml")
                       .mqtt;
    EXPECT_EQ(c.client_id, "leakd-north-main-2");
    EXPECT_EQ(c.port, 8883);
    EXPECT_EQ(c.tls.ca_file, "/etc/ssl/ca.pem");
}

TEST(MqttConfig, ANameWithASeparatorOrAWildcardIsRefusedWithItsLine) {
    for (const std::string bad : {"main/2", "main+", "#", "a#b"}) {
        const std::string text =
            prototype_with("mqtt:\n  enabled: true\n  site: north\n  pipeline: \"" + bad + "\"\n");
        const auto e = error_of(text);
        EXPECT_EQ(e.key(), "mqtt.pipeline");
        EXPECT_EQ(e.where().line, line_of(text, "pipeline: \"" + bad));
        EXPECT_THAT(e.what(), HasSubstr("test.yaml:" + std::to_string(e.where().line)));
        EXPECT_THAT(e.what(), HasSubstr("'" + bad + "'"));
        EXPECT_THAT(e.what(), HasSubstr("one MQTT topic level"));
    }
    EXPECT_EQ(error_of(prototype_with("mqtt:\n  site: \"x/y\"\n")).key(), "mqtt.site");
    EXPECT_EQ(
        error_of(prototype_with("mqtt:\n  enabled: true\n  site: s\n  pipeline: \"$SYS\"\n")).key(),
        "mqtt.pipeline");
}

TEST(MqttConfig, EnabledNeedsSiteAndPipeline) {
    const auto e = error_of(prototype_with("mqtt:\n  enabled: true\n  site: north\n"));
    EXPECT_EQ(e.key(), "mqtt.pipeline");
    EXPECT_THAT(e.what(), HasSubstr("required when mqtt.enabled is true"));
}

TEST(MqttConfig, TlsAndCredentialsAreChecked) {
    EXPECT_EQ(error_of(prototype_with("mqtt:\n  tls: {cert_file: c.pem}\n")).key(),
              "mqtt.tls.cert_file");
    EXPECT_EQ(error_of(prototype_with("mqtt:\n  password: secret\n")).key(), "mqtt.password");
    EXPECT_EQ(error_of(prototype_with("mqtt:\n  reconnect_min_s: 5\n  reconnect_max_s: 1\n")).key(),
              "mqtt.reconnect_max_s");
    EXPECT_EQ(error_of(prototype_with("mqtt:\n  prot: 1883\n")).key(), "mqtt.prot");
}

TEST(MqttConfig, ThePasswordComesFromPasswordFile) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("leakd-test-mqtt-password-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string file = (dir / "north.mqtt-password").string();
    std::ofstream(file) << "s3cret word\r\nsecond line ignored\n";
    const auto c =
        parse_config(prototype_with("mqtt:\n  username: north\n  password_file: " + file + "\n"),
                     "test.yaml")
            .mqtt;
    EXPECT_EQ(c.password, "s3cret word");
    EXPECT_EQ(c.password_file, file);

    // Unreadable: the key, its line, the file and the reason.
    const std::string missing = (dir / "nosuch").string();
    const std::string text =
        prototype_with("mqtt:\n  username: north\n  password_file: " + missing + "\n");
    auto e = error_of(text);
    EXPECT_EQ(e.key(), "mqtt.password_file");
    EXPECT_EQ(e.where().line, line_of(text, "password_file:"));
    EXPECT_THAT(e.what(), HasSubstr("cannot read '" + missing + "': No such file or directory"));

    std::ofstream(dir / "empty") << "\n";
    e = error_of(prototype_with(
        "mqtt:\n  username: north\n  password_file: " + (dir / "empty").string() + "\n"));
    EXPECT_EQ(e.key(), "mqtt.password_file");
    EXPECT_THAT(e.what(), HasSubstr("holds no password"));
    e = error_of(
        prototype_with("mqtt:\n  username: north\n  password: x\n  password_file: " + file + "\n"));
    EXPECT_EQ(e.key(), "mqtt.password_file");
    EXPECT_THAT(e.what(), HasSubstr("exclude each other"));
    EXPECT_EQ(error_of(prototype_with("mqtt:\n  password_file: " + file + "\n")).key(),
              "mqtt.password_file");
    std::filesystem::remove_all(dir);
}

}  // namespace
