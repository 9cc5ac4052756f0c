#pragma once
// Helpers shared by the HAL tests: the prototype's configuration, temporary files.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "leakd/config/config.hpp"
#include "leakd/config/config_error.hpp"

namespace leakd::test {

inline std::string source_file(const std::string& rel) {
    std::ifstream in(std::string(LEAKD_SOURCE_DIR) + "/" + rel);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline common::Config prototype_config() {
    return common::load_config(std::string(LEAKD_SOURCE_DIR) + "/config/prototype.yaml");
}

/// The prototype's text with its `daq:` section replaced by `daq` (which starts "daq:").
inline std::string prototype_with_daq(const std::string& daq) {
    std::string text = source_file("config/prototype.yaml");
    const auto pos = text.find("\ndaq:");
    if (pos == std::string::npos) throw std::runtime_error("prototype.yaml has no daq section");
    // The daq section runs to the next top-level key or the end.
    auto end = text.find("\n", pos + 1);
    while (end != std::string::npos && end + 1 < text.size() &&
           (text[end + 1] == ' ' || text[end + 1] == '#' || text[end + 1] == '\n'))
        end = text.find("\n", end + 1);
    const std::string rest = end == std::string::npos ? std::string() : text.substr(end);
    return text.substr(0, pos + 1) + daq + rest;
}

/// A file in a per-test temporary directory, removed with it.
class TempDir {
  public:
    TempDir() {
        const auto* info = testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("leakd-hal-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
                std::to_string(::getpid()));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    ~TempDir() { std::filesystem::remove_all(dir_); }
    [[nodiscard]] std::string write(const std::string& name, const std::string& text) const {
        const auto p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }

  private:
    std::filesystem::path dir_;
};

}  // namespace leakd::test
