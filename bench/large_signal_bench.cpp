// The large-signal model (issues 10 and 21): the ten runs of examples/hst-design2.toml (the five default
// scenarios on both models, 10 s at 1 ms each) on one core, after the design and the linear runs,
// which are set up once outside the timed loop.
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"

using namespace hstcad;

namespace {

dynamics::dynamics_result design2() {
  const std::string path = std::string(HSTCAD_EXAMPLES) + "/hst-design2.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const case_file c = parse_case(text.str(), path);
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto t = losses::tabulate(c, d, c.oil.nu);
  return dynamics::run_dynamics(c, d, t);
}

void BM_large_signal_runs_design2(benchmark::State& state) {
  auto r = design2();
  std::size_t samples = 0;
  for (const auto& run : r.runs) samples += run.tr.w.size();
  for (auto _ : state) {
    dynamics::run_large_signal(r);
    benchmark::DoNotOptimize(r.large_signal.runs.data());
  }
  state.counters["runs"] = static_cast<double>(r.large_signal.runs.size());
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_large_signal_runs_design2)->Unit(benchmark::kMillisecond);

/// The same ten runs with one of the four-quadrant effects of issue 21 off (the argument: 0 all
/// of them and the relief valves rated at Q_p,max, the model of issue 10; 6 the relief valves
/// alone; 7–11 the effect), to see what each costs.
void BM_large_signal_runs_design2_without(benchmark::State& state) {
  auto r = design2();
  auto& e = r.large_signal.effects;
  const auto k = state.range(0);
  if (k == 0 || k == 7) e.four_quadrant = false;
  if (k == 0 || k == 8) e.over_centre = false;
  if (k == 0 || k == 9) e.finite_charge = false;
  if (k == 0 || k == 10) e.cavitation = false;
  if (k == 0 || k == 11) e.servo_rate_limit = false;
  if (k == 0 || k == 6) r.large_signal.params.relief_flow = r.setup.Q_pump_max;  // issue 10's relief valves
  for (auto _ : state) {
    dynamics::run_large_signal(r);
    benchmark::DoNotOptimize(r.large_signal.runs.data());
  }
}
BENCHMARK(BM_large_signal_runs_design2_without)
    ->Arg(0)
    ->Arg(6)
    ->Arg(7)
    ->Arg(8)
    ->Arg(9)
    ->Arg(10)
    ->Arg(11)
    ->Unit(benchmark::kMillisecond);

}  // namespace
