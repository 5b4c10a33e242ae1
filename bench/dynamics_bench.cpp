// The dynamics stage: the clipped step-response recurrence (eq. 4.36 with the relief valve of
// §4.3.4) alone, reported as steps/s, and a K_p design sweep end to end (model, discretisation,
// simulation), the workload a compensation-gain study runs.
#include <benchmark/benchmark.h>

#include <cstddef>

#include "dynamics/discretize.hpp"
#include "dynamics/model.hpp"
#include "dynamics/simulate.hpp"

using namespace hstcad::dynamics;

namespace {

// Table 5.1 (starred rows, as corrected in
// docs/thesis-corrections.md#table-51-the-parameters-of-the-two-hst-designs), SI.
hst_parameters design_1() {
  hst_parameters p;
  p.J = 8.0;
  p.B = 20.0;
  p.M = 36.0;
  p.D_m = 4.743e-5;
  p.eta_m = 0.93;
  p.eta_v = 0.90;
  p.beta_e = 0.737e9;
  p.V = 1.209e-3;
  p.K_q = 4.695e-3;
  p.K_s = 0.67;
  p.tau_p = 0.3;
  p.K_p = 0.7e-8;
  return p;
}

hst_parameters design_2() {
  hst_parameters p;
  p.J = 0.3298;
  p.B = 0.5656;
  p.M = 6.5;
  p.D_m = 0.3613e-5;
  p.eta_m = 0.94;
  p.eta_v = 0.92;
  p.beta_e = 0.951e9;
  p.V = 0.566e-3;
  p.K_q = 1.526e-3;
  p.K_s = 1.056;
  p.tau_p = 0.1;
  p.K_p = 0.7e-8;
  return p;
}

constexpr double T_thesis = 1e-3;  // [s], §5.2

// Design 1 without compensation, a step of U_m = 0.473 A: the pressure overshoots the 120 bar
// setting from P_0 = 80.708 bar, so the clip is exercised, not just compiled in. A fresh
// trajectory per run, as the by-value API returns it.
void BM_clipped_recurrence(benchmark::State& state) {
  const auto p = design_1();
  const auto d = discretize(uncompensated(p), T_thesis);
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  const auto steps = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    auto tr = simulate(d, 0.473, 0.0, steps, rv);
    benchmark::DoNotOptimize(tr.p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_clipped_recurrence)->Arg(3000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

// The same into one trajectory reused across iterations: the recurrence without the cost of
// allocating and first touching 24 bytes + 1 per step of fresh memory.
void BM_clipped_recurrence_reused(benchmark::State& state) {
  const auto p = design_1();
  const auto d = discretize(uncompensated(p), T_thesis);
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  const auto steps = static_cast<std::size_t>(state.range(0));
  trajectory tr;
  for (auto _ : state) {
    simulate(d, 0.473, 0.0, steps, rv, tr);
    benchmark::DoNotOptimize(tr.p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_clipped_recurrence_reused)->Arg(3000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

// 1000 values of K_p in [0, 2e-8] rad/Pa on design 2 with compensation, U_m = 0.467 A, relief
// at 270 bar from P_0 = 181.795 bar: per value build A, discretise, run 3000 steps (3 s).
void BM_kp_sweep(benchmark::State& state) {
  constexpr int n_values = 1000;
  constexpr std::size_t steps = 3000;
  auto p = design_2();
  const relief_valve rv{270e5, 181.795e5, p.D_m / p.eta_v};
  for (auto _ : state) {
    double energy = 0;
    for (int i = 0; i < n_values; ++i) {
      p.K_p = 2e-8 * i / (n_values - 1);
      const auto tr = simulate(discretize(compensated(p), T_thesis), 0.467, 0.0, steps, rv);
      energy += tr.relief_energy;
    }
    benchmark::DoNotOptimize(energy);
  }
  state.SetItemsProcessed(state.iterations() * n_values);
}
BENCHMARK(BM_kp_sweep)->Unit(benchmark::kMillisecond);

}  // namespace
