// The readable summary `hstcad design` prints: the selected components, the updated speeds and
// flows, the loss table, the pump pressure, the relief setting and the power, in engineering
// units (bar, L/min, rpm, kW) as a design engineer reads them.
#pragma once

#include <string>

#include "app/commands.hpp"

namespace hstcad::app {

std::string design_summary(const design_run& r);

}  // namespace hstcad::app
