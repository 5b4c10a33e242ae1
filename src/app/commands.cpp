#include "app/commands.hpp"

#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "app/output.hpp"
#include "app/results.hpp"
#include "app/summary.hpp"
#include "units/units.hpp"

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

simulate_run compute_simulation(const simulate_options& o) {
  simulate_run r;
  r.design = compute_design(o);
  std::optional<double> step;
  if (o.step) {
    try {
      step = units::parse_quantity(*o.step, units::dim::time).si;
    } catch (const units::parse_error& e) {
      throw_input({"command line", 0, 0}, "--step", "\"" + *o.step + "\"", e.what());
    }
    if (!(*step > 0) || *step > 1)
      throw_input({"command line", 0, 0}, "--step", "\"" + *o.step + "\"", "must lie in (0 s, 1 s]");
  }
  const auto& d = r.design;
  if (d.input.actuator != actuator_kind::motor || d.input.circuit != circuit_kind::closed)
    throw_input({d.input.path, 0, 0}, "case.circuit", "",
                "the dynamic model (ch. IV) is of a closed-circuit HST with a motor; this case has none");
  r.dyn = dynamics::run_dynamics(d.input, d.d, d.losses, step);
  return r;
}

void run_simulate(const simulate_options& o, std::ostream& out) {
  const simulate_run r = compute_simulation(o);
  const std::string dir = (std::filesystem::path(o.out) / r.design.input.name).string();
  json j = results_json(r.design);
  j["dynamics"] = dynamics_json(r.dyn);
  write_atomically(dir, {{"results.json", j.dump(2) + "\n"},
                         {"losses.csv", losses_csv(r.design)},
                         {"transients.csv", transients_csv(r.dyn)}});
  out << dynamics_summary(r.dyn);
  out << "\nwrote " << dir << "/results.json, losses.csv and transients.csv\n";
}

void run_design(const design_options& o, std::ostream& out) {
  const design_run r = compute_design(o);
  const std::string dir = (std::filesystem::path(o.out) / r.input.name).string();
  write_atomically(dir, {{"results.json", results_json(r).dump(2) + "\n"}, {"losses.csv", losses_csv(r)}});
  out << design_summary(r);
  out << "\nwrote " << dir << "/results.json and " << dir << "/losses.csv\n";
}

}  // namespace hstcad::app
