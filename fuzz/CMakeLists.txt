# libFuzzer targets for the three parsers that read user input: the case file, the catalogue
# CSV and the unit expressions. Built only with -DHSTCAD_FUZZ=ON and clang; scripts/fuzz builds
# and runs them. Each fuzzer links the module libraries it needs (hstcad::units,
# hstcad::catalogue, hstcad::casefile); with HSTCAD_FUZZ the top-level CMakeLists.txt compiles
# every library with the coverage instrumentation (-fsanitize=fuzzer-no-link) and the
# sanitizers, so the code under test carries them without a second list of its sources here.
#
# toml++ is linked as the Debian shared library hstcad ships with, not compiled header-only:
# the 3.3.0 headers reach TOML_UNREACHABLE in is_non_ascii_horizontal_whitespace() for some
# non-ASCII characters outside strings (marzer/tomlplusplus#190, #295; fixed upstream after
# 3.3.0) and a false TOML_ASSERT_ASSUME in parse_key() for a table header such as "[!]".
# The compiled library turns both into parse errors (tests/fuzz_regression_test.cpp checks
# them); compiled again by clang they are undefined behaviour that would stop every run.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "HSTCAD_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++. "
                  "The fuzzers are not built.")
  return()
endif()

# hstcad_add_fuzzer(NAME LIBRARY): one libFuzzer executable, NAME.cpp linked with LIBRARY.
function(hstcad_add_fuzzer name library)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${library})
endfunction()

hstcad_add_fuzzer(case_fuzz hstcad::casefile)
hstcad_add_fuzzer(catalogue_fuzz hstcad::catalogue)
hstcad_add_fuzzer(units_fuzz hstcad::units)
