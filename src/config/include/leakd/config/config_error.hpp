#pragma once
// A configuration or input-file error that names where it is: file, line, column and key.

#include <stdexcept>
#include <string>

namespace leakd::common {

struct SourceLocation {
    std::string file;
    int line = 0;    ///< 1-based; 0 when unknown
    int column = 0;  ///< 1-based; 0 when unknown
};

class ConfigError : public std::runtime_error {
  public:
    ConfigError(SourceLocation where, std::string key, const std::string& message);

    [[nodiscard]] const SourceLocation& where() const { return where_; }
    [[nodiscard]] const std::string& key() const { return key_; }
    [[nodiscard]] const std::string& message() const { return message_; }

  private:
    SourceLocation where_;
    std::string key_;
    std::string message_;
};

}  // namespace leakd::common
