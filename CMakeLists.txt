cmake_minimum_required(VERSION 3.25)
project(hstcad VERSION 0.5.0 LANGUAGES CXX
        DESCRIPTION "Design dossiers for hydrostatic transmissions")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HSTCAD_BUILD_TESTS "Build the test suite" ON)
option(HSTCAD_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
option(HSTCAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HSTCAD_TSAN "Build with ThreadSanitizer (scripts/test --tsan)" OFF)

find_package(fmt 9 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Boost.Odeint (header-only) integrates the large-signal model: a well-kept stiff solver at
# 9.5 MB of download, against some 70 MB and 140 packages (MPI, PETSc) for SUNDIALS.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo>=1.16 cairo-pdf cairo-svg cairo-png pangocairo>=1.50 libpng16)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)

add_compile_options(-Wall -Wextra -Wpedantic)
# __FILE__ (an internal error's location) names src/…, not this machine's source tree: an
# installed binary holds no path of the tree it was built in.
add_compile_options("-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=")
# Warnings are errors in the sanitizer build of scripts/test (CI), with -Wshadow and -Wconversion
# on top. -Wsign-conversion is not on yet: 13 findings in src/ (pixel rows, Eigen's signed Index).
option(HSTCAD_WERROR "Treat warnings as errors and add -Wshadow -Wconversion" OFF)
if(HSTCAD_WERROR)
  add_compile_options(-Werror -Wshadow -Wconversion)
  # Clang's -Wconversion includes -Wsign-conversion, GCC's does not: the same set on both.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-Wno-sign-conversion)
  endif()
endif()
if(HSTCAD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12's -Wmaybe-uninitialized misfires inside libstdc++'s <regex> under the sanitizers'
  # instrumentation; the Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

if(HSTCAD_TSAN)
  if(HSTCAD_SANITIZE)
    message(FATAL_ERROR "HSTCAD_TSAN and HSTCAD_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)  # GCC's misfire under the instrumentation, as above
  endif()
  add_link_options(-fsanitize=thread)
endif()

# libFuzzer targets (clang only); scripts/fuzz builds and runs them. With HSTCAD_FUZZ every
# module library is compiled with the fuzzers' coverage instrumentation and sanitizers, so that
# fuzz/ links the libraries instead of compiling their sources again.
option(HSTCAD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(HSTCAD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(HSTCAD_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_compile_options(-fsanitize=fuzzer-no-link ${HSTCAD_FUZZ_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

# The data bundled with hstcad, where the binary of a build tree finds it: share/hstcad/ beside
# it, links to the source tree's folders. Installed, the binary finds it in ../share/hstcad
# (default_catalogues in src/app/commands.cpp); no path is compiled in.
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/share/hstcad")
foreach(d catalogues templates)
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${d}" "${PROJECT_BINARY_DIR}/share/hstcad/${d}" SYMBOLIC)
endforeach()

# The version: the project's, and the commit of a git checkout, written at every build into a
# file of its own (cmake/version.cmake), so that a new commit recompiles that file only.
# HSTCAD_VERSION_STRING replaces it outright: scripts/same-outputs builds two commits with one
# string, so that their outputs can be compared byte for byte.
set(HSTCAD_VERSION_STRING "" CACHE STRING "A version string to print instead of the project's and the commit's")
set(HSTCAD_VERSION_CPP "${PROJECT_BINARY_DIR}/generated/version.cpp")
add_custom_target(hstcad_version_file
  COMMAND "${CMAKE_COMMAND}" -DBASE=${PROJECT_VERSION} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${HSTCAD_VERSION_CPP}
          "-DFIXED=${HSTCAD_VERSION_STRING}" -P "${PROJECT_SOURCE_DIR}/cmake/version.cmake"
  BYPRODUCTS "${HSTCAD_VERSION_CPP}"
  COMMENT "hstcad version"
  VERBATIM)

# Ninja (1.11) starts the compilations that are ready in the order build.ninja lists them, which is
# the order the targets are created here. Each library is one unity compilation, and the four
# longest (in the ASan build hstcad_dynamics 47 s, hstcad_app 39 s, hstcad_report 27 s, the
# executable's main.cpp 13 s; the rest 1-7 s each) are created first, so that they start first and
# the short ones fill the other core. Created in module order, hstcad_app started last, at 55 s,
# and compiled alone for its last 33 s. Their sources are added below, in their modules' places.
add_library(hstcad_dynamics)
add_library(hstcad_app)
add_library(hstcad_report)
add_executable(hstcad)

# One library per module; dependencies point one way:
# core -> units -> catalogue -> casefile -> design -> losses -> dynamics -> review -> explore -> report -> render -> app,
# and units -> toml (the strict TOML reader) -> casefile and report (templates).
add_library(hstcad_core src/core/error.cpp src/core/strings.cpp src/core/sha256.cpp src/core/files.cpp
                        src/core/memory.cpp "${HSTCAD_VERSION_CPP}")
add_library(hstcad::core ALIAS hstcad_core)
add_dependencies(hstcad_core hstcad_version_file)
set_source_files_properties("${HSTCAD_VERSION_CPP}" PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(hstcad_core PUBLIC src)
target_link_libraries(hstcad_core PUBLIC fmt::fmt PRIVATE PkgConfig::NETTLE)

add_library(hstcad_units src/units/units.cpp)
add_library(hstcad::units ALIAS hstcad_units)
target_link_libraries(hstcad_units PUBLIC hstcad::core)

# The strict TOML table reader of case files and templates: header-only.
add_library(hstcad_toml INTERFACE)
add_library(hstcad::toml ALIAS hstcad_toml)
target_link_libraries(hstcad_toml INTERFACE hstcad::units tomlplusplus::tomlplusplus)

add_library(hstcad_catalogue src/catalogue/kinds.cpp src/catalogue/csv.cpp src/catalogue/catalogue.cpp)
add_library(hstcad::catalogue ALIAS hstcad_catalogue)
target_link_libraries(hstcad_catalogue PUBLIC hstcad::units)

add_library(hstcad_casefile src/casefile/case_file.cpp src/casefile/explore.cpp src/casefile/parameters.cpp
  src/casefile/cycles.cpp src/casefile/prime_mover.cpp src/casefile/thermal.cpp)
add_library(hstcad::casefile ALIAS hstcad_casefile)
target_link_libraries(hstcad_casefile PUBLIC hstcad::catalogue PRIVATE hstcad::toml)

add_library(hstcad_design src/design/select.cpp)
add_library(hstcad::design ALIAS hstcad_design)
target_link_libraries(hstcad_design PUBLIC hstcad::catalogue hstcad::casefile)

add_library(hstcad_losses src/losses/losses.cpp)
add_library(hstcad::losses ALIAS hstcad_losses)
target_link_libraries(hstcad_losses PUBLIC hstcad::design)

# Odeint's stiff steppers work on uBLAS, and Boost 1.74's uBLAS calls std::allocator::construct,
# which C++20 removed: the large-signal integrator is a target of its own compiled as C++17 (its
# interface is plain C++17, and libstdc++ keeps one ABI across the standard modes).
add_library(hstcad_large_signal OBJECT src/dynamics/large_signal.cpp)
set_target_properties(hstcad_large_signal PROPERTIES CXX_STANDARD 17)
target_include_directories(hstcad_large_signal PRIVATE src)
target_link_libraries(hstcad_large_signal PRIVATE fmt::fmt Eigen3::Eigen Boost::headers)
# uBLAS's own debug checks are off in every build (BOOST_UBLAS_NDEBUG; NDEBUG implies it in
# Release): without them, in the sanitizer builds, each matrix operation of the stiff stepper's LU
# solve was computed a second time into a temporary and compared (BOOST_UBLAS_TYPE_CHECK), and each
# element access checked its index through an exception's std::string: half of every large-signal
# run's time under ASan (the winch example's dossier 5.6 s against 0.64 s in Release). What they
# check is uBLAS's indexing inside Odeint, which our code does not do; ASan and UBSan still check
# every access the integrator makes.
target_compile_definitions(hstcad_large_signal PRIVATE BOOST_UBLAS_NDEBUG)

target_sources(hstcad_dynamics PRIVATE src/dynamics/model.cpp src/dynamics/discretize.cpp src/dynamics/simulate.cpp
  src/dynamics/metrics.cpp src/dynamics/parameters.cpp src/dynamics/runs.cpp src/dynamics/frequency.cpp
  $<TARGET_OBJECTS:hstcad_large_signal> src/dynamics/large_signal_setup.cpp
  src/dynamics/large_signal_runs.cpp src/dynamics/ratings.cpp src/dynamics/reachable_speed.cpp
  src/dynamics/linearise.cpp src/dynamics/cycles.cpp src/dynamics/speed_control.cpp
  src/dynamics/prime_mover.cpp src/dynamics/thermal.cpp)
add_library(hstcad::dynamics ALIAS hstcad_dynamics)
target_link_libraries(hstcad_dynamics PUBLIC hstcad::losses Eigen3::Eigen PRIVATE Boost::headers)

# The review looks at everything computed before it: the design and losses, and the dynamics.
add_library(hstcad_review src/review/review.cpp src/review/dynamics_review.cpp)
add_library(hstcad::review ALIAS hstcad_review)
target_link_libraries(hstcad_review PUBLIC hstcad::losses hstcad::dynamics)

# An exploration: the alternatives of a case enumerated, each designed and simulated, and ranked.
add_library(hstcad_explore src/explore/explore.cpp)
add_library(hstcad::explore ALIAS hstcad_explore)
target_link_libraries(hstcad_explore PUBLIC hstcad::dynamics)

target_sources(hstcad_report PRIVATE src/report/plot_layout.cpp src/report/layout.cpp src/report/template.cpp
  src/report/assemble.cpp src/report/compare.cpp src/report/explore.cpp src/report/cycles.cpp
  src/report/speed_control.cpp src/report/prime_mover.cpp src/report/thermal.cpp)
add_library(hstcad::report ALIAS hstcad_report)
target_link_libraries(hstcad_report PUBLIC hstcad::review hstcad::explore hstcad::dynamics PRIVATE hstcad::toml)

add_library(hstcad_render src/render/text.cpp src/render/plot.cpp src/render/render.cpp)
add_library(hstcad::render ALIAS hstcad_render)
target_link_libraries(hstcad_render PUBLIC hstcad::report PRIVATE PkgConfig::CAIRO)

target_sources(hstcad_app PRIVATE src/app/results.cpp src/app/summary.cpp src/app/output.cpp src/app/commands.cpp
  src/app/catalogue_cmd.cpp src/app/batch.cpp src/app/compare_cmd.cpp src/app/init_cmd.cpp src/app/explore.cpp
  src/app/index.cpp)
add_library(hstcad::app ALIAS hstcad_app)
target_link_libraries(hstcad_app PUBLIC hstcad::render nlohmann_json::nlohmann_json Threads::Threads)

target_sources(hstcad PRIVATE src/app/main.cpp)
target_link_libraries(hstcad PRIVATE hstcad::app CLI11::CLI11)

# One precompiled header for every library of src/ and the executable: the standard and fmt
# headers nearly every file includes, and Eigen, which the dynamics headers bring into most of the
# rest. Parsing them was about 40 % of a file's compile time, paid once a file in each of CI's
# three builds. The Release build still checks that each file compiles on its own: a missing
# #include is caught by clang-tidy (scripts/lint), which parses each file without the PCH.
# hstcad_large_signal is compiled as C++17 (above) and so does not use the C++20 PCH; hstcad_render's
# three files are compiled with Pango's -pthread (_REENTRANT), which GCC's PCH must match. The tests have one
# of their own (tests/CMakeLists.txt): they are compiled with other options.
option(HSTCAD_PCH "Precompile the common headers (faster builds)" ON)
if(HSTCAD_PCH)
  set(HSTCAD_PCH_HEADERS <algorithm> <cmath> <functional> <map> <optional> <string> <string_view> <vector>
      <filesystem> <fmt/format.h> <Eigen/Dense>)
  # The header's owner is a target of its own, which depends on nothing of ours.
  file(WRITE "${PROJECT_BINARY_DIR}/hstcad_pch.cpp" "// The owner of the precompiled header (CMakeLists.txt).\n")
  add_library(hstcad_pch OBJECT "${PROJECT_BINARY_DIR}/hstcad_pch.cpp")
  target_link_libraries(hstcad_pch PRIVATE fmt::fmt Eigen3::Eigen)
  target_precompile_headers(hstcad_pch PRIVATE ${HSTCAD_PCH_HEADERS})
  foreach(t hstcad_core hstcad_units hstcad_catalogue hstcad_casefile hstcad_design hstcad_losses hstcad_dynamics
          hstcad_review hstcad_explore hstcad_report hstcad_app hstcad)
    target_precompile_headers(${t} REUSE_FROM hstcad_pch)
    # The PCH's text form includes Eigen; the compiled one needs no include path, the fallback does.
    target_link_libraries(${t} PRIVATE Eigen3::Eigen)
  endforeach()
endif()

# Installation (cmake --install BUILD --prefix PREFIX): the binary in PREFIX/bin, the bundled
# catalogues, templates and examples in PREFIX/share/hstcad, where the binary looks for them, and
# the documentation in PREFIX/share/doc/hstcad.
include(GNUInstallDirs)
install(TARGETS hstcad RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY catalogues templates examples DESTINATION "${CMAKE_INSTALL_DATADIR}/hstcad")
install(DIRECTORY docs/ DESTINATION "${CMAKE_INSTALL_DOCDIR}")
install(FILES README.md DESTINATION "${CMAKE_INSTALL_DOCDIR}")

# A Debian package of the same (cpack -G DEB in a build tree): its shared-library dependencies
# found by dpkg-shlibdeps, the font the templates name added by hand.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hstcad)
set(CPACK_PACKAGE_VENDOR "hstcad")
set(CPACK_PACKAGE_CONTACT "hstcad developers <hstcad@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
set(CPACK_STRIP_FILES ON)
include(CPack)

if(HSTCAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HSTCAD_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

if(HSTCAD_FUZZ)
  add_subdirectory(fuzz)
endif()
