#include "casefile/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "casefile/readers.hpp"
#include "core/files.hpp"
#include "core/strings.hpp"
#include "toml/reader.hpp"
#include "units/display.hpp"
#include "units/units.hpp"

namespace hstcad {

std::string to_string(line_id id) {
  switch (id) {
    case line_id::suction:
      return "suction";
    case line_id::delivery:
      return "delivery";
    case line_id::line_a:
      return "line_a";
    case line_id::line_b:
      return "line_b";
    case line_id::ret:
      return "return";
    case line_id::drain:
      return "drain";
  }
  return "?";
}

std::string to_string(loop_layout v) {
  return v == loop_layout::charged ? "charged" : "thesis";
}

std::optional<loop_layout> parse_loop_layout(std::string_view s) {
  if (s == "thesis") return loop_layout::thesis;
  if (s == "charged") return loop_layout::charged;
  return std::nullopt;
}

std::vector<std::string> words_loop_layout() {
  return {"thesis", "charged"};
}

namespace {

using namespace toml_reading;
namespace dim = units::dim;

using units::display::bar;
using units::display::cSt;
using units::display::lpm;
using units::display::rpm;
using units::display::um;

/// The longest title-block text [case] accepts, in characters.
constexpr std::size_t max_title_block_chars = 100;

/// A title-block text of [case] (project, designer, checker, revision): if given, a string that
/// is not blank, of at most max_title_block_chars characters, without control characters.
std::string title_block_text(reader& r, const std::string& key, problem_list& p) {
  // A control character is refused by the reader itself, as in every text (core is_control).
  const auto v = r.text(key, {}, false);
  if (!v) return "";
  const std::size_t chars = code_points(*v);
  const auto bad = [&](const std::string& rule) {
    p.add(r.where(key), r.field(key), quoted_for_message(*v), rule);
    return std::string();
  };
  if (trim(*v).empty()) return bad("must not be empty or blank; leave the key out to use the template's");
  if (chars > max_title_block_chars)
    return bad(fmt::format("too long: {} characters, at most {} are allowed", chars, max_title_block_chars));
  return *v;
}

void read_cylinder(reader& load, reader& actuator, case_file& c) {
  cylinder_load cl;
  if (auto t = actuator.text("type", words_cylinder_type())) cl.type = *parse_cylinder_type(*t);
  const bool all = casefile_detail::read_parameters(load, casefile::cylinder_load_parameters(), cl);
  for (const char* key : {"torque", "speed", "inertia", "viscous_friction", "dry_friction"})
    load.forbid(key,
                "a cylinder load has force, friction_factor, velocity and stroke; this key is for a motor");
  if (all) c.cyl = cl;
}

void read_motor(reader& load, reader& actuator, reader& top, case_file& c, problem_list& p) {
  rotational_load rl;
  if (auto t = actuator.text("type", words_motor_type())) rl.type = *parse_motor_type(*t);
  const bool all = casefile_detail::read_parameters(load, casefile::motor_load_parameters(), rl);
  for (const char* key : {"force", "friction_factor", "velocity", "stroke"})
    load.forbid(key,
                "a motor load has torque, speed, inertia, viscous_friction and dry_friction; this key is for "
                "a cylinder");
  if (const auto* rt = top.table("reductor", false)) {
    reader r(*rt, "reductor", c, p);
    rl.red = casefile_detail::read_reductor_keys(r).value_or(reductor{});
    r.finish();
  }
  if (all) {
    if (rl.M_l + rl.M_fl <= 0 && rl.B_l <= 0)
      p.add(load.where("torque"), load.field("torque"), "0 N*m",
            "the load has no torque, dry friction nor viscous friction: nothing to design for");
    c.rot = rl;
  }
}

/// Whether a line must, must not, or may be given (when the circuit word was not understood).
enum class want { yes, no, maybe };

void read_line(reader& layout, const std::string& key, line_id id, want wanted, case_file& c,
               problem_list& p) {
  if (wanted == want::no) {
    layout.forbid(key, c.circuit == circuit_kind::closed
                           ? "a closed circuit has no directional valve and so no line A or B (Fig. 3.2)"
                           : "not used in this circuit");
    return;
  }
  const toml::table* t = layout.table(key, wanted == want::yes);
  if (!t) return;
  reader r(*t, layout.field(key), c, p);
  auto L = r.quantity("length", dim::length, positive_up_to(1000, "m"));
  auto nT = r.count("t_joints", 0, 100);
  auto nL = r.count("l_joints", 0, 100);
  r.finish();
  if (L && nT && nL) c.lines[static_cast<int>(id)] = {true, *L, *nT, *nL};
}

/// [rules]: the rows of casefile::rules_parameters(). A key of the charged loop is read only in a
/// charged loop (docs/case-format.md#the-charged-loop); in any other case each one given is an error.
void read_rules(reader& rules, const case_file& c, design_rules& d) {
  for (const auto& row : casefile::rules_parameters()) {
    if (row.charged_only && c.loop != loop_layout::charged)
      rules.forbid(row.key, "belongs to the charged loop (case.loop = \"charged\" in a closed circuit)");
    else
      casefile_detail::read_parameter(rules, row, d);
  }
  rules.finish();
}

/// "10 %" (a share of a basis) or an absolute quantity of dimension `d`.
std::optional<step_amount> read_step(reader& r, const std::string& key, const units::dimension& d,
                                     problem_list& p) {
  if (!r.has(key)) return std::nullopt;
  const location at = r.where(key);
  const auto text = r.text(key);
  if (!text) return std::nullopt;
  std::string why;
  auto a = casefile_detail::parse_step_text(*text, d, why);
  if (!a) p.add(at, r.field(key), "\"" + std::string(trim(*text)) + "\"", why);
  return a;
}

void read_large_signal(reader& dyn, case_file& c, problem_list& p) {
  const toml::table* t = dyn.table("large_signal", false);
  if (!t) return;
  auto& L = c.dynamics.large_signal;
  L.present = true;
  reader r(*t, "dynamics.large_signal", c, p);
  L.where = r.where();
  for (const auto& row : casefile::large_signal_parameters()) casefile_detail::read_parameter(r, row, L);
  {
    // Both absolute; the released gas must lie between the vapour pressure and the ambient.
    const double p_v = L.vapour_pressure.value_or(0.01 * c.rules.p_atm);
    const double p_g = L.gas_release_pressure.value_or(0.3 * c.rules.p_atm);
    if ((L.vapour_pressure || L.gas_release_pressure) && !(p_v < p_g))
      p.add(r.where(L.gas_release_pressure ? "gas_release_pressure" : "vapour_pressure"),
            "dynamics.large_signal.gas_release_pressure", fmt::format("{} bar", short_number(p_g / bar)),
            fmt::format("the gas-release pressure (absolute) must lie above the vapour pressure, {} bar",
                        short_number(p_v / bar)));
  }
  r.finish();
}

void read_dynamics(reader& top, case_file& c, problem_list& p) {
  const toml::table* t = top.table("dynamics", false);
  if (!t) return;
  auto& D = c.dynamics;
  D.present = true;
  reader r(*t, "dynamics", c, p);
  D.where = r.where();
  for (const auto& row : casefile::dynamics_parameters()) casefile_detail::read_parameter(r, row, D);
  if (D.target_damping && D.K_p)
    p.add(r.where("target_damping"), "dynamics.target_damping", short_number(*D.target_damping),
          "give either kp or target_damping, not both");

  r.has("scenario");
  if (const toml::node* n = t->get("scenario")) {
    const toml::array* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      p.add(loc(c.path, n->source()), "dynamics.scenario", "",
            "expected an array of tables [[dynamics.scenario]]");
    } else if (arr->size() > max_scenarios) {
      // Refused before any is read: each scenario costs a run, its plots and its dossier pages.
      p.add(loc(c.path, n->source()), "dynamics.scenario", fmt::format("{} scenarios", arr->size()),
            fmt::format("a case has at most {} scenarios", max_scenarios));
    } else {
      std::size_t i = 0;
      for (const auto& e : *arr) {
        const toml::table& st = *e.as_table();
        reader sr(st, fmt::format("dynamics.scenario[{}]", i++), c, p);
        scenario_request s;
        s.where = sr.where();
        s.name = sr.text("name").value_or("");
        s.current = read_step(sr, "current", dim::current, p);
        s.torque = read_step(sr, "torque", dim::torque, p);
        s.duration = sr.quantity("duration", dim::time, positive_up_to(3600, "s"), false);
        s.reactive = sr.text("load", {"active", "reactive"}, false).value_or("active") == "reactive";
        if (s.reactive && s.torque && s.torque->value < 0)
          p.add(
              sr.where("torque"), sr.field("torque"),
              s.torque->percent ? fmt::format("{} %", short_number(s.torque->value))
                                : fmt::format("{} N*m", short_number(s.torque->value)),
              "a reactive torque step opposes the motion and is given as its size: it must be at least zero "
              "(an overrunning load is active: load = \"active\")");
        if (!sr.has("current") && !sr.has("torque"))
          p.add(s.where, sr.field("current"), "", "a scenario needs a step in current, torque or both");
        casefile_detail::read_models(sr, st, c, p, s.uncompensated, s.compensated);
        sr.finish();
        for (const auto& other : D.scenarios)
          if (other.name == s.name && !s.name.empty())
            p.add(s.where, sr.field("name"), "\"" + s.name + "\"", "another scenario has this name");
        D.scenarios.push_back(std::move(s));
      }
    }
  }
  r.has("cycle");
  if (const toml::node* n = t->get("cycle")) casefile_detail::read_cycles(*n, c, p);
  if (const toml::table* sc = r.table("speed_control", false)) {
    auto& S = D.speed_control;
    S.present = true;
    reader sr(*sc, "dynamics.speed_control", c, p);
    S.where = sr.where();
    casefile_detail::read_parameters(sr, casefile::speed_control_parameters(), S);
    // The target: a crossover or a closed-loop bandwidth, one of the two.
    if (sr.has("crossover") == sr.has("bandwidth"))
      p.add(S.where, sr.field(sr.has("crossover") ? "bandwidth" : "crossover"), "",
            sr.has("crossover")
                ? "the loop's target is its crossover or its closed-loop bandwidth, not both"
                : "the loop needs its target: a crossover (e.g. \"3 rad/s\") or a closed-loop "
                  "bandwidth");
    sr.finish();
  }
  read_large_signal(r, c, p);
  r.finish();
}

/// [case]; whether its circuit word was understood (an unknown one makes the line set unknown).
bool read_case_table(reader& top, case_file& c, problem_list& p) {
  bool circuit_known = false;
  if (const auto* t = top.table("case")) {
    reader r(*t, "case", c, p);
    c.title = r.text("title", {}, false).value_or("");
    if (auto d = r.text("date", {}, false)) {
      // An ISO date (YYYY-MM-DD) for the dossier's title block: documents are dated by their inputs.
      const bool iso = is_iso_date(*d);
      if (!iso)
        p.add(r.where("date"), "case.date", "\"" + *d + "\"", "expected an ISO date such as \"2026-12-14\"");
      else
        c.date = *d;
    }
    c.job = r.text("job", {}, false).value_or("");
    c.project = title_block_text(r, "project", p);
    c.designer = title_block_text(r, "designer", p);
    c.checker = title_block_text(r, "checker", p);
    c.revision = title_block_text(r, "revision", p);
    if (auto v = r.text("circuit", words_circuit_kind())) {
      c.circuit = *parse_circuit_kind(*v);
      circuit_known = true;
    }
    if (auto v =
            r.quantity("system_pressure", dim::pressure, closed(1 * bar, 1000 * bar, bar.symbol, bar.scale)))
      c.p_s = *v;
    if (r.has("loop")) {
      // The loop layout belongs to a closed circuit; an open circuit has a directional valve instead.
      if (circuit_known && c.circuit == circuit_kind::open)
        r.forbid("loop",
                 "a loop layout belongs to a closed circuit (circuit = \"closed\"); an open circuit "
                 "has none");
      else if (auto v = r.text("loop", words_loop_layout(), false))
        c.loop = *parse_loop_layout(*v);
    }
    r.finish();
  }

  return circuit_known;
}

/// [actuator] and [load] (and [reductor] for a motor).
void read_actuator_and_load(reader& top, case_file& c, problem_list& p) {
  const toml::table* at = top.table("actuator");
  const toml::table* lt = top.table("load");
  if (at && lt) {
    reader actuator(*at, "actuator", c, p);
    reader load(*lt, "load", c, p);
    const auto k = actuator.text("kind", words_actuator_kind());
    if (!k) {
      actuator.ignore_rest();
      load.ignore_rest();
      top.has("reductor");
    } else {
      c.actuator = *parse_actuator_kind(*k);
      if (c.actuator == actuator_kind::cylinder) {
        read_cylinder(load, actuator, c);
        top.forbid("reductor", "a reductor drives a rotational load; this case has a cylinder");
        if (c.circuit == circuit_kind::closed)
          p.add(actuator.where("kind"), "actuator.kind", "\"cylinder\"",
                "a closed HST circuit drives a motor (§2.2.4); use circuit = \"open\" for a cylinder");
      } else {
        read_motor(load, actuator, top, c, p);
      }
    }
    actuator.finish();
    load.finish();
  }
}

/// [pump].
void read_pump(reader& top, case_file& c, problem_list& p) {
  if (const auto* t = top.table("pump")) {
    reader r(*t, "pump", c, p);
    const auto type = r.text("type", words_pump_type());
    if (type) c.pump.type = *parse_pump_type(*type);
    if (auto v = r.text("control", words_pump_control())) c.pump.control = *parse_pump_control(*v);
    if (!type) {
      r.has("construction");  // cannot tell whether it belongs; the type is the problem
    } else if (c.pump.type == pump_type::axial_piston) {
      if (auto v = r.text("construction", {"swash_plate", "bent_axis"}))
        c.pump.construction = *parse_pump_construction(*v);
    } else {
      r.forbid("construction", "only an axial piston pump has a construction (swash_plate or bent_axis)");
    }
    if (type && c.pump.type == pump_type::gear && c.pump.control == pump_control::variable)
      p.add(r.where("control"), "pump.control", "\"variable\"", "gear pumps are fixed-displacement (§2.3.3)");
    if (auto v =
            r.quantity("speed", dim::rotational_speed, positive_up_to(20000 * rpm, rpm.symbol, rpm.scale)))
      c.pump.n = *v;
    r.finish();
  }
}

/// [oil].
void read_oil(reader& top, case_file& c, problem_list& p) {
  if (const auto* t = top.table("oil")) {
    reader r(*t, "oil", c, p);
    casefile_detail::read_parameters(r, casefile::oil_parameters(), c.oil);
    if (auto v = r.text("viscosity_sweep", {}, false)) {
      try {
        c.sweep = parse_viscosity_sweep(*v, r.where("viscosity_sweep"), "oil.viscosity_sweep");
      } catch (const input_error& e) {
        for (const auto& q : e.problems()) p.add(q.where, q.field, q.value, q.rule);
      }
    }
    casefile_detail::read_viscosity_points(r, *t, c, p);
    r.finish();
  }
}

/// [layout]: the tank height and the lines the circuit has.
void read_layout(reader& top, case_file& c, problem_list& p, bool circuit_known) {
  if (const auto* t = top.table("layout")) {
    reader r(*t, "layout", c, p);
    if (auto v = r.quantity("tank_height", dim::length, closed(-50, 50, "m"))) c.h_tank = *v;
    const want ab = !circuit_known ? want::maybe : c.circuit == circuit_kind::open ? want::yes : want::no;
    read_line(r, "suction", line_id::suction, want::yes, c, p);
    read_line(r, "delivery", line_id::delivery, want::yes, c, p);
    read_line(r, "line_a", line_id::line_a, ab, c, p);
    read_line(r, "line_b", line_id::line_b, ab, c, p);
    read_line(r, "return", line_id::ret, want::yes, c, p);
    if (c.loop == loop_layout::charged)
      read_line(r, "drain", line_id::drain, want::maybe, c, p);
    else
      r.forbid("drain", "only the charged loop has a case drain line (case.loop = \"charged\")");
    r.finish();
  }
}

}  // namespace

