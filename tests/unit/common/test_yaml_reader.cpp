#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "leakd/config/yaml_reader.hpp"

using leakd::common::ConfigError;
using leakd::common::Range;
using leakd::common::YamlMap;
using testing::HasSubstr;

TEST(YamlReader, TypedValuesAndDefaults) {
    auto m = YamlMap::load_string("a: 1.5\nb: 7\nc: true\nd: hello\ne: [1, 2.5]\n", "x.yaml");
    EXPECT_DOUBLE_EQ(m.number("a"), 1.5);
    EXPECT_EQ(m.integer("b", 0, 10), 7);
    EXPECT_TRUE(m.boolean("c"));
    EXPECT_EQ(m.string("d"), "hello");
    EXPECT_EQ(m.numbers("e"), (std::vector<double>{1, 2.5}));
    EXPECT_DOUBLE_EQ(m.number("missing", 3.0), 3.0);
    EXPECT_FALSE(m.optional_number("nothing").has_value());
    EXPECT_NO_THROW(m.finish());
}

TEST(YamlReader, IntegerRefusesFractions) {
    auto m = YamlMap::load_string("n: 2.5\n", "x.yaml");
    try {
        (void)m.integer("n", 0, 10);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.where().line, 1);
        EXPECT_EQ(e.where().column, 4);
        EXPECT_EQ(e.key(), "n");
    }
}

TEST(YamlReader, NestedKeyPathsInMessages) {
    auto m = YamlMap::load_string("outer:\n  inner:\n    x: abc\n", "x.yaml");
    auto inner = m.map("outer").map("inner");
    try {
        (void)inner.number("x", Range::positive());
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "outer.inner.x");
        EXPECT_EQ(e.where().line, 3);
        EXPECT_THAT(e.what(), HasSubstr("x.yaml:3:8: outer.inner.x: expected a finite number"));
    }
}

TEST(YamlReader, NullValueIsMissing) {
    auto m = YamlMap::load_string("a:\n", "x.yaml");
    EXPECT_THROW((void)m.number("a"), ConfigError);
}

// A --set override on a file that is a list or a scalar: the file is refused, as it is without
// overrides, rather than replaced by the overrides' mapping. An empty file takes them.
TEST(YamlReader, OverridesDoNotReplaceAFileThatIsNotAMapping) {
    const std::string path =
        (std::filesystem::temp_directory_path() / "leakd-yaml-reader-list.yaml").string();
    for (const std::string text : {"- a\n- b\n", "just a scalar\n"}) {
        std::ofstream(path) << text;
        try {
            (void)YamlMap::load_file(path, {"pipe.length_m=85"});
            FAIL() << text;
        } catch (const ConfigError& e) {
            EXPECT_THAT(e.what(), HasSubstr(path));
            EXPECT_THAT(e.what(), HasSubstr("must be a mapping of sections"));
            EXPECT_EQ(e.where().line, 1);
        }
    }
    std::ofstream(path) << "";
    YamlMap m = YamlMap::load_file(path, {"pipe.length_m=85"});
    EXPECT_DOUBLE_EQ(m.map("pipe").number("length_m"), 85.0);
    std::remove(path.c_str());
}
