#include "app/commands.hpp"

#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "app/output.hpp"
#include "app/results.hpp"
#include "app/summary.hpp"

namespace hstcad::app {

std::string default_catalogues() {
  if (const char* env = std::getenv("HSTCAD_CATALOGUES"); env && *env) return env;
  return HSTCAD_SOURCE_CATALOGUES;
}

design_run compute_design(const design_options& o) {
  design_run r;
  r.input = read_case(o.case_path);
  if (o.sweep) r.input.sweep = parse_viscosity_sweep(*o.sweep, {"command line", 0, 0}, "--viscosity-sweep");
  r.lib = catalogue::load_library(o.catalogues);
  r.d = design::select(r.input, r.lib);
  r.losses = losses::tabulate(r.input, r.d, r.input.oil.nu);
  if (r.input.sweep) r.sweep = losses::sweep(r.input, r.d, *r.input.sweep);
  r.findings = review::review(r.input, r.d, r.losses);
  return r;
}

void run_design(const design_options& o, std::ostream& out) {
  const design_run r = compute_design(o);
  const std::string dir = (std::filesystem::path(o.out) / r.input.name).string();
  write_atomically(dir, {{"results.json", results_json(r).dump(2) + "\n"}, {"losses.csv", losses_csv(r)}});
  out << design_summary(r);
  out << "\nwrote " << dir << "/results.json and " << dir << "/losses.csv\n";
}

}  // namespace hstcad::app
