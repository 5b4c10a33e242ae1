// The plain keys of the case file, declared once, a row each
// (issue 24): its key, its kind, the dimension and range of its value, the field it sets and the
// thesis equation or section it comes from. The case reader reads these tables through the rows,
// results.json names the design rules by them, and tests/docs_test.cpp checks docs/case-format.md
// against them (every key with its type, its range and, for [rules], its default).
//
// A key with logic of its own (a step given as a percentage, a scenario, a sub-table, a key that
// forbids another) is read by hand in case_file.cpp; these rows are the keys that are only a value.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "casefile/case_file.hpp"
#include "toml/range.hpp"
#include "units/units.hpp"

namespace hstcad::casefile {

/// What a key's value is in the file (docs/case-format.md, "Value types").
enum class parameter_kind {
  quantity,  ///< a string "<number> <unit>" of the row's dimension
  number,    ///< a plain number (dimensionless)
  flag,      ///< true or false
  word,      ///< a string from the row's words
};

/// A word key whose field is not a string (an enum, a choice held as a bool): how the word sets it
/// and reads back from it.
template <class S>
struct word_field {
  void (*set)(S&, const std::string&);
  std::string (*get)(const S&);
};

/// The field of `S` a key sets.
template <class S>
using parameter_field =
    std::variant<double S::*, std::optional<double> S::*, bool S::*, std::optional<bool> S::*,
                 std::string S::*, std::optional<std::string> S::*, word_field<S>>;

/// One key of a table whose fields are in `S`.
template <class S>
struct parameter {
  std::string key;  ///< the key in the file, e.g. "suction_velocity_max"
  parameter_kind kind = parameter_kind::number;
  units::dimension dimension{};    ///< of a quantity; dim::none otherwise
  toml_reading::range allowed;     ///< of a quantity or a number, in SI
  std::vector<std::string> words;  ///< of a word
  parameter_field<S> field;
  std::string source;         ///< the thesis's equation or section, or the model's effect
  bool charged_only = false;  ///< [rules]: a key of the charged loop only
  bool required = false;      ///< the table must give it
};

/// [load] of a cylinder (§2.3.1.1, eq. 2.9–2.11), every key required.
const std::vector<parameter<cylinder_load>>& cylinder_load_parameters();
/// [load] of a motor (§2.3.1.2, eq. 2.1–2.8), every key required.
const std::vector<parameter<rotational_load>>& motor_load_parameters();
/// [reductor] and each [[explore.reductor]] (Fig. 2.6, eq. 2.3–2.6), every key required.
const std::vector<parameter<reductor>>& reductor_parameters();
/// [oil] without its viscosity sweep, read by hand (eq. 2.23–2.26), every key required.
const std::vector<parameter<oil>>& oil_parameters();

/// [rules]: the thesis's design constants (§2.3), the charged loop's first.
const std::vector<parameter<design_rules>>& rules_parameters();
/// [dynamics]: the inputs of the derivations and the overrides of derived parameters (ch. IV,
/// Appendix B), without the scenarios and the [dynamics.large_signal] table.
const std::vector<parameter<dynamics_request>>& dynamics_parameters();
/// [dynamics.large_signal]: the settings, the effects and the parameters of the large-signal model.
const std::vector<parameter<large_signal_request>>& large_signal_parameters();
/// [dynamics.speed_control]: the PI speed controller's target (issue 23).
const std::vector<parameter<speed_control_request>>& speed_control_parameters();

/// [prime_mover]: its kind, inertia and rating (issue 23); the diesel's torque curve is read by hand.
const std::vector<parameter<prime_mover_request>>& prime_mover_parameters();
/// [thermal]: the heat balance's inputs (issue 23, item 4; docs/dynamics.md §13).
const std::vector<parameter<thermal_request>>& thermal_parameters();

/// The key under which results.json records a value of `p`: the key, and for a quantity its SI
/// unit in lower case with `_` for `/` ("suction_velocity_max_m_s", "ambient_pressure_pa").
template <class S>
std::string json_key(const parameter<S>& p) {
  return p.kind == parameter_kind::quantity ? p.key + "_" + units::json_unit(p.dimension) : p.key;
}

}  // namespace hstcad::casefile
