// Archiving many cases: `hstcad batch` writes the dossier of every case into out/<case>/, in
// parallel, skips cases whose inputs did not change since the last run (a SHA-256 over the case,
// the catalogues, the template and the tool version, kept in out/<case>/inputs.sha256), and
// writes an archive index, out/index.csv and out/index.pdf, one row per case. A failing case is
// reported and does not stop the others.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace hstcad::app {

struct batch_options {
  std::vector<std::string> inputs;  ///< case files and directories (their *.toml, sorted)
  dossier_options dossier;          ///< catalogues, template, out, png dpi
  unsigned jobs = 0;                ///< cases in parallel; 0: every core
  bool force = false;               ///< re-render unchanged cases too
};

/// One case's outcome.
struct batch_entry {
  std::string case_path;
  std::string name;
  std::string status;   ///< "written", "unchanged", or "failed"
  std::string message;  ///< the error for a failed case; for a written one, a warning or
  int code = 0;         ///< its exit code
};

/// The case files named by `inputs`: files as given, directories' *.toml in name order. Throws
/// input_error for a path that does not exist, a directory without cases, or a name twice.
std::vector<std::string> collect_cases(const std::vector<std::string>& inputs);

/// The hash of everything a case's dossier depends on.
std::string inputs_hash(const std::string& case_path, const dossier_options& o);

/// Runs the batch; progress goes to `progress` (a bar on a terminal, plain lines otherwise).
/// Returns every case's outcome in input order, after writing out/index.csv and out/index.pdf.
std::vector<batch_entry> run_batch(const batch_options& o, std::ostream& progress, bool terminal);

}  // namespace hstcad::app
