// The MQTT spool (docs/fleet.md "Nothing lost"): records read back in order, truncated once all
// are acknowledged, kept across a reopen; a corrupt file's good records kept and the file
// preserved; a full spool refusing; an unusable directory falling back to memory.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/daemon/mqtt_spool.hpp"

using leakd::daemon::MqttSpool;
using testing::HasSubstr;

namespace {

struct Dir {
    std::string path;
    Dir() {
        char t[] = "/tmp/leakd-spool-XXXXXX";
        path = ::mkdtemp(t);
    }
    ~Dir() { std::filesystem::remove_all(path); }
};

std::string read_text(const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(MqttSpool, RecordsComeBackInOrderAndTheFileIsTruncatedOnceAllAreAcknowledged) {
    Dir d;
    MqttSpool s(d.path, 1 << 20, true);
    EXPECT_TRUE(s.on_disk());
    ASSERT_TRUE(s.append("leakd/a/b/alarm", R"({"type":"alarm","seq":1})"));
    ASSERT_TRUE(s.append("leakd/a/b/isolation", R"({"type":"isolation","seq":2})"));
    EXPECT_EQ(s.pending(), 2u);
    const auto r1 = s.read_at(0);
    ASSERT_TRUE(r1);
    EXPECT_EQ(r1->topic, "leakd/a/b/alarm");
    EXPECT_EQ(r1->payload, R"({"type":"alarm","seq":1})");
    const auto r2 = s.read_at(r1->end);
    ASSERT_TRUE(r2);
    EXPECT_EQ(r2->topic, "leakd/a/b/isolation");
    EXPECT_FALSE(s.read_at(r2->end));
    EXPECT_FALSE(s.acknowledged(r1->end));  // one still outstanding: nothing truncated
    EXPECT_EQ(s.pending(), 1u);
    EXPECT_GT(std::filesystem::file_size(s.path()), 0u);
    EXPECT_TRUE(s.acknowledged(r2->end));
    EXPECT_EQ(s.pending(), 0u);
    EXPECT_EQ(std::filesystem::file_size(s.path()), 0u);
    ASSERT_TRUE(s.append("leakd/a/b/fault", R"({"type":"fault"})"));
    EXPECT_EQ(s.read_at(0)->topic, "leakd/a/b/fault");
}

TEST(MqttSpool, WhatWasNotAcknowledgedOutlivesAReopen) {
    Dir d;
    {
        MqttSpool s(d.path, 1 << 20, false);
        ASSERT_TRUE(s.append("t/alarm", R"({"n":1})"));
        ASSERT_TRUE(s.append("t/fault", R"({"n":2})"));
        (void)s.acknowledged(s.read_at(0)->end);
    }
    MqttSpool s(d.path, 1 << 20, false);
    EXPECT_EQ(s.recovered(), 2u) << "acknowledged records stay until the file is truncated";
    EXPECT_EQ(s.read_at(0)->payload, R"({"n":1})");
    EXPECT_EQ(s.read_at(s.read_at(0)->end)->payload, R"({"n":2})");
}

TEST(MqttSpool, ACorruptFileKeepsItsGoodRecordsAndIsPreserved) {
    Dir d;
    std::ofstream(d.path + "/spool") << "t/alarm\t{\"n\":1}\n"
                                     << "garbage without a tab\n"
                                     << "t/fault\t{\"n\":2\n"  // not JSON
                                     << "t/+\t{\"n\":3}\n"     // a wildcard
                                     << "t/fault\t{\"n\":4}\n"
                                     << "t/alarm\t{\"n\":5";  // partial: no newline
    MqttSpool s(d.path, 1 << 20, true);
    EXPECT_EQ(s.recovered(), 2u);
    EXPECT_EQ(s.corrupt(), 4u);
    EXPECT_EQ(read_text(s.path()), "t/alarm\t{\"n\":1}\nt/fault\t{\"n\":4}\n");
    bool preserved = false;
    for (const auto& e : std::filesystem::directory_iterator(d.path))
        if (e.path().filename().string().rfind("spool.corrupt-", 0) == 0) {
            preserved = true;
            EXPECT_THAT(read_text(e.path()), HasSubstr("garbage without a tab"));
        }
    EXPECT_TRUE(preserved);
    EXPECT_EQ(s.read_at(0)->payload, R"({"n":1})");
}

TEST(MqttSpool, AFullSpoolRefusesAndSaysWhy) {
    Dir d;
    MqttSpool s(d.path, 4096, false);
    const std::string big(3000, 'x');
    ASSERT_TRUE(s.append("t/alarm", "{\"p\":\"" + big + "\"}"));
    EXPECT_FALSE(s.append("t/alarm", "{\"p\":\"" + big + "\"}"));
    EXPECT_THAT(s.last_error(), HasSubstr("spool full"));
    EXPECT_EQ(s.pending(), 1u);
}

TEST(MqttSpool, AnUnusableDirectoryFallsBackToMemory) {
    Dir d;
    std::ofstream(d.path + "/file") << "x";
    MqttSpool s(d.path + "/file/sub", 1 << 20, true);  // below a plain file: never a directory
    EXPECT_FALSE(s.on_disk());
    EXPECT_THAT(s.last_error(), HasSubstr("cannot open"));
    ASSERT_TRUE(s.append("t/alarm", R"({"n":1})"));
    EXPECT_EQ(s.read_at(0)->payload, R"({"n":1})");
}

}  // namespace
