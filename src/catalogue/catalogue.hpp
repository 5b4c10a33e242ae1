// The component catalogues: one CSV file per family (cylinders, motors, pumps, directional
// valves, relief valves, filters, pipes), read and validated strictly, converted to SI once.
//
// A header names each column with its unit (`displacement_cm3_rev`); every row has an `id`
// and a `source` saying where the data come from (docs/catalogues.md). Loading checks every
// cell of a file and reports all problems together as `file:line: column: value: rule`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "catalogue/kinds.hpp"
#include "units/units.hpp"

namespace hstcad::catalogue {

/// Where a row stands in its file, for messages and the dossier's appendix.
struct row_origin {
  std::string file;
  int line = 0;
  std::string source;  ///< the row's `source` cell
};

struct cylinder {
  std::string id;
  cylinder_type type{};
  double D_p = 0;         ///< piston diameter [m]
  double D_r = 0;         ///< rod diameter [m]
  double stroke_max = 0;  ///< maximum stroke [m]
  double p_max = 0;       ///< maximum pressure [Pa]
  row_origin origin;
};

struct motor {
  std::string id;
  motor_type type{};
  double D_m = 0;    ///< displacement [m3/rad]
  double n_max = 0;  ///< maximum speed [rad/s]
  double p_max = 0;  ///< maximum pressure [Pa]
  double J_m = 0;    ///< rotor inertia [kg*m2]
  double eta_m = 0;  ///< mechanical efficiency [-]
  double eta_v = 0;  ///< volumetric efficiency [-]
  row_origin origin;
};

/// The control data of a variable pump (Appendix B): maximum swivel angle, the control current
/// range of Fig. B.1 (U_max = I_max - I_0, eq. B.1) and the minimum swivel time (eq. B.8).
struct pump_control_data {
  double phi_max = 0;   ///< maximum swivel angle [rad]
  double I_0 = 0;       ///< control current at zero displacement [A]
  double I_max = 0;     ///< control current at full displacement [A]
  double T_swivel = 0;  ///< minimum swivel time [s]
};

struct pump {
  std::string id;
  pump_type type{};
  pump_control control{};
  pump_construction construction{};
  double D_p = 0;                         ///< (maximum) displacement [m3/rad]
  double n_max = 0;                       ///< maximum speed [rad/s]
  double p_max = 0;                       ///< maximum pressure [Pa]
  double eta_v = 0;                       ///< volumetric efficiency [-]
  double eta_m = 0;                       ///< mechanical efficiency [-]
  std::optional<pump_control_data> ctrl;  ///< present exactly for variable pumps
  row_origin origin;
};

/// Δp = c1·Q + c2·Q² + c3·Q³ (eq. 2.20), Q in m3/s, Δp in Pa.
struct cubic_fit {
  double c1 = 0;  ///< [Pa*s/m3]
  double c2 = 0;  ///< [Pa*s2/m6]
  double c3 = 0;  ///< [Pa*s3/m9]
  double operator()(double Q) const { return Q * (c1 + Q * (c2 + Q * c3)); }
};

struct directional_valve {
  std::string id;
  double ng = 0;     ///< nominal size NG [mm]
  double p_max = 0;  ///< [Pa]
  double Q_max = 0;  ///< rated flow [m3/s]
  cubic_fit pa;      ///< path P→A (and P→B)
  cubic_fit bt;      ///< path B→T (and A→T)
  row_origin origin;
};

struct relief_valve {
  std::string id;
  double ng = 0;     ///< nominal size NG [mm]
  double p_max = 0;  ///< [Pa]
  double Q_max = 0;  ///< [m3/s]
  row_origin origin;
};

struct filter {
  std::string id;
  double Q_max = 0;       ///< rated flow [m3/s]
  double filtration = 0;  ///< filtration rating [m]
  double K_f = 0;         ///< loss coefficient, Δp = K_f·Q² (eq. 2.22) [Pa*s2/m6]
  double p_max = 0;       ///< [Pa]
  row_origin origin;
};

struct pipe {
  std::string id;
  double dn = 0;                              ///< nominal diameter DN [mm]
  double OD = 0;                              ///< outer diameter [m]
  double ID = 0;                              ///< inner diameter [m]
  double p_max = 0;                           ///< allowed pressure [Pa]
  double E = 0;                               ///< modulus of elasticity of the wall [Pa]
  double t() const { return (OD - ID) / 2; }  ///< wall thickness [m]
  row_origin origin;
};

/// Every family, as loaded from one directory.
struct library {
  std::string dir;
  std::vector<cylinder> cylinders;
  std::vector<motor> motors;
  std::vector<pump> pumps;
  std::vector<directional_valve> directional_valves;
  std::vector<relief_valve> relief_valves;
  std::vector<filter> filters;
  std::vector<pipe> pipes;
  // The charged loop's families (issue 20; docs/catalogues.md): read from files of their own, so the
  // thesis's layout, which never looks at them, chooses from the same rows as before.
  std::vector<pipe> tubes;                         ///< precision steel tubes, EN 10305-4
  std::vector<pipe> hoses;                         ///< hydraulic hoses, SAE J517 / EN 853 / EN 856
  std::vector<relief_valve> loop_relief_valves;    ///< cross-port high-pressure relief valves
  std::vector<relief_valve> charge_relief_valves;  ///< charge relief valves
  std::vector<relief_valve> check_valves;          ///< make-up check valves (rated flow, pressure)
  std::vector<filter> charge_filters;              ///< pressure filters for the charge line
  std::vector<std::string> files;                  ///< the files read, in family order
  std::vector<std::string> file_sha256;  ///< lowercase hex SHA-256 of the bytes parsed of each of `files`
};

/// The family names, which are also the file stems: "cylinders", "motors", ... The seven of the
/// thesis first, then the charged loop's six.
const std::vector<std::string>& family_names();

/// How many of family_names() the thesis's layouts choose from: the first seven.
inline constexpr std::size_t thesis_families = 7;

/// The longest component id a catalogue may give: 64 characters (code points). A manufacturer's
/// full type code is 20 to 45 ("A4VG125EP2D1/32R-NZF02F021SH" has 28); the dossier prints an id
/// on one line in headings and table cells, where 64 still fit (issue 25).
inline constexpr std::size_t max_id_length = 64;

/// The family whose columns and record `family` shares: "tubes" and "hoses" are "pipes",
/// "loop_relief_valves", "charge_relief_valves" and "check_valves" are "relief_valves",
/// "charge_filters" is "filters"; any other family is its own.
std::string record_family(const std::string& family);

/// How the cells of a catalogue column are read.
enum class column_kind {
  text,             ///< any non-empty text (id, source)
  word,             ///< one of the column's accepted words (type, control, construction)
  number,           ///< a number in the column's unit
  optional_number,  ///< the same, or empty (a fixed pump's control data)
};

/// The rule a number cell must satisfy.
enum class value_rule { none, positive, nonnegative, efficiency };

/// One column of a family's file: the schema the loader checks every cell against, and that
/// `catalogue list --where` compares by. It is stated once, here (docs/catalogues.md).
struct column_spec {
  std::string name;  ///< the header: "max_pressure_bar"
  std::string base;  ///< the header without its unit suffix: "max_pressure"
  column_kind kind = column_kind::number;
  std::string unit;         ///< the cells' unit ("bar", "cm3/rev"); empty for text, words, unit-less numbers
  units::dimension dims{};  ///< the unit's dimension
  value_rule rule = value_rule::none;
  std::vector<std::string> words;  ///< the accepted words of a word column
  /// A nominal size (dn_mm): compared as the quantity its unit says ("dn<=20 mm"), but loaded as
  /// written, not in SI: DN20 is 20.
  bool nominal = false;
};

/// The columns of `family`'s file, in the order of the bundled files. The family must be one of
/// family_names().
const std::vector<column_spec>& family_columns(const std::string& family);

/// The column `header` of `family`, or null if the family has no such column.
const column_spec* find_column(const std::string& family, const std::string& header);

/// Loads and validates every family's file of `dir`. Throws input_error listing every problem of
/// every file (unknown or missing column, non-numeric cell, size <= 0, duplicate id,
/// efficiency outside (0, 1], unknown word in a kind column, an empty family).
library load_library(const std::string& dir);

/// Loads one family from CSV text (for tests and `catalogue check`); fills that family only.
void load_family(const std::string& family, const std::string& text, const std::string& path, library& into);

}  // namespace hstcad::catalogue
