// Unit-expression parser and SI conversion; see units.hpp for the grammar.
#include "units/units.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <system_error>
#include <vector>

namespace hstcad::units {
namespace {

constexpr double pi = std::numbers::pi;

/// One accepted unit symbol.
struct symbol_entry {
  std::string_view symbol;
  double scale;
  dimension dims;
};

// Explicit table instead of SI-prefix combinatorics: every accepted symbol is listed, so
// "Mm" or "mN" cannot sneak in as typos of "mm" or "N". Order matters only for
// suggestions: on a tie in edit distance the earlier (more common) symbol wins.
constexpr double litre = 1e-3;
constexpr double us_gallon = 3.785411784e-3;
constexpr double pound_force = 4.4482216152605;
constexpr double inch = 0.0254;
constexpr double foot = 0.3048;

const std::vector<symbol_entry>& symbol_table() {
  static const std::vector<symbol_entry> table = {
      // length
      {"m", 1.0, dim::length},
      {"mm", 1e-3, dim::length},
      {"cm", 1e-2, dim::length},
      {"km", 1e3, dim::length},
      {"um", 1e-6, dim::length},
      {"\u00b5m", 1e-6, dim::length},  // micro sign
      {"\u03bcm", 1e-6, dim::length},  // Greek mu, which keyboards often produce instead
      {"in", inch, dim::length},
      {"ft", foot, dim::length},
      // mass
      {"kg", 1.0, dim::mass},
      {"g", 1e-3, dim::mass},
      {"lb", 0.45359237, dim::mass},  // avoirdupois pound (exact)
      // time
      {"s", 1.0, dim::time},
      {"ms", 1e-3, dim::time},
      {"us", 1e-6, dim::time},
      {"\u00b5s", 1e-6, dim::time},
      {"\u03bcs", 1e-6, dim::time},
      {"min", 60.0, dim::time},
      {"h", 3600.0, dim::time},
      {"Hz", 1.0, dimension{{0, 0, -1, 0, 0}}},
      // current
      {"A", 1.0, dim::current},
      {"mA", 1e-3, dim::current},
      // angle
      {"rad", 1.0, dim::angle},
      {"deg", pi / 180.0, dim::angle},
      {"\u00b0", pi / 180.0, dim::angle},
      {"rev", 2.0 * pi, dim::angle},
      // rotational speed
      {"rpm", 2.0 * pi / 60.0, dim::rotational_speed},
      // force
      {"N", 1.0, dim::force},
      {"kN", 1e3, dim::force},
      {"MN", 1e6, dim::force},
      {"lbf", pound_force, dim::force},
      // torque and energy
      {"Nm", 1.0, dim::torque},
      {"kNm", 1e3, dim::torque},
      {"J", 1.0, dim::energy},
      {"kJ", 1e3, dim::energy},
      {"MJ", 1e6, dim::energy},
      {"Wh", 3600.0, dim::energy},
      {"kWh", 3.6e6, dim::energy},
      // power
      {"W", 1.0, dim::power},
      {"kW", 1e3, dim::power},
      {"MW", 1e6, dim::power},
      {"hp", 745.69987158227, dim::power},  // mechanical horsepower
      // pressure
      {"Pa", 1.0, dim::pressure},
      {"bar", 1e5, dim::pressure},
      {"kPa", 1e3, dim::pressure},
      {"MPa", 1e6, dim::pressure},
      {"GPa", 1e9, dim::pressure},
      {"hPa", 1e2, dim::pressure},
      {"mbar", 1e2, dim::pressure},
      {"psi", 6894.757293168, dim::pressure},
      // volume
      {"L", litre, dim::volume},
      {"l", litre, dim::volume},
      {"mL", 1e-6, dim::volume},
      {"ml", 1e-6, dim::volume},
      {"cc", 1e-6, dim::volume},  // hydraulic catalogues write "cc/rev"
      {"gal", us_gallon, dim::volume},
      // flow
      {"lpm", litre / 60.0, dim::volume_flow},
      {"gpm", us_gallon / 60.0, dim::volume_flow},
      // kinematic viscosity
      {"cSt", 1e-6, dim::kinematic_viscosity},
      {"St", 1e-4, dim::kinematic_viscosity},
      // temperature: the kelvin; a degree Celsius or Fahrenheit is its size here (a difference),
      // its zero is added by affine_offset when it is the whole unit.
      {"K", 1.0, dim::temperature},
      {"degC", 1.0, dim::temperature},
      {"\u00b0C", 1.0, dim::temperature},
      {"degF", 5.0 / 9.0, dim::temperature},
      {"\u00b0F", 5.0 / 9.0, dim::temperature},
  };
  return table;
}

/// Dimension arithmetic: exponents add when units multiply.
dimension add(const dimension& a, const dimension& b, int sign) {
  dimension r;
  for (std::size_t i = 0; i < r.e.size(); ++i) r.e[i] = a.e[i] + sign * b.e[i];
  return r;
}

dimension scaled(const dimension& a, int power) {
  dimension r;
  for (std::size_t i = 0; i < r.e.size(); ++i) r.e[i] = a.e[i] * power;
  return r;
}

/// An integer power by repeated multiplication, so that e.g. cm3 is 1e-6 as exactly as
/// the table allows rather than whatever pow(double, double) rounds to.
double int_pow(double base, int power) {
  double r = 1.0;
  for (int i = 0; i < std::abs(power); ++i) r *= base;
  return power < 0 ? 1.0 / r : r;
}

/// Optimal-string-alignment distance (Levenshtein plus adjacent transposition), so that
/// "rmp" is one edit from "rpm".
int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

char ascii_lower(char c) {
  return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
  }
  return true;
}

/// The known symbol the user probably meant, or nothing if none is close.
std::optional<std::string_view> closest_symbol(std::string_view typed) {
  // A wrong case ("kpa", "BAR") is the most likely slip, so it beats any edit distance.
  for (const auto& entry : symbol_table()) {
    if (equal_ignoring_case(entry.symbol, typed)) return entry.symbol;
  }
  std::optional<std::string_view> best;
  int best_distance = 3;
  for (const auto& entry : symbol_table()) {
    const int dist = edit_distance(typed, entry.symbol);
    // Requiring dist < length keeps "q" from being "corrected" to an unrelated "A".
    if (dist < best_distance && dist < static_cast<int>(typed.size())) {
      best = entry.symbol;
      best_distance = dist;
    }
  }
  return best;
}

/// The zero of an affine temperature unit written alone ("40 degC" is 313.15 K): 0 °C is
/// 273.15 K and 0 °F is 459.67·5/9 K (NIST SP 811, Appendix B.8 and §B.9) [K]; 0 for any other.
double affine_offset(std::string_view unit_text) {
  if (unit_text == "degC" || unit_text == "\u00b0C") return 273.15;
  if (unit_text == "degF" || unit_text == "\u00b0F") return 459.67 * 5.0 / 9.0;
  return 0.0;
}

const symbol_entry* find_symbol(std::string_view s) {
  for (const auto& entry : symbol_table()) {
    if (entry.symbol == s) return &entry;
  }
  return nullptr;
}

/// Byte length of the symbol character starting at `s[i]`, or 0 if none: ASCII letters
/// plus the UTF-8 micro sign, Greek mu and degree sign.
std::size_t symbol_char_length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return 1;
  if (i + 1 < s.size()) {
    const auto c2 = static_cast<unsigned char>(s[i + 1]);
    if (c == 0xC2 && (c2 == 0xB5 || c2 == 0xB0)) return 2;
    if (c == 0xCE && c2 == 0xBC) return 2;
  }
  return 0;
}

