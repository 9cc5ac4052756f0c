#pragma once
// How each fuzz target feeds one input to leakd's parsers. Shared by the libFuzzer targets
// (tests/fuzz/fuzz_*.cpp) and the CTest replay of the kept inputs
// (tests/unit/common/test_fuzz_regressions.cpp), so that a regression input runs through the
// very same code in the g++ build as where it failed.
//
// Each entry point returns whether the parser accepted the input. The parser's documented
// rejection is caught here; anything escaping is a bug: another exception, or InvariantBroken
// when an accepted input gave a result the parser promises never to give.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace leakd::fuzz {

enum class Outcome { accepted, rejected };

/// An accepted input whose result breaks the parser's contract (a check of this harness).
class InvariantBroken : public std::logic_error {
  public:
    using std::logic_error::logic_error;
};

/// `parse_config(text, name)`, then the detector (core::Engine) built from an accepted
/// configuration, as leakd does; the rejection is ConfigError.
Outcome config(std::string_view data);

/// `load_config(path, overrides)`, the path of `leaksim --set`. The input is the overrides, one
/// per line, then a NUL byte, then the file's text (without a NUL byte: the file alone).
/// Then the detector, as for `config`. The rejection is ConfigError.
Outcome config_overrides(std::string_view data);

/// `parse_scenario(text, name, config)` for config/prototype-sim.yaml; the rejection is
/// ConfigError.
Outcome scenario(std::string_view data);

/// `RecordingReader` over a file holding the input, every row read. When the first line is a
/// number alone it is the configured sample period and the file is the rest; otherwise the
/// file is the whole input and the period is the prototype's 0.118 s. The rejection is
/// RecordingError.
Outcome recording(std::string_view data);

/// `protocol::parse_request(line)` and the reply leakd serialises for it. Never throws: a bad
/// line is a RequestError, answered.
Outcome request(std::string_view line);

/// A client's byte stream through the daemon's own framing (daemon::ClientConnection over a
/// socket pair), written in arbitrary pieces, each line then through `request`. The first
/// byte chooses the line limit (256 B to 64 KiB), the next four seed the piece sizes (1 B to
/// 64 KiB), the rest is the stream. Accepted when the framing gave lines and each was.
Outcome request_stream(std::string_view data);

struct Target {
    const char* name;  ///< the directory under tests/fuzz/corpus and tests/fuzz/regressions
    Outcome (*run)(std::string_view);
};

/// Every target, named as scripts/fuzz and the corpus directories name them.
const std::vector<Target>& targets();

}  // namespace leakd::fuzz
