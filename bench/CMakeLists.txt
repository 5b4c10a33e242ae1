# Benchmarks (Google Benchmark). Run: build/<dir>/bench/design_bench --benchmark_repetitions=10
add_executable(design_bench design_bench.cpp)
target_link_libraries(design_bench PRIVATE hstcad::app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(design_bench PRIVATE
  HSTCAD_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  HSTCAD_CATALOGUES="${PROJECT_SOURCE_DIR}/catalogues")

add_executable(dynamics_bench dynamics_bench.cpp)
target_link_libraries(dynamics_bench PRIVATE hstcad::dynamics benchmark::benchmark benchmark::benchmark_main)

add_executable(dossier_bench dossier_bench.cpp)
target_link_libraries(dossier_bench PRIVATE hstcad::app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(dossier_bench PRIVATE
  HSTCAD_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  HSTCAD_CATALOGUES="${PROJECT_SOURCE_DIR}/catalogues"
  HSTCAD_TEMPLATES="${PROJECT_SOURCE_DIR}/templates")

add_executable(large_signal_bench large_signal_bench.cpp)
target_link_libraries(large_signal_bench PRIVATE hstcad::dynamics benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(large_signal_bench PRIVATE
  HSTCAD_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  HSTCAD_CATALOGUES="${PROJECT_SOURCE_DIR}/catalogues")

add_executable(explore_bench explore_bench.cpp)
target_link_libraries(explore_bench PRIVATE hstcad::app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(explore_bench PRIVATE
  HSTCAD_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  HSTCAD_CATALOGUES="${PROJECT_SOURCE_DIR}/catalogues")

add_executable(thermal_bench thermal_bench.cpp)
target_link_libraries(thermal_bench PRIVATE hstcad::dynamics benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(thermal_bench PRIVATE
  HSTCAD_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  HSTCAD_CATALOGUES="${PROJECT_SOURCE_DIR}/catalogues")
