// The large-signal model (issues 10 and 21): the ten runs of examples/hst-design2.toml (the five default
// scenarios on both models, 10 s at 1 ms each) on one core, after the design and the linear runs,
// which are set up once outside the timed loop; and a 60 s duty cycle of the same design (issue 23).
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

case_file design2_case(const std::string& extra = "") {
  const std::string path = std::string(HSTCAD_EXAMPLES) + "/hst-design2.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_case(text.str() + extra, path);
}

dynamics::dynamics_result design2() {
  const case_file c = design2_case();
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

/// Issue 23: a 60 s duty cycle of design 2 on the large-signal model, compensated, on one core:
/// hoist at the operating point, a torque pulse, a stop, a reversal and a stop (14 points, ramps
/// and holds), 60 001 samples at 1 ms. The issue asks for under 0.2 s.
const char* const cycle_60s = R"(
[[dynamics.cycle]]
name = "60 s"
models = ["compensated"]
points = [["0 s", "0 %", "0 %"], ["5 s", "0 %", "0 %"], ["7 s", "30 %", "0 %"], ["15 s", "30 %", "0 %"],
          ["15 s", "30 %", "40 %"], ["22 s", "30 %", "40 %"], ["24 s", "0 %", "0 %"], ["30 s", "0 %", "0 %"],
          ["32 s", "-100 %", "0 %"], ["38 s", "-100 %", "0 %"], ["41 s", "-150 %", "0 %"], ["50 s", "-150 %", "0 %"],
          ["52 s", "-100 %", "0 %"], ["60 s", "-100 %", "0 %"]]
)";

/// The case's one duty cycle run again and again (its setup made once), with its step count; with
/// `engine` the run must have carried its prime mover's speed.
void run_cycle_bench(benchmark::State& state, const case_file& c, bool engine) {
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto t = losses::tabulate(c, d, c.oil.nu);
  const auto r = dynamics::run_dynamics(c, d, t);  // the setup; its cycle is run again below
  std::size_t steps = 0;
  for (auto _ : state) {
    const auto runs = dynamics::run_cycles(c, r, 1);
    if (runs.size() != 1 || !runs[0].ran() || (engine && runs[0].abs.omega_e.empty()))
      state.SkipWithError("the cycle did not run");
    steps = runs[0].abs.steps;
    benchmark::DoNotOptimize(runs.data());
  }
  state.counters["samples"] = 60001;
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_cycle_60s_design2(benchmark::State& state) {
  run_cycle_bench(state, design2_case(cycle_60s), false);
}
BENCHMARK(BM_cycle_60s_design2)->Unit(benchmark::kMillisecond);

/// Issue 23, item 3: the same 60 s cycle with an induction motor driving the pump, its speed a
/// fifth state of the model (docs/dynamics.md §12).
void BM_cycle_60s_design2_electric(benchmark::State& state) {
  run_cycle_bench(state, design2_case(std::string(cycle_60s) + R"(
[prime_mover]
kind = "electric"
inertia = "0.05 kg*m2"
synchronous_speed = "1500 rpm"
rated_speed = "1460 rpm"
rated_torque = "72 N*m"
breakdown_torque = "180 N*m"
)"),
                  true);
}
BENCHMARK(BM_cycle_60s_design2_electric)->Unit(benchmark::kMillisecond);

/// Issue 23: the speed loop of design 2's compensated model (ω_c = 3 rad/s, 60°) on the
/// large-signal model: a load step without and with the PI, a speed step with it, 10 s each at 1 ms,
/// every sample a restart of the stepper, on one core.
void BM_speed_loop_design2(benchmark::State& state) {
  const case_file c = design2_case("\n[dynamics.speed_control]\ncrossover = \"3 rad/s\"\n");
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto t = losses::tabulate(c, d, c.oil.nu);
  auto r = dynamics::run_dynamics(c, d, t);
  for (auto _ : state) {
    dynamics::run_speed_control(r, 1);
    if (r.speed_control.runs.size() != 3) state.SkipWithError("the speed loop's runs were not made");
    benchmark::DoNotOptimize(r.speed_control.runs.data());
  }
  state.counters["runs"] = static_cast<double>(r.speed_control.runs.size());
}
BENCHMARK(BM_speed_loop_design2)->Unit(benchmark::kMillisecond);

}  // namespace
