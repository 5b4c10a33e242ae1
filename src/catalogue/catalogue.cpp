#include "catalogue/catalogue.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "catalogue/csv.hpp"
#include "core/error.hpp"
#include "core/strings.hpp"
#include "units/units.hpp"

namespace hstcad::catalogue {

namespace {

namespace dim = units::dim;

/// The smallest magnitude of a number cell other than 0, in the column's own unit (mm, bar, A,
/// bar/(L/min)^3): the bundled catalogues have valve coefficients of 2e-10.
constexpr double smallest_cell = 1e-15;

column_spec text(std::string name) {
  std::string base = name;
  return {std::move(name), std::move(base), column_kind::text, "", {}, value_rule::none, {}, false};
}
column_spec word(std::string name, std::vector<std::string> words) {
  std::string base = name;
  return {
      std::move(name), std::move(base), column_kind::word, "", {}, value_rule::none, std::move(words), false};
}
/// A number column `<base>_<unit suffix>` whose cells are in `unit`.
column_spec num(std::string name, std::string base, std::string unit, units::dimension d,
                value_rule r = value_rule::positive) {
  return {std::move(name), std::move(base), column_kind::number, std::move(unit), d, r, {}, false};
}
/// The same, the cell may be empty.
column_spec opt(std::string name, std::string base, std::string unit, units::dimension d,
                value_rule r = value_rule::positive) {
  return {std::move(name), std::move(base), column_kind::optional_number, std::move(unit), d, r, {}, false};
}
/// A unit-less number column: the header is the base.
column_spec plain(std::string name) {
  std::string base = name;
  return {
      std::move(name), std::move(base), column_kind::number, "", dim::none, value_rule::positive, {}, false};
}
column_spec eff(std::string name) {
  std::string base = name;
  return {std::move(name),
          std::move(base),
          column_kind::number,
          "",
          dim::none,
          value_rule::efficiency,
          {},
          false};
}
/// A nominal size in `unit`: compared as a quantity, kept as written (DN20 is 20).
column_spec nominal(std::string name, std::string base, std::string unit, units::dimension d) {
  auto c = num(std::move(name), std::move(base), std::move(unit), d);
  c.nominal = true;
  return c;
}

// Δp coefficient dimensions: Pa/(m3/s)^k.
constexpr units::dimension dp_per_q1{{-4, 1, -1, 0, 0}};
constexpr units::dimension dp_per_q2{{-7, 1, 0, 0, 0}};
constexpr units::dimension dp_per_q3{{-10, 1, 1, 0, 0}};

constexpr auto nonneg = value_rule::nonnegative;

const std::map<std::string, std::vector<column_spec>>& schemas() {
  static const std::map<std::string, std::vector<column_spec>> s = {
      {"cylinders",
       {text("id"), word("type", words_cylinder_type()),
        num("piston_diameter_mm", "piston_diameter", "mm", dim::length),
        num("rod_diameter_mm", "rod_diameter", "mm", dim::length),
        num("max_stroke_mm", "max_stroke", "mm", dim::length),
        num("max_pressure_bar", "max_pressure", "bar", dim::pressure), text("source")}},
      {"motors",
       {text("id"), word("type", words_motor_type()),
        num("displacement_cm3_rev", "displacement", "cm3/rev", dim::displacement),
        num("max_speed_rpm", "max_speed", "rpm", dim::rotational_speed),
        num("max_pressure_bar", "max_pressure", "bar", dim::pressure),
        num("inertia_kg_m2", "inertia", "kg*m2", dim::inertia), eff("mechanical_efficiency"),
        eff("volumetric_efficiency"), text("source")}},
      {"pumps",
       {text("id"), word("type", words_pump_type()), word("control", words_pump_control()),
        word("construction", words_pump_construction()),
        num("displacement_cm3_rev", "displacement", "cm3/rev", dim::displacement),
        num("max_speed_rpm", "max_speed", "rpm", dim::rotational_speed),
        num("max_pressure_bar", "max_pressure", "bar", dim::pressure), eff("volumetric_efficiency"),
        eff("mechanical_efficiency"), opt("max_swivel_angle_deg", "max_swivel_angle", "deg", dim::angle),
        opt("control_current_min_a", "control_current_min", "A", dim::current, nonneg),
        opt("control_current_max_a", "control_current_max", "A", dim::current),
        opt("min_swivel_time_s", "min_swivel_time", "s", dim::time), text("source")}},
      {"directional_valves",
       {text("id"), plain("ng"), num("max_pressure_bar", "max_pressure", "bar", dim::pressure),
        num("max_flow_l_min", "max_flow", "L/min", dim::volume_flow),
        num("pa_c1_bar_per_l_min", "pa_c1", "bar/(L/min)", dp_per_q1, nonneg),
        num("pa_c2_bar_per_l_min2", "pa_c2", "bar/(L/min)2", dp_per_q2, nonneg),
        num("pa_c3_bar_per_l_min3", "pa_c3", "bar/(L/min)3", dp_per_q3, nonneg),
        num("bt_c1_bar_per_l_min", "bt_c1", "bar/(L/min)", dp_per_q1, nonneg),
        num("bt_c2_bar_per_l_min2", "bt_c2", "bar/(L/min)2", dp_per_q2, nonneg),
        num("bt_c3_bar_per_l_min3", "bt_c3", "bar/(L/min)3", dp_per_q3, nonneg), text("source")}},
      {"relief_valves",
       {text("id"), plain("ng"), num("max_pressure_bar", "max_pressure", "bar", dim::pressure),
        num("max_flow_l_min", "max_flow", "L/min", dim::volume_flow), text("source")}},
      {"filters",
       {text("id"), num("max_flow_l_min", "max_flow", "L/min", dim::volume_flow),
        num("filtration_um", "filtration", "um", dim::length),
        num("loss_coefficient_bar_s2_m6", "loss_coefficient", "bar/(m3/s)2", dim::loss_coefficient),
        num("max_pressure_bar", "max_pressure", "bar", dim::pressure), text("source")}},
      {"pipes",
       {text("id"), nominal("dn_mm", "dn", "mm", dim::length),
        num("outer_diameter_mm", "outer_diameter", "mm", dim::length),
        num("inner_diameter_mm", "inner_diameter", "mm", dim::length),
        num("max_pressure_bar", "max_pressure", "bar", dim::pressure),
        num("elastic_modulus_gpa", "elastic_modulus", "GPa", dim::pressure), text("source")}},
  };
  return s;
}

}  // namespace

std::string record_family(const std::string& family) {
  static const std::map<std::string, std::string> shared = {{"tubes", "pipes"},
                                                            {"hoses", "pipes"},
                                                            {"loop_relief_valves", "relief_valves"},
                                                            {"charge_relief_valves", "relief_valves"},
                                                            {"check_valves", "relief_valves"},
                                                            {"charge_filters", "filters"}};
  const auto it = shared.find(family);
  return it == shared.end() ? family : it->second;
}

const std::vector<column_spec>& family_columns(const std::string& family) {
  const auto it = schemas().find(record_family(family));
  HSTCAD_CHECK(it != schemas().end(), "unknown catalogue family " + family);
  return it->second;
}

const column_spec* find_column(const std::string& family, const std::string& header) {
  for (const auto& c : family_columns(family))
    if (c.name == header) return &c;
  return nullptr;
}

namespace {

/// The cells of one row, validated against the schema, with SI values for numbers.
struct checked_row {
  int line = 0;
  std::map<std::string, std::string> text;
  std::map<std::string, std::optional<double>> si;
  std::string get(const std::string& c) const { return text.at(c); }
  double num(const std::string& c) const { return si.at(c).value_or(0.0); }
  std::optional<double> maybe(const std::string& c) const { return si.at(c); }
};

std::vector<checked_row> check_table(const csv_table& t, const std::vector<column_spec>& schema,
                                     problem_list& problems) {
  std::vector<std::string> names;
  names.reserve(schema.size());
  for (const auto& c : schema) names.push_back(c.name);
  // Header: every column known, none missing, none twice.
  std::map<std::string, std::size_t> index;
  const std::size_t before = problems.size();
  for (std::size_t i = 0; i < t.header.cells.size(); ++i) {
    const auto& h = t.header.cells[i];
    if (h.empty()) {
      problems.add({t.path, t.header.line, 0}, fmt::format("column {}", i + 1), "\"\"",
                   "empty column name (a stray comma in the header?)");
      continue;
    }
    bool known = false;
    for (const auto& n : names) known = known || n == h;
    if (!known) {
      const auto hint = closest_match(h, names);
      problems.add(
          {t.path, t.header.line, 0}, h, "",
          hint.empty() ? "unknown column" : fmt::format("unknown column; did you mean \"{}\"?", hint));
    } else if (index.count(h)) {
      problems.add({t.path, t.header.line, 0}, h, "", "column appears twice");
    } else {
      index[h] = i;
    }
  }
  for (const auto& n : names)
    if (!index.count(n)) problems.add({t.path, t.header.line, 0}, n, "", "missing column");
  if (problems.size() != before) return {};  // without a sound header no cell can be read
  if (t.rows.empty()) problems.add({t.path, t.header.line, 0}, "", "", "the family has no rows");

  std::vector<checked_row> out;
  std::set<std::string> ids;
  for (const auto& r : t.rows) {
    checked_row row;
    row.line = r.line;
    if (r.cells.size() != t.header.cells.size()) {
      problems.add({t.path, r.line, 0}, "", "",
                   fmt::format("row has {} cells, the header has {}", r.cells.size(), t.header.cells.size()));
      continue;
    }
    bool ok = true;
    for (const auto& c : schema) {
      const std::string& cell = r.cells[index.at(c.name)];
      row.text[c.name] = cell;
      const auto bad = [&](const std::string& rule) {
        problems.add({t.path, r.line, 0}, c.name, cell.empty() ? "\"\"" : cell, rule);
        ok = false;
      };
      switch (c.kind) {
        case column_kind::text:
          if (cell.empty()) bad("must not be empty");
          // The dossier prints the id on one line, in headings and table cells (issue 25: a
          // 120-character id made every dossier fail with a message about the template).
          if (c.name == "id" && code_points(cell) > max_id_length)
            bad(fmt::format("an id is at most {} characters (this one has {})", max_id_length,
                            code_points(cell)));
          break;
        case column_kind::word: {
          bool known = false;
          for (const auto& w : c.words) known = known || w == cell;
          if (!known) {
            const auto hint = closest_match(cell, c.words);
            bad(fmt::format("unknown word; accepted: {}{}", quoted_list(c.words),
                            hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint)));
          }
          break;
        }
        case column_kind::number:
        case column_kind::optional_number: {
          if (cell.empty()) {
            if (c.kind == column_kind::number) bad("must be a number");
            row.si[c.name] = std::nullopt;
            break;
          }
          const auto v = parse_number(cell);
          if (!v) {
            bad("not a number");
            break;
          }
          if (c.rule == value_rule::positive && !(*v > 0)) bad("must be greater than zero");
          if (c.rule == value_rule::nonnegative && *v < 0) bad("must not be negative");
          if (c.rule == value_rule::efficiency && !(*v > 0 && *v <= 1))
            bad("an efficiency must lie in (0, 1]");
          // 1e-310 A passed "> 0" and made the design divide to infinity: no rating is so small.
          if (*v != 0 && std::abs(*v) < smallest_cell)
            bad(fmt::format(
                "a value other than 0 must be at least {:g} in the column's unit (a smaller one is not "
                "physical)",
                smallest_cell));
          const double si = c.unit.empty() || c.nominal ? *v : units::to_si(*v, c.unit, c.dims);
          if (!std::isfinite(si)) bad("out of range once converted to SI");
          row.si[c.name] = si;
          break;
        }
      }
    }
    if (!row.get("id").empty() && !ids.insert(row.get("id")).second) {
      problems.add({t.path, r.line, 0}, "id", row.get("id"), "duplicate id");
      ok = false;
    }
    if (ok) out.push_back(std::move(row));
  }
  return out;
}

row_origin origin_of(const csv_table& t, const checked_row& r) {
  return {t.path, r.line, r.get("source")};
}

/// The vector a family of relief-valve, filter or pipe records fills.
template <class T>
std::vector<T>& target(const std::string& family, library& lib);
template <>
std::vector<relief_valve>& target(const std::string& family, library& lib) {
  return family == "loop_relief_valves"     ? lib.loop_relief_valves
         : family == "charge_relief_valves" ? lib.charge_relief_valves
         : family == "check_valves"         ? lib.check_valves
                                            : lib.relief_valves;
}
template <>
std::vector<filter>& target(const std::string& family, library& lib) {
  return family == "charge_filters" ? lib.charge_filters : lib.filters;
}
template <>
std::vector<pipe>& target(const std::string& family, library& lib) {
  return family == "tubes" ? lib.tubes : family == "hoses" ? lib.hoses : lib.pipes;
}

void fill(const std::string& named, const csv_table& t, const std::vector<checked_row>& rows, library& lib,
          problem_list& problems) {
  const std::string family = record_family(named);
  for (const auto& r : rows) {
    const auto at = [&](const std::string&) { return location{t.path, r.line, 0}; };
    if (family == "cylinders") {
      cylinder c{r.get("id"),
                 *parse_cylinder_type(r.get("type")),
                 r.num("piston_diameter_mm"),
                 r.num("rod_diameter_mm"),
                 r.num("max_stroke_mm"),
                 r.num("max_pressure_bar"),
                 origin_of(t, r)};
      if (c.D_r >= c.D_p)
        problems.add(at("rod_diameter_mm"), "rod_diameter_mm", r.get("rod_diameter_mm"),
                     "the rod must be thinner than the piston (" + r.get("piston_diameter_mm") + " mm)");
      lib.cylinders.push_back(std::move(c));
    } else if (family == "motors") {
      lib.motors.push_back({r.get("id"), *parse_motor_type(r.get("type")), r.num("displacement_cm3_rev"),
                            r.num("max_speed_rpm"), r.num("max_pressure_bar"), r.num("inertia_kg_m2"),
                            r.num("mechanical_efficiency"), r.num("volumetric_efficiency"), origin_of(t, r)});
    } else if (family == "pumps") {
      pump p{r.get("id"),
             *parse_pump_type(r.get("type")),
             *parse_pump_control(r.get("control")),
             *parse_pump_construction(r.get("construction")),
             r.num("displacement_cm3_rev"),
             r.num("max_speed_rpm"),
             r.num("max_pressure_bar"),
             r.num("volumetric_efficiency"),
             r.num("mechanical_efficiency"),
             std::nullopt,
             origin_of(t, r)};
      const std::vector<std::string> ctrl_cols = {"max_swivel_angle_deg", "control_current_min_a",
                                                  "control_current_max_a", "min_swivel_time_s"};
      if (p.control == pump_control::variable) {
        bool all = true;
        for (const auto& c : ctrl_cols)
          if (!r.maybe(c)) {
            problems.add(at(c), c, "\"\"", "a variable pump needs this value (Appendix B)");
            all = false;
          }
        if (all) {
          p.ctrl = pump_control_data{r.num("max_swivel_angle_deg"), r.num("control_current_min_a"),
                                     r.num("control_current_max_a"), r.num("min_swivel_time_s")};
          if (p.ctrl->I_max <= p.ctrl->I_0)
            problems.add(at("control_current_max_a"), "control_current_max_a", r.get("control_current_max_a"),
                         "must exceed control_current_min_a (" + r.get("control_current_min_a") + " A)");
          if (p.ctrl->phi_max >= 3.14159265358979 / 2)
            problems.add(at("max_swivel_angle_deg"), "max_swivel_angle_deg", r.get("max_swivel_angle_deg"),
                         "a swivel angle must be below 90 deg");
        }
      } else {
        for (const auto& c : ctrl_cols)
          if (r.maybe(c)) problems.add(at(c), c, r.get(c), "must be empty for a fixed pump");
      }
      const bool axial = p.type == pump_type::axial_piston;
      if (axial && p.construction == pump_construction::none)
        problems.add(at("construction"), "construction", r.get("construction"),
                     "an axial piston pump is \"swash_plate\" or \"bent_axis\"");
      if (!axial && p.construction != pump_construction::none)
        problems.add(at("construction"), "construction", r.get("construction"),
                     "only axial piston pumps have a construction; use \"none\"");
      if (p.type == pump_type::gear && p.control == pump_control::variable)
        problems.add(at("control"), "control", r.get("control"),
                     "gear pumps are fixed-displacement (§2.3.3)");
      lib.pumps.push_back(std::move(p));
    } else if (family == "directional_valves") {
      lib.directional_valves.push_back({r.get("id"), r.num("ng"), r.num("max_pressure_bar"),
                                        r.num("max_flow_l_min"),
                                        cubic_fit{r.num("pa_c1_bar_per_l_min"), r.num("pa_c2_bar_per_l_min2"),
                                                  r.num("pa_c3_bar_per_l_min3")},
                                        cubic_fit{r.num("bt_c1_bar_per_l_min"), r.num("bt_c2_bar_per_l_min2"),
                                                  r.num("bt_c3_bar_per_l_min3")},
                                        origin_of(t, r)});
    } else if (family == "relief_valves") {
      target<relief_valve>(named, lib)
          .push_back({r.get("id"), r.num("ng"), r.num("max_pressure_bar"), r.num("max_flow_l_min"),
                      origin_of(t, r)});
    } else if (family == "filters") {
      target<filter>(named, lib)
          .push_back({r.get("id"), r.num("max_flow_l_min"), r.num("filtration_um"),
                      r.num("loss_coefficient_bar_s2_m6"), r.num("max_pressure_bar"), origin_of(t, r)});
    } else if (family == "pipes") {
      pipe p{r.get("id"),
             r.num("dn_mm"),
             r.num("outer_diameter_mm"),
             r.num("inner_diameter_mm"),
             r.num("max_pressure_bar"),
             r.num("elastic_modulus_gpa"),
             origin_of(t, r)};
      if (p.ID >= p.OD)
        problems.add(at("inner_diameter_mm"), "inner_diameter_mm", r.get("inner_diameter_mm"),
                     "must be smaller than outer_diameter_mm (" + r.get("outer_diameter_mm") + ")");
      target<pipe>(named, lib).push_back(std::move(p));
    }
  }
}

void load_table(const std::string& family, const csv_table& t, library& lib, problem_list& problems) {
  const auto& schema = schemas().at(record_family(family));
  const auto rows = check_table(t, schema, problems);
  fill(family, t, rows, lib, problems);
}

}  // namespace

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = {
      "cylinders", "motors", "pumps", "directional_valves", "relief_valves", "filters", "pipes",
      // the charged loop's (issue 20)
      "tubes", "hoses", "loop_relief_valves", "charge_relief_valves", "check_valves", "charge_filters"};
  return names;
}

void load_family(const std::string& family, const std::string& text, const std::string& path, library& into) {
  HSTCAD_CHECK(schemas().count(record_family(family)) == 1, "unknown family " + family);
  problem_list problems;
  load_table(family, parse_csv(text, path), into, problems);
  problems.throw_if_any();
}

library load_library(const std::string& dir) {
  namespace fs = std::filesystem;
  library lib;
  lib.dir = dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_input({dir, 0, 0}, "", "", "the catalogue directory does not exist");
  problem_list problems;
  for (const auto& family : family_names()) {
    const std::string path = (fs::path(dir) / (family + ".csv")).string();
    lib.files.push_back(path);
    lib.file_sha256.emplace_back();
    try {
      const csv_table table = read_csv(path);
      lib.file_sha256.back() = table.sha256;
      load_table(family, table, lib, problems);
    } catch (const input_error& e) {
      for (const auto& p : e.problems()) problems.add(p.where, p.field, p.value, p.rule);
    }
  }
  problems.throw_if_any();
  return lib;
}

}  // namespace hstcad::catalogue
