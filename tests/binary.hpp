// The hstcad executable the tests run: the one this build made, or $HSTCAD_TEST_BINARY. The
// ThreadSanitizer stage (scripts/test --tsan) runs the Release build's command-line tests against
// its own instrumented hstcad this way: those tests only start the binary, whose threads are
// what TSan checks, so they need not be compiled a second time.
#pragma once

#include <cstdlib>
#include <string>

namespace hstcad::test {

inline const char* hstcad_binary() {
  static const std::string path = [] {
    const char* env = std::getenv("HSTCAD_TEST_BINARY");
    return std::string(env && *env ? env : HSTCAD_BUILT_BINARY);
  }();
  return path.c_str();
}

}  // namespace hstcad::test

#define HSTCAD_BINARY (::hstcad::test::hstcad_binary())
