#pragma once
// A driver's last error message in a fixed buffer: set on the real-time path without
// allocating (vsnprintf into the buffer), read as a std::string outside it.

#include <array>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <string_view>

namespace leakd::hal {

class ErrorText {
  public:
    __attribute__((format(printf, 2, 3))) void set(const char* format, ...) noexcept {
        va_list args;
        va_start(args, format);
        std::vsnprintf(buf_.data(), buf_.size(), format, args);
        va_end(args);
    }
    void clear() noexcept { buf_[0] = '\0'; }
    [[nodiscard]] std::string str() const { return std::string(buf_.data()); }
    [[nodiscard]] std::string_view view() const noexcept { return buf_.data(); }
    [[nodiscard]] bool empty() const noexcept { return buf_[0] == '\0'; }

  private:
    std::array<char, 768> buf_{};
};

}  // namespace leakd::hal
