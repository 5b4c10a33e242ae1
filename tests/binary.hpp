// The hstcad executable the tests run: $HSTCAD_TEST_BINARY, or the one beside the test's own build
// tree (a test executable is BUILD/tests/NAME, the binary BUILD/hstcad). The path is found when the
// test runs, not compiled in, so the sanitizer build links the Release build's test objects
// (tests/CMakeLists.txt, HSTCAD_TEST_OBJECTS_FROM) and they run its own instrumented hstcad. The
// ThreadSanitizer stage (scripts/test --tsan) runs the Release build's command-line tests against
// its instrumented hstcad through the variable: those tests only start the binary, whose threads
// are what TSan checks, so they need not be built a second time.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace hstcad::test {

inline const char* hstcad_binary() {
  static const std::string path = [] {
    const char* env = std::getenv("HSTCAD_TEST_BINARY");
    if (env && *env) return std::string(env);
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("test setup: cannot read /proc/self/exe: " + ec.message());
    return (self.parent_path().parent_path() / "hstcad").string();
  }();
  return path.c_str();
}

}  // namespace hstcad::test

#define HSTCAD_BINARY (::hstcad::test::hstcad_binary())
