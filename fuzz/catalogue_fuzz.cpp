// libFuzzer target: the catalogue loader. The first byte picks the family, the rest is the CSV
// text. Any input must either load or be rejected with an input_error; any other exception, a
// crash, a hang or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "catalogue/catalogue.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& families = hstcad::catalogue::family_names();
  const std::string& family = families[data[0] % families.size()];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  hstcad::catalogue::library lib;
  try {
    hstcad::catalogue::load_family(family, text, "fuzz.csv", lib);
  } catch (const hstcad::input_error&) {
    // A clean rejection.
  }
  return 0;
}
