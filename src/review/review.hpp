// The design review: the plain-sentence findings a checker looks for once the components are
// chosen and the losses are known — values near a limit, ratings the operating point exceeds,
// cavitation risk at the pump inlet, and what the thesis's static method does not cover (the
// retract stroke of a differential cylinder). The rules themselves were checked in selection;
// these are the warnings about how close the design sits to them.
#pragma once

#include <string>
#include <vector>

#include "losses/losses.hpp"
#include "units/display.hpp"

namespace hstcad::review {

/// What a quantity in a finding measures, and so the unit it is printed in: the dossier's unit
/// system for those a template chooses (pressure, flow, ...), SI with a prefix for the others.
enum class quantity_kind {
  pressure,          ///< bar | psi
  flow,              ///< L/min | gpm
  speed,             ///< rpm
  angular_velocity,  ///< rad/s
  velocity,          ///< m/s | ft/s
  power,             ///< kW | hp
  torque,            ///< N·m | lbf·ft
  energy,            ///< J, kJ, MJ, GJ
  time,              ///< s
  current,           ///< A
  length,            ///< m | ft
  size,              ///< mm | in
  filtration,        ///< µm
  plain,             ///< a pure number
  temperature,       ///< °C | °F (issue 23, the heat balance)
  temperature_step,  ///< K | °F, a difference
  conductance,       ///< kW/K | hp/°F
  viscosity,         ///< cSt
};

/// A quantity of `kind`, x in SI, as a token inside a message, printed with `digits` significant
/// digits (at least the integer part) by render(): the finding stays a sentence, and each printer
/// formats its quantities in its own units (a US dossier in psi and gpm).
std::string q(quantity_kind kind, double si, int digits = 4);

/// The message with each quantity token in the units of `U`.
std::string render(const std::string& message, const units::display::unit_set& U);

/// error: the design fails one of the verdict's criteria (a rating exceeded, the design speed out
/// of reach, the damping below its target); warning: a risk the checker should weigh (near a
/// limit, a run that does not settle); note: information (a relief valve that opened in a run, a
/// linear run beyond what the hardware does where the large-signal model stands in).
enum class severity { note, warning, error };
std::string to_string(severity s);

struct finding {
  severity level = severity::note;
  std::string code;     ///< stable identifier, e.g. "velocity-near-limit"
  std::string subject;  ///< what it is about, e.g. "delivery pipe SCH40-DN20"
  std::string message;  ///< one sentence, with the numbers as quantity tokens (q())
  /// The message with its quantities in the units of `U`.
  std::string text(const units::display::unit_set& U = units::display::si_units) const {
    return render(message, U);
  }
};

/// A short title for the kind of finding `code` names, for the grouped list of the dossier.
std::string title_of(const std::string& code);

/// Limits of the review, each a fraction of the limit it watches.
struct review_options {
  double near_limit = 0.9;     ///< a value above this share of its limit is "near" it [-]
  double p_inlet_min = 0.8e5;  ///< lowest safe absolute pressure at the pump inlet [Pa]
};

std::vector<finding> review(const case_file& c, const design::design& d, const losses::loss_table& t,
                            const review_options& o = {});

}  // namespace hstcad::review
