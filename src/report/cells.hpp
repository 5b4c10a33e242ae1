// How the dossiers print numbers in their tables: fixed, general and scientific notation, signed
// percentages, poles as complex numbers, and "-" for a value that does not exist. A value that is
// not finite is never printed as "nan" or "inf" but as "-": a dossier shows no NaN.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <optional>
#include <string>

#include "units/display.hpp"

namespace hstcad::report::cells {

/// The display units of the dossiers: divide an SI quantity by one to print it.
using namespace units::display;

inline std::string f(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "-";
}
inline std::string g(double v, int digits = 4) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : "-";
}
/// Scientific notation for matrix entries and SI parameters: "4.743e-05".
inline std::string e(double v) {
  return std::isfinite(v) ? fmt::format("{:.4e}", v) : "-";
}
/// A fraction as a signed percentage: 0.123 → "+12.3 %".
inline std::string pct(double v) {
  return std::isfinite(v) ? fmt::format("{:+.1f} %", 100 * v) : "-";
}

/// A pole: "-12.5" or "-3.2 − 41.7j" [1/s].
inline std::string pole_text(const std::complex<double>& z) {
  if (std::abs(z.imag()) < 1e-12) return g(z.real(), 5);
  return fmt::format("{} {} {}j", g(z.real(), 5), z.imag() < 0 ? "−" : "+", g(std::abs(z.imag()), 5));
}

/// The decimals that print a value in display unit `u` about as finely as `si_decimals` print it
/// in u's SI display unit: one more per factor of ten that `u` is larger (mm → in: +1), one less
/// per factor of ten that it is smaller (bar → psi: −1), never fewer than none. For an SI unit,
/// `si_decimals` as they are.
inline int decimals_in(const display_unit& u, int si_decimals) {
  const display_unit si = si_counterpart(u);
  if (same_unit(si, u)) return si_decimals;
  return std::max(0, si_decimals + static_cast<int>(std::lround(std::log10(u.scale / si.scale))));
}
/// An SI value in display unit `u`, fixed, as finely as `si_decimals` in the SI display unit: the
/// number of "f(p / bar, 1)" for any unit system.
inline std::string fq(double si, const display_unit& u, int si_decimals) {
  return f(si / u, decimals_in(u, si_decimals));
}
/// fq with the unit: "3480.9 psi".
inline std::string fqu(double si, const display_unit& u, int si_decimals) {
  return fq(si, u, si_decimals) + " " + u.print;
}

/// An optional metric: the value with `decimals` and `unit`, or "-" when it does not exist.
inline std::string metric_cell(const std::optional<double>& v, int decimals, const char* unit = "") {
  return v && std::isfinite(*v) ? f(*v, decimals) + unit : "-";
}

}  // namespace hstcad::report::cells