namespace casefile_detail {

std::optional<cell_quantity> quantity_cell(const toml::node& n, const units::dimension& d, const location& at,
                                           const std::string& field, const std::string& expected,
                                           problem_list& p) {
  const auto text = n.value<std::string>();
  if (!text) {
    p.add(at, field, "", expected);
    return std::nullopt;
  }
  try {
    return cell_quantity{units::parse_quantity(*text, d).si, *text};
  } catch (const units::parse_error& e) {
    p.add(at, field, "\"" + *text + "\"", e.what());
    return std::nullopt;
  }
}

std::optional<step_amount> parse_step_text(std::string_view text, const units::dimension& d,
                                           std::string& why) {
  const std::string t(trim(text));
  if (!t.empty() && t.back() == '%') {
    const std::string num(trim(t.substr(0, t.size() - 1)));
    char* end = nullptr;
    const double v = std::strtod(num.c_str(), &end);
    if (num.empty() || *end != '\0' || !std::isfinite(v) || std::abs(v) > 1000) {
      why = "a percentage must be a number in [-1000, 1000] followed by %";
      return std::nullopt;
    }
    return step_amount{true, v};
  }
  try {
    const auto q = units::parse_quantity(t, d);
    return step_amount{false, q.si};
  } catch (const units::parse_error& e) {
    why = std::string(e.what()) + "; or a percentage such as \"20 %\"";
    return std::nullopt;
  }
}

void read_models(reader& r, const toml::table& t, const case_file& c, problem_list& p, bool& uncompensated,
                 bool& compensated) {
  if (!r.has("models")) return;
  const toml::node* m = t.get("models");
  const toml::array* ma = m->as_array();
  uncompensated = compensated = false;
  bool ok = ma != nullptr && !ma->empty();
  if (ma)
    for (const auto& w : *ma) {
      const auto word = w.value<std::string>();
      if (word == "uncompensated")
        uncompensated = true;
      else if (word == "compensated")
        compensated = true;
      else
        ok = false;
    }
  if (!ok)
    p.add(loc(c.path, m->source()), r.field("models"), "",
          "expected a non-empty array of \"uncompensated\" and \"compensated\"");
}

std::optional<reductor> read_reductor_keys(reader& r) {
  reductor red;
  if (read_parameters(r, casefile::reductor_parameters(), red)) return red;
  return std::nullopt;
}

}  // namespace casefile_detail

