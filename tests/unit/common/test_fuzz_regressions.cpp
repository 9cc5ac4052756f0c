// Replays every input a fuzzer failed on (tests/fuzz/regressions/<target>/) and every seed
// (tests/fuzz/corpus/<target>/) through the fuzz targets' own entry points
// (tests/fuzz/entry_points.hpp), in the normal build: each must be accepted, or rejected with
// the parser's documented error. Another exception or a broken invariant fails the case; a
// crash fails it too (CTest runs each case as its own process).
//
// A kept failure is named for what the fixed parser does with it, accepted-* or rejected-*,
// and that outcome is checked.

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <typeinfo>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include <leakd/config/config.hpp>
#include <leakd/config/config_error.hpp>
#include <leakd/protocol/protocol.hpp>

#include "entry_points.hpp"

namespace {

namespace fs = std::filesystem;
using leakd::fuzz::Outcome;

const fs::path fuzz_dir = fs::path(LEAKD_SOURCE_DIR) / "tests" / "fuzz";

struct Case {
    leakd::fuzz::Target target;
    fs::path file;
    bool regression = false;
};

std::vector<Case> cases(const char* kind) {
    std::vector<Case> out;
    for (const auto& target : leakd::fuzz::targets()) {
        const fs::path dir = fuzz_dir / kind / target.name;
        if (!fs::is_directory(dir)) continue;
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(dir))
            if (e.is_regular_file()) files.push_back(e.path());
        std::sort(files.begin(), files.end());  // stable test names and order
        for (const auto& f : files)
            out.push_back({target, f, std::string(kind) == "regressions"});
    }
    return out;
}

std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
    std::string name = std::string(info.param.target.name) + "_" + info.param.file.stem().string();
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

class FuzzInput : public testing::TestWithParam<Case> {};

TEST_P(FuzzInput, IsAcceptedOrRejectedWithTheDocumentedError) {
    const Case& c = GetParam();
    ASSERT_TRUE(fs::is_regular_file(c.file)) << c.file;
    const std::string data = read_all(c.file);
    Outcome outcome = Outcome::rejected;
    try {
        outcome = c.target.run(data);
    } catch (const std::exception& e) {
        FAIL() << c.file << ": " << typeid(e).name() << ": " << e.what();
    } catch (...) {
        FAIL() << c.file << ": an exception that is not a std::exception";
    }
    RecordProperty("outcome", outcome == Outcome::accepted ? "accepted" : "rejected");
    if (!c.regression) return;
    const std::string stem = c.file.filename().string();
    if (stem.starts_with("accepted-")) {
        EXPECT_EQ(outcome, Outcome::accepted) << c.file;
    } else if (stem.starts_with("rejected-")) {
        EXPECT_EQ(outcome, Outcome::rejected) << c.file;
    } else {
        ADD_FAILURE() << c.file << ": a kept input is named accepted-* or rejected-*";
    }
}

INSTANTIATE_TEST_SUITE_P(Regressions, FuzzInput, testing::ValuesIn(cases("regressions")),
                         case_name);
INSTANTIATE_TEST_SUITE_P(Seeds, FuzzInput, testing::ValuesIn(cases("corpus")), case_name);

// What the fixes say, beyond "no crash".

TEST(FuzzFindings, ADurationOfTooManySamplesIsAConfigErrorAtItsKey) {
    // learning.delay_s sizes a buffer of that many samples: 1e300 s was undefined behaviour
    // (the count beyond size_t), 6e9 s an allocation of terabytes; both crashed leaksim.
    const std::string text =
        read_all(fuzz_dir / "regressions" / "config" / "rejected-learning-delay-1e300.yaml");
    try {
        (void)leakd::common::parse_config(text, "delay.yaml");
        FAIL() << "accepted";
    } catch (const leakd::common::ConfigError& e) {
        EXPECT_EQ(e.key(), "detector.learning.delay_s") << e.what();
        EXPECT_EQ(e.where().file, "delay.yaml");
        EXPECT_EQ(e.where().line, 38) << e.what();
        EXPECT_NE(e.message().find("sample periods"), std::string::npos) << e.what();
    }
}

TEST(FuzzFindings, ADeepRequestIsAnsweredNotACrash) {
    // The id is copied and echoed: nlohmann::json copies and dumps recursively, and a 64 KiB line
    // of brackets overflowed the stack (under ASan; a longer line in the release build).
    const auto deep = leakd::protocol::parse_request(
        read_all(fuzz_dir / "regressions" / "request" / "rejected-nested-32000-id.json"));
    ASSERT_TRUE(std::holds_alternative<leakd::protocol::RequestError>(deep));
    EXPECT_NE(std::get<leakd::protocol::RequestError>(deep).message.find("nested deeper"),
              std::string::npos);
    const auto big = leakd::protocol::parse_request(R"({"cmd":"status","id":1e400})");
    ASSERT_TRUE(std::holds_alternative<leakd::protocol::RequestError>(big));
    EXPECT_NE(std::get<leakd::protocol::RequestError>(big).message.find("number"),
              std::string::npos);
}

TEST(FuzzInputs, EveryTargetHasSeeds) {
    for (const auto& target : leakd::fuzz::targets()) {
        const fs::path dir = fuzz_dir / "corpus" / target.name;
        EXPECT_TRUE(fs::is_directory(dir) && !fs::is_empty(dir)) << dir;
    }
}

}  // namespace
