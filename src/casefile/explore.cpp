// The [explore] table of a case file (docs/case-format.md#explore): the lists of what an
// exploration may vary, read with the same reader, units and problem messages as the rest of the
// case, and the limit on the number of combinations, refused before any is designed.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "casefile/readers.hpp"
#include "core/strings.hpp"
#include "units/units.hpp"

namespace hstcad {

std::string alternative_text(const case_file& c, const alternative_choice& a, const std::string& comment) {
  toml::table t = toml_reading::parse_toml(c.text, c.path, "a TOML case file");
  t.erase("explore");
  const auto exact = [](double v) { return fmt::format("{}", v); };  // the shortest exact form
  if (auto* cs = t["case"].as_table()) {
    cs->insert_or_assign("title", a.title);
    cs->insert_or_assign("system_pressure", exact(a.p_s / 1e5) + " bar");
  }
  if (a.motor)
    if (auto* act = t["actuator"].as_table()) act->insert_or_assign("type", to_string(*a.motor));
  if (c.rot) {
    t.erase("reductor");
    if (a.drive)
      t.insert_or_assign("reductor", toml::table{{"ratio", a.drive->N},
                                                 {"inertia_load_side", exact(a.drive->J_r1) + " kg*m2"},
                                                 {"inertia_motor_side", exact(a.drive->J_r2) + " kg*m2"},
                                                 {"viscous_friction", exact(a.drive->B_r) + " N*m*s/rad"},
                                                 {"dry_friction", exact(a.drive->M_fr) + " N*m"}});
  }
  if (auto* pu = t["pump"].as_table()) {
    pu->insert_or_assign("type", to_string(a.pump.type));
    if (a.pump.construction == pump_construction::none)
      pu->erase("construction");
    else
      pu->insert_or_assign("construction", to_string(a.pump.construction));
  }
  std::ostringstream os;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
  os << "\n" << toml::toml_formatter{t} << "\n";
  return os.str();
}

const std::string& explore_criterion_key(explore_criterion c) {
  static const std::array<std::string, explore_criterion_count> keys = {
      "shaft_power",
      "overall_efficiency",
      "installed_displacement",
      "rule_margin",
      "damping_uncompensated",
      "damping_compensated",
      "overshoot_uncompensated",
      "overshoot_compensated",
      "relief_energy_uncompensated",
      "relief_energy_compensated",
      "speed_droop_compensated",
      "ls_overshoot_uncompensated",
      "ls_overshoot_compensated",
      "ls_relief_energy_uncompensated",
      "ls_relief_energy_compensated",
  };
  return keys.at(static_cast<std::size_t>(c));
}

std::vector<std::string> words_explore_criterion() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < explore_criterion_count; ++i)
    out.push_back(explore_criterion_key(static_cast<explore_criterion>(i)));
  return out;
}

std::vector<std::string> default_explore_criteria() {
  return {"shaft_power", "installed_displacement", "damping_uncompensated", "overshoot_compensated"};
}

std::size_t explore_request::alternatives() const {
  std::size_t n = 1;
  for (const std::size_t k : {motor_types.size(), drives.size(), pumps.size(), system_pressures.size()}) {
    const std::size_t m = std::max<std::size_t>(k, 1);
    if (n > SIZE_MAX / m) return SIZE_MAX;  // saturates: only compared with max_alternatives
    n *= m;
  }
  return n;
}

namespace casefile_detail {

namespace {

using namespace toml_reading;
namespace dim = units::dim;

constexpr double bar = 1e5;

struct word_at {
  std::string text;
  location where;
};

/// The strings of the array `key` of [explore], each with its place: a problem for a key that is
/// not a non-empty array of strings, for an element outside `words` (when given) and for an
/// element written twice.
std::vector<word_at> string_list(reader& r, const toml::table& t, const std::string& key,
                                 const std::string& path, const std::vector<std::string>& words,
                                 problem_list& p) {
  std::vector<word_at> out;
  if (!r.has(key)) return out;
  const toml::node* n = t.get(key);
  const toml::array* arr = n->as_array();
  if (!arr || arr->empty()) {
    p.add(r.where(key), r.field(key), "",
          words.empty() ? "expected a non-empty array of strings"
                        : "expected a non-empty array of " + quoted_list(words));
    return out;
  }
  for (const auto& e : *arr) {
    const location at = loc(path, e.source());
    const auto s = e.value<std::string>();
    if (!e.is_string() || !s) {
      p.add(at, r.field(key), "", "expected a string");
      continue;
    }
    if (!words.empty() && std::find(words.begin(), words.end(), *s) == words.end()) {
      const auto hint = closest_match(*s, words);
      p.add(at, r.field(key), "\"" + *s + "\"",
            fmt::format("unknown word; accepted: {}{}", quoted_list(words),
                        hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint)));
      continue;
    }
    if (std::any_of(out.begin(), out.end(), [&](const word_at& w) { return w.text == *s; })) {
      p.add(at, r.field(key), "\"" + *s + "\"", "listed twice; each alternative is tried once");
      continue;
    }
    out.push_back({*s, at});
  }
  return out;
}

void read_pumps(reader& r, const toml::table& t, case_file& c, problem_list& p) {
  auto& X = c.explore;
  const auto types = string_list(r, t, "pump_types", c.path, words_pump_type(), p);
  const auto cons = string_list(r, t, "pump_constructions", c.path, {"swash_plate", "bent_axis"}, p);
  if (types.empty() && cons.empty()) return;
  // The case's own pump type where only the constructions vary.
  std::vector<pump_type> ts;
  ts.reserve(types.size() + 1);
  for (const auto& w : types) ts.push_back(*parse_pump_type(w.text));
  if (types.empty()) ts.push_back(c.pump.type);
  bool any_axial = false;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts[i] == pump_type::gear && c.pump.control == pump_control::variable)
      p.add(types[i].where, "explore.pump_types", "\"gear\"",
            "gear pumps are fixed-displacement (§2.3.3) and this case's pump.control is \"variable\"");
    if (ts[i] != pump_type::axial_piston) {
      X.pumps.push_back({ts[i], pump_construction::none});
      continue;
    }
    any_axial = true;
    if (cons.empty() && c.pump.construction == pump_construction::none)
      p.add(types[i].where, "explore.pump_types", "\"axial_piston\"",
            "an axial piston pump needs a construction and the case's pump has none: give "
            "explore.pump_constructions");
    if (cons.empty()) X.pumps.push_back({ts[i], c.pump.construction});
    for (const auto& w : cons) X.pumps.push_back({ts[i], *parse_pump_construction(w.text)});
  }
  if (!cons.empty() && !any_axial)
    p.add(r.where("pump_constructions"), "explore.pump_constructions", "",
          "only an axial piston pump has a construction; no pump type of this exploration is axial_piston");
}