std::string to_string(air_process a) {
  return a == air_process::isothermal ? "isothermal" : "adiabatic";
}

viscosity_sweep parse_viscosity_sweep(const std::string& text, const location& where,
                                      const std::string& field) {
  const auto fail = [&](const std::string& rule) { throw_input(where, field, "\"" + text + "\"", rule); };
  const auto a = text.find(':');
  const auto b = a == std::string::npos ? a : text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos)
    fail("expected \"FROM:TO:COUNT\", e.g. \"20 cSt:100 cSt:9\"");
  viscosity_sweep s;
  try {
    s.from = units::parse_quantity(text.substr(0, a), dim::kinematic_viscosity).si;
    s.to = units::parse_quantity(text.substr(a + 1, b - a - 1), dim::kinematic_viscosity).si;
  } catch (const units::parse_error& e) {
    fail(e.what());
  }
  const std::string n(trim(text.substr(b + 1)));
  char* end = nullptr;
  const long v = std::strtol(n.c_str(), &end, 10);
  if (n.empty() || *end != '\0' || v < 2 || v > 1000) fail("the count must be a whole number in [2, 1000]");
  s.n = static_cast<int>(v);
  const range r = closed(1e-6, 1e-2, cSt.symbol, cSt.scale);
  if (!inside(r, s.from) || !inside(r, s.to)) fail("viscosities " + describe(r));
  if (!(s.to > s.from)) fail("TO must be greater than FROM");
  return s;
}

