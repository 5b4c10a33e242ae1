// `hstcad explore CASE`: every combination of the case's [explore] lists designed with the
// normal selection rules, each feasible one simulated on the linear models, the criteria of each,
// the ranking (report/explore.hpp), and the outputs in OUT/<case>-explore/: alternatives.csv,
// explore.json, the exploration dossier and, with --dossiers N, the dossiers of the top N
// (docs/explore.md).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "report/explore.hpp"

namespace hstcad::app {

struct explore_options {
  dossier_options dossier;  ///< case path, catalogues, --out, template, PNG resolution, date
  unsigned jobs = 0;        ///< alternatives designed in parallel; 0: every core
  unsigned dossiers = 0;    ///< full dossiers of the top N
};

/// The most --dossiers: 20. Each is a dossier of 10–20 pages rendered in memory before the write.
inline constexpr unsigned max_explore_dossiers = 20;

/// The cases of the alternatives, in enumeration order: motor types outermost, then drives, pumps
/// and system pressures, each in the order of its [explore] list (a list not given: the case's
/// own choice). Each is the case with those four replaced, its `given` values updated.
std::vector<case_file> alternative_cases(const case_file& c);

/// Designs one alternative (§3.2) and, for an HST with [dynamics], runs its dynamic model; an
/// infeasible design (or a dynamic model the case's settings refuse) is kept with the reason.
report::alternative evaluate(const case_file& alt, const catalogue::library& lib, std::size_t index,
                             std::size_t count);

/// The exploration, ranked, and every output file (name under OUT/<case>-explore/, bytes).
struct explore_files {
  std::string folder;  ///< "<case>-explore"
  report::exploration x;
  std::vector<std::pair<std::string, std::string>> files;
  std::size_t pages = 0;
};

/// Everything `hstcad explore` computes; nothing written. The bytes do not depend on `jobs`.
explore_files compute_exploration(const explore_options& o);

/// alternatives.csv: one row per alternative, in ranked order (docs/results.md).
std::string alternatives_csv(const report::exploration& x);

/// `hstcad explore`: computes, then replaces OUT/<case>-explore/ as a whole.
void run_explore(const explore_options& o, std::ostream& out);

}  // namespace hstcad::app
