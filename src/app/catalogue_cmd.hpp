// `hstcad catalogue check` and `hstcad catalogue list`: the catalogue files as a user sees them.
//
// `check` validates the seven families of a directory with the loader the design commands use
// and reports every problem of every file at once. `list` prints one family as an aligned table
// with the file's own columns and values, optionally filtered by `--where` conditions:
//
//   COLUMN OP VALUE, OP one of >=, <=, >, <, ==, !=
//
// COLUMN is resolved in this order: (1) a header name ("max_pressure_bar"); (2) a header name
// without its unit suffix ("max_pressure"); (3) the only header whose name without the unit
// suffix contains COLUMN as whole '_'-separated words ("pressure" -> "max_pressure_bar",
// "displacement" -> "displacement_cm3_rev", "current_max" -> "control_current_max_a"). If
// several headers contain it, the condition is ambiguous and the candidates are listed.
//
// VALUE is a quantity with a unit for a column with a unit ("250 bar", "100 L/min", "0.5 L/rev");
// cell and value are both converted to SI and compared there, equality within a relative
// 1e-9. A unit-less column (ng, efficiencies) takes a plain number. A text or word column (id,
// type, control, construction, source) takes a word and only == and != (a word column checks
// the word against the accepted ones). An empty cell (a fixed pump's control data) satisfies
// no numeric condition. Several conditions must all hold.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "units/units.hpp"

namespace hstcad::app {

struct catalogue_check_options {
  std::string dir;  ///< catalogue directory
};

struct catalogue_list_options {
  std::string family;              ///< "pumps", "motors", ...
  std::string catalogues;          ///< catalogue directory
  std::vector<std::string> where;  ///< --where conditions, ANDed
};

/// How a catalogue column is compared.
enum class column_kind { text, word, number };

/// A catalogue column as named in a file's header, as `--where` compares it: the loader's
/// schema (catalogue::family_columns), which is stated once.
struct column_info {
  std::string header;  ///< "max_pressure_bar"
  std::string base;    ///< the header without its unit suffix: "max_pressure"
  column_kind kind = column_kind::text;
  std::string unit;                ///< the cells' unit, "bar"; empty for unit-less numbers and text
  units::dimension dims{};         ///< the unit's dimension
  std::vector<std::string> words;  ///< accepted words of a word column
};

/// The description of column `header` of `family`, from the loader's schema; an unknown header
/// is a text column.
column_info describe_column(const std::string& family, const std::string& header);

enum class where_op { ge, le, gt, lt, eq, ne };

/// One parsed and resolved --where condition.
struct where_clause {
  std::string expr;   ///< as written
  std::size_t index;  ///< the column's index in the header
  column_info column;
  where_op op = where_op::eq;
  double si = 0;     ///< the value in SI, for number columns
  std::string word;  ///< the value, for text and word columns
};

/// Parses `expr` against the header of `family`. Throws input_error naming --where, the
/// expression and the rule for: no or an unknown operator, no column or value, an unknown
/// column (with a suggestion), an ambiguous column (with the candidates), an ordering operator
/// on a text column, an unknown word, a bare number for a column with a unit, a unit of the
/// wrong dimension, or a unit for a unit-less column.
where_clause parse_where(const std::string& expr, const std::string& family,
                         const std::vector<std::string>& header);

/// Whether a row's cells (in header order) satisfy the condition.
bool matches(const where_clause& w, const std::vector<std::string>& cells);

/// `hstcad catalogue check`: prints one line per family to `out`, then "all catalogues valid";
/// if any file breaks a rule, prints the per-file problem counts and throws input_error listing
/// every problem of every file.
void run_catalogue_check(const catalogue_check_options& o, std::ostream& out);

/// `hstcad catalogue list`: validates the family's file, then prints the rows satisfying every
/// --where condition as a table, in file order, and the count of rows shown.
void run_catalogue_list(const catalogue_list_options& o, std::ostream& out);

}  // namespace hstcad::app
