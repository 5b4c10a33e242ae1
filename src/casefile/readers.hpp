// The table readers of the case file that more than one part of it uses: the reductor's keys (in
// [reductor] and in each [[explore.reductor]]), the [explore] table, and the arrays of points of
// quantities (a duty cycle's, a torque curve's). Private to casefile/.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include "casefile/case_file.hpp"
#include "casefile/parameters.hpp"
#include "toml/reader.hpp"

namespace hstcad::casefile_detail {

/// The five keys of a reductor (Fig. 2.6, eq. 2.3–2.6) in `r`; nullopt (and problems) if one is
/// missing or bad. Does not call r.finish().
std::optional<reductor> read_reductor_keys(toml_reading::reader& r);

/// A step amount as a scenario or a duty cycle writes it: "20 %" (a share of a basis, in
/// [−1000, 1000]) or a quantity of dimension `d`. nullopt, with the rule it broke in `why`, if
/// it is neither.
std::optional<step_amount> parse_step_text(std::string_view text, const units::dimension& d,
                                           std::string& why);

/// `models = ["uncompensated", "compensated"]` of a scenario or a duty cycle, if given: sets the
/// two flags (a problem if the array is empty or holds another word).
void read_models(toml_reading::reader& r, const toml::table& t, const case_file& c, problem_list& p,
                 bool& uncompensated, bool& compensated);

/// A quantity of dimension `d` written as a string in a cell of an array of points: its SI value
/// and its text; nullopt with a problem at `at` when the cell is not a string (`expected` says what
/// it should be) or not a quantity of `d`.
struct cell_quantity {
  double si = 0;
  std::string text;
};
std::optional<cell_quantity> quantity_cell(const toml::node& n, const units::dimension& d, const location& at,
                                           const std::string& field, const std::string& expected,
                                           problem_list& p);

/// Calls each(row, field_k, location_k) for every element k of `arr` that is an array of `width`
/// cells, field_k being "field[k]"; a problem `expected` at each other element.
template <class Each>
void for_each_row(const toml::array& arr, std::size_t width, const std::string& field,
                  const std::string& expected, const std::string& path, problem_list& p, Each&& each) {
  std::size_t k = 0;
  for (const auto& e : arr) {
    const std::string f = field + "[" + std::to_string(k++) + "]";
    const location where = toml_reading::loc(path, e.source());
    const toml::array* row = e.as_array();
    if (!row || row->size() != width) {
      p.add(where, f, "", expected);
      continue;
    }
    each(*row, f, where);
  }
}

/// Reads the [[dynamics.cycle]] array `n` into c.dynamics.cycles (src/casefile/cycles.cpp).
void read_cycles(const toml::node& n, case_file& c, problem_list& p);

/// Reads [prime_mover] into c.prime_mover, if the file has one (src/casefile/prime_mover.cpp).
void read_prime_mover(toml_reading::reader& top, case_file& c, problem_list& p);
/// Reads [oil] viscosity_points of table `t` into c.viscosity_points (src/casefile/thermal.cpp).
void read_viscosity_points(toml_reading::reader& oil, const toml::table& t, case_file& c, problem_list& p);

/// Reads [thermal] into c.thermal, if the file has one (src/casefile/thermal.cpp); after [dynamics].
void read_thermal(toml_reading::reader& top, case_file& c, problem_list& p);

/// Reads [explore] into c.explore, if the file has one (src/casefile/explore.cpp).
void read_explore(toml_reading::reader& top, case_file& c, problem_list& p);

/// Reads the key of `row` from `r` into its field of `into`, if the key is given and good (a
/// problem in `r`'s list if not, or if it is required and absent). A field that is not optional
/// keeps its default when the key is absent; an optional one is set to what was read (nullopt
/// when absent or bad). Returns whether a value was read.
template <class S>
bool read_parameter(toml_reading::reader& r, const casefile::parameter<S>& row, S& into) {
  bool read = false;
  using casefile::parameter_kind;
  // `value` is the reader's std::optional<V>; the row's field must hold a V (or an optional V).
  const auto store = [&](const auto& value) {
    using V = typename std::decay_t<decltype(value)>::value_type;
    read = value.has_value();
    std::visit(
        [&](const auto& field) {
          using F = std::decay_t<decltype(field)>;
          if constexpr (std::is_same_v<F, casefile::word_field<S>>) {
            HSTCAD_CHECK((std::is_same_v<V, std::string>), "a word field is set from a word: " + row.key);
            if constexpr (std::is_same_v<V, std::string>)
              if (value) field.set(into, *value);
          } else {
            using M = std::decay_t<decltype(into.*field)>;
            HSTCAD_CHECK((std::is_same_v<M, V> || std::is_same_v<M, std::optional<V>>),
                         "the field of a parameter row holds its kind's value: " + row.key);
            if constexpr (std::is_same_v<M, std::optional<V>>)
              into.*field = value;  // an optional field: what was read, or nullopt
            else if constexpr (std::is_same_v<M, V>)
              if (value) into.*field = *value;  // a plain field keeps its default
          }
        },
        row.field);
  };
  switch (row.kind) {
    case parameter_kind::quantity:
      store(r.quantity(row.key, row.dimension, row.allowed, row.required));
      break;
    case parameter_kind::number:
      store(r.number(row.key, row.allowed, row.required));
      break;
    case parameter_kind::flag:
      store(r.boolean(row.key, row.required));
      break;
    case parameter_kind::word:
      store(r.text(row.key, row.words, row.required));
      break;
  }
  return read;
}

/// Reads every row of `rows` from `r` into `into`; whether each gave a value.
template <class S>
bool read_parameters(toml_reading::reader& r, const std::vector<casefile::parameter<S>>& rows, S& into) {
  bool all = true;
  for (const auto& row : rows) all = read_parameter(r, row, into) && all;
  return all;
}

}  // namespace hstcad::casefile_detail
