// The display units of hstcad's outputs: the units in which the dossiers, the console, the
// messages and the rule checks print a quantity that is SI everywhere inside.
//
// Each display unit is one fact: its symbol as a case file would write it (and parse_unit reads
// it), its typographic form for the dossier, its size in SI and its dimension, from which its SI
// unit follows (si_unit_of). Dividing an SI value by a display unit gives the number to print;
// multiplying a number by one gives the SI value:
//
//     fmt::format("{:.1f} bar", p / bar);   // p [Pa]
//     const double p_max = 1000 * bar;      // [Pa]
#pragma once

#include <numbers>

#include "units/units.hpp"

namespace hstcad::units::display {

/// A unit a value is printed in.
struct display_unit {
  const char* symbol;  ///< ASCII, as parse_unit reads it and the console prints it: "cm3/rev"
  const char* print;   ///< as the dossier prints it: "cm³/rev"
  double scale;        ///< SI per display unit, e.g. 1e5 Pa per bar
  dimension dims;      ///< what it measures; its SI unit is si_unit_of(dims)
};

/// The number to print: an SI value in display unit `u`.
constexpr double operator/(double si, const display_unit& u) {
  return si / u.scale;
}
/// The SI value of `value` given in display unit `u`.
constexpr double operator*(double value, const display_unit& u) {
  return value * u.scale;
}

inline constexpr display_unit bar{"bar", "bar", 1e5, dim::pressure};                                // [Pa]
inline constexpr display_unit lpm{"L/min", "L/min", 1e-3 / 60, dim::volume_flow};                   // [m3/s]
inline constexpr display_unit rpm{"rpm", "rpm", 2 * std::numbers::pi / 60, dim::rotational_speed};  // [rad/s]
inline constexpr display_unit cm3_rev{"cm3/rev", "cm³/rev", 1e-6 / (2 * std::numbers::pi),
                                      dim::displacement};                         // [m3/rad]
inline constexpr display_unit mm{"mm", "mm", 1e-3, dim::length};                  // [m]
inline constexpr display_unit um{"um", "µm", 1e-6, dim::length};                  // [m]
inline constexpr display_unit rad_s{"rad/s", "rad/s", 1, dim::rotational_speed};  // [rad/s]
inline constexpr display_unit m_s{"m/s", "m/s", 1, dim::velocity};                // [m/s]
inline constexpr display_unit cSt{"cSt", "cSt", 1e-6, dim::kinematic_viscosity};  // [m2/s]
inline constexpr display_unit kW{"kW", "kW", 1e3, dim::power};                    // [W]
/// The loss coefficient K of eq. 2.26 and 3.1 in bar per (m³/s)².
inline constexpr display_unit coef_bar{"bar/(m3/s)2", "bar/(m³/s)²", 1e5,
                                       dim::loss_coefficient};  // [Pa*s2/m6]
/// A pure number (a nominal size NG, a ratio).
inline constexpr display_unit one{"", "", 1, dim::none};  // [-]

}  // namespace hstcad::units::display
