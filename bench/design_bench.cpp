// The static design stage: catalogue loading, selection (§3.2 steps 1–8) and the loss table
// (steps 9–13), separately, so a slow stage shows by itself.
#include <benchmark/benchmark.h>

#include <string>

#include "app/commands.hpp"

using namespace hstcad;

namespace {

const std::string ex1 = std::string(HSTCAD_EXAMPLES) + "/ex1-cylinder.toml";

void BM_load_catalogues(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(catalogue::load_library(HSTCAD_CATALOGUES));
}
BENCHMARK(BM_load_catalogues)->Unit(benchmark::kMicrosecond);

void BM_read_case(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(read_case(ex1));
}
BENCHMARK(BM_read_case)->Unit(benchmark::kMicrosecond);

void BM_select(benchmark::State& state) {
  const auto c = read_case(ex1);
  const auto lib = catalogue::load_library(HSTCAD_CATALOGUES);
  for (auto _ : state) benchmark::DoNotOptimize(design::select(c, lib));
}
BENCHMARK(BM_select)->Unit(benchmark::kMicrosecond);

void BM_tabulate(benchmark::State& state) {
  const auto c = read_case(ex1);
  const auto lib = catalogue::load_library(HSTCAD_CATALOGUES);
  const auto d = design::select(c, lib);
  for (auto _ : state) benchmark::DoNotOptimize(losses::tabulate(c, d, c.oil.nu));
}
BENCHMARK(BM_tabulate)->Unit(benchmark::kMicrosecond);

void BM_compute_design(benchmark::State& state) {
  app::design_options o;
  o.case_path = ex1;
  o.catalogues = HSTCAD_CATALOGUES;
  for (auto _ : state) benchmark::DoNotOptimize(app::compute_design(o));
}
BENCHMARK(BM_compute_design)->Unit(benchmark::kMicrosecond);

}  // namespace
