// Reading TOML tables strictly: every key asked for is checked for its type, unit and range,
// every key never asked for is reported as unknown (with the closest known key), and all
// problems are collected, each as `file:line:column: field: value: rule`. Used for case files
// (casefile/) and dossier templates (report/) alike; it knows neither, only TOML, units and the
// problem list.
#pragma once

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/strings.hpp"
#include "toml/range.hpp"
#include "units/units.hpp"

namespace hstcad::toml_reading {

namespace dim = units::dim;

inline location loc(const std::string& file, const toml::source_region& s) {
  return {file, static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
}

/// Parses TOML text; a syntax error, or NUL bytes, are an input_error at their line and column.
inline toml::table parse_toml(const std::string& text, const std::string& path, const std::string& what) {
  if (text.find('\0') != std::string::npos)
    throw_input({path, 0, 0}, "", "", "the file contains NUL bytes; expected " + what);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw_input(loc(path, e.source()), "", "",
                std::string("malformed TOML: ") + std::string(e.description()));
  }
}

/// A value as read, for whoever keeps them (the dossier's requirements page).
struct read_value {
  std::string key;           ///< dotted, e.g. "load.force"
  std::string written;       ///< as written, e.g. "60000 N" or "1.15"
  double si = 0;             ///< in SI
  std::string si_unit;       ///< e.g. "N"; "-" for a plain number, "" for a text or a boolean
  units::dimension dims{};   ///< of a quantity; dim::none otherwise
  double written_scale = 1;  ///< SI per unit of the unit it was written in (bar: 1e5) [SI/unit]
};

/// Called with every value read.
using value_sink = std::function<void(read_value)>;

/// Reads the keys of one TOML table, remembering which were asked for, so that the rest can
/// be reported as unknown (with the closest known key as a hint).
class reader {
 public:
  /// `given`, when set, is called with every value read (for the dossier's requirements page).
  reader(const toml::table& t, std::string prefix, std::string path, problem_list& p, value_sink given = {})
      : t_(t), prefix_(std::move(prefix)), path_(std::move(path)), p_(p), given_(std::move(given)) {}
  /// A table of a source `s` that keeps what was read (a case file): problems name `s.path`, and
  /// every value read is appended to `s.given`.
  template <class Source>
  requires requires(Source& s) {
    s.path;
    s.given;
  }
  reader(const toml::table& t, std::string prefix, Source& s, problem_list& p)
      : reader(t, std::move(prefix), s.path, p, [&s](read_value v) {
          s.given.push_back(
              {std::move(v.key), std::move(v.written), v.si, std::move(v.si_unit), v.dims, v.written_scale});
        }) {}

