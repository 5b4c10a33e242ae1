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
  /// The SI value of the unit's zero: 273.15 K for an absolute temperature in °C; 0 for every
  /// other unit (a temperature difference in K or °F too) [SI].
  double offset = 0;
};

/// The number to print: an SI value in display unit `u`.
constexpr double operator/(double si, const display_unit& u) {
  return (si - u.offset) / u.scale;
}
/// The SI value of `value` given in display unit `u`.
constexpr double operator*(double value, const display_unit& u) {
  return u.offset != 0 ? value * u.scale + u.offset : value * u.scale;  // no −0 + 0 = +0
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
inline constexpr display_unit one{"", "", 1, dim::none};                                      // [-]
inline constexpr display_unit metre{"m", "m", 1, dim::length};                                // [m]
inline constexpr display_unit N_m{"N*m", "N·m", 1, dim::torque};                              // [N*m]
inline constexpr display_unit newton{"N", "N", 1, dim::force};                                // [N]
inline constexpr display_unit kg_m2{"kg*m2", "kg·m²", 1, dim::inertia};                       // [kg*m2]
inline constexpr display_unit kg_m3{"kg/m3", "kg/m³", 1, dim::density};                       // [kg/m3]
inline constexpr display_unit N_m_s_rad{"N*m*s/rad", "N·m·s/rad", 1, dim::viscous_friction};  // [N*m*s/rad]
inline constexpr display_unit litre{"L", "L", 1e-3, dim::volume};                             // [m3]
inline constexpr display_unit m_s2{"m/s2", "m/s²", 1, dimension{{1, 0, -2, 0, 0}}};           // [m/s2]
inline constexpr display_unit rad_bar{"rad/bar", "rad/bar", 1e-5, dim::angle_per_pressure};   // [rad/Pa]
// The heat balance (issue 23): an oil temperature in °C (0 °C = 273.15 K), a temperature
// difference in K, a thermal conductance (a cooler's rating) in kW/K.
inline constexpr display_unit degC{"degC", "°C", 1, dim::temperature, 273.15};      // [K]
inline constexpr display_unit kelvin{"K", "K", 1, dim::temperature};                // [K]
inline constexpr display_unit kW_K{"kW/K", "kW/K", 1e3, dim::thermal_conductance};  // [W/K]

// US customary units, for a dossier whose template chooses them ([units] system = "us"). The
// factors are exact, from the definitions that NIST SP 811 (2008), Appendix B.8, rounds to seven
// digits: the inch 0.0254 m and the foot 0.3048 m (exact), the avoirdupois pound 0.45359237 kg
// (exact), the pound-force 0.45359237 kg × 9.80665 m/s² = 4.4482216152605 N (exact), the US
// gallon 231 in³ = 3.785411784 L (exact), the mechanical horsepower 550 ft·lbf/s =
// 745.69987158227022 W (SP 811: 7.456 999 E+02 W). SP 811's rounded values are given beside each.
namespace nist {
inline constexpr double inch_m = 0.0254;                              // [m]
inline constexpr double foot_m = 0.3048;                              // [m]
inline constexpr double pound_kg = 0.45359237;                        // [kg]
inline constexpr double pound_force_N = 4.4482216152605;              // [N]
inline constexpr double gallon_m3 = 231 * inch_m * inch_m * inch_m;   // [m3] 3.785411784e-3
inline constexpr double horsepower_W = 550 * foot_m * pound_force_N;  // [W] 745.69987158227022
}  // namespace nist

/// Pound-force per square inch: 6.894 757 E+03 Pa (SP 811).
inline constexpr display_unit psi{"psi", "psi", nist::pound_force_N / (nist::inch_m * nist::inch_m),
                                  dim::pressure};  // [Pa]
/// US gallon per minute: 6.309 020 E-05 m³/s (SP 811).
inline constexpr display_unit gpm{"gpm", "gpm", nist::gallon_m3 / 60, dim::volume_flow};  // [m3/s]
/// Cubic inch per revolution: 1.638 706 E-05 m³ (SP 811) per 2π rad.
inline constexpr display_unit in3_rev{"in3/rev", "in³/rev",
                                      nist::inch_m* nist::inch_m* nist::inch_m / (2 * std::numbers::pi),
                                      dim::displacement};                         // [m3/rad]
inline constexpr display_unit inch{"in", "in", nist::inch_m, dim::length};        // [m]
inline constexpr display_unit foot{"ft", "ft", nist::foot_m, dim::length};        // [m]
inline constexpr display_unit ft_s{"ft/s", "ft/s", nist::foot_m, dim::velocity};  // [m/s]
/// Mechanical horsepower, 550 ft·lbf/s: 7.456 999 E+02 W (SP 811).
inline constexpr display_unit hp{"hp", "hp", nist::horsepower_W, dim::power};  // [W]
/// Pound-force foot: 1.355 818 E+00 N·m (SP 811).
inline constexpr display_unit lbf_ft{"lbf*ft", "lbf·ft", nist::pound_force_N* nist::foot_m,
                                     dim::torque};  // [N*m]
/// Pound-force: 4.448 222 E+00 N (SP 811).
inline constexpr display_unit lbf{"lbf", "lbf", nist::pound_force_N, dim::force};  // [N]
/// Pound foot squared: 4.214 011 E-02 kg·m² (SP 811).
inline constexpr display_unit lb_ft2{"lb*ft2", "lb·ft²", nist::pound_kg* nist::foot_m* nist::foot_m,
                                     dim::inertia};  // [kg*m2]
/// Pound per cubic foot: 1.601 846 E+01 kg/m³ (SP 811).
inline constexpr display_unit lb_ft3{"lb/ft3", "lb/ft³",
                                     nist::pound_kg / (nist::foot_m * nist::foot_m * nist::foot_m),
                                     dim::density};  // [kg/m3]
/// Pound-force foot second per radian, the viscous friction B of eq. 2.8 in US units.
inline constexpr display_unit lbf_ft_s_rad{"lbf*ft*s/rad", "lbf·ft·s/rad", nist::pound_force_N* nist::foot_m,
                                           dim::viscous_friction};  // [N*m*s/rad]
/// Cubic inch: 1.638 706 E-05 m³ (SP 811).
inline constexpr display_unit in3{"in3", "in³", nist::inch_m* nist::inch_m* nist::inch_m,
                                  dim::volume};                                                    // [m3]
inline constexpr display_unit ft_s2{"ft/s2", "ft/s²", nist::foot_m, dimension{{1, 0, -2, 0, 0}}};  // [m/s2]
inline constexpr display_unit rad_psi{"rad/psi", "rad/psi", 1 / psi.scale,
                                      dim::angle_per_pressure};  // [rad/Pa]
/// The loss coefficient K of eq. 2.26 and 3.1 in psi per gpm²: ΔP [psi] = K·Q² with Q in gpm.
inline constexpr display_unit coef_psi{"psi/gpm2", "psi/gpm²", psi.scale / (gpm.scale * gpm.scale),
                                       dim::loss_coefficient};  // [Pa*s2/m6]
/// Degree Fahrenheit, absolute: t/°F = T/K × 1.8 − 459.67 (SP 811, §B.9) [K].
inline constexpr display_unit degF{"degF", "°F", 5.0 / 9.0, dim::temperature, 459.67 * 5.0 / 9.0};  // [K]
/// A temperature difference in degrees Fahrenheit: 1 °F = 5/9 K (SP 811, §B.9) [K].
inline constexpr display_unit delta_degF{"degF", "°F", 5.0 / 9.0, dim::temperature};  // [K]
/// A thermal conductance (a cooler's rating) in horsepower per degree Fahrenheit, as US cooler
/// catalogues quote a heat rejection per °F of entering temperature difference [W/K].
inline constexpr display_unit hp_degF{"hp/degF", "hp/°F", hp.scale / (5.0 / 9.0), dim::thermal_conductance};

/// The unit systems a dossier prints in. The results files are SI in both.
enum class unit_system { si, us };

/// The display unit of each kind of quantity the dossier prints, in one unit system. Two
/// quantities of one dimension may be printed in different units: a bore in mm (in), a pipe's
/// length in m (ft).
struct unit_set {
  display_unit pressure;          // bar | psi                      [Pa]
  display_unit flow;              // L/min | gpm                    [m3/s]
  display_unit displacement;      // cm³/rev | in³/rev              [m3/rad]
  display_unit size;              // mm | in: bores, pistons, strokes [m]
  display_unit length;            // m | ft: pipe lengths, heights  [m]
  display_unit velocity;          // m/s | ft/s                     [m/s]
  display_unit power;             // kW | hp                        [W]
  display_unit torque;            // N·m | lbf·ft                   [N*m]
  display_unit force;             // N | lbf                        [N]
  display_unit inertia;           // kg·m² | lb·ft²                 [kg*m2]
  display_unit density;           // kg/m³ | lb/ft³                 [kg/m3]
  display_unit viscous_friction;  // N·m·s/rad | lbf·ft·s/rad       [N*m*s/rad]
  display_unit volume;            // L | in³                        [m3]
  display_unit loss_coefficient;  // bar/(m³/s)² | psi/gpm²         [Pa*s2/m6]
  display_unit per_pressure;      // rad/bar | rad/psi              [rad/Pa]
  display_unit acceleration;      // m/s² | ft/s²                   [m/s2]
  display_unit temperature;       // °C | °F, absolute               [K]
  display_unit temperature_step;  // K | °F, a difference            [K]
  display_unit conductance;       // kW/K | hp/°F                    [W/K]
  // The same in both systems: speeds in rpm and rad/s, viscosity in cSt (US practice; SUS is
  // not used), filtration ratings in µm (the filter makers' unit in both systems).
  display_unit speed;             // rpm                            [rad/s]
  display_unit angular_velocity;  // rad/s                          [rad/s]
  display_unit viscosity;         // cSt                            [m2/s]
  display_unit filtration;        // µm                             [m]
};

inline constexpr unit_set si_units{bar,    lpm,    cm3_rev, mm,        metre, m_s,      kW,      N_m,
                                   newton, kg_m2,  kg_m3,   N_m_s_rad, litre, coef_bar, rad_bar, m_s2,
                                   degC,   kelvin, kW_K,    rpm,       rad_s, cSt,      um};
inline constexpr unit_set us_units{psi,  gpm,        in3_rev, inch,         foot,  ft_s,     hp,      lbf_ft,
                                   lbf,  lb_ft2,     lb_ft3,  lbf_ft_s_rad, in3,   coef_psi, rad_psi, ft_s2,
                                   degF, delta_degF, hp_degF, rpm,          rad_s, cSt,      um};

constexpr const unit_set& units_of(unit_system s) {
  return s == unit_system::us ? us_units : si_units;
}

/// Whether two display units are the same unit (same dimension, size and zero).
constexpr bool same_unit(const display_unit& a, const display_unit& b) {
  return a.dims == b.dims && a.scale == b.scale && a.offset == b.offset;
}

/// Every kind of quantity of a unit_set.
inline constexpr display_unit unit_set::*const unit_slots[] = {&unit_set::pressure,
                                                               &unit_set::flow,
                                                               &unit_set::displacement,
                                                               &unit_set::size,
                                                               &unit_set::length,
                                                               &unit_set::velocity,
                                                               &unit_set::power,
                                                               &unit_set::torque,
                                                               &unit_set::force,
                                                               &unit_set::inertia,
                                                               &unit_set::density,
                                                               &unit_set::viscous_friction,
                                                               &unit_set::volume,
                                                               &unit_set::loss_coefficient,
                                                               &unit_set::per_pressure,
                                                               &unit_set::acceleration,
                                                               &unit_set::temperature,
                                                               &unit_set::temperature_step,
                                                               &unit_set::conductance,
                                                               &unit_set::speed,
                                                               &unit_set::angular_velocity,
                                                               &unit_set::viscosity,
                                                               &unit_set::filtration};

/// The unit `to` prints what SI display unit `from` prints: bar → psi for the US system, mm → in.
/// A rule check carries its SI display unit; this is what the dossier prints it in. A unit without
/// a counterpart (rpm, a pure number) is returned as it is.
constexpr display_unit counterpart(const display_unit& from, const unit_set& to) {
  for (const auto slot : unit_slots)
    if (same_unit(si_units.*slot, from)) return to.*slot;
  return from;
}

/// The SI display unit of what US unit `u` prints: psi → bar, in → mm. An SI unit is its own.
constexpr display_unit si_counterpart(const display_unit& u) {
  for (const auto slot : unit_slots)
    if (same_unit(us_units.*slot, u)) return si_units.*slot;
  return u;
}

}  // namespace hstcad::units::display
