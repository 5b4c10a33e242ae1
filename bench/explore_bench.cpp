// One alternative of an exploration, on one core: what `hstcad explore` spends per alternative
// (app::evaluate: design §3.2, loss table, and for a feasible HST the linear models' runs), and the
// design alone, over the 36 alternatives of examples/table51-explore.toml. bench/explore.sh times
// the whole command over 1008 alternatives; the difference is the I/O and bookkeeping.
#include <benchmark/benchmark.h>

#include <string>

#include "app/explore.hpp"

namespace {

struct inputs {
  hstcad::case_file c;
  hstcad::catalogue::library lib;
  std::vector<hstcad::case_file> cases;
};

const inputs& table51() {
  static const inputs in = [] {
    inputs i;
    i.c = hstcad::read_case(std::string(HSTCAD_EXAMPLES) + "/table51-explore.toml");
    i.lib = hstcad::catalogue::load_library(HSTCAD_CATALOGUES);
    i.cases = hstcad::explore::alternative_cases(i.c);
    return i;
  }();
  return in;
}

void BM_evaluate_alternative(benchmark::State& state) {
  const auto& in = table51();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hstcad::explore::evaluate(in.cases[k], in.lib, k, in.cases.size()));
    k = (k + 1) % in.cases.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_evaluate_alternative)->Unit(benchmark::kMicrosecond)->Iterations(36 * 20);

void BM_design_alternative(benchmark::State& state) {
  const auto& in = table51();
  std::size_t k = 0;
  for (auto _ : state) {
    try {
      const auto d = hstcad::design::select(in.cases[k], in.lib);
      benchmark::DoNotOptimize(hstcad::losses::tabulate(in.cases[k], d, in.cases[k].oil.nu));
    } catch (const hstcad::infeasible_error&) {
    }
    k = (k + 1) % in.cases.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_design_alternative)->Unit(benchmark::kMicrosecond)->Iterations(36 * 20);

}  // namespace