bool starts_with_at(std::string_view s, std::size_t i, std::string_view what) {
  return s.substr(i, what.size()) == what;
}

constexpr std::string_view middle_dot = "\u00b7";
constexpr std::string_view superscript_two = "\u00b2";
constexpr std::string_view superscript_three = "\u00b3";

/// Recursive-descent parser over one unit expression.
///
///   expr    := product ('/' product)*       every product after a '/' divides
///   product := factor (('*' | '.' | '·') factor)*
///   factor  := (symbol | '1' | '(' expr ')') power?
///   power   := digits | '^' '-'? digits | '²' | '³'
class unit_parser {
 public:
  explicit unit_parser(std::string_view text) : text_(text) {}

  unit parse() {
    skip_space();
    if (at_end()) throw parse_error("empty unit");
    unit u = parse_expr(0);
    skip_space();
    if (!at_end()) fail_unexpected();
    if (!std::isfinite(u.scale) || u.scale == 0.0) {
      throw parse_error("unit \"" + std::string(text_) + "\" has a scale out of range");
    }
    return u;
  }

 private:
  // Deep enough for any real unit, shallow enough that hostile input cannot blow the stack.
  static constexpr int max_depth = 16;
  // The largest exponent of a base unit; checked after every step, so none can overflow.
  static constexpr int max_power = 99;

