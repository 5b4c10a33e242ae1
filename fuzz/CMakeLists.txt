# libFuzzer targets for the three parsers that read user input: the case file, the catalogue
# CSV and the unit expressions. Built only with -DHSTCAD_FUZZ=ON and clang; scripts/fuzz builds
# and runs them. Each fuzzer compiles the hstcad sources it needs itself, so that all of them
# carry the coverage instrumentation and the sanitizers.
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

set(HSTCAD_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)

set(hstcad_fuzz_core ${PROJECT_SOURCE_DIR}/src/core/error.cpp ${PROJECT_SOURCE_DIR}/src/core/strings.cpp
  ${PROJECT_SOURCE_DIR}/src/core/files.cpp)
set(hstcad_fuzz_units ${hstcad_fuzz_core} ${PROJECT_SOURCE_DIR}/src/units/units.cpp)
set(hstcad_fuzz_catalogue ${hstcad_fuzz_units} ${PROJECT_SOURCE_DIR}/src/catalogue/kinds.cpp
    ${PROJECT_SOURCE_DIR}/src/catalogue/csv.cpp ${PROJECT_SOURCE_DIR}/src/catalogue/catalogue.cpp)
set(hstcad_fuzz_casefile ${hstcad_fuzz_catalogue} ${PROJECT_SOURCE_DIR}/src/casefile/case_file.cpp)

# hstcad_add_fuzzer(NAME SOURCES...): one libFuzzer executable.
function(hstcad_add_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE ${HSTCAD_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${HSTCAD_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
endfunction()

hstcad_add_fuzzer(case_fuzz ${hstcad_fuzz_casefile})
hstcad_add_fuzzer(catalogue_fuzz ${hstcad_fuzz_catalogue})
hstcad_add_fuzzer(units_fuzz ${hstcad_fuzz_units})
