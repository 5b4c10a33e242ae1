// The readable summary `hstcad design` prints: the selected components, the updated speeds and
// flows, the loss table, the pump pressure, the relief setting and the power, in engineering
// units (bar, L/min, rpm, kW) as a design engineer reads them.
#pragma once

#include <string>

#include "app/commands.hpp"

namespace hstcad::app {

std::string design_summary(const design_run& r);

/// The parameter table, the poles and damping of both models and a metrics table per run.
std::string dynamics_summary(const dynamics::dynamics_result& r);

}  // namespace hstcad::app