  std::string_view text_;
  std::size_t pos_ = 0;

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }

  void skip_space() {
    while (!at_end() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw parse_error("cannot read unit \"" + std::string(text_) + "\": " + why);
  }

  static bool is_continuation_byte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

  /// `d` if every exponent stays within max_power: nested powers ("((m99)99)99") multiply.
  dimension checked(const dimension& d) const {
    for (const int e : d.e) {
      if (e > max_power || e < -max_power) fail("power is too large");
    }
    return d;
  }

  [[noreturn]] void fail_unexpected() const {
    if (at_end()) fail("it ends too early");
    // Quote a whole UTF-8 sequence, not a lone lead byte.
    std::size_t len = 1;
    while (pos_ + len < text_.size() && is_continuation_byte(text_[pos_ + len])) ++len;
    fail("unexpected \"" + std::string(text_.substr(pos_, len)) + "\"");
  }

  unit parse_expr(int depth) {
    if (depth > max_depth) fail("too many nested parentheses");
    unit result = parse_product(depth);
    for (;;) {
      skip_space();
      if (peek() != '/') return result;
      ++pos_;
      const unit divisor = parse_product(depth);
      result.scale /= divisor.scale;
      result.dims = checked(add(result.dims, divisor.dims, -1));
    }
  }

  bool take_multiply() {
    skip_space();
    if (peek() == '*' || peek() == '.') {
      ++pos_;
      return true;
    }
    if (starts_with_at(text_, pos_, middle_dot)) {
      pos_ += middle_dot.size();
      return true;
    }
    return false;
  }

  unit parse_product(int depth) {
    unit result = parse_factor(depth);
    while (take_multiply()) {
      const unit f = parse_factor(depth);
      result.scale *= f.scale;
      result.dims = checked(add(result.dims, f.dims, +1));
    }
    return result;
  }

  unit parse_factor(int depth) {
    skip_space();
    unit base;
    if (peek() == '(') {
      ++pos_;
      base = parse_expr(depth + 1);
      skip_space();
      if (peek() != ')') {
        if (at_end()) fail("missing \")\"");
        fail_unexpected();
      }
      ++pos_;
    } else if (peek() == '1' && !is_digit_at(pos_ + 1)) {
      // "1/s", "1/min": a literal one is the only number allowed inside a unit.
      ++pos_;
    } else {
      base = parse_symbol();
    }
    const int power = parse_power();
    return unit{int_pow(base.scale, power), checked(scaled(base.dims, power))};
  }

  bool is_digit_at(std::size_t i) const { return i < text_.size() && text_[i] >= '0' && text_[i] <= '9'; }

  unit parse_symbol() {
    const std::size_t start = pos_;
    while (!at_end()) {
      const std::size_t len = symbol_char_length(text_, pos_);
      if (len == 0) break;
      pos_ += len;
    }
    if (pos_ == start) fail_unexpected();
    const std::string_view sym = text_.substr(start, pos_ - start);
    if (const symbol_entry* entry = find_symbol(sym)) return unit{entry->scale, entry->dims};
    std::string message = "unknown unit \"" + std::string(sym) + "\"";
    if (const auto guess = closest_symbol(sym)) {
      message += "; did you mean \"" + std::string(*guess) + "\"?";
    }
    throw parse_error(message);
  }

  /// The power suffix directly after a symbol or ')'; 1 if there is none.
  int parse_power() {
    if (starts_with_at(text_, pos_, superscript_two)) {
      pos_ += superscript_two.size();
      return 2;
    }
    if (starts_with_at(text_, pos_, superscript_three)) {
      pos_ += superscript_three.size();
      return 3;
    }
    int sign = 1;
    if (peek() == '^') {
      ++pos_;
      if (peek() == '-') {
        sign = -1;
        ++pos_;
      }
      if (!is_digit_at(pos_)) fail("expected a number after \"^\"");
    }
    if (!is_digit_at(pos_)) return 1;
    int value = 0;
    int digits = 0;
    while (is_digit_at(pos_)) {
      value = value * 10 + (text_[pos_] - '0');
      ++pos_;
      // Two digits are plenty for a physical unit and keep exponents far from overflow.
      if (++digits > 2) fail("power is too large");
    }
    if (value == 0) fail("a power of zero cancels the unit");
    return sign * value;
  }
};

/// Everything a message needs to know about a named dimension.
struct dimension_info {
  dimension dims;
  std::string_view name;
  std::string_view si;
  std::string_view examples;
};

