// The heat balance (issue 23, item 4) on one core: the balance alone over the winch example's
// completed duty cycle runs (the lumped model, the feedback T → ν → loss table → P̄ and the
// cooler), and the whole heat_balance of examples/hst-design2.toml with ISO VG 46's viscosity
// points, a 40 L reservoir and no cycles (its two 1 s steady runs on the large-signal model, the
// feedback iterated to 0.01 K).
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "dynamics/thermal.hpp"
#include "losses/losses.hpp"

using namespace hstcad;

namespace {

const char* const thermal = R"(
[thermal]
ambient_temperature = "40 degC"
max_oil_temperature = "60 degC"
reservoir_volume = "40 L"
reservoir_surface = "0.9 m2"
)";

/// Design 2 with ISO VG 46's points in [oil] and `extra` appended.
case_file design2_case(const std::string& extra) {
  const std::string path = std::string(HSTCAD_EXAMPLES) + "/hst-design2.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string at = "density = \"858.2 kg/m3\"\n";
  s.insert(s.find(at) + at.size(),
           "viscosity_points = [{ temperature = \"40 degC\", viscosity = \"46 cSt\" }, "
           "{ temperature = \"100 degC\", viscosity = \"6.8 cSt\" }]\n");
  return parse_case(s + extra, path);
}

/// The winch example (examples/winch-cycle.toml): its two 22 s cycles on both models, a cooler.
void BM_heat_balance_winch_cycles(benchmark::State& state) {
  const std::string path = std::string(HSTCAD_EXAMPLES) + "/winch-cycle.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const case_file c = parse_case(text.str(), path);
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto t = losses::tabulate(c, d, c.oil.nu);
  const auto r = dynamics::run_dynamics(c, d, t);  // the cycles' runs; their balance is made again below
  for (auto _ : state) {
    const auto h = dynamics::balance_of(c, d, r.cycles, false);
    if (!h.made() || !h.cooler_needed) state.SkipWithError("the heat balance was not made");
    benchmark::DoNotOptimize(h.curve.T.data());
  }
  state.counters["runs"] = static_cast<double>(r.cycles.size());
}
BENCHMARK(BM_heat_balance_winch_cycles)->Unit(benchmark::kMicrosecond);

void BM_heat_balance_steady_design2(benchmark::State& state) {
  const case_file c = design2_case(thermal);
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto t = losses::tabulate(c, d, c.oil.nu);
  const auto r = dynamics::run_dynamics(c, d, t);
  for (auto _ : state) {
    const auto h = dynamics::heat_balance(c, d, r, 1);
    if (!h.made() || h.sources.size() != 2) state.SkipWithError("the steady heat balance was not made");
    benchmark::DoNotOptimize(h.curve.T.data());
  }
}
BENCHMARK(BM_heat_balance_steady_design2)->Unit(benchmark::kMillisecond);

}  // namespace