  std::string field(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  location where() const { return loc(path_, t_.source()); }
  location where(const std::string& key) const {
    if (const auto* n = t_.get(key)) return loc(path_, n->source());
    return where();
  }
  bool has(const std::string& key) {
    known_.insert(key);
    return t_.contains(key);
  }

  /// A quantity with a unit; nullopt (and a problem) if missing or bad.
  std::optional<double> quantity(const std::string& key, const units::dimension& d, const range& r,
                                 bool required = true) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) missing(key, fmt::format("a {} such as \"{}\"", units::name_of(d), example(d)));
      return std::nullopt;
    }
    const auto at = loc(path_, n->source());
    if (n->is_number()) {
      const double v = n->value<double>().value_or(0);
      p_.add(at, field(key), short_number(v),
             fmt::format("a bare number needs a unit of {}, e.g. \"{}\" (accepted: {})", units::name_of(d),
                         example(d), units::examples_for(d)));
      return std::nullopt;
    }
    if (!n->is_string()) {
      p_.add(at, field(key), type_name(*n),
             fmt::format("expected a {} as a string such as \"{}\"", units::name_of(d), example(d)));
      return std::nullopt;
    }
    const std::string text = n->value<std::string>().value_or("");
    try {
      const auto q = units::parse_quantity(text, d);
      if (!inside(r, q.si)) {
        p_.add(at, field(key), quote(text), describe(r, q.si));
        return std::nullopt;
      }
      remember({field(key), text, q.si, units::si_unit_of(d), d, q.value != 0 ? q.si / q.value : 1});
      return q.si;
    } catch (const units::parse_error& e) {
      p_.add(at, field(key), quote(text), e.what());
      return std::nullopt;
    }
  }

  /// A plain (dimensionless) number.
  std::optional<double> number(const std::string& key, const range& r, bool required = true) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) missing(key, "a plain number");
      return std::nullopt;
    }
    const auto at = loc(path_, n->source());
    if (!n->is_number()) {
      p_.add(at, field(key), n->is_string() ? quote(n->value<std::string>().value_or("")) : type_name(*n),
             "expected a plain number without a unit (this value is dimensionless)");
      return std::nullopt;
    }
    const double v = n->value<double>().value_or(NAN);
    if (!std::isfinite(v)) {
      p_.add(at, field(key), short_number(v), "value is not a finite number");
      return std::nullopt;
    }
    if (!inside(r, v)) {
      p_.add(at, field(key), short_number(v), describe(r, v));
      return std::nullopt;
    }
    remember({field(key), short_number(v), v, "-"});
    return v;
  }

  /// A whole number (joint counts).
  std::optional<int> count(const std::string& key, int lo, int hi, bool required = true) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) missing(key, "a whole number");
      return std::nullopt;
    }
    const auto at = loc(path_, n->source());
    if (!n->is_integer()) {
      const std::string v = n->is_floating_point() ? short_number(n->value<double>().value_or(0))
                            : n->is_string()       ? quote(n->value<std::string>().value_or(""))
                                                   : type_name(*n);
      p_.add(at, field(key), v, "expected a whole number");
      return std::nullopt;
    }
    const auto v = n->value<int64_t>().value_or(0);
    if (v < lo || v > hi) {
      p_.add(at, field(key), std::to_string(v), fmt::format("must lie in [{}, {}]", lo, hi));
      return std::nullopt;
    }
    remember({field(key), std::to_string(v), static_cast<double>(v), "-"});
    return static_cast<int>(v);
  }

  /// A string, optionally restricted to a list of words.
  std::optional<std::string> text(const std::string& key, const std::vector<std::string>& words = {},
                                  bool required = true) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) missing(key, words.empty() ? std::string("a string") : "one of " + quoted_list(words));
      return std::nullopt;
    }
    const auto at = loc(path_, n->source());
    if (!n->is_string()) {
      p_.add(at, field(key), type_name(*n), "expected a string");
      return std::nullopt;
    }
    std::string v = n->value<std::string>().value_or("");
    // One rule for every text of a case or a template (issue 25): no control character, NUL or
    // bidirectional override, which would print otherwise than it reads in the terminal, the PDF
    // and the SVGs ("Pump test \u202Eexe.pdf").
    if (const auto cp = first_control(v)) {
      p_.add(at, field(key), quoted_for_message(v),
             fmt::format("contains the control character U+{:04X}; write it on one line, without control "
                         "characters",
                         static_cast<unsigned>(*cp)));
      return std::nullopt;
    }
    if (!words.empty()) {
      bool ok = false;
      for (const auto& w : words) ok = ok || w == v;
      if (!ok) {
        const auto hint = closest_match(v, words);
        p_.add(at, field(key), quote(v),
               fmt::format("unknown word; accepted: {}{}", quoted_list(words),
                           hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint)));
        return std::nullopt;
      }
    }
    remember({field(key), v, 0, ""});
    return v;
  }

  /// A boolean (true or false); nullopt (and a problem) if missing or not a boolean.
  std::optional<bool> boolean(const std::string& key, bool required = true) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) missing(key, "true or false");
      return std::nullopt;
    }
    if (!n->is_boolean()) {
      p_.add(loc(path_, n->source()), field(key), show(*n), "expected true or false");
      return std::nullopt;
    }
    const bool v = n->value<bool>().value_or(false);
    remember({field(key), v ? "true" : "false", 0, ""});
    return v;
  }

  /// A sub-table; nullptr (and a problem when required) if missing or not a table.
  const toml::table* table(const std::string& key, bool required = true) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) {
        // A missing top-level table has no place in the file; a nested one is placed at its parent.
        const location at = prefix_.empty() ? location{path_, 0, 0} : where();
        p_.add(at, field(key), "", "missing table [" + field(key) + "]");
      }
      return nullptr;
    }
    if (!n->is_table()) {
      p_.add(loc(path_, n->source()), field(key), type_name(*n), "expected a table [" + field(key) + "]");
      return nullptr;
    }
    return n->as_table();
  }

  /// Reports a key that is given but must not be (e.g. a reductor key on a cylinder case).
  void forbid(const std::string& key, const std::string& why) {
    known_.insert(key);
    if (const toml::node* n = t_.get(key)) p_.add(where(key), field(key), show(*n), why);
  }

  /// Marks every key as known: used when a problem already reported (an unknown kind) makes
  /// the rest of the table unreadable, so the user is not told about keys that are fine.
  void ignore_rest() {
    for (auto&& [k, v] : t_) known_.insert(std::string(k.str()));
  }

  /// Reports every key that was never asked for.
  void finish() {
    std::vector<std::string> known(known_.begin(), known_.end());
    for (auto&& [k, v] : t_) {
      const std::string key(k.str());
      if (known_.count(key)) continue;
      const auto hint = closest_match(key, known);
      const std::string what = v.is_table() ? "unknown table" : "unknown key";
      p_.add(loc(path_, k.source()), field(key), "",
             !hint.empty()   ? fmt::format("{}; did you mean \"{}\"?", what, hint)
             : known.empty() ? what
                             : fmt::format("{} (known here: {})", what, quoted_list(known)));
    }
  }

 private:
  void remember(read_value v) {
    if (given_) given_(std::move(v));
  }
  void missing(const std::string& key, const std::string& what) {
    p_.add(where(), field(key), "", "missing key; expected " + what);
  }
  static std::string quote(const std::string& s) { return "\"" + s + "\""; }
  static std::string show(const toml::node& n) {
    if (n.is_string()) return quote(n.value<std::string>().value_or(""));
    if (n.is_number()) return short_number(n.value<double>().value_or(0));
    return type_name(n);
  }
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table:
        return "a table";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a number";
      case toml::node_type::boolean:
        return "a boolean";
      default:
        return "a date or time";
    }
  }
  static std::string example(const units::dimension& d) {
    if (d == dim::pressure) return "100 bar";
    if (d == dim::velocity) return "0.15 m/s";
    if (d == dim::rotational_speed) return "1450 rpm";
    if (d == dim::force) return "60000 N";
    if (d == dim::length) return "1200 mm";
    if (d == dim::torque) return "81.2 N*m";
    if (d == dim::kinematic_viscosity) return "40 cSt";
    if (d == dim::density) return "858.2 kg/m3";
    if (d == dim::inertia) return "7.9 kg*m2";
    if (d == dim::viscous_friction) return "20 N*m*s/rad";
    if (d == dim::temperature) return "40 degC";
    return "1 " + units::si_unit_of(d);
  }

  const toml::table& t_;
  std::string prefix_;
  std::string path_;
  problem_list& p_;
  value_sink given_;
  std::set<std::string> known_;
};

}  // namespace hstcad::toml_reading
