// How the dossiers print numbers in their tables: fixed, general and scientific notation, signed
// percentages, poles as complex numbers, and "-" for a value that does not exist. A value that is
// not finite is never printed as "nan" or "inf" but as "-": a dossier shows no NaN.
#pragma once

#include <fmt/format.h>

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

/// An optional metric: the value with `decimals` and `unit`, or "-" when it does not exist.
inline std::string metric_cell(const std::optional<double>& v, int decimals, const char* unit = "") {
  return v && std::isfinite(*v) ? f(*v, decimals) + unit : "-";
}

}  // namespace hstcad::report::cells