// energy shares torque's exponents, so one entry covers both.
const std::vector<dimension_info>& dimension_table() {
  static const std::vector<dimension_info> table = {
      {dim::none, "dimensionless", "1", "1"},
      {dim::length, "length", "m", "mm, m, in"},
      {dim::area, "area", "m2", "mm2, cm2, m2"},
      {dim::volume, "volume", "m3", "L, cm3, m3"},
      {dim::mass, "mass", "kg", "kg, g"},
      {dim::time, "time", "s", "s, ms, min, h"},
      {dim::current, "current", "A", "A, mA"},
      {dim::angle, "angle", "rad", "rad, deg, rev"},
      {dim::velocity, "velocity", "m/s", "m/s, mm/s, m/min"},
      {dim::rotational_speed, "rotational speed", "rad/s", "rpm, rad/s, rev/s"},
      {dim::force, "force", "N", "N, kN, lbf"},
      {dim::torque, "torque or energy", "N*m", "N*m, kN*m, lbf*ft, J"},
      {dim::power, "power", "W", "kW, W, hp"},
      {dim::pressure, "pressure", "Pa", "bar, MPa, Pa, psi"},
      {dim::volume_flow, "flow", "m3/s", "L/min, m3/s, gpm"},
      {dim::displacement, "displacement", "m3/rad", "cm3/rev, m3/rad, in3/rev"},
      {dim::kinematic_viscosity, "kinematic viscosity", "m2/s", "cSt, mm2/s, m2/s"},
      {dim::density, "density", "kg/m3", "kg/m3, g/cm3, kg/L"},
      {dim::inertia, "inertia", "kg*m2", "kg*m2, kg*cm2, g*cm2"},
      {dim::viscous_friction, "viscous friction", "N*m*s/rad", "N*m*s/rad, N*m/(rad/s), N*m/rpm"},
      {dim::flow_gain, "flow gain", "m3/(rad*s)", "m3/(rad*s), L/min/rad, cm3/(rad*s)"},
      {dim::angle_per_current, "angle per current", "rad/A", "rad/A, rad/mA, deg/mA"},
      {dim::angle_per_pressure, "angle per pressure", "rad/Pa", "rad/Pa, rad/bar, deg/bar"},
      {dim::loss_coefficient, "loss coefficient", "Pa*s2/m6", "Pa*s2/m6, bar/(m3/s)2, bar/(L/min)2"},
      {dim::temperature, "temperature", "K", "degC, K, degF"},
      {dim::thermal_conductance, "thermal conductance", "W/K", "W/K, kW/K"},
      {dim::heat_transfer_coefficient, "heat transfer coefficient", "W/(m2*K)", "W/(m2*K)"},
      {dim::specific_heat, "specific heat", "J/(kg*K)", "J/(kg*K), kJ/(kg*K)"},
  };
  return table;
}

const dimension_info* find_dimension(const dimension& d) {
  for (const auto& info : dimension_table()) {
    if (info.dims == d) return &info;
  }
  return nullptr;
}

/// The generic SI expression for a dimension without a name, e.g. "kg/(m*s2)" or "m/s2":
/// written in the grammar parse_unit reads, so a user can copy it into a case file.
std::string generic_si(const dimension& d) {
  static constexpr std::array<std::string_view, 6> base = {"m", "kg", "s", "A", "rad", "K"};
  std::string num, den;
  int n_den = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const int e = d.e[i];
    if (e == 0) continue;
    std::string& part = e > 0 ? num : den;
    if (!part.empty()) part += '*';
    part += base[i];
    const int a = e > 0 ? e : -e;
    if (a != 1) part += std::to_string(a);
    n_den += e < 0;
  }
  if (num.empty() && den.empty()) return "1";
  if (den.empty()) return num;
  return (num.empty() ? std::string("1") : num) + "/" + (n_den > 1 ? "(" + den + ")" : den);
}

bool starts_with_vowel(std::string_view s) {
  return !s.empty() && std::string_view("aeiou").find(s.front()) != std::string_view::npos;
}

/// "a pressure", "an angle", "dimensionless" or "in kg/m": what follows "is" in a message.
std::string describe(const dimension& d) {
  if (d == dim::none) return "dimensionless";
  const dimension_info* info = find_dimension(d);
  if (info == nullptr) return "in " + generic_si(d);
  return std::string(starts_with_vowel(info->name) ? "an " : "a ") + std::string(info->name);
}

/// Throws the wrong-dimension message unless `u` has dimension `expected`.
void check_dimension(const unit& u, std::string_view unit_text, const dimension& expected) {
  if (u.dims == expected) return;
  std::string message = "unit \"" + std::string(unit_text) + "\" is " + describe(u.dims) + ", ";
  if (expected == dim::none) {
    message += "expected a dimensionless number (write the number alone)";
  } else {
    const std::string wanted = describe(expected);
    message += "expected " + (wanted.starts_with("in ") ? "a quantity " + wanted : wanted) +
               " (accepted: " + examples_for(expected) + ")";
  }
  throw parse_error(message);
}

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Whether the text after the number can begin a unit; anything else ("1,5 bar", "5 %")
/// means the quantity as a whole is malformed rather than the unit.
bool can_start_unit(std::string_view s) {
  if (s.empty()) return false;
  if (s.front() == '(') return true;
  if (s.front() == '1' && s.size() > 1 && s[1] == '/') return true;
  return symbol_char_length(s, 0) > 0;
}

