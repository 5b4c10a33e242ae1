// libFuzzer target: the case-file reader. Any input must either parse or be rejected with an
// input_error; any other exception, a crash, a hang or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "casefile/case_file.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)hstcad::parse_case(text, "fuzz.toml");
  } catch (const hstcad::input_error&) {
    // A clean rejection.
  }
  return 0;
}
