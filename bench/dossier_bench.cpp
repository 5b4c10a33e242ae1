// The whole dossier of examples/hst-design2.toml: design, dynamics, assembly, layout and the
// rendering of every page (PDF, PNG at 150 dpi, SVG), in memory — what `hstcad dossier` does
// before it writes. Wall time (UseRealTime): the rendering runs on all cores.
// The end-to-end command, writes included, is timed with hyperfine (docs/performance.md).
#include <benchmark/benchmark.h>

#include <string>

#include "app/commands.hpp"

namespace {

hstcad::app::dossier_options options(double dpi) {
  hstcad::app::dossier_options o;
  o.case_path = std::string(HSTCAD_EXAMPLES) + "/hst-design2.toml";
  o.catalogues = HSTCAD_CATALOGUES;
  o.templates_dir = HSTCAD_TEMPLATES;
  o.png_dpi = dpi;
  return o;
}

void BM_dossier_design2(benchmark::State& state) {
  const auto o = options(150);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto d = hstcad::app::compute_dossier(o);
    for (const auto& f : d.files) bytes += f.second.size();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_dossier_design2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_dossier_design2_no_png(benchmark::State& state) {
  const auto o = options(30);  // the PNG pages at 30 dpi: what the rest of the pipeline costs
  for (auto _ : state) benchmark::DoNotOptimize(hstcad::app::compute_dossier(o));
}
BENCHMARK(BM_dossier_design2_no_png)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace
