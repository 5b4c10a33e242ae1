// The whole dossier of examples/hst-design2.toml: design, dynamics, assembly, layout and the
// rendering of every page (PDF, PNG at 150 dpi, SVG), in memory — what `hstcad dossier` does
// before it writes. Wall time (UseRealTime): the rendering runs on all cores.
// The end-to-end command, writes included, is timed with hyperfine (docs/performance.md).
//
// And transients.csv of a long case (design 1, two current steps of 100 s at 1 ms, 4·10⁵ rows):
// formatted in memory, as a dossier below 64 MiB of it does, against streamed in 1 MiB chunks to
// /dev/null, as a longer case's file is written (issue 25).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "app/commands.hpp"
#include "app/results.hpp"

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
    for (const auto& f : d.files) bytes += hstcad::app::bytes_of(f).size();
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

/// The long case computed once: design 1 with two 100 s current steps, written to a temp file.
const hstcad::app::dossier_case& long_case() {
  static const auto k = [] {
    namespace fs = std::filesystem;
    std::ifstream in(std::string(HSTCAD_EXAMPLES) + "/hst-design1.toml");
    std::stringstream text;
    text << in.rdbuf();
    for (const char* name : {"long a", "long b"})
      text << "\n[[dynamics.scenario]]\nname = \"" << name
           << "\"\ncurrent = \"10 %\"\nduration = \"100 s\"\n";
    const fs::path dir = fs::temp_directory_path() / ("hstcad-bench-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "long.toml") << text.str();
    auto o = options(30);
    o.case_path = (dir / "long.toml").string();
    auto c = std::make_unique<hstcad::app::dossier_case>(hstcad::app::compute_case(o));
    fs::remove_all(dir);
    return c;
  }();
  return *k;
}

void BM_transients_in_memory(benchmark::State& state) {
  const auto& k = long_case();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string csv = hstcad::app::transients_csv(*k.dyn);
    bytes += csv.size();
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_transients_in_memory)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_transients_streamed(benchmark::State& state) {
  const auto& k = long_case();
  const int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  std::size_t bytes = 0;
  for (auto _ : state)
    hstcad::app::transients_csv(*k.dyn, [&](std::string_view chunk) {
      bytes += chunk.size();
      benchmark::DoNotOptimize(::write(fd, chunk.data(), chunk.size()));
    });
  ::close(fd);
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_transients_streamed)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace
