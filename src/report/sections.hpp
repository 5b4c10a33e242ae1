// The dossier's sections that live in files of their own beside assemble.cpp, and the helper
// each section opens with. Private to report/.
#pragma once

#include <string>

#include "report/assemble.hpp"

namespace hstcad::report {

/// A section of the dossier's table (dossier_sections() in assemble.cpp), opened with its heading.
section dossier_section(const std::string& id);

/// "Speed control" (report/speed_control.cpp): the PI speed loops of [dynamics.speed_control] (issue 23).
section speed_control_section(const dossier_input& in, const dossier_template& t);

/// "Duty cycles" (report/cycles.cpp): every [[dynamics.cycle]] of the case (issue 23).
section cycles_section(const dossier_input& in, const dossier_template& t);

}  // namespace hstcad::report