[[noreturn]] void fail_form(std::string_view text) {
  throw parse_error("expected \"<number> <unit>\", got \"" + std::string(text) + "\"");
}

}  // namespace

std::string name_of(const dimension& d) {
  if (const dimension_info* info = find_dimension(d)) return std::string(info->name);
  return generic_si(d);
}

std::string si_unit_of(const dimension& d) {
  if (const dimension_info* info = find_dimension(d)) return std::string(info->si);
  return generic_si(d);
}

std::string json_unit(const dimension& d) {
  std::string unit = si_unit_of(d);
  for (char& ch : unit)
    ch = ch == '/' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return unit;
}

std::string examples_for(const dimension& d) {
  if (const dimension_info* info = find_dimension(d)) return std::string(info->examples);
  return generic_si(d);
}

unit parse_unit(std::string_view text) {
  unit u = unit_parser(text).parse();
  u.offset = affine_offset(trim(text));
  return u;
}

quantity parse_quantity(std::string_view text, const dimension& expected) {
  const std::string_view trimmed = trim(text);
  if (trimmed.empty()) throw parse_error("empty value; expected \"<number> <unit>\"");

  // The number is split off first, so the '.' in "0.5 bar" never reaches the unit
  // parser, where it would mean multiplication.
  std::string_view rest = trimmed;
  bool negative = false;
  if (!rest.empty() && (rest.front() == '+' || rest.front() == '-')) {
    negative = rest.front() == '-';
    rest.remove_prefix(1);
  }
  // from_chars accepts its own '-', which would let "--5" through as 5.
  if (!rest.empty() && (rest.front() == '+' || rest.front() == '-')) fail_form(trimmed);

  double value = 0.0;
  // from_chars is locale-independent, unlike strtod: "0.5" never becomes "0,5".
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
  if (ec == std::errc::invalid_argument) fail_form(trimmed);
  const std::string_view number_text = trimmed.substr(0, static_cast<std::size_t>(end - trimmed.data()));
  if (ec == std::errc::result_out_of_range) {
    throw parse_error("value " + std::string(number_text) + " is out of range");
  }
  if (!std::isfinite(value)) throw parse_error("value is not a finite number");
  if (negative) value = -value;
  rest.remove_prefix(static_cast<std::size_t>(end - rest.data()));
  const std::string_view unit_text = trim(rest);

  quantity q;
  q.value = value;
  q.unit_text = std::string(unit_text);
  if (unit_text.empty()) {
    if (expected == dim::none) {
      q.si = value;
      q.dims = dim::none;
      return q;
    }
    const std::string examples = examples_for(expected);
    const std::string first = examples.substr(0, examples.find(", "));
    throw parse_error("a bare number needs a unit of " + name_of(expected) + ", e.g. \"" +
                      std::string(number_text) + " " + first + "\" (accepted: " + examples + ")");
  }
  if (!can_start_unit(unit_text)) fail_form(trimmed);

  const unit u = parse_unit(unit_text);
  check_dimension(u, unit_text, expected);
  // The offset only where there is one: −0 + 0 would be +0, and every other unit stays as it was.
  q.si = u.offset != 0 ? value * u.scale + u.offset : value * u.scale;
  if (!std::isfinite(q.si)) throw parse_error("value " + std::string(trimmed) + " is out of range");
  // A temperature is absolute: none lies below 0 K.
  if (u.dims == dim::temperature && q.si < 0)
    throw parse_error("temperature " + std::string(trimmed) +
                      " is below absolute zero (0 K = -273.15 degC = -459.67 degF)");
  q.dims = u.dims;
  return q;
}

double to_si(double value, std::string_view unit_text, const dimension& expected) {
  const unit u = parse_unit(unit_text);
  check_dimension(u, trim(unit_text), expected);
  return u.offset != 0 ? value * u.scale + u.offset : value * u.scale;
}

double from_si(double value_si, std::string_view unit_text, const dimension& expected) {
  const unit u = parse_unit(unit_text);
  check_dimension(u, trim(unit_text), expected);
  return (value_si - u.offset) / u.scale;
}

}  // namespace hstcad::units