void read_drives(reader& r, const toml::table& t, case_file& c, problem_list& p) {
  auto& X = c.explore;
  bool direct = true, direct_false = false;  // plain flags: GCC 12 misreads an optional<bool> here
  if (r.has("direct_drive")) {
    if (const auto v = t.get("direct_drive")->value<bool>()) {
      direct = *v;
      direct_false = !*v;
    } else {
      p.add(r.where("direct_drive"), "explore.direct_drive", "", "expected true or false");
    }
  }
  const bool reductors = r.has("reductor");
  if (!r.has("direct_drive") && !reductors) return;
  if (direct) X.drives.push_back(std::nullopt);
  if (!reductors) {
    // direct_drive = false and no reductor leaves no drive: said, not explored as the direct drive
    // (the drive list empty meant "as in the case").
    if (direct_false)
      p.add(r.where("direct_drive"), "explore.direct_drive", "false",
            "leaves no drive to explore: give [[explore.reductor]] entries, or direct_drive = true");
    return;
  }
  const toml::node* n = t.get("reductor");
  const toml::array* arr = n->as_array();
  if (!arr || !arr->is_array_of_tables() || arr->empty()) {
    p.add(loc(c.path, n->source()), "explore.reductor", "",
          "expected an array of tables [[explore.reductor]]");
    return;
  }
  std::size_t i = 0;
  for (const auto& e : *arr) {
    reader rr(*e.as_table(), fmt::format("explore.reductor[{}]", i++), c.path, p);
    if (const auto red = read_reductor_keys(rr)) X.drives.push_back(*red);
    rr.finish();
  }
}

}  // namespace

void read_explore(reader& top, case_file& c, problem_list& p) {
  const toml::table* t = top.table("explore", false);
  if (!t) return;
  auto& X = c.explore;
  X.present = true;
  // Not remembered in c.given: the requirements page shows the case as designed, not the lists.
  reader r(*t, "explore", c.path, p);
  X.where = r.where();
  const std::size_t before = p.size();
  if (c.actuator == actuator_kind::motor) {
    for (const auto& w : string_list(r, *t, "motor_types", c.path, words_motor_type(), p))
      X.motor_types.push_back(*parse_motor_type(w.text));
    read_drives(r, *t, c, p);
  } else {
    for (const char* key : {"motor_types", "direct_drive", "reductor"})
      r.forbid(key, "a cylinder case has no motor nor reductor to vary");
  }
  read_pumps(r, *t, c, p);
  const range pr = closed(1 * bar, 1000 * bar, "bar", bar);  // as case.system_pressure
  for (const auto& w : string_list(r, *t, "system_pressures", c.path, {}, p)) {
    try {
      const double v = units::parse_quantity(w.text, dim::pressure).si;
      if (!inside(pr, v))
        p.add(w.where, "explore.system_pressures", "\"" + w.text + "\"", describe(pr, v));
      else
        X.system_pressures.push_back(v);
    } catch (const units::parse_error& e) {
      p.add(w.where, "explore.system_pressures", "\"" + w.text + "\"", e.what());
    }
  }
  for (const auto& w : string_list(r, *t, "criteria", c.path, words_explore_criterion(), p))
    X.criteria.push_back(w.text);
  r.finish();
  // Refused before any work: a table of a thousand entries per list would ask for 10¹² designs.
  if (p.size() == before && X.alternatives() > max_alternatives)
    p.add(X.where, "explore", fmt::format("{} alternatives", X.alternatives()),
          fmt::format("an exploration has at most {} alternatives (the product of the lengths of its lists)",
                      max_alternatives));
}

}  // namespace casefile_detail

}  // namespace hstcad