case_file parse_case(const std::string& text, const std::string& path) {
  case_file c;
  c.path = path;
  c.name = std::filesystem::path(path).stem().string();
  c.text = text;
  const toml::table doc = parse_toml(text, path, "a TOML case file");
  problem_list p;
  reader top(doc, "", c, p);
  const bool circuit_known = read_case_table(top, c, p);
  read_actuator_and_load(top, c, p);
  read_pump(top, c, p);
  read_oil(top, c, p);
  read_layout(top, c, p, circuit_known);

  read_dynamics(top, c, p);
  casefile_detail::read_prime_mover(top, c, p);
  if (c.dynamics.present && c.actuator == actuator_kind::cylinder)
    p.add(c.dynamics.where, "dynamics", "",
          "the dynamic model is of an HST with a motor (ch. IV); a cylinder case has none");
  casefile_detail::read_thermal(top, c, p);

  casefile_detail::read_explore(top, c, p);

  if (const auto* t = top.table("rules", false)) {
    reader r(*t, "rules", c, p);
    read_rules(r, c, c.rules);
  }
  top.finish();
  p.throw_if_any();
  return c;
}

case_file read_case(const std::string& path) {
  constexpr std::uintmax_t max_size = 1 << 20;  // 1 MiB: a case is a page of text
  const std::string text = read_input_file(path, "case file", max_size);
  if (trim(text).empty()) throw_input({path, 0, 0}, "", "", "the case file is empty");
  return parse_case(text, path);
}

}  // namespace hstcad
