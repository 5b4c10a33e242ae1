// An allowed interval of SI values and the words that name it when a value falls outside: what
// the strict reader (toml/reader.hpp) checks every number against, and what the case file's
// parameter tables (casefile/parameters.hpp) declare for each key. No TOML here.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <utility>

#include "core/strings.hpp"

namespace hstcad::toml_reading {

/// An allowed interval of SI values, with the words used when a value falls outside it.
struct range {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
  std::string unit;   ///< unit in which the bounds are printed ("" for SI)
  double scale = 1;   ///< SI per printed unit
  double offset = 0;  ///< SI value of the printed unit's zero: 273.15 for a temperature in degC [SI]
};

inline range positive_up_to(double hi, std::string unit = "", double scale = 1) {
  return {0, hi, true, false, std::move(unit), scale};
}
inline range closed(double lo, double hi, std::string unit = "", double scale = 1) {
  return {lo, hi, false, false, std::move(unit), scale};
}

/// The smallest value a range open at zero accepts, as a share of its upper bound: 1e-12. No drive
/// has a pressure, a length or a volume a million-millionth of the largest one hstcad accepts, and
/// values so small (denormals such as 1e-320) make the design or the model divide to infinity.
inline constexpr double smallest_share = 1e-12;

inline double smallest(const range& r) {
  return r.lo_open && r.lo == 0 && std::isfinite(r.hi) ? r.hi * smallest_share : r.lo;
}

/// The rule `x` broke. A positive value below smallest() is named as such.
inline std::string describe(const range& r, double x = NAN) {
  const auto b = [&](double v) {
    return short_number((v - r.offset) / r.scale) + (r.unit.empty() ? "" : " " + r.unit);
  };
  if (x > 0 && x < smallest(r) && x > r.lo)
    return fmt::format("must lie in {}{}, {}{} and be at least {} (a smaller value is not physical)",
                       r.lo_open ? "(" : "[", b(r.lo), b(r.hi), r.hi_open ? ")" : "]", b(smallest(r)));
  if (std::isinf(r.hi)) return fmt::format("must be {} {}", r.lo_open ? "greater than" : "at least", b(r.lo));
  return fmt::format("must lie in {}{}, {}{}", r.lo_open ? "(" : "[", b(r.lo), b(r.hi),
                     r.hi_open ? ")" : "]");
}

inline bool inside(const range& r, double x) {
  if (r.lo_open ? !(x > r.lo) : !(x >= r.lo)) return false;
  if (!(x >= smallest(r))) return false;
  if (r.hi_open ? !(x < r.hi) : !(x <= r.hi)) return false;
  return true;
}

}  // namespace hstcad::toml_reading
