// Physical quantities with units, parsed once at the edge and kept in SI inside.
//
// A quantity in a case file is a string "<number> <unit>", e.g. "100 bar",
// "0.15 m/s", "1450 rpm", "40 cSt", "81.2 N*m", "22.7 cm3/rev". The unit is an
// expression of unit symbols joined by '*' (or '.') and '/', each symbol with an
// optional integer power written as a suffix ("m2", "s^-1", "in3"). Parentheses
// group a denominator: "N*m/(rad/s)". Everything after the first '/' that is not in
// parentheses divides ("kg/m/s2" = kg·m⁻¹·s⁻²).
//
// Dimensions are tracked as exponents of the SI base units m, kg, s, A plus the
// radian, which is kept as a dimension of its own so that a rotational speed
// (rad/s) is not a velocity (m/s) and a displacement per radian (m3/rad) is not a
// volume (m3). "rev" is 2π rad, "rpm" is rev/min.
//
// Temperature (issue 23, the heat balance) is a sixth base, the kelvin. "K" is absolute and a
// difference alike; "degC" (or "°C") and "degF" (or "°F") are affine when they stand alone, the
// whole unit of a quantity ("40 degC" is 313.15 K), and differences inside a compound unit
// ("W/(m2*degC)" is W/(m2*K)). A temperature below absolute zero is refused.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hstcad::units {

/// Exponents of m, kg, s, A, rad, K.
struct dimension {
  std::array<int, 6> e{};  // m, kg, s, A, rad, K
  friend bool operator==(const dimension&, const dimension&) = default;
};

/// The dimensions a field can ask for. Each has a name used in messages.
namespace dim {
inline constexpr dimension none{{0, 0, 0, 0, 0}};
inline constexpr dimension length{{1, 0, 0, 0, 0}};                // m
inline constexpr dimension area{{2, 0, 0, 0, 0}};                  // m2
inline constexpr dimension volume{{3, 0, 0, 0, 0}};                // m3
inline constexpr dimension mass{{0, 1, 0, 0, 0}};                  // kg
inline constexpr dimension time{{0, 0, 1, 0, 0}};                  // s
inline constexpr dimension current{{0, 0, 0, 1, 0}};               // A
inline constexpr dimension angle{{0, 0, 0, 0, 1}};                 // rad
inline constexpr dimension velocity{{1, 0, -1, 0, 0}};             // m/s
inline constexpr dimension rotational_speed{{0, 0, -1, 0, 1}};     // rad/s
inline constexpr dimension force{{1, 1, -2, 0, 0}};                // N
inline constexpr dimension torque{{2, 1, -2, 0, 0}};               // N*m (also J)
inline constexpr dimension energy{{2, 1, -2, 0, 0}};               // J
inline constexpr dimension power{{2, 1, -3, 0, 0}};                // W
inline constexpr dimension pressure{{-1, 1, -2, 0, 0}};            // Pa
inline constexpr dimension volume_flow{{3, 0, -1, 0, 0}};          // m3/s
inline constexpr dimension displacement{{3, 0, 0, 0, -1}};         // m3/rad
inline constexpr dimension kinematic_viscosity{{2, 0, -1, 0, 0}};  // m2/s
inline constexpr dimension density{{-3, 1, 0, 0, 0}};              // kg/m3
inline constexpr dimension inertia{{2, 1, 0, 0, 0}};               // kg*m2
inline constexpr dimension viscous_friction{{2, 1, -1, 0, -1}};    // N*m*s/rad
inline constexpr dimension flow_gain{{3, 0, -1, 0, -1}};           // m3/(rad*s)  (K_q)
inline constexpr dimension angle_per_current{{0, 0, 0, -1, 1}};    // rad/A       (K_s)
inline constexpr dimension angle_per_pressure{{1, -1, 2, 0, 1}};   // rad/Pa      (K_p)
inline constexpr dimension loss_coefficient{{-7, 1, 0, 0, 0}};     // Pa*s2/m6
// The heat balance (issue 23).
inline constexpr dimension temperature{{0, 0, 0, 0, 0, 1}};                  // K
inline constexpr dimension thermal_conductance{{2, 1, -3, 0, 0, -1}};        // W/K
inline constexpr dimension heat_transfer_coefficient{{0, 1, -3, 0, 0, -1}};  // W/(m2*K)
inline constexpr dimension specific_heat{{2, 0, -2, 0, 0, -1}};              // J/(kg*K)
}  // namespace dim

/// The SI unit of `d` as results.json writes it in a key: lower case, `_` for `/` ("rad_s", "pa",
/// "m3_s"), as in "max_pressure_pa".
std::string json_unit(const dimension& d);

/// A human name for a dimension, e.g. "pressure"; the SI unit string if it has no name.
std::string name_of(const dimension& d);

/// The SI unit of a dimension written as an expression, e.g. "Pa", "m3/s", "N*m*s/rad".
std::string si_unit_of(const dimension& d);

/// Thrown for a quantity string that cannot be read. what() is a sentence without
/// location: the caller adds file, line, column and field.
struct parse_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A parsed unit: SI value = scale * number + offset. The offset is 0 but for an absolute
/// temperature written as "degC", "°C", "degF" or "°F" alone (273.15 K, 459.67·5/9 K).
struct unit {
  double scale = 1.0;
  dimension dims{};
  double offset = 0.0;  ///< [SI]
};

/// Parses a unit expression ("bar", "L/min", "N*m*s/rad", "cm3/rev"). Throws parse_error
/// naming the unknown symbol and, where one is close, the symbol probably meant.
unit parse_unit(std::string_view text);

/// A quantity as written and in SI.
struct quantity {
  double si = 0.0;        ///< value in SI units of `dims`
  double value = 0.0;     ///< the number as written
  std::string unit_text;  ///< the unit as written, e.g. "bar"
  dimension dims{};
};

/// Parses "<number> <unit>" (the space is optional: "100bar" is accepted). Throws
/// parse_error for: no number, a non-finite number (nan, inf), no unit ("a bare number
/// needs a unit of pressure, e.g. "100 bar" (accepted: ...)"), an unknown unit, or a
/// unit whose dimension is not `expected` ("unit "N" is a force, expected a pressure
/// (accepted: bar, MPa, Pa, psi)"), or a temperature below absolute zero. A bare number is
/// accepted when `expected` is dim::none.
quantity parse_quantity(std::string_view text, const dimension& expected);

/// A few accepted units for a dimension, for messages: "bar, MPa, Pa, psi".
std::string examples_for(const dimension& d);

/// SI value of `value` given in `unit_text` (which must have dimension `expected`);
/// convenience for catalogue headers such as "cm3_rev" written as "cm3/rev".
double to_si(double value, std::string_view unit_text, const dimension& expected);

/// Value in `unit_text` of an SI value (inverse of to_si), for printing.
double from_si(double value_si, std::string_view unit_text, const dimension& expected);

}  // namespace hstcad::units
