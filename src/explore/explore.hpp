// The exploration of a task (`hstcad explore`, docs/explore.md): its alternatives enumerated from
// the case's [explore] lists, each designed (§3.2) and simulated as any case is, judged by the
// criteria, and ranked (the Pareto front over the criteria the case selects, then a documented
// order). Plain values in and out; report/explore.hpp assembles the exploration dossier from them
// and app/explore.cpp writes the files.
//
// Ranking, with no weights: an alternative dominates another when it is no worse in every
// selected criterion and better in at least one. The front is the set of feasible alternatives
// no other feasible one dominates. The order: by the number of feasible alternatives that
// dominate it (0 on the front), then by the first selected criterion (better first), then by
// alternative index.
// A criterion an alternative has no value for (no settled current step, no dynamic model) counts
// as the worst value. Infeasible alternatives have no rank and follow, by index.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"

namespace hstcad::explore {

enum class better { smaller, larger };

/// One criterion: its key in [explore] criteria, its CSV column (SI, unit in the name), what it
/// is, and how the dossier prints it.
struct criterion_def {
  explore_criterion id = explore_criterion::shaft_power;
  std::string key;     ///< explore_criterion_key(id), e.g. "shaft_power"
  std::string column;  ///< alternatives.csv column, e.g. "shaft_power_w"
  std::string label;   ///< e.g. "shaft power (eq. 2.17, 2.18)"
  std::string si_unit;
  better sense = better::smaller;
  std::string unit;  ///< display unit, e.g. "kW"
  double scale = 1;  ///< SI per display unit
  int decimals = 2;
  std::string short_name;  ///< the dossier's column header, e.g. "ζ unc."
};

/// Every criterion, one row an explore_criterion in its order: row k is criterion k.
const std::vector<criterion_def>& explore_criteria();

/// The row of `c` in explore_criteria() and in an alternative's values.
inline std::size_t criterion_index(explore_criterion c) {
  return static_cast<std::size_t>(c);
}

/// The criterion of `key`; an internal error for an unknown key (the case reader checked it).
std::size_t criterion_index(const std::string& key);

/// One alternative of an exploration: what was chosen, feasible or why not, its criteria.
struct alternative {
  std::size_t index = 0;                                 ///< in enumeration order, from 0
  std::string id;                                        ///< "a01", …: its folder name for --dossiers
  std::string motor_type, pump_type, pump_construction;  ///< words of the case file; "" for none
  double N = 1;                                          ///< gear ratio, 1 for a straight drive [-]
  bool direct = true;                                    ///< no reductor
  double p_s = 0;                                        ///< rated system pressure [Pa]
  bool feasible = false;
  std::string reason;  ///< why not, as `hstcad design` says it
  std::string motor_id, pump_id;
  double D_p = 0, D_m = 0;    ///< pump and motor displacement [m3/rad]
  std::string tightest_rule;  ///< the rule with the smallest margin
  /// The current steps the linear relief energies leave out, beyond the linear model's limits:
  /// "scenario (model)", separated by "; " (issue 22: headline numbers from physical runs only).
  std::string relief_energy_excluded_runs;
  std::optional<double> K_p;                  ///< the compensated model's K_p [rad/Pa]
  std::vector<std::optional<double>> values;  ///< SI, one per explore_criteria()
  std::optional<std::size_t> dominated_by;    ///< feasible alternatives dominating it; none when infeasible
  bool on_front() const { return dominated_by && *dominated_by == 0; }
  std::string description()
      const;  ///< e.g. "radial_piston motor, direct, axial_piston (swash_plate) pump, 120 bar"
};

/// For each point `v[i]`, how many other points dominate it (0: on the Pareto front), criterion k
/// better as `sense[k]`. NaN is not allowed; give a missing value as the worst, ±infinity.
std::vector<std::size_t> dominated_by(const std::vector<std::vector<double>>& v,
                                      const std::vector<better>& sense);

/// Ranks the feasible alternatives over `criteria` (keys) and returns the indices into `alts`
/// in the documented order, the infeasible ones last; sets each feasible one's dominated_by.
std::vector<std::size_t> rank_alternatives(std::vector<alternative>& alts,
                                           const std::vector<std::string>& criteria);

/// An exploration, ranked.
struct exploration {
  const case_file* input = nullptr;
  std::vector<alternative> alts;      ///< enumeration order
  std::vector<std::size_t> order;     ///< ranked order (feasible), then the infeasible by index
  std::vector<std::string> criteria;  ///< the keys ranked over
  std::string date, tool_version, case_sha256;
};

/// The cases of the alternatives, in enumeration order: motor types outermost, then drives, pumps
/// and system pressures, each in the order of its [explore] list (a list not given: the case's
/// own choice). Each is the case with those four replaced, its `given` values updated.
std::vector<case_file> alternative_cases(const case_file& c);

/// Designs one alternative (§3.2) and, for an HST with [dynamics], runs its dynamic model; an
/// infeasible design (or a dynamic model the case's settings refuse) is kept with the reason.
alternative evaluate(const case_file& alt, const catalogue::library& lib, std::size_t index,
                     std::size_t count);

}  // namespace hstcad::explore
