// The dossier's sections that live in files of their own beside assemble.cpp, and the helper
// each section opens with. Private to report/.
#pragma once

#include <string>
#include <vector>

#include "report/assemble.hpp"

namespace hstcad::report {

/// The phase of G along a grid in degrees, continued from its first point (no jump of 360°).
std::vector<double> continued_phase_deg(const std::vector<dynamics::cplx>& G);

/// A series of samples y_k at t_k = k·T, shown as (offset + y)/scale, decimated for the page
/// (its min/max envelope over 2000 buckets).
series sampled(std::string label, const std::vector<double>& y, double T, double offset, double scale,
               int colour, line_style style);

/// A section of the dossier's table (dossier_sections() in assemble.cpp), opened with its heading.
section dossier_section(const std::string& id);

/// "Speed control" (report/speed_control.cpp): the PI speed loops of [dynamics.speed_control] (issue 23).
section speed_control_section(const dossier_input& in, const dossier_template& t);

/// "Duty cycles" (report/cycles.cpp): every [[dynamics.cycle]] of the case (issue 23).
section cycles_section(const dossier_input& in, const dossier_template& t);

/// "Prime mover" (report/prime_mover.cpp): the [prime_mover] that drives the pump (issue 23).
section prime_mover_section(const dossier_input& in, const dossier_template& t);
/// "Heat balance" (report/thermal.cpp): the heat balance and the cooler of [thermal] (issue 23).
section thermal_section(const dossier_input& in, const dossier_template& t);

}  // namespace hstcad::report
