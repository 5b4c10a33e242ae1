// The commands of the hstcad executable as functions: read the inputs at the edge, run the
// stages, write the outputs. main.cpp only parses the command line and maps errors to exit codes.
#pragma once

#include <algorithm>
#include <iosfwd>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/output.hpp"
#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "report/assemble.hpp"
#include "report/template.hpp"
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
  std::string catalogues;            ///< catalogue directory
  std::string out = "out";           ///< output root; results go to <out>/<case>/
  std::optional<std::string> sweep;  ///< --viscosity-sweep "FROM:TO:N", overrides the case's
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
  std::string template_path;      ///< --template FILE; empty: the default template only
  std::optional<double> png_dpi;  ///< --png-dpi, overrides the template's
  std::string templates_dir;      ///< where templates/default.toml is
  bool date_today = false;        ///< --date-today: date the dossier by the clock
  unsigned case_threads =
      0;  ///< threads one case uses: its large-signal runs, then its rendering; 0: every core
  std::optional<double> default_duration;  ///< length of runs whose scenario gives none [s]; compare sets it
};

/// Everything a dossier holds, rendered, ready to be written.
struct dossier_files {
  std::string case_name;
  std::vector<output_file> files;  ///< by their names in the case folder; transients.csv may be streamed
  std::size_t pages = 0;
};

/// One case computed for a dossier: design, dynamics (a closed-circuit motor case with
/// [dynamics]), the template, the date and the input fingerprints. Nothing written.
struct dossier_case {
  design_run r;
  std::optional<dynamics::dynamics_result> dyn;
  report::dossier_template tpl;
  std::string date;
  std::string case_sha256;
  std::vector<std::pair<std::string, std::string>> catalogue_sha256;  ///< (file, hash)
  std::string template_sha256;
};

dossier_case compute_case(const dossier_options& o);

/// The rest of compute_case for a case already designed (an exploration's alternative): its
/// dynamics, the template of `o`, the date and the fingerprints.
dossier_case complete_case(design_run r, const dossier_options& o);

/// The assembly's view of a computed case; points into `k`, which must outlive it.
report::dossier_input input_of(const dossier_case& k);

/// The most pages a dossier may have: 500. The examples have 9 to 16; the limit bounds the PNG
/// pages rendered (and held in memory) for a case or catalogue no real drive has.
inline constexpr std::size_t max_dossier_pages = 500;

/// The threads a document is rendered on: `threads`, or for 0 every core, at most 8.
inline unsigned render_threads(unsigned threads) {
  return threads > 0 ? threads : std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
}

/// Lays out and renders a document: dossier.pdf, page-NN.png and figures/*.svg appended to
/// `files` in a fixed order, on `threads` threads (0: every core). Returns the page count.
std::size_t render_document(const report::document& doc, const report::dossier_template& tpl,
                            unsigned threads, std::vector<output_file>& files);

/// Design, dynamics (when the case has them), assembly, layout and rendering; nothing written.
dossier_files compute_dossier(const dossier_options& o);

/// Assembly and rendering of a computed case (on `case_threads`, 0: every core). A
/// transients.csv of more than streamed_transients_bytes is not formatted here: its file streams
/// it from `k`'s runs as it is written, and shares `k` until then.
dossier_files dossier_of(std::shared_ptr<const dossier_case> k, unsigned case_threads);

/// The size (transients_bytes_estimate) above which a dossier's transients.csv is streamed to
/// its file instead of formatted in memory beside the rendering: 64 MiB, a few runs of 10⁵
/// samples. Below it the formatting overlaps the layout on a thread of its own; above it
/// the file would cost more memory than everything else of the dossier (issue 25).
inline constexpr std::size_t streamed_transients_bytes = std::size_t{64} << 20;

/// Replaces OUT/<d.case_name>/ by the files of `d` as a whole and says so on `out`.
void write_dossier(const std::string& out_root, const dossier_files& d, std::ostream& out);

/// `hstcad dossier`: computes and replaces out/<case>/ as a whole.
void run_dossier(const dossier_options& o, std::ostream& out);

/// The dossier's date, reproducibly: the case's, the template's, SOURCE_DATE_EPOCH, the clock only
/// when `today`, else "undated".
std::string dossier_date(const case_file& c, const report::dossier_template& t, bool today);

/// The template of `o` (--template over the default, --png-dpi) with the case's title block.
report::dossier_template template_for(const case_file& c, const dossier_options& o);

/// The default template directory: $HSTCAD_TEMPLATES, else the bundled templates/ (share/hstcad
/// beside the executable in a build tree, ../share/hstcad once installed).
std::string default_templates();

/// The default catalogue directory: $HSTCAD_CATALOGUES, else the bundled catalogues/, found as
/// default_templates() finds the templates.
std::string default_catalogues();

/// Refuses (input_error at the file) a case whose name, its file name without .toml, is not a
/// plain folder name (why_not_plain_name): "...toml" would write into the parent of --out.
void check_case_name(const std::string& case_path);

/// Refuses (input_error at `option` on the command line) a path that is not valid UTF-8.
void check_utf8_path(const std::string& option, const std::string& path);

/// Refuses an empty --out (input_error at the command line): it would write into the working folder.
void check_out_root(const std::string& out);

/// `j` as written to results.json: indented, a byte that is not UTF-8 replaced by U+FFFD.
std::string json_text(const nlohmann::ordered_json& j);

/// Reads, selects and tabulates; no output is written.
design_run compute_design(const design_options& o);

/// Selects, tabulates (and sweeps, when the case asks) and reviews a case already read.
design_run design_case(case_file c, catalogue::library lib);

/// `hstcad design`: compute, print the summary to `out`, write results.json and losses.csv.
void run_design(const design_options& o, std::ostream& out);

/// Design, then the dynamic model and its step runs; no output is written.
simulate_run compute_simulation(const simulate_options& o);

/// `hstcad simulate`: compute, print the parameter table, poles and metrics, and write
/// results.json (with /dynamics), losses.csv and transients.csv.
void run_simulate(const simulate_options& o, std::ostream& out);

}  // namespace hstcad::app
