find_package(Catch2 2.13 REQUIRED)
include(Catch)

# In the sanitizer builds (HSTCAD_SANITIZE, HSTCAD_TSAN) the tests' own sources are compiled
# without the instrumentation: what the sanitizers are for is the code under test (the module
# libraries, which the tests link, and the hstcad binary most of them run), and instrumenting
# Catch2's assertions more than doubled each test's compile time (Catch2's main alone: 35 s
# against 12 s). The tests are still linked with the sanitizers' runtimes, so every allocation,
# free and thread of the code under test is checked as before.
if(HSTCAD_SANITIZE OR HSTCAD_TSAN)
  get_directory_property(hstcad_test_options COMPILE_OPTIONS)
  list(FILTER hstcad_test_options EXCLUDE REGEX "^-fsanitize|^-fno-sanitize")
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${hstcad_test_options}")
endif()

# The tests' own sources are compiled without optimisation or debug information in every build
# (-O0 -g0 after the build type's flags, so they win): what a test computes itself is small beside
# the code it tests, which the module libraries and the hstcad binary carry at the build's level
# (-O2 in Release, -O1 with the sanitizers). A test file then compiles in about 40 % of the time
# (units_test 16 s → 6 s, cli_test 47 s → 18 s here), which keeps CI's three builds within its
# 30 minutes. Their assertions are on in every build (-UNDEBUG), as they were in the sanitizer build.
set(hstcad_test_compile_options -O0 -g0 -UNDEBUG)

# HSTCAD_TEST_OBJECTS_FROM: the build tree whose compiled tests this one links. The tests' own
# objects are the same in every build (the options above, no instrumentation, no path of the tree:
# tests/binary.hpp finds the hstcad beside the test executable), so the sanitizer build links the
# Release build's test objects with its instrumented libraries and the sanitizers' runtimes instead
# of compiling them again: 120 s of CPU in CI's ASan stage (docs/performance.md, "CI time").
# scripts/test --sanitize builds them first (target hstcad_test_objects of that tree).
set(HSTCAD_TEST_OBJECTS_FROM "" CACHE PATH "Build tree whose compiled test objects this tree links (empty: compile them)")
if(HSTCAD_TEST_OBJECTS_FROM)
  set(hstcad_test_objects_file "${HSTCAD_TEST_OBJECTS_FROM}/tests/test_objects.cmake")
  if(NOT EXISTS "${hstcad_test_objects_file}")
    message(FATAL_ERROR "HSTCAD_TEST_OBJECTS_FROM=${HSTCAD_TEST_OBJECTS_FROM}: ${hstcad_test_objects_file} is missing; "
                        "configure that tree with HSTCAD_BUILD_TESTS=ON first")
  endif()
  include("${hstcad_test_objects_file}")
else()
  if(HSTCAD_PCH)
    # Catch2's single header is most of a test file's parse; every test reuses this one PCH, owned
    # by a target of its own (main.cpp defines CATCH_CONFIG_MAIN before it includes Catch2, so it
    # cannot take the PCH). It is created first, so that Ninja, which starts the compilations that
    # are ready in build.ninja's order, compiles it before the other test objects, which wait for it.
    file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/hstcad_test_pch.cpp" "// The owner of the tests' precompiled header.\n")
    add_library(hstcad_test_pch OBJECT "${CMAKE_CURRENT_BINARY_DIR}/hstcad_test_pch.cpp")
    target_link_libraries(hstcad_test_pch PRIVATE Catch2::Catch2 fmt::fmt Eigen3::Eigen nlohmann_json::nlohmann_json)
    target_compile_options(hstcad_test_pch PRIVATE ${hstcad_test_compile_options})
    target_precompile_headers(hstcad_test_pch PRIVATE <catch2/catch.hpp> ${HSTCAD_PCH_HEADERS} <sstream>
                              <fstream> <nlohmann/json.hpp>)
  endif()
  add_library(hstcad_test_main OBJECT main.cpp)
  target_link_libraries(hstcad_test_main PUBLIC Catch2::Catch2)
  target_compile_options(hstcad_test_main PRIVATE ${hstcad_test_compile_options})
  # The reading of read_outputs.py's JSON (other_tool.cpp) is the one test source compiled with
  # optimisation: nlohmann's parser at -O0 took 9 s over a duty cycle's 120 000 CSV rows, 2 s at -O2.
  add_library(hstcad_test_support OBJECT other_tool.cpp)
  target_link_libraries(hstcad_test_support PUBLIC Catch2::Catch2 nlohmann_json::nlohmann_json)
  target_compile_options(hstcad_test_support PRIVATE -O2 -g0 -UNDEBUG)
  add_custom_target(hstcad_test_objects DEPENDS hstcad_test_main hstcad_test_support)
  set(hstcad_test_objects_list "set(hstcad_test_objects_common \"$<TARGET_OBJECTS:hstcad_test_main>;$<TARGET_OBJECTS:hstcad_test_support>\")\n")
