// The exploration dossier (`hstcad explore`, docs/explore.md): the task, the ranked alternatives,
// the Pareto plots and the top alternatives side by side, from an explore::exploration (the
// enumeration, the criteria and the ranking are in src/explore/).
#pragma once

#include <vector>

#include "explore/explore.hpp"
#include "report/assemble.hpp"
#include "report/template.hpp"

namespace hstcad::report {

/// The exploration dossier: the task, the ranked alternatives (infeasible ones with their reasons
/// at the end), Pareto scatter plots with the front marked and the top alternatives side by side
/// (`top`: their inputs, in ranked order, at most three).
document assemble_exploration(const explore::exploration& x, const std::vector<dossier_input>& top,
                              const dossier_template& t);

}  // namespace hstcad::report
