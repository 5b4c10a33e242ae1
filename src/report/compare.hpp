// The comparison dossier: two designs of the same task side by side, as the thesis sets design 1
// (straight drive) beside design 2 (with a reductor) in Table 5.1 and Fig. 5.2–5.18. Task and
// requirements, components, key figures, pressure losses line by line, the dynamic parameters
// and poles, and the step responses of both designs overlaid in the same axes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "report/assemble.hpp"

namespace hstcad::report {

/// One figure of both designs, in display units, for the comparison table and comparison.json.
struct key_figure {
  std::string key;             ///< e.g. "pump_pressure"
  std::string label;           ///< e.g. "pump pressure (eq. 2.28)"
  std::string unit;            ///< display unit, e.g. "bar"
  std::optional<double> a, b;  ///< absent where a design has no such quantity (a cylinder's motor speed)
  int decimals = 3;
};

/// The key figures of two designs: actuator, pump, flows, pressures, losses, powers, and, where
/// both cases have a dynamic model, damping, natural frequencies, worst overshoot and relief energy.
std::vector<key_figure> key_figures(const dossier_input& a, const dossier_input& b,
                                    const units::display::unit_set& U = units::display::si_units);

/// The task of a case is its circuit, its actuator kind, every value of [load] and the operating
/// speed of [dynamics]. Lists each that differs between the two cases ("load.torque: 36 N*m vs
/// 40 N*m"); empty when they describe the same task.
std::vector<std::string> task_differences(const case_file& a, const case_file& b);

/// The step response of one state in one scenario of one design, measured.
struct compared_metric {
  std::string scenario, model, state, unit;  ///< state: "load speed", "pressure", "flow"
  std::optional<double> peak_a, peak_b, overshoot_a, overshoot_b, settling_a, settling_b;
  bool in_a = false, in_b = false;
};

/// Every (scenario, model, state) of either design, matched by scenario name and model.
std::vector<compared_metric> compared_metrics(const dossier_input& a, const dossier_input& b,
                                              const units::display::unit_set& U = units::display::si_units);

/// The comparison document. `a` and `b` are each complete as for `assemble`; the template's
/// section order applies, and the appendix holds both case files.
document assemble_comparison(const dossier_input& a, const dossier_input& b, const dossier_template& t);

}  // namespace hstcad::report