endif()

# hstcad_add_test(NAME SOURCES... LIBS ...): one executable per module, discovered by ctest. Its
# sources are compiled in an object library NAME_objects, or taken from HSTCAD_TEST_OBJECTS_FROM.
function(hstcad_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  if(HSTCAD_TEST_OBJECTS_FROM)
    set(objects ${hstcad_test_objects_${name}} ${hstcad_test_objects_common})
    if(NOT hstcad_test_objects_${name})
      message(FATAL_ERROR "${hstcad_test_objects_file} has no objects for ${name}")
    endif()
    set_source_files_properties(${objects} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
    add_executable(${name} ${objects})
  else()
    add_library(${name}_objects OBJECT ${T_SOURCES})
    target_link_libraries(${name}_objects PRIVATE ${T_LIBS} Catch2::Catch2)
    target_compile_options(${name}_objects PRIVATE ${hstcad_test_compile_options})
    if(HSTCAD_PCH)
      target_precompile_headers(${name}_objects REUSE_FROM hstcad_test_pch)
      target_link_libraries(${name}_objects PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
    endif()
    # GCC 12 reports "literal" + std::string as overlapping memcpy (GCC bug 105329) wherever its
    # inliner happens to look; the tests build such strings throughout.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${name}_objects PRIVATE -Wno-restrict)
    endif()
    target_compile_definitions(${name}_objects PRIVATE
      HSTCAD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      HSTCAD_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
      HSTCAD_CATALOGUES="${PROJECT_SOURCE_DIR}/catalogues"
      HSTCAD_TEMPLATES="${PROJECT_SOURCE_DIR}/templates"
      HSTCAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_executable(${name} $<TARGET_OBJECTS:${name}_objects> $<TARGET_OBJECTS:hstcad_test_main>
                           $<TARGET_OBJECTS:hstcad_test_support>)
    add_dependencies(hstcad_test_objects ${name}_objects)
    set(hstcad_test_objects_list
        "${hstcad_test_objects_list}set(hstcad_test_objects_${name} \"$<TARGET_OBJECTS:${name}_objects>\")\n" PARENT_SCOPE)
  endif()
  target_link_libraries(${name} PRIVATE ${T_LIBS} Catch2::Catch2)
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

# The three longest compilations first (10, 6 and 6 s in Release; the others 1-3 s): Ninja starts
# the ready ones in build.ninja's order, and created in module order they came last and alone.
hstcad_add_test(speed_control_test SOURCES speed_control_test.cpp LIBS hstcad::dynamics)
hstcad_add_test(cycles_test SOURCES cycles_test.cpp LIBS hstcad::app)
hstcad_add_test(dynamics_test SOURCES dynamics_test.cpp LIBS hstcad::app)
hstcad_add_test(units_test SOURCES units_test.cpp LIBS hstcad::units)
hstcad_add_test(casefile_test SOURCES casefile_test.cpp LIBS hstcad::casefile)
hstcad_add_test(catalogue_test SOURCES catalogue_test.cpp LIBS hstcad::catalogue)
hstcad_add_test(design_test SOURCES design_test.cpp LIBS hstcad::design)
hstcad_add_test(losses_test SOURCES losses_test.cpp LIBS hstcad::losses)
hstcad_add_test(review_test SOURCES review_test.cpp LIBS hstcad::review)
hstcad_add_test(dynamics_numerics_test SOURCES dynamics_numerics_test.cpp LIBS hstcad::dynamics)
hstcad_add_test(metrics_test SOURCES metrics_test.cpp LIBS hstcad::dynamics)
hstcad_add_test(frequency_test SOURCES frequency_test.cpp LIBS hstcad::dynamics)
hstcad_add_test(plot_layout_test SOURCES plot_layout_test.cpp LIBS hstcad::report)
hstcad_add_test(layout_test SOURCES layout_test.cpp LIBS hstcad::report)
hstcad_add_test(render_test SOURCES render_test.cpp LIBS hstcad::render)
hstcad_add_test(thesis_test SOURCES thesis_test.cpp LIBS hstcad::app)
hstcad_add_test(charged_test SOURCES charged_test.cpp LIBS hstcad::app)
hstcad_add_test(cli_test SOURCES cli_test.cpp LIBS hstcad::app)
add_dependencies(cli_test hstcad)
hstcad_add_test(catalogue_cmd_test SOURCES catalogue_cmd_test.cpp LIBS hstcad::app)
add_dependencies(catalogue_cmd_test hstcad)
hstcad_add_test(batch_test SOURCES batch_test.cpp LIBS hstcad::app)
add_dependencies(batch_test hstcad)
hstcad_add_test(files_test SOURCES files_test.cpp LIBS hstcad::report)
hstcad_add_test(compare_test SOURCES compare_test.cpp LIBS hstcad::units nlohmann_json::nlohmann_json)
add_dependencies(compare_test hstcad)
hstcad_add_test(fuzz_regression_test SOURCES fuzz_regression_test.cpp LIBS hstcad::casefile)
hstcad_add_test(faults_test SOURCES faults_test.cpp LIBS hstcad::app)
add_dependencies(faults_test hstcad)
hstcad_add_test(hostile_input_test SOURCES hostile_input_test.cpp LIBS hstcad::app)
add_dependencies(hostile_input_test hstcad)
# The fuzz corpora (fuzz/corpus/, and build/fuzz/corpus/ when scripts/fuzz has grown them) through
# the whole command: never exit 4, never a signal, at most HSTCAD_REPLAY_SECONDS in all.
hstcad_add_test(replay_test SOURCES replay_test.cpp LIBS hstcad::core)
add_dependencies(replay_test hstcad)
# The reference docs against the code's tables: catalogue columns, dossier sections.
hstcad_add_test(docs_test SOURCES docs_test.cpp LIBS hstcad::report)
hstcad_add_test(template_extremes_test SOURCES template_extremes_test.cpp LIBS hstcad::core)
add_dependencies(template_extremes_test hstcad)
hstcad_add_test(us_units_test SOURCES us_units_test.cpp LIBS hstcad::report)
add_dependencies(us_units_test hstcad)
hstcad_add_test(large_signal_test SOURCES large_signal_test.cpp LIBS hstcad::dynamics)
hstcad_add_test(large_signal_runs_test SOURCES large_signal_runs_test.cpp LIBS hstcad::review)
hstcad_add_test(four_quadrant_test SOURCES four_quadrant_test.cpp LIBS hstcad::dynamics)
hstcad_add_test(prime_mover_test SOURCES prime_mover_test.cpp LIBS hstcad::app)
hstcad_add_test(thermal_test SOURCES thermal_test.cpp LIBS hstcad::app)
hstcad_add_test(work_budget_test SOURCES work_budget_test.cpp LIBS hstcad::review)
hstcad_add_test(explore_test SOURCES explore_test.cpp LIBS hstcad::app)
add_dependencies(explore_test hstcad)
hstcad_add_test(shard_test SOURCES shard_test.cpp LIBS hstcad::app)
add_dependencies(shard_test hstcad)
hstcad_add_test(hostile_records_test SOURCES hostile_records_test.cpp LIBS hstcad::core)
add_dependencies(hostile_records_test hstcad)
# A real one-node Slurm (munged, slurmctld, slurmd as root, state in a temporary folder): a 4-task
# array of scripts/slurm-batch and its index job give the same bytes as one unsharded run. Skips
# (77) where Slurm cannot run; label slurm, which the sanitizer stages leave out (scripts/test).
add_test(NAME slurm_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:hstcad>
  ${PROJECT_SOURCE_DIR})
# It waits on Slurm's daemons more than it computes (20 s of CPU in 24 s on two cores): it starts
# first (COST; a fresh clone has no timings of earlier runs to order by) and shares the cores with
# the other tests, where it ran last and alone.
set_tests_properties(slurm_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS slurm COST 1000)
hstcad_add_test(ratings_test SOURCES ratings_test.cpp LIBS hstcad::app)

# The installed tree and the Debian package (tests/package_test.sh): label package, which the
# sanitizer stages leave out (scripts/test).
add_test(NAME package_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR}
                                   ${PROJECT_SOURCE_DIR})
set_tests_properties(package_test PROPERTIES LABELS package TIMEOUT 300)

# docs/architecture.md against the tree: the module folders, the include rule, who opens files.
add_test(NAME architecture_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.py ${PROJECT_SOURCE_DIR})

# The test objects of this tree, for a tree configured with HSTCAD_TEST_OBJECTS_FROM pointing here.
if(NOT HSTCAD_TEST_OBJECTS_FROM)
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/test_objects.cmake"
       CONTENT "# Written by tests/CMakeLists.txt: the compiled objects of each test of this tree.\n${hstcad_test_objects_list}")
endif()
