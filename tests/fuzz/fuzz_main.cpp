// One libFuzzer target: LEAKD_FUZZ_ENTRY names its entry point in entry_points.hpp (the
// targets differ only in that, so they share this file; tests/fuzz/CMakeLists.txt).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "entry_points.hpp"
#include "leakd/hal/driver_registry.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
    leakd::hal::register_linked_drivers();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // A documented rejection is caught inside; whatever escapes ends the run as a crash.
    (void)leakd::fuzz::LEAKD_FUZZ_ENTRY(
        std::string_view(reinterpret_cast<const char*>(data), size));
    return 0;
}
