// The commands of the hstcad executable as functions: read the inputs at the edge, run the
// stages, write the outputs. main.cpp only parses the command line and maps errors to exit codes.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "review/review.hpp"

namespace hstcad::app {

/// Everything `hstcad design` computes for one case.
struct design_run {
  case_file input;
  catalogue::library lib;
  design::design d;
  losses::loss_table losses;
  std::vector<losses::loss_table> sweep;  ///< empty unless a viscosity sweep was asked for
  std::vector<review::finding> findings;
};

struct design_options {
  std::string case_path;
  std::string catalogues;               ///< catalogue directory
  std::string out = "out";              ///< output root; results go to <out>/<case>/
  std::optional<std::string> sweep;     ///< --viscosity-sweep "FROM:TO:N", overrides the case's
};

/// Everything `hstcad simulate` computes: the design and the dynamics of its HST.
struct simulate_run {
  design_run design;
  dynamics::dynamics_result dyn;
};

struct simulate_options : design_options {
  std::optional<std::string> step;  ///< --step, e.g. "1ms"; overrides the case's
};

struct dossier_options : design_options {
  std::string template_path;            ///< --template FILE; empty: the default template only
  std::optional<double> png_dpi;        ///< --png-dpi, overrides the template's
  std::string templates_dir;            ///< where templates/default.toml is
  bool date_today = false;              ///< --date-today: date the dossier by the clock
  unsigned render_threads = 0;          ///< threads rendering one dossier; 0: every core
};

/// Everything a dossier holds, rendered, ready to be written.
struct dossier_files {
  std::string case_name;
  std::vector<std::pair<std::string, std::string>> files;  ///< (name in the case folder, bytes)
  std::size_t pages = 0;
};

/// Design, dynamics (when the case has them), assembly, layout and rendering; nothing written.
dossier_files compute_dossier(const dossier_options& o);

/// `hstcad dossier`: computes and replaces out/<case>/ as a whole.
void run_dossier(const dossier_options& o, std::ostream& out);

/// The default template directory: $HSTCAD_TEMPLATES, else the source tree's templates/.
std::string default_templates();

/// The default catalogue directory: $HSTCAD_CATALOGUES, else the source tree's catalogues/.
std::string default_catalogues();

/// Reads, selects and tabulates; no output is written.
design_run compute_design(const design_options& o);

/// `hstcad design`: compute, print the summary to `out`, write results.json and losses.csv.
void run_design(const design_options& o, std::ostream& out);

/// Design, then the dynamic model and its step runs; no output is written.
simulate_run compute_simulation(const simulate_options& o);

/// `hstcad simulate`: compute, print the parameter table, poles and metrics, and write
/// results.json (with /dynamics), losses.csv and transients.csv.
void run_simulate(const simulate_options& o, std::ostream& out);

}  // namespace hstcad::app
