// The cross-section of a round bore, a piston or a rod, and the mean velocity of a flow through
// a bore: the geometry every stage after the selection shares.
#pragma once

#include <numbers>

namespace hstcad::design {

/// The area π/4·d² of a circle of diameter d [m] in m²: the piston and annulus areas of
/// eq. 2.10/2.11, and the bore area A of eq. 2.23 and 2.26 (Re = 4Q/(π·d·ν) = v·d/ν).
inline double circle_area(double d) {
  return std::numbers::pi / 4 * d * d;
}

/// The mean velocity Q/A [m/s] of a flow Q [m³/s] through a bore of diameter d [m] (§2.3.4,
/// eq. 2.26).
inline double bore_velocity(double Q, double d) {
  return Q / circle_area(d);
}

}  // namespace hstcad::design
