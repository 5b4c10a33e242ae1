#include "report/assemble.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include "core/strings.hpp"
#include "design/geometry.hpp"
#include "report/cells.hpp"
#include "report/plot_layout.hpp"
#include "report/sections.hpp"
#include "review/dynamics_review.hpp"

namespace hstcad::report {

namespace {
/// The title of a section of the dossier's table.
std::string section_title(const std::string& id);

using namespace cells;

/// A rule check's value against its limit in its display unit, or that unit's counterpart in `U`:
/// "3.77 <= 5 m/s".
std::string value_vs_limit(const design::rule_check& r, const unit_set& U) {
  const display_unit u = counterpart(r.unit, U);
  // Four significant digits: a rule's margin is shown beside it to 0.1 %.
  return fmt::format("{:.4g} {} {:.4g} {}", r.actual / u, r.at_least ? ">=" : "<=", r.limit / u, u.symbol);
}

std::string margin_text(const design::rule_check& r, const unit_set& U) {
  return fmt::format("{} ({})", value_vs_limit(r, U), pct(r.margin()));
}

/// The units a value read from the case file is shown in by the US requirements table: the US unit
/// and the SI display unit beside it, chosen by its dimension and, for a length, by the size of
/// the unit it was written in (mm → in, m → ft, µm as it is). None for a quantity both systems
/// print alike (a current, a time, a flow gain): it is shown in SI.
std::optional<std::pair<display_unit, display_unit>> given_units(const units::dimension& d,
                                                                 double written_scale) {
  if (d == units::dim::length) {
    if (written_scale <= 1e-5) return std::pair{um, um};
    return written_scale < 0.1 ? std::pair{us_units.size, si_units.size}
                               : std::pair{us_units.length, si_units.length};
  }
  for (const auto slot : unit_slots)
    if (!same_unit(si_units.*slot, us_units.*slot) && (si_units.*slot).dims == d && slot != &unit_set::size &&
        slot != &unit_set::length)
      return std::pair{us_units.*slot, si_units.*slot};
  if (d == units::dim::rotational_speed) return std::pair{rpm, rpm};
  if (d == units::dim::kinematic_viscosity) return std::pair{cSt, cSt};
  return std::nullopt;
}

/// A value read from the case file in US units with its SI value beside it: "3480.91 psi (240 bar)",
/// a no-break space between each number and its unit, so that a narrow column breaks the cell only
/// before the SI value. Empty for a text value.
std::string us_with_si(const given_value& gv) {
  if (gv.si_unit.empty()) return "";
  if (gv.si_unit == "-") return g(gv.si, 6);  // a pure number
  constexpr const char* nbsp = "\u00a0";
  // The reader kept the dimension and the unit the value was written in: nothing is parsed again.
  if (gv.dims == units::dim::none) return g(gv.si, 6);
  const auto us = given_units(gv.dims, gv.written_scale);
  if (!us) return g(gv.si, 6) + nbsp + gv.si_unit;
  const auto& [shown, si] = *us;
  if (same_unit(shown, si)) return g(gv.si / shown, 6) + nbsp + shown.print;
  return fmt::format("{}{}{} ({}{}{})", g(gv.si / shown, 6), nbsp, shown.print, short_number(gv.si / si),
                     nbsp, si.print);
}

/// Shortens a rule to its name for a column header: "delivery velocity (§2.3.4 ii)" → as is.
std::string rule_header(const std::string& rule) {
  const auto colon = rule.find(" at ");
  return colon == std::string::npos ? rule : rule.substr(0, colon);
}

section title_section(const dossier_input& in, const dossier_template& t) {
  const auto& c = *in.input;
  section s{"title", section_title("title"), {}};
  s.blocks.push_back(heading{0, "Design dossier"});
  s.blocks.push_back(heading{2, c.title.empty() ? c.name : c.title});
  kv_table tb;
  tb.title = "Title block";
  tb.rows = {{"project", t.title.project},
             {"case", c.name + (c.job.empty() ? "" : " (" + c.job + ")")},
             {"designer", t.title.designer},
             {"checker", t.title.checker},
             {"revision", t.title.revision},
             {"date", in.date},
             {"tool", "hstcad " + in.tool_version},
             {"case file", std::filesystem::path(c.path).filename().string()}};
  s.blocks.push_back(tb);
  s.blocks.push_back(fingerprints({{std::filesystem::path(c.path).filename().string(), in.case_sha256}}, in));
  s.blocks.push_back(contents{});
  s.blocks.push_back(sign_off());
  return s;
}

section requirements_section(const dossier_input& in, const unit_set& U) {
  const auto& c = *in.input;
  const bool us = !same_unit(U.pressure, bar);
  section s = dossier_section("requirements");
  s.blocks.push_back(paragraph{
      us ? fmt::format("The case file {} as read: every value in the user's units, in US customary units "
                       "with the SI value beside it, and in SI. Circuit: {}; actuator: {}; rated system "
                       "pressure {} {} ({} bar).",
                       std::filesystem::path(c.path).filename().string(), to_string(c.circuit),
                       to_string(c.actuator), g(c.p_s / U.pressure, 6), U.pressure.print,
                       short_number(c.p_s / bar))
         : fmt::format("The case file {} as read: every value in the user's units and in SI. "
                       "Circuit: {}; actuator: {}; rated system pressure {} bar.",
                       std::filesystem::path(c.path).filename().string(), to_string(c.circuit),
                       to_string(c.actuator), short_number(c.p_s / bar)),
      false, false});
  data_table tab;
  if (us)
    tab.columns = {{"field", "", align::left, 1.9},
                   {"as given", "", align::left, 1.2},
                   {"US customary (SI)", "", align::left, 2.6},
                   {"SI value", "", align::decimal, 1.0},
                   {"SI unit", "", align::left, 0.8}};
  else
    tab.columns = {{"field", "", align::left, 2.2},
                   {"as given", "", align::left, 1.4},
                   {"SI value", "", align::decimal, 1.2},
                   {"SI unit", "", align::left, 0.9}};
  for (const auto& gv : c.given) {
    const bool text = gv.si_unit.empty();
    if (us)
      tab.rows.push_back(
          {gv.field, gv.written, us_with_si(gv), text ? "" : g(gv.si, 6), text ? "" : gv.si_unit});
    else
      tab.rows.push_back({gv.field, gv.written, text ? "" : g(gv.si, 6), text ? "" : gv.si_unit});
  }
  s.blocks.push_back(tab);
  kv_table rules;
  rules.title = "Design rules applied (thesis defaults unless the case overrides them)";
  const auto& R = c.rules;
  rules.rows = {
      {"suction / return line velocity", fqu(R.v_suction_max, U.velocity, 2) + " (§2.3.4 i)"},
      {"delivery line velocity", fqu(R.v_delivery_max, U.velocity, 2) + " (§2.3.4 ii)"},
      {"pump capacity margin in HST circuits", f(R.pump_margin_hst, 2) + " × demand (§2.3.3)"},
      {"relief setting", f(R.relief_factor, 2) + " × pump pressure (CADHST)"},
      {"return filter rating", fqu(R.filtration_max, U.filtration, 0) + " (§2.3.6)"},
      {"valve sizes", fmt::format("NG_dv >= {}·DN (eq. 2.19), NG_rv >= {}·DN (eq. 2.21)",
                                  short_number(R.dv_size_ratio), short_number(R.rv_size_ratio))},
      {"joint coefficients",
       fmt::format("T {}, L {}, contraction {}, expansion {} (§2.3.7)", short_number(R.K_T),
                   short_number(R.K_L), short_number(R.K_contraction), short_number(R.K_expansion))},
      {"laminar / turbulent", fmt::format("Re {} (eq. 2.24/2.25)", short_number(R.Re_transition))},
      {"ambient pressure, gravity",
       fmt::format("{} {}, {} {}", short_number(R.p_atm / U.pressure), U.pressure.print,
                   short_number(R.g / U.acceleration), U.acceleration.print)}};
  if (c.loop == loop_layout::charged && c.circuit == circuit_kind::closed) {
    // The thesis's rows as the charged loop applies them.
    rules.rows[0].first = "suction line velocity (charge suction, case drain)";
    rules.rows[1].first = "delivery line velocity (loop lines A and B)";
    rules.rows[4].first = "charge filter rating";
    rules.rows[5] = {"valve sizes", "by their rated flow and pressure (eq. 2.19/2.21 not used)"};
    rules.rows.push_back(
        {"loop layout", "charged: both loop lines delivery lines (§2.3.4), a charge pump (§2.2)"});
    rules.rows.push_back({"charge pump flow", f(100 * R.charge_flow_fraction, 0) +
                                                  " % of the main pump's maximum flow (§2.2), at least the "
                                                  "leakage and the flushing flow"});
    rules.rows.push_back({"charge pressure", fqu(R.p_charge, U.pressure, 1) + " (charge relief setting)"});
    rules.rows.push_back({"loop flushing flow", R.Q_flushing > 0 ? fqu(R.Q_flushing, U.flow, 2) : "none"});
    rules.rows.push_back({"loop lines", R.loop_hoses ? "hoses (hoses.csv)" : "tubes (tubes.csv)"});
  }
  s.blocks.push_back(rules);
  return s;
}

/// A component's table: its description, then every rule its selection checked.
void component_checks(section& s, const design::design& d, const component_description& c,
                      const unit_set& U) {
  kv_table kv;
  kv.title = c.title + " " + c.id;
  kv.rows = c.ratings;
  kv.rows.insert(kv.rows.end(), c.duty.begin(), c.duty.end());
  for (const auto& fam : d.candidates)
    if (fam.role == c.role)
      for (const auto& e : fam.entries)
        if (e.chosen)
          for (const auto& r : e.checks) kv.rows.push_back({"rule: " + r.rule, margin_text(r, U)});
  s.blocks.push_back(kv);
}

/// The most candidates a role lists in full in the Alternatives; longer families list the chosen
/// and the feasible entries up to this many and count the rest.
constexpr std::size_t max_listed_candidates = 40;

section components_section(const dossier_input& in, const unit_set& U) {
  const auto& d = *in.d;
  section s = dossier_section("components");
  s.blocks.push_back(
      paragraph{"Each component is the smallest catalogue entry that satisfies every rule (§3.2 steps "
                "1–8). Margins are relative to the rule's limit.",
                false, false});
  for (const auto& c : component_descriptions(d, U)) component_checks(s, d, c, U);
  kv_table up;
  up.title = "Updated speeds and flows";
  if (d.cyl)
    up.rows = {{"forward / backward velocity",
                fq(d.v_forward, U.velocity, 3) + " / " + fqu(d.v_backward, U.velocity, 3)},
               {"return flow", fqu(d.Q_ret, U.flow, 3)}};
  else
    up.rows = {{"motor speed", f(d.Omega_m / rpm, 1) + " rpm (" + f(d.Omega_m, 2) + " rad/s)"},
               {"return flow", fqu(d.Q_ret, U.flow, 3)}};
  s.blocks.push_back(up);

  s.blocks.push_back(heading{2, "Alternatives: every candidate per role"});
  s.blocks.push_back(
      paragraph{"The chosen entry is in bold and marked ✓. Each rule column gives the margin by which the "
                "entry meets (+) or misses (−) the rule.",
                true, false});
  for (const auto& fam : d.candidates) {
    if (fam.entries.empty()) continue;
    data_table t;
    t.title = fam.role;
    std::replace(t.title.begin(), t.title.end(), '_', ' ');
    t.title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(t.title[0])));
    t.columns.push_back({"candidate", "", align::left, 1.6});
    t.columns.push_back({"", "", align::left, 0.3});
    for (const auto& r : fam.entries.front().checks)
      t.columns.push_back({rule_header(r.rule), "%", align::decimal, 1});
    // A long family lists the chosen entry and the feasible ones, up to max_listed, and counts the
    // rest: the dossier stays proportional to what a reviewer reads, whatever the catalogue's size.
    const bool all = fam.entries.size() <= max_listed_candidates;
    std::size_t listed = 0, feasible_unlisted = 0, infeasible_unlisted = 0;
    for (const auto& en : fam.entries) {
      const bool list = all || en.chosen || (en.feasible() && listed < max_listed_candidates);
      if (!list) {
        ++(en.feasible() ? feasible_unlisted : infeasible_unlisted);
        continue;
      }
      ++listed;
      std::vector<std::string> row{en.id, en.chosen ? "✓" : (en.feasible() ? "" : "✗")};
      for (const auto& r : en.checks) row.push_back(fmt::format("{:+.1f}", 100 * r.margin()));
      t.rows.push_back(row);
      t.emphasised.push_back(en.chosen);
    }
    s.blocks.push_back(t);
    if (!all)
      s.blocks.push_back(paragraph{
          fmt::format("{} of {} candidates listed: the chosen one and the feasible ones, up to {}. "
                      "Not listed: {} more feasible, {} that miss a rule. results.json lists them all.",
                      listed, fam.entries.size(), max_listed_candidates, feasible_unlisted,
                      infeasible_unlisted),
          true, false});
  }
  return s;
}

figure loss_vs_flow(const dossier_input& in, double height, const unit_set& U) {
  const auto& t = *in.losses;
  const double Q = in.d->Q_p;
  figure fig;
  fig.svg_name = "losses-vs-flow";
  fig.height_mm = height;
  fig.caption = fmt::format(
      "Total pressure loss ΔP_t = K_t·Q² (eq. 3.1) with K_t = {}, evaluated at "
      "the operating point; the marker is the pump flow.",
      fqu(t.total_coefficient, U.loss_coefficient, 0));
  fig.p.title = "Total pressure loss vs flow";
  fig.p.x = {"flow", U.flow.print, 0.0, std::nullopt};
  fig.p.y = {"total loss", U.pressure.print, 0.0, std::nullopt};
  series s{"ΔP_t = K_t·Q²", {}, {}, 0, line_style::solid, 1.4};
  for (int i = 0; i <= 60; ++i) {
    const double q = 1.5 * Q * i / 60;
    s.x.push_back(q / U.flow);
    s.y.push_back(t.total_coefficient * q * q / U.pressure);
  }
  fig.p.lines.push_back(s);
  fig.p.markers.push_back({Q / U.flow, t.total / U.pressure,
                           fmt::format("Q_p {}, {}", fqu(Q, U.flow, 1), fqu(t.total, U.pressure, 2)), 1});
  return fig;
}

figure loss_vs_viscosity(const dossier_input& in, double height, const unit_set& U) {
  figure fig;
  fig.svg_name = "losses-vs-viscosity";
  fig.height_mm = height;
  fig.caption =
      "Total pressure loss over the oil viscosity sweep (§5.1). A jump marks a line changing between "
      "laminar and turbulent flow (Re 2500, eq. 2.24/2.25).";
  fig.p.title = "Pressure losses vs viscosity";
  fig.p.x = {"viscosity", "cSt", std::nullopt, std::nullopt};
  fig.p.y = {"total loss", U.pressure.print, 0.0, std::nullopt};
  series s{"total loss", {}, {}, 0, line_style::solid, 1.4};
  for (const auto& w : *in.sweep) {
    s.x.push_back(w.nu / cSt);
    s.y.push_back(w.total / U.pressure);
  }
  fig.p.lines.push_back(s);
  return fig;
}

section losses_section(const dossier_input& in, const dossier_template& tpl) {
  const auto& t = *in.losses;
  const auto& d = *in.d;
  const unit_set& U = units_of(tpl.units);
  section s = dossier_section("losses");
  s.blocks.push_back(paragraph{
      fmt::format("Per line and component at ν = {} cSt and ρ = {} {} (§2.3.5–2.3.8, "
                  "§3.4). Pipe lines: Δp = (f·L/d + ΣK)·ρ/(2A²)·Q², f = 64/Re below Re 2500, "
                  "0.332·Re^-0.25 above. Valve paths: cubic fit (eq. 2.20).",
                  short_number(t.nu / cSt), short_number(in.input->oil.rho / U.density), U.density.print),
      false, false});
  if (d.charge)
    s.blocks.push_back(paragraph{
        "The charged loop in both directions of travel (§2.3.4): line A high, line A carries the pump "
        "flow and line B the motor's outflow η_v·Q_p back to the pump; then line B high. The pump pressure "
        "is the larger direction's (eq. 2.28). Then the charge circuit: the charge pump draws its flow "
        "through the charge suction line and delivers it through the charge filter at the charge "
        "pressure; its power is part of the shaft power (eq. 2.17).",
        false, false});
  data_table tab;
  tab.columns = {{"item", "", align::left, 2.0},
                 {"L", U.length.print, align::decimal, 0.7},
                 {"T/L joints", "", align::right, 0.7},
                 {"d", U.size.print, align::decimal, 0.7},
                 {"Q", U.flow.print, align::decimal, 0.9},
                 {"v", U.velocity.print, align::decimal, 0.8},
                 {"Re", "", align::decimal, 0.8},
                 {"regime", "", align::left, 0.9},
                 {"f", "", align::decimal, 0.8},
                 {"Δp", U.pressure.print, align::decimal, 0.9},
                 {"K", U.loss_coefficient.print, align::decimal, 1.2}};
  for (const auto& it : t.items) {
    if (it.pipe)
      tab.rows.push_back({it.label, fq(it.L, U.length, 2), fmt::format("{}/{}", it.n_T, it.n_L),
                          fq(it.d, U.size, 1), fq(it.Q, U.flow, 3), fq(it.v, U.velocity, 3), f(it.Re, 0),
                          losses::to_string(it.flow_regime), f(it.f, 4), fq(it.dp, U.pressure, 5),
                          fq(it.coefficient, U.loss_coefficient, 0)});
    else
      tab.rows.push_back({it.label, "", "", "", fq(it.Q, U.flow, 3), "", "", "", "", fq(it.dp, U.pressure, 5),
                          fq(it.coefficient, U.loss_coefficient, 0)});
  }
  s.blocks.push_back(tab);
  kv_table tot;
  tot.title = "Totals";
  tot.rows = {
      {"total pressure losses (all but the suction line)", fqu(t.total, U.pressure, 5)},
      {"total loss coefficient K_t (eq. 3.1, 3.2)",
       fqu(t.total_coefficient, U.loss_coefficient, 0) + ", return side × " + f(t.return_correction, 4)},
      {"pressure at the pump inlet", fqu(t.inlet_pressure, U.pressure, 5) + " absolute"},
      {"pump pressure (eq. 2.28)", fqu(t.pump_pressure, U.pressure, 5)},
      {"relief valve setting", fqu(t.relief_setting, U.pressure, 5)},
      {"hydraulic power ΔP_p·Q_p (eq. 2.27)", fqu(t.hydraulic_power, U.power, 4)},
      {"shaft power ΔP_p·Q_p/η_t (eq. 2.17, 2.18)",
       fqu(t.shaft_power, U.power, 4) + " (η_t = " + f(d.pump.eta_v * d.pump.eta_m, 4) + ")"}};
  if (d.charge) {
    // The charged loop: both directions, the charge pump's inlet and its power in the shaft power.
    tot.rows[0].first = "total pressure losses of the loop, the larger direction";
    tot.rows[2].first = "pressure at the charge pump's inlet";
    tot.rows.insert(tot.rows.begin() + 3,
                    {{"pump pressure, line A high / line B high",
                      fq(t.pump_pressure_a, U.pressure, 5) + " / " + fqu(t.pump_pressure_b, U.pressure, 5)}});
    tot.rows[5].first = "cross-port relief setting (over the low line)";
    tot.rows.push_back(
        {"charge pump outlet: charge pressure + filter loss", fqu(t.charge_outlet, U.pressure, 4)});
    tot.rows.push_back({"charge pump power (eq. 2.17), in the shaft power", fqu(t.charge_power, U.power, 4)});
    tot.rows[7].first = "shaft power, main pump ΔP_p·Q_p/η_t (eq. 2.17, 2.18) + charge pump";
  }
  s.blocks.push_back(tot);
  s.blocks.push_back(loss_vs_flow(in, tpl.plot_height_mm, U));
  if (in.sweep && !in.sweep->empty()) s.blocks.push_back(loss_vs_viscosity(in, tpl.plot_height_mm, U));
  return s;
}

data_table matrix_table(const std::string& title, const dynamics::linear_model& lm) {
  data_table t;
  t.title = title;
  t.columns = {{"row", "", align::left, 0.8}, {"ω_m", "", align::right, 1},   {"p_i", "", align::right, 1},
               {"q_p", "", align::right, 1},  {"B (u)", "", align::right, 1}, {"C (m)", "", align::right, 1}};
  const char* names[3] = {"dω_m/dt", "dp_i/dt", "dq_p/dt"};
  for (int i = 0; i < 3; ++i)
    t.rows.push_back({names[i], e(lm.A(i, 0)), e(lm.A(i, 1)), e(lm.A(i, 2)), e(lm.B(i)), e(lm.C(i))});
  return t;
}

/// A model's parameter rows as a table: symbol, parameter, value (SI), unit and `last`.
template <class Last>
data_table parameter_table(std::string title, const std::vector<dynamics::parameter_row>& rows,
                           const char* last_title, const Last& last) {
  data_table t;
  t.title = std::move(title);
  t.columns = {{"symbol", "", align::left, 0.6},
               {"parameter", "", align::left, 2.2},
               {"value", "", align::right, 1.0},
               {"unit", "", align::left, 0.9},
               {last_title, "", align::left, 2.0}};
  for (const auto& row : rows) t.rows.push_back({row.symbol, row.label, g(row.si, 5), row.unit, last(row)});
  return t;
}

/// The large-signal model's settings and parameters (docs/dynamics.md §9), after the linear one's.
void large_signal_blocks(section& s, const dynamics::large_signal_result& ls) {
  s.blocks.push_back(heading{2, "Large-signal model"});
  if (!ls.not_run.empty()) {
    s.blocks.push_back(paragraph{"The large-signal model was not run: " + ls.not_run + ".", false, false});
    return;
  }
  s.blocks.push_back(paragraph{
      fmt::format("Every run is repeated on a nonlinear model of the closed circuit whose linearisation "
                  "is the model above (docs/dynamics.md §9): both main lines with the bulk modulus at "
                  "their own pressure, the swivel angle and control current within their ranges, "
                  "cross-port relief valves with a pressure–flow characteristic, the charge circuit's "
                  "check valves, and Coulomb friction. Setting “{}”; effects on: {}. Integrated by an "
                  "error-controlled Rosenbrock method (rtol {}, atol {} on scaled states) and sampled on "
                  "the linear runs' grid.",
                  ls.setting, dynamics::describe(ls.effects), short_number(ls.solver.rel_tol),
                  short_number(ls.solver.abs_tol)),
      false, false});
  s.blocks.push_back(parameter_table("Large-signal parameters", ls.table, "source",
                                     [](const dynamics::parameter_row& row) { return row.source; }));
}

section dynamics_section(const dossier_input& in, const unit_set& U) {
  const auto& r = *in.dyn;
  const auto& st = r.setup;
  section s = dossier_section("dynamics");
  const bool thesis_model = r.linear.thesis;
  s.blocks.push_back(paragraph{
      thesis_model
          ? "Linear model of the variable-pump / fixed-motor HST about the operating point (§4.1): "
            "state x = [ω_m, p_i, q_p] (deviations, SI), input u (A), disturbance m (N·m); "
            "uncompensated eq. 4.22, pressure compensated eq. 4.27 with the corrected elements of "
            "docs/thesis-corrections.md (a33 gains −1/τ_p); zero-order-hold discretisation eq. 4.33–4.36."
          : "Linear model of the charged loop about the operating point: the Jacobian of its large-signal "
            "model (docs/dynamics.md §9.9), with the laminar leakage of both machines, β at the line's "
            "pressure and the pump's tan/sin flow, line B at the charge circuit's equilibrium, in the "
            "thesis's states x = [ω_m, p_i, q_p] (deviations, SI; p_i the load pressure), input u (A), "
            "disturbance m (N·m); zero-order-hold discretisation eq. 4.33–4.36.",
      false, false});
  s.blocks.push_back(parameter_table(
      "Parameters (Table 5.1 layout)", st.table, "derived / given",
      [](const dynamics::parameter_row& row) { return row.given ? "given" : "derived: " + row.source; }));
  kv_table op;
  op.title = "Operating point (§5.2)";
  op.rows = {
      {"motor speed Ω_0", g(st.op.Omega_0, 5) + " rad/s"},
      {"inlet pressure P_0 = (M + B·Ω_0)/(D_m·η_m)", fqu(st.op.P_0, U.pressure, 3)},
      {"current holding Ω_0, uncompensated / compensated", f(st.op.U_0, 4) + " / " + f(st.op.U_0c, 4) + " A"},
      {"relief setting (limit of the deviations: " + fqu(st.relief_setting - st.op.P_0, U.pressure, 3) + ")",
       fqu(st.relief_setting, U.pressure, 3)}};
  if (st.K_p_tuned)
    op.rows.push_back({"K_p tuned for ζ = " + short_number(st.target_damping) +
                           (st.K_p_source.empty() ? " (eq. B.9/B.10)" : " (on the Jacobian)"),
                       e(st.p.K_p) + " rad/Pa"});
  s.blocks.push_back(op);
  if (const auto& R = st.reach; R.known) {
    kv_table reach;
    reach.title = "Speed at full control current (eq. 4.16–4.24 at rest)";
    reach.rows = {{"design motor speed Ω_m", g(R.design_speed, 5) + " rad/s"},
                  {fmt::format("steady speed at U_max = {} A, uncompensated", g(R.U_max, 4)),
                   g(R.uncompensated, 5) + " rad/s"},
                  {fmt::format("… compensated, K_p = {} rad/Pa", e(st.p.K_p)),
                   g(R.compensated, 5) + " rad/s" + (R.reaches_design_speed() ? "" : ": below Ω_m")}};
    if (R.K_p_max)
      reach.rows.push_back({thesis_model ? "largest K_p that reaches Ω_m, and its ζ (eq. B.9/B.10)"
                                         : "largest K_p that reaches Ω_m, and its ζ (the Jacobian)",
                            fmt::format("{} rad/Pa, ζ = {}", e(*R.K_p_max), f(R.zeta_at_K_p_max, 3))});
    else if (R.uncompensated < R.design_speed)
      reach.rows.push_back({"largest K_p that reaches Ω_m", "none: full swivel does not reach it"});
    s.blocks.push_back(reach);
  }
  s.blocks.push_back(matrix_table(thesis_model ? "A, B and C without pressure compensation (eq. 4.22)"
                                               : "A, B and C without pressure compensation (the Jacobian)",
                                  r.uncompensated.lm));
  s.blocks.push_back(matrix_table(thesis_model ? "A, B and C with pressure compensation (eq. 4.27)"
                                               : "A, B and C with pressure compensation (the Jacobian)",
                                  r.compensated.lm));
  data_table poles;
  poles.title = "Poles and damping";
  poles.columns = {{"model", "", align::left, 1.2},
                   {"poles", "1/s", align::left, 2.8},
                   {"ω_n", "rad/s", align::decimal, 0.8},
                   {"ζ", "", align::decimal, 0.7},
                   {"ω_0 (B.9)", "rad/s", align::decimal, 0.8},
                   {"ζ (B.10)", "", align::decimal, 0.7}};
  for (const auto* m : {&r.uncompensated, &r.compensated})
    poles.rows.push_back({to_string(m->model),
                          pole_text(m->eigenvalues[0]) + ", " + pole_text(m->eigenvalues[1]) + ", " +
                              pole_text(m->eigenvalues[2]),
                          m->omega_n ? f(*m->omega_n, 3) : "overdamped", m->zeta ? f(*m->zeta, 4) : "-",
                          f(m->estimate.omega_0, 3), f(m->estimate.zeta, 4)});
  s.blocks.push_back(poles);
  s.blocks.push_back(
      note{"Appendix B's estimates (τ_p neglected) coincide with the dominant pair: with eq. 4.25 as "
           "corrected, q_p + K_p·K_q·p_i follows the pump's first-order lag alone, so the pole −1/τ_p "
           "separates exactly from the (ω_m, p_i) pair of eq. B.9/B.10.",
           false});
  large_signal_blocks(s, r.large_signal);
  return s;
}

}  // namespace

std::array<bode_view, 3> bode_views(const unit_set& U) {
  // A gain per torque in rad/(s·lbf·ft) is 1/(lbf·ft in N·m) of one in rad/(s·N·m).
  return {{{"motor speed per control current ω_m/u", "rad/(s·A)", 1.0, 0},
           {"inlet pressure per control current p_i/u", fmt::format("{}/A", U.pressure.print),
            U.pressure.scale, 1},
           {"motor speed per load torque ω_m/m", fmt::format("rad/(s·{})", U.torque.print),
            1.0 / U.torque.scale, 0}}};
}

std::vector<figure> bode_figures(const std::vector<bode_source>& sources, const dossier_template& tpl,
                                 const std::string& svg_prefix, const unit_set& U) {
  const auto db = [](dynamics::cplx z, double scale) { return 20 * std::log10(std::abs(z) / scale); };
  const auto phases = [](const std::vector<dynamics::cplx>& G) { return continued_phase_deg(G); };
  std::vector<figure> figs;
  const auto views = bode_views(U);
  for (std::size_t k = 0; k < views.size(); ++k)
    for (const bool phase : {false, true}) {
      figure fig;
      fig.height_mm = tpl.plot_height_mm * 0.6;
      fig.svg_name = fmt::format("{}-{}-{}", svg_prefix, sources.front().f->uncompensated.tfs[k].name,
                                 phase ? "phase" : "magnitude");
      // Speeds divided by a gear ratio are the load's.
      const bool at_load =
          views[k].state == 0 && std::any_of(sources.begin(), sources.end(),
                                             [](const bode_source& x) { return x.speed_scale != 1; });
      const std::string title =
          at_load ? std::string("load speed ω_m/N") + (k == 0 ? " per control current" : " per motor torque")
                  : std::string(views[k].title);
      fig.p.title = fmt::format("{} — {}", title, phase ? "phase" : "magnitude");
      fig.p.x = {"angular frequency ω", "rad/s", std::nullopt, std::nullopt, true};
      // Ticks every 20 dB and every 45° (or a multiple where the axis is short).
      fig.p.y = phase ? axis{"phase", "°", std::nullopt, std::nullopt, false, 45.0}
                      : axis{fmt::format("|G| re 1 {}", views[k].gain_unit),
                             "dB",
                             std::nullopt,
                             std::nullopt,
                             false,
                             20.0};
      for (const auto& src : sources)
        for (const auto* m : {&src.f->uncompensated, &src.f->compensated}) {
          const auto& tf = m->tfs[k];
          const bool comp = m == &src.f->compensated;
          const int colour = comp ? src.colour_compensated : src.colour_uncompensated;
          // The speed divided by the source's speed scale (the gear ratio, to compare at the load).
          const double scale = views[k].scale * (views[k].state == 0 ? src.speed_scale : 1.0);
          series cont{src.label + to_string(m->model),
                      {},
                      {},
                      colour,
                      comp ? line_style::solid : line_style::dashed,
                      1.3};
          const auto ph = phases(tf.G);
          for (std::size_t i = 0; i < tf.G.size(); ++i) {
            cont.x.push_back(src.f->omega[i]);
            cont.y.push_back(phase ? ph[i] : db(tf.G[i], scale));
          }
          fig.p.lines.push_back(std::move(cont));
          if (src.discrete) {
            // The ZOH model in a colour of its own, drawn over the continuous one: where the two
            // agree (well below π/T) its dots lie on the line, and they part towards π/T.
            series disc{
                fmt::format("ZOH, {}", to_string(m->model)), {}, {}, colour + 4, line_style::dotted, 1.6};
            const auto dph = phases(tf.G_discrete);
            for (std::size_t i = 0; i < tf.G_discrete.size(); ++i) {
              disc.x.push_back(src.f->omega[i]);
              disc.y.push_back(phase ? dph[i] : db(tf.G_discrete[i], scale));
            }
            fig.p.lines.push_back(std::move(disc));
          }
          // M_r and ω_b on the magnitude plot, at the grid point nearest to them.
          const auto mark = [&](std::optional<double> w, const std::string& label) {
            if (phase || !w) return;
            std::size_t best = 0;
            for (std::size_t i = 1; i < src.f->omega.size(); ++i)
              if (std::abs(std::log(src.f->omega[i] / *w)) < std::abs(std::log(src.f->omega[best] / *w)))
                best = i;
            fig.p.markers.push_back({*w, db(tf.G[best], scale), label, colour});
          };
          // Each model's marks named for it: two "ω_b" side by side would not say whose is whose.
          const char* who = comp ? "comp." : "unc.";
          if (tf.resonant_peak_db) mark(tf.resonant_frequency, fmt::format("M_r {}", who));
          if (k == 0) mark(tf.bandwidth, fmt::format("ω_b {}", who));
        }
      figs.push_back(std::move(fig));
    }
  return figs;
}

namespace {

/// The root locus of the compensated model's poles as K_p rises, the ζ ray of the target and the
/// chosen K_p's poles.
figure root_locus_figure(const dynamics::kp_chart& ch, const dossier_template& tpl) {
  figure locus;
  locus.height_mm = tpl.plot_height_mm;
  locus.svg_name = "kp-root-locus";
  locus.p.title =
      fmt::format("poles of the compensated model, K_p from 0 to {} rad/Pa", e(ch.points.back().K_p));
  locus.p.x = {"real part", "1/s", std::nullopt, 0.0};
  locus.p.y = {"imaginary part", "1/s", std::nullopt, std::nullopt};
  for (int b = 0; b < 3; ++b) {
    series br{b == 0 ? "poles as K_p rises" : "", {}, {}, 0, line_style::solid, 1.1};
    for (const auto& k : ch.points) {
      // Branches: the pole of largest imaginary part, of smallest, and the remaining one.
      auto p = k.poles;
      std::sort(p.begin(), p.end(), [](auto x, auto y) {
        return x.imag() != y.imag() ? x.imag() > y.imag() : x.real() > y.real();
      });
      const auto z = b == 0 ? p[0] : b == 1 ? p[2] : p[1];
      br.x.push_back(z.real());
      br.y.push_back(z.imag());
    }
    locus.p.lines.push_back(std::move(br));
  }
  double re_min = 0, im_max = 0;
  for (const auto& k : ch.points)
    for (const auto& z : k.poles)
      re_min = std::min(re_min, z.real()), im_max = std::max(im_max, std::abs(z.imag()));
  const double slope = std::tan(std::acos(ch.target_damping));  // the ζ ray: |Im| = tan(acos ζ)·|Re|
  const double reach = std::min(-re_min, im_max > 0 ? im_max / slope : -re_min);
  locus.p.lines.push_back({fmt::format("ζ = {}", short_number(ch.target_damping)),
                           {0, -reach},
                           {0, reach * slope},
                           2,
                           line_style::dotted,
                           0.9});
  locus.p.lines.push_back({"", {0, -reach}, {0, -reach * slope}, 2, line_style::dotted, 0.9});
  // The chosen K_p's poles, one of them labelled: the upper of a pair, or the slowest when all are real.
  for (const auto& k : ch.points)
    if (k.K_p == ch.chosen) {
      const bool pair =
          std::any_of(k.poles.begin(), k.poles.end(), [](const auto& z) { return z.imag() > 0; });
      for (std::size_t i = 0; i < k.poles.size(); ++i) {
        const auto& z = k.poles[i];
        const bool label = pair ? z.imag() > 0 : i == 0;
        locus.p.markers.push_back({z.real(), z.imag(), label ? "chosen K_p" : "", 1});
      }
    }
  return locus;
}

/// The K_p chart (the choice of K_p): the root locus, the damping, the droop and the peak pressure
/// against K_p, and the band of K_p that meets the target.
void kp_chart_blocks(section& s, const dynamics::dynamics_result& r, const dossier_template& tpl,
                     const unit_set& U) {
  const auto& ch = r.frequency.chart;
  s.blocks.push_back(heading{2, "Choosing K_p"});
  s.blocks.push_back(root_locus_figure(ch, tpl));

  const auto kp_plot = [&](const std::string& name, const std::string& title, axis y, auto value,
                           std::string svg) {
    figure fig;
    fig.height_mm = tpl.plot_height_mm * 0.55;
    fig.svg_name = std::move(svg);
    fig.p.title = title;
    fig.p.x = {"K_p", "rad/Pa", 0.0, std::nullopt};
    fig.p.y = std::move(y);
    series sr{name, {}, {}, 1, line_style::solid, 1.3};
    for (const auto& k : ch.points) {
      sr.x.push_back(k.K_p);
      sr.y.push_back(value(k));
    }
    fig.p.lines.push_back(std::move(sr));
    if (ch.band_from)
      fig.p.spans.push_back({*ch.band_from, ch.band_to.value_or(ch.points.back().K_p),
                             fmt::format("ζ ≥ {}", short_number(ch.target_damping)), 2});
    for (const auto& k : ch.points)
      if (k.K_p == ch.chosen) fig.p.markers.push_back({k.K_p, value(k), "chosen", 1});
    return fig;
  };
  s.blocks.push_back(kp_plot(
      "ζ", "dominant damping ratio against K_p", axis{"damping ratio ζ", "", 0.0, std::nullopt},
      [](const dynamics::kp_point& k) { return k.zeta; }, "kp-damping"));
  // A droop per lbf·ft is the droop per N·m times the N·m of one lbf·ft [rad/(s*N*m)].
  const double per_torque = U.torque.scale;
  const std::string droop_unit = fmt::format("rad/(s·{})", U.torque.print);
  s.blocks.push_back(kp_plot(
      "droop", fmt::format("steady speed droop per {} of load step (conclusion iii)", U.torque.print),
      axis{"Δω_m/Δm", droop_unit, std::nullopt, 0.0},
      [per_torque](const dynamics::kp_point& k) { return k.droop * per_torque; }, "kp-droop"));
  s.blocks.push_back(kp_plot(
      "peak", "peak pressure deviation of a +10 % U_m step (linear, no relief valve)",
      axis{"peak Δp_i", U.pressure.print, 0.0, std::nullopt},
      [&U](const dynamics::kp_point& k) { return k.peak_pressure / U.pressure; }, "kp-peak-pressure"));
  // The band and the droop at its ends.
  std::string band;
  const auto droop_at = [&](double K) { return dynamics::kp_droop(r.linear, K) * per_torque; };
  if (ch.band_from) {
    band = fmt::format(
        "K_p from {} rad/Pa{} gives ζ ≥ {}{}; the droop there is {} {}{}.", e(*ch.band_from),
        ch.band_to ? fmt::format(" to {} rad/Pa", e(*ch.band_to))
                   : std::string(" up to the chart's end and beyond"),
        short_number(ch.target_damping),
        ch.target_given ? " (the case's target_damping)" : " (0.7: the case gives K_p, no target)",
        g(droop_at(*ch.band_from), 4), droop_unit,
        ch.band_to ? fmt::format(" at the lower end and {} at the upper", g(droop_at(*ch.band_to), 4))
                   : fmt::format(" at the lower end and {} at the chart's end",
                                 g(ch.points.back().droop * per_torque, 4)));
  } else {
    band = fmt::format("No K_p on the chart reaches ζ = {}.", short_number(ch.target_damping));
  }
  s.blocks.push_back(paragraph{
      fmt::format("The chosen K_p = {} rad/Pa{}. {} More K_p damps the pair but lowers the steady speed "
                  "under load: the trade-off of the thesis's conclusion iii.",
                  e(ch.chosen), r.setup.K_p_tuned ? " (tuned by eq. B.9/B.10)" : " (given)", band),
      true, false});
}

section frequency_section(const dossier_input& in, const dossier_template& tpl) {
  const unit_set& U = units_of(tpl.units);
  const auto& r = *in.dyn;
  const auto& fr = r.frequency;
  section s = dossier_section("frequency");
  s.blocks.push_back(paragraph{
      fmt::format(
          "G(jω) = eᵀ·(jωI − A)⁻¹·b of both linear models, computed exactly from A, B and "
          "C ({}), on a log grid from a decade below the slowest pole to a "
          "decade above the fastest ({} to {} rad/s). Dotted: the discrete (ZOH) model at "
          "the step size {} s, up to the Nyquist frequency π/T = {} rad/s; where it leaves "
          "the continuous curve, the step is too coarse for that frequency.",
          r.linear.thesis ? "eq. 4.22, 4.27" : "the large-signal model's Jacobian, docs/dynamics.md §9.9",
          g(fr.omega.front(), 3), g(fr.omega.back(), 3), short_number(r.setup.T), g(fr.nyquist, 4)),
      false, false});
  for (auto& fig : bode_figures({{&fr, "", 0, 1, 1.0, true}}, tpl, "bode", U))
    s.blocks.push_back(std::move(fig));
  const auto views = bode_views(U);
  data_table t;
  t.title = "Figures of the frequency response";
  t.columns = {{"model", "", align::left, 1.1},
               {"transfer function", "", align::left, 1.3},
               {"DC gain", "", align::decimal, 0.9},
               {"unit", "", align::left, 0.9},
               {"bandwidth", "rad/s", align::decimal, 0.8},
               {"phase at ω_b", "°", align::decimal, 0.8},
               {"M_r", "dB", align::decimal, 0.6},
               {"at", "rad/s", align::decimal, 0.7}};
  for (const auto* m : {&fr.uncompensated, &fr.compensated})
    for (std::size_t k = 0; k < m->tfs.size(); ++k) {
      const auto& tf = m->tfs[k];
      t.rows.push_back({to_string(m->model), tf.name, g(tf.dc_gain / views[k].scale, 5), views[k].gain_unit,
                        metric_cell(tf.bandwidth, 3), metric_cell(tf.phase_at_bandwidth_deg, 1),
                        metric_cell(tf.resonant_peak_db, 2), metric_cell(tf.resonant_frequency, 3)});
    }
  s.blocks.push_back(t);
  s.blocks.push_back(paragraph{
      "DC gain −eᵀ·A⁻¹·b: the steady state of a unit step. Bandwidth: the first ω where |G| falls 3 dB "
      "below |G(0)|. M_r = max|G|/|G(0)|, where the maximum lies above ω → 0; where G(0) = 0 (the "
      "torque on the uncompensated speed) the last column is the frequency of the largest |G|.",
      true, false});
  kv_table loop;
  loop.title = "Compensation loop: L(s) = K_p·K_q·P(s), P(s) = p_i per pump flow, uncompensated";
  const auto& L = fr.loop;
  loop.rows = {
      {"phase margin (|L| = 1)",
       L.phase_margin_deg ? fmt::format("{}° at {} rad/s", f(*L.phase_margin_deg, 1), g(*L.gain_crossover, 4))
                          : std::string("none: |L| stays below 1")},
      {"gain margin (∠L = −180°)",
       L.gain_margin_db ? fmt::format("{} dB at {} rad/s", f(*L.gain_margin_db, 1), g(*L.phase_crossover, 4))
                        : std::string("unbounded: ∠L stays above −180°")}};
  s.blocks.push_back(loop);

  kp_chart_blocks(s, r, tpl, U);
  return s;
}

/// The large-signal runs of one scenario's linear runs (same index in r.runs), completed or not.
std::vector<const dynamics::large_signal_run*> large_signal_partners(
    const dynamics::dynamics_result& r, const std::vector<const dynamics::run_result*>& runs) {
  std::vector<const dynamics::large_signal_run*> out;
  for (const auto* run : runs) {
    const auto i = static_cast<std::size_t>(run - r.runs.data());
    if (i < r.large_signal.runs.size()) out.push_back(&r.large_signal.runs[i]);
  }
  return out;
}

/// The absolute line pressures of a scenario's large-signal runs against the relief valves'
/// opening (P_set above the other line, here the charge pressure), the rated pressure and the
/// charge circuit's floor; and the swivel angle against its range.
void large_signal_figures(section& s, const std::vector<const dynamics::large_signal_run*>& big,
                          const dynamics::large_signal_result& ls, double rated, const dossier_template& tpl,
                          const unit_set& U, int scenario_no, const std::string& name) {
  const display_unit& P = U.pressure;
  figure pf;
  pf.height_mm = tpl.plot_height_mm * 0.75;
  pf.svg_name = fmt::format("scenario-{}-line-pressures", scenario_no);
  pf.p.title = "line pressures, large-signal model — " + name;
  pf.p.x = {"time", "s", 0.0, std::nullopt};
  pf.p.y = {"gauge pressure", P.print, std::nullopt, std::nullopt};
  figure af;
  af.height_mm = tpl.plot_height_mm * 0.6;
  af.svg_name = fmt::format("scenario-{}-swivel", scenario_no);
  af.p.title = "swivel angle, large-signal model — " + name;
  af.p.x = {"time", "s", 0.0, std::nullopt};
  af.p.y = {"swivel angle φ", "rad", std::nullopt, std::nullopt};
  bool over_centre = false;  // a run swivelled through zero (effect 8): its lower limit is −φ_max
  for (const auto* run : big) {
    if (!run->ran()) continue;
    const bool comp = run->model == dynamics::model_kind::compensated;
    const auto& a = run->abs;
    over_centre = over_centre || std::any_of(a.phi.begin(), a.phi.end(), [](double x) { return x < 0; });
    const auto add = [&](figure& fig, const std::vector<double>& y, double scale, std::string label,
                         int colour, line_style style) {
      series sr{std::move(label), {}, {}, colour, style, 1.2};
      for (const std::size_t i : decimate_minmax(y, 2000)) {
        sr.x.push_back(static_cast<double>(i) * a.T);
        sr.y.push_back(y[i] / scale);
      }
      fig.p.lines.push_back(std::move(sr));
    };
    const line_style style = comp ? line_style::solid : line_style::dashed;
    add(pf, a.g_A, P.scale, "p_A, " + to_string(run->model), comp ? 3 : 2, style);
    add(pf, a.g_B, P.scale, "p_B, " + to_string(run->model), comp ? 5 : 4, style);
    add(af, a.phi, 1.0, "φ, " + to_string(run->model), comp ? 3 : 2, style);
  }
  // Where a line's pressure is above the rated pressure, a wide band under its curve (issue 22):
  // one series, broken (NaN) where every line is at or below it.
  series above{"above rated pressure", {}, {}, 1, line_style::solid, 4.5};
  for (const auto* run : big) {
    if (!run->ran()) continue;
    const auto& a = run->abs;
    for (const auto* line : {&a.g_A, &a.g_B}) {
      bool was_above = false;
      for (const std::size_t i : decimate_minmax(*line, 2000)) {
        const bool over = (*line)[i] > rated;
        if (over) {
          above.x.push_back(static_cast<double>(i) * a.T);
          above.y.push_back((*line)[i] / P.scale);
        } else if (was_above) {
          above.x.push_back(std::numeric_limits<double>::quiet_NaN());
          above.y.push_back(std::numeric_limits<double>::quiet_NaN());
        }
        was_above = over;
      }
      if (was_above) {
        above.x.push_back(std::numeric_limits<double>::quiet_NaN());
        above.y.push_back(std::numeric_limits<double>::quiet_NaN());
      }
    }
  }
  if (!above.x.empty()) pf.p.lines.insert(pf.p.lines.begin(), std::move(above));
  const auto& p = ls.params;
  pf.p.limits.push_back({(p.p_charge + p.P_set) / P, "relief opens (p_c + P_set)"});
  pf.p.limits.push_back({rated / P, "rated pressure"});
  pf.p.limits.push_back({(p.p_charge - p.check_cracking) / P, "make-up floor"});
  af.p.limits.push_back({p.phi_max, "φ_max"});
  af.p.limits.push_back({0.0, "zero swivel"});
  if (over_centre) af.p.limits.push_back({-p.phi_max, "−φ_max"});
  s.blocks.push_back(std::move(pf));
  s.blocks.push_back(std::move(af));
}

/// The runs of one scenario, linear and large-signal, as the transients section shows them.
struct scenario_runs {
  std::string name;
  int number = 0;  ///< from 1, in the order of the scenarios
  std::vector<const dynamics::run_result*> runs;
  std::vector<const dynamics::large_signal_run*> big;  ///< the large-signal partners of `runs`
  bool with_large = false;                             ///< the large-signal model ran
};

/// The paragraphs that open the transients section: how the runs were made and measured.
void transients_intro(section& s, const dynamics::dynamics_result& r, const unit_set& U) {
  const auto& st = r.setup;
  const auto& ls = r.large_signal;
  const bool with_large = ls.not_run.empty();
  s.blocks.push_back(paragraph{
      fmt::format(
          "Deviations from the operating point after a step at t = 0, both models "
          "overlaid (cf. thesis Fig. 5.2–5.18); step size {} s. The pressure is held "
          "at the relief setting {} where it would exceed it (§4.3.4), {}; as a "
          "deviation from P_0 = {} that is the dashed line at {}. A scenario "
          "without a duration runs until every state of both models has settled "
          "(at most {} s). Overshoot, rise (10–90 %) and settling (2 % band) are "
          "measured against the linear steady state, or against the final value "
          "of a settled run in which the relief valve opened. Where a linear run "
          "leaves what the pump and the motor can do, its curve goes on thin and "
          "dotted (\"beyond its limits\"): the linear response there is not physical, "
          "and the other curves keep their look. Where a scenario's runs last at least five times four "
          "periods of the slowest oscillating mode (a slow pole sets their length), its speed and "
          "pressure are drawn again over four periods or so from the start, or from one period before "
          "the speed's first overshooting peak where a relief clip holds the oscillation back.",
          short_number(st.T), fqu(st.relief_setting, U.pressure, 1),
          st.clip == dynamics::clip_method::exact
              ? "the valve's opening and closing located inside the step and the clipped system "
                "integrated exactly (relief_clip = \"exact\": independent of the step size)"
              : "clipped after each step as the thesis does (relief_clip = \"per_step\": the clipped "
                "runs depend on the step size)",
          fqu(st.op.P_0, U.pressure, 1), fqu(st.relief_setting - st.op.P_0, U.pressure, 1),
          short_number(r.duration_cap)),
      false, false});
  if (with_large)
    s.blocks.push_back(paragraph{
        "The large-signal runs (green and purple, the wide bands under the linear curves, so that both "
        "show where the models agree) start from the same operating point and are measured "
        "the same way, against their own final value; their pressure is the load pressure p_A − p_B. "
        "Below the deviations, the line pressures of the large-signal runs against the relief "
        "valves' opening, the rated pressure and the charge circuit's floor (a line above the rated "
        "pressure drawn over a wide vermilion band), and the swivel angle against its range.",
        false, false});
  else
    s.blocks.push_back(paragraph{"The large-signal model was not run: " + ls.not_run + ".", false, false});
}

/// The figure of state x of a scenario over the whole run, or over the zoom's window `w`.
figure state_figure(const scenario_runs& sc, dynamics::model_state x, time_window w,
                    const dynamics::dynamics_setup& st, const dossier_template& tpl, const unit_set& U) {
  using dynamics::model_state;
  const auto& runs = sc.runs;
  const auto& big = sc.big;
  const auto& name = sc.name;
  const int scenario_no = sc.number;
  const bool with_large = sc.with_large;
  const auto unit_of = [&](model_state y) { return state_unit(y, U); };
  const bool zoomed = !w.whole();
  figure fig;
  fig.height_mm = tpl.plot_height_mm * (zoomed ? 0.55 : 0.75);
  fig.svg_name = fmt::format("scenario-{}-{}{}", scenario_no, dynamics::info(x).key, zoomed ? "-zoom" : "");
  fig.p.title = !zoomed ? fmt::format("{} — {}", dynamics::info(x).label, name)
                : w.from <= 0
                    ? fmt::format("{} — {}, first {} s", dynamics::info(x).label, name, short_number(w.to))
                    : fmt::format("{} — {}, {}–{} s", dynamics::info(x).label, name, short_number(w.from),
                                  short_number(w.to));
  fig.p.x = {"time", "s", zoomed ? w.from : 0.0, zoomed ? std::optional<double>(w.to) : std::nullopt};
  fig.p.y = {dynamics::info(x).label, unit_of(x).print, std::nullopt, std::nullopt};
  for (const auto* run : runs) {
    const auto& y = dynamics::samples(run->tr, x);
    const auto& met = dynamics::metrics_of(*run, x);
    const bool comp = run->model == dynamics::model_kind::compensated;
    // Beyond the first limit it crosses, a run's curve is drawn thin and dotted, labelled so:
    // the other curves of the plot keep their look (issue 22: a shaded plot made valid curves
    // look invalid).
    add_run_series(fig.p, *run, x, unit_of(x).scale,
                   with_large ? "linear, " + to_string(run->model) : to_string(run->model), comp ? 1 : 0,
                   comp ? line_style::solid : line_style::dashed, 1.3, w);
    // A peak is worth a marker where it stands out: an overshoot, a signal that returns to
    // zero, or a run with no reference. The largest sample of a monotone approach is not.
    const bool peak_stands_out = met.returns || met.reference_from == dynamics::reference_kind::none ||
                                 (met.overshoot_pct && *met.overshoot_pct >= 0.5);
    if (!met.negligible && peak_stands_out && std::abs(met.peak) > 0 &&
        met.peak_time < run->duration - 1.5 * run->tr.T && met.peak_time >= w.from && met.peak_time <= w.to)
      fig.p.markers.push_back({met.peak_time, met.peak / unit_of(x).scale, "peak",
                               run->model == dynamics::model_kind::compensated ? 1 : 0});
    if (met.settled && met.settling_time && *met.settling_time > 0 && *met.settling_time >= w.from &&
        *met.settling_time <= w.to) {
      const std::size_t i =
          std::min(y.size() - 1, static_cast<std::size_t>(std::lround(*met.settling_time / run->tr.T)));
      fig.p.markers.push_back({*met.settling_time, y[i] / unit_of(x).scale, "t_s",
                               run->model == dynamics::model_kind::compensated ? 1 : 0});
    }
  }
  // The large-signal curves wide and solid under the linear ones: where the two models agree
  // the linear line runs inside the wider band, and both can be seen.
  std::vector<series> under;
  for (const auto* run : big)
    if (run->ran()) {
      const bool comp = run->model == dynamics::model_kind::compensated;
      under.push_back(state_series(run->dev, x, unit_of(x).scale, "large-signal, " + to_string(run->model),
                                   comp ? 3 : 2, line_style::solid, 3.2, w));
    }
  fig.p.lines.insert(fig.p.lines.begin(), std::make_move_iterator(under.begin()),
                     std::make_move_iterator(under.end()));
  if (x == model_state::pressure) {
    const double margin = (st.relief_setting - st.op.P_0) / U.pressure;
    if (relief_in_view(fig.p, margin))
      fig.p.limits.push_back({margin, "relief setting"});
    else if (!zoomed)
      fig.caption = fmt::format("The relief setting, {} above P_0, is off the scale.",
                                fqu(st.relief_setting - st.op.P_0, U.pressure, 1));
  }
  return fig;
}

/// The metrics table of a scenario's runs, linear and large-signal; a state's note (why a metric is
/// none) goes to `notes`.
data_table metrics_table(const scenario_runs& sc, const unit_set& U, std::vector<std::string>& notes) {
  using dynamics::model_state;
  const auto unit_of = [&](model_state y) { return state_unit(y, U); };
  data_table m;
  m.title = "Metrics";
  m.columns = {{"model", "", align::left, 1.6, true},  {"state", "", align::left, 0.7},
               {"unit", "", align::left, 0.5},         {"peak", "", align::decimal, 0.9},
               {"t_peak", "s", align::decimal, 0.7},   {"final", "", align::decimal, 0.9},
               {"reference", "", align::decimal, 0.9}, {"overshoot", "%", align::decimal, 0.8},
               {"rise", "s", align::decimal, 0.7},     {"settling", "s", align::decimal, 0.9}};
  const auto metric_rows = [&](const std::string& model, const std::string& label, const auto& metrics_of) {
    for (const model_state x : dynamics::model_states) {
      const dynamics::signal_metrics& met = metrics_of(x);
      const double scale = unit_of(x).scale;
      if (met.negligible) {
        m.rows.push_back(
            {label, dynamics::info(x).key, unit_of(x).print, "–", "–", "–", "–", "–", "–", "no response"});
        continue;
      }
      m.rows.push_back({label, dynamics::info(x).key, unit_of(x).print, g(met.peak / scale, 5),
                        f(met.peak_time, 3), g(met.final / scale, 5),
                        met.reference ? g(*met.reference / scale, 5) : "none",
                        metric_cell(met.overshoot_pct, 1), metric_cell(met.rise_time, 3),
                        met.settled ? f(*met.settling_time, 3) : "not settled"});
      if (!met.why.empty() &&
          (met.reference_from == dynamics::reference_kind::none || met.returns || !met.overshoot_pct))
        notes.push_back(fmt::format("{} {}: {}", model, dynamics::info(x).key, met.why));
    }
  };
  for (const auto* run : sc.runs)
    // A run that crossed a limit of the linear model is flagged with a dagger (notes below).
    metric_rows(
        to_string(run->model), to_string(run->model) + (run->limits.empty() ? "" : " †"),
        [run](model_state x) -> const dynamics::signal_metrics& { return dynamics::metrics_of(*run, x); });
  for (const auto* run : sc.big)
    if (run->ran())
      metric_rows(
          "large-signal " + to_string(run->model), "LS " + to_string(run->model),
          [run](model_state x) -> const dynamics::signal_metrics& { return dynamics::metrics_of(*run, x); });
  return m;
}

/// The absolute values of a scenario's runs a reviewer checks against the drive's task and the
/// ratings: the speed at the load (through the reductor), the load pressure and, large-signal,
/// each line's.
data_table absolute_values(const scenario_runs& sc, const dossier_input& in, const unit_set& U) {
  const auto& st = in.dyn->setup;
  const double N = in.input->rot && in.input->rot->red ? in.input->rot->red->N : 1.0;
  data_table a;
  a.title = "Absolute values";
  a.columns = {{"run", "", align::left, 1.6, true},
               {"load speed, final", "rpm", align::decimal, 1.0},
               {"load speed, peak", "rpm", align::decimal, 1.0},
               {"load pressure, final", U.pressure.print, align::decimal, 1.0},
               {"load pressure, peak", U.pressure.print, align::decimal, 1.0},
               {"line A / B, peak", U.pressure.print, align::left, 1.2}};
  const auto peak_of = [](const std::vector<double>& y, double base) {
    double v = 0;
    for (const double x : y) v = std::abs(base + x) > std::abs(v) ? base + x : v;
    return v;
  };
  for (const auto* run : sc.runs)
    a.rows.push_back({to_string(run->model), g((st.op.Omega_0 + run->tr.w.back()) / N / rpm, 4),
                      g(peak_of(run->tr.w, st.op.Omega_0) / N / rpm, 4),
                      g((st.op.P_0 + run->tr.p.back()) / U.pressure, 4),
                      g(peak_of(run->tr.p, st.op.P_0) / U.pressure, 4), "–"});
  for (const auto* run : sc.big)
    if (run->ran() && !run->abs.omega.empty()) {
      const auto& A = run->abs;
      std::vector<double> dp(A.g_A.size());
      for (std::size_t i = 0; i < dp.size(); ++i) dp[i] = A.g_A[i] - A.g_B[i];
      a.rows.push_back(
          {"LS " + to_string(run->model), g(A.omega.back() / N / rpm, 4), g(peak_of(A.omega, 0) / N / rpm, 4),
           g(dp.back() / U.pressure, 4), g(peak_of(dp, 0) / U.pressure, 4),
           fmt::format("{} / {}", g(*std::max_element(A.g_A.begin(), A.g_A.end()) / U.pressure, 4),
                       g(*std::max_element(A.g_B.begin(), A.g_B.end()) / U.pressure, 4))});
    }
  return a;
}

/// The paragraphs under a scenario's tables: each run's length and relief energy, each large-signal
/// run's effects and ratings, and the notes of `notes` with those of the runs beyond their limits.
void run_notes(section& s, const scenario_runs& sc, const dynamics::dynamics_setup& st, const unit_set& U,
               std::vector<std::string> notes) {
  const auto& runs = sc.runs;
  const auto& big = sc.big;
  std::string relief;
  for (const auto* run : runs)
    relief += fmt::format("{}{}: {} s{}, relief valve open {} s, energy dissipated {} J",
                          relief.empty() ? "" : "; ", run->model, short_number(run->duration),
                          run->duration_given ? " (given)" : "", f(run->tr.relief_open_time, 3),
                          g(run->tr.relief_energy, 4));
  s.blocks.push_back(paragraph{relief + " (eq. 4.39–4.40).", true, false});
  for (const auto* run : big) {
    if (!run->ran()) {
      notes.push_back(
          fmt::format("The large-signal run ({}) was not completed: {}.", run->model, run->failure));
      continue;
    }
    std::string acted;
    for (const auto& e : run->effects)
      acted += fmt::format("{}{} from {} s", acted.empty() ? "" : ", ", dynamics::describe_effect(e.effect),
                           short_number(e.first_time));
    std::string beyond;
    for (const auto& x : dynamics::check_ratings(run->abs, st.ratings))
      beyond += (beyond.empty() ? "; beyond the ratings: " : "; ") + review::render(review::describe(x), U);
    s.blocks.push_back(paragraph{
        fmt::format("LS {}: relief valves passed flow {} s and dissipated {} J (∫ Δp·Q_relief dt); energy "
                    "balance residual {}; {}{}.",
                    run->model, f(run->dev.relief_open_time, 3), g(run->abs.E_relief, 4),
                    e(run->abs.energy_residual), acted.empty() ? "no limit acted" : acted, beyond),
        true, false});
  }
  for (const auto* run : runs)
    if (!run->limits.empty()) {
      std::string what;
      for (const auto& x : run->limits)
        what += fmt::format("{}{} from {} s", what.empty() ? "" : "; ",
                            review::render(review::describe(x), U), short_number(x.first_time));
      notes.push_back(fmt::format("† {}: {}; the linear response after {} s is not physical.", run->model,
                                  what, short_number(run->limits.front().first_time)));
    }
  for (const auto& n : notes) s.blocks.push_back(paragraph{n, true, false});
}

section transients_section(const dossier_input& in, const dossier_template& tpl) {
  const unit_set& U = units_of(tpl.units);
  const auto& r = *in.dyn;
  section s = dossier_section("transients");
  transients_intro(s, r, U);
  int scenario_no = 0;
  for (const auto& name : scenario_names(r)) {
    scenario_runs sc{name, ++scenario_no, {}, {}, r.large_signal.not_run.empty()};
    for (const auto& run : r.runs)
      if (run.name == name) sc.runs.push_back(&run);
    sc.big = large_signal_partners(r, sc.runs);
    if (scenario_no > 1) s.blocks.push_back(page_break{});
    const auto* r0 = sc.runs.front();
    s.blocks.push_back(heading{2, fmt::format("Scenario “{}”: Δu = {} A, Δm = {} {}", name, g(r0->du, 4),
                                              g(r0->dm / U.torque, 4), U.torque.print)});
    // A run much longer than its oscillation (a slow pole sets the duration): the speed and the
    // pressure again over the first periods, where a reviewer reads the oscillation.
    const std::optional<time_window> zoom = zoom_window(r, sc.runs);
    for (const auto x : dynamics::model_states) {
      s.blocks.push_back(state_figure(sc, x, {}, r.setup, tpl, U));
      if (zoom && x != dynamics::model_state::flow)
        s.blocks.push_back(state_figure(sc, x, *zoom, r.setup, tpl, U));
    }
    if (sc.with_large)
      large_signal_figures(s, sc.big, r.large_signal, in.input->p_s, tpl, U, scenario_no, name);
    std::vector<std::string> notes;
    s.blocks.push_back(metrics_table(sc, U, notes));
    s.blocks.push_back(absolute_values(sc, in, U));
    run_notes(s, sc, r.setup, U, std::move(notes));
  }
  return s;
}

}  // namespace

std::optional<time_window> zoom_window(const dynamics::dynamics_result& r,
                                       const std::vector<const dynamics::run_result*>& runs) {
  double period = 0;  // [s]
  for (const auto* m : {&r.uncompensated, &r.compensated})
    for (const auto& l : m->eigenvalues)
      if (std::abs(l.imag()) > 1e-9 * std::abs(l))
        period = std::max(period, 2 * std::numbers::pi / std::abs(l.imag()));
  double longest = 0;  // [s]
  for (const auto* run : runs) longest = std::max(longest, run->duration);
  if (period <= 0 || !std::isfinite(period)) return std::nullopt;
  const double width = dynamics::round_up_125(4 * period);
  if (longest < 5 * width) return std::nullopt;
  // The earliest speed peak that overshoots (a monotone approach peaks at its end and says nothing).
  std::optional<double> peak;  // [s]
  for (const auto* run : runs) {
    const auto& m = run->speed;
    if (!m.negligible && m.overshoot_pct && *m.overshoot_pct >= 0.5 && std::isfinite(m.peak_time))
      peak = std::min(peak.value_or(m.peak_time), m.peak_time);
  }
  const double half = width / 2;
  double from = peak && *peak > period ? std::floor((*peak - period) / half) * half : 0.0;
  from = std::clamp(from, 0.0, std::max(0.0, longest - width));
  return time_window{from, from + width};
}

std::vector<block> findings_blocks(const std::vector<review::finding>& findings, const unit_set& U,
                                   const std::function<std::string(const review::finding&)>& where) {
  // One note a kind of finding, errors first: the first finding of the kind in full, and the
  // other subjects it concerns.
  std::vector<std::vector<const review::finding*>> groups;
  for (const auto level : {review::severity::error, review::severity::warning, review::severity::note})
    for (const auto& x : findings) {
      if (x.level != level) continue;
      auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& gr) {
        return gr.front()->code == x.code && gr.front()->level == level;
      });
      if (g == groups.end())
        groups.push_back({&x});
      else
        g->push_back(&x);
    }
  std::vector<block> out;
  for (const auto& g : groups) {
    const auto& first = *g.front();
    const char* label = first.level == review::severity::error     ? "Error"
                        : first.level == review::severity::warning ? "Warning"
                                                                   : "Note";
    std::string text = fmt::format("{}: {}", label, review::title_of(first.code));
    if (g.size() > 1) {
      std::string others;
      for (std::size_t i = 1; i < g.size(); ++i) {
        others += (i == 1 ? "" : "; ") + g[i]->subject;
        if (where) others += where(*g[i]);
      }
      text += fmt::format(", {} times. {}{} The same for {}.", g.size(), first.text(U),
                          where ? where(first) : "", others);
    } else {
      text += ". " + first.text(U) + (where ? where(first) : "");
    }
    out.push_back(note{text, first.level != review::severity::note});
  }
  return out;
}

namespace {

/// The dossier's page of the evidence for a finding: the transients of its scenario, the
/// dynamics section for the pump control, the components for the rest.
std::string evidence_page(const review::finding& f, const dossier_input& in) {
  if (in.dyn) {
    // The prime mover's findings, of a scenario or a cycle: its section, where each run's row is.
    if (f.code.rfind("prime-mover-", 0) == 0) return fmt::format(" (p.\u00a0{})", page_ref("prime_mover"));
    const auto names = scenario_names(*in.dyn);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (f.subject.rfind("scenario “" + names[i] + "”", 0) == 0) {
        const bool lines = f.code == "large-signal-beyond-rating" && in.dyn->large_signal.not_run.empty();
        return fmt::format(" (p.\u00a0{})", page_ref(fmt::format("scenario-{}-{}", i + 1,
                                                                 lines ? "line-pressures" : "speed")));
      }
    // A duty cycle's finding: its line pressures, where its ratings, pressures and relief show.
    std::vector<std::string> cycles;
    for (const auto& c : in.dyn->cycles)
      if (std::find(cycles.begin(), cycles.end(), c.name) == cycles.end()) cycles.push_back(c.name);
    for (std::size_t i = 0; i < cycles.size(); ++i)
      if (f.subject.rfind("cycle “" + cycles[i] + "”", 0) == 0)
        return fmt::format(" (p.\u00a0{})", page_ref(fmt::format("cycle-{}-pressures", i + 1)));
    if (f.subject.rfind("speed loop", 0) == 0) return fmt::format(" (p.\u00a0{})", page_ref("speed_control"));
    if (f.subject == "heat balance" || f.code.rfind("oil-viscosity-at-", 0) == 0)
      return fmt::format(" (p.\u00a0{})", page_ref("thermal"));
    if (f.subject == "pump control" || f.subject == "step size" ||
        f.subject.find("model") != std::string::npos)
      return fmt::format(" (p.\u00a0{})", page_ref("dynamics"));
  }
  return fmt::format(" (p.\u00a0{})", page_ref("components"));
}

/// A rule's margin this close to zero is a catalogue class matched exactly (10 µm for 10 µm, after
/// the unit's round trip), not a design sitting at its limit [-].
constexpr double exact_match = 1e-9;

/// One criterion of the verdict: what it asks, whether it passes, and the evidence.
struct verdict_criterion {
  std::string what;
  std::optional<bool> pass;  ///< nullopt: not decided (no data)
  std::string evidence;
};

/// The findings of `F` that are errors with one of `codes`.
std::vector<const review::finding*> errors_of(const std::vector<review::finding>& F,
                                              std::initializer_list<const char*> codes) {
  std::vector<const review::finding*> out;
  for (const auto& f : F)
    if (f.level == review::severity::error)
      for (const char* c : codes)
        if (f.code == c) out.push_back(&f);
  return out;
}

/// 1. Every design rule of the chosen components, and every rating the settings must stay under.
verdict_criterion rules_criterion(const dossier_input& in, const unit_set& U) {
  const auto& d = *in.d;
  const auto& F = *in.findings;
  const auto page_of = [&](const review::finding& f) { return evidence_page(f, in); };
  std::size_t n = 0, failed = 0;
  const design::rule_check* tightest = nullptr;
  std::string tight_id;
  for (const auto& fam : d.candidates)
    for (const auto& e : fam.entries)
      if (e.chosen)
        for (const auto& r : e.checks) {
          ++n;
          if (r.margin() < 0) ++failed;
          // The tightest rule with some margin: an exact match of a catalogue class (margin 0)
          // says nothing about how close the design sits.
          if (std::abs(r.margin()) > exact_match && (!tightest || r.margin() < tightest->margin())) {
            tightest = &r;
            tight_id = e.id;
          }
        }
  const auto rated = errors_of(F, {"pump-pressure-over-rating", "relief-setting-over-rating",
                                   "loop-rating-below-relief", "charge-rating-below-pressure"});
  std::string ev = fmt::format("{} rules of the chosen components, {} failed", n, failed);
  if (tightest)
    ev += fmt::format("; the tightest: {} of {}, margin {:+.1f} %", tightest->rule, tight_id,
                      100 * tightest->margin());
  ev += fmt::format(" (p.\u00a0{})", page_ref("findings"));
  for (const auto* f : rated) ev += ". " + f->text(U) + page_of(*f);
  return {"Every design rule and component rating is met", failed == 0 && rated.empty(), ev};
}

/// 2. Every run within the ratings: the large-signal runs, which are what the hardware does.
verdict_criterion ratings_criterion(const dossier_input& in) {
  const auto* r = in.dyn;
  const auto& F = *in.findings;
  const auto page_of = [&](const review::finding& f) { return evidence_page(f, in); };
  if (r->large_signal.not_run.empty()) {
    std::size_t n = 0;
    std::vector<std::string> beyond;
    for (const auto& big : r->large_signal.runs) n += big.ran() ? 1 : 0;
    for (const auto& c : r->cycles) n += c.ran() ? 1 : 0;  // the duty cycles' runs count too
    for (const auto* f : errors_of(F, {"large-signal-beyond-rating", "cycle-beyond-rating"}))
      beyond.push_back(f->subject + page_of(*f));
    std::string ev = beyond.empty()
                         ? fmt::format(
                               "all {} large-signal runs stay within the ratings of the "
                               "pipes, pump, motor and relief valves",
                               n)
                         : fmt::format("{} of {} large-signal runs {} beyond a rating: ", beyond.size(), n,
                                       beyond.size() == 1 ? "goes" : "go");
    for (std::size_t i = 0; i < beyond.size(); ++i) ev += (i ? "; " : "") + beyond[i];
    return {"Every run stays within the components' ratings", beyond.empty(), ev};
  }
  return {"Every run stays within the components' ratings", std::nullopt,
          "not decided: the large-signal model did not run (" + r->large_signal.not_run + ")"};
}

/// 3. The design speed, reachable at full control current with compensation.
verdict_criterion speed_criterion(const dynamics::dynamics_setup& st, const unit_set& U) {
  if (st.reach.known)
    return verdict_criterion(
        {"The design speed is reachable with pressure compensation", st.reach.reaches_design_speed(),
         fmt::format("Ω_m = {}; at full current U_max = {} the drive reaches {} with compensation "
                     "and {} without (p.\u00a0{})",
                     review::render(review::q(review::quantity_kind::speed, st.reach.design_speed), U),
                     review::render(review::q(review::quantity_kind::current, st.reach.U_max, 3), U),
                     review::render(review::q(review::quantity_kind::speed, st.reach.compensated), U),
                     review::render(review::q(review::quantity_kind::speed, st.reach.uncompensated), U),
                     page_ref("dynamics"))});
  return {"The design speed is reachable with pressure compensation", std::nullopt,
          "not decided: the pump has no control data (I_0, I_max)"};
}

/// 4. The design control current and the operating currents inside the pump's range; none for a
/// pump without control data.
std::optional<verdict_criterion> currents_criterion(const dynamics::dynamics_setup& st, const unit_set& U) {
  if (!(st.U_max > 0)) return std::nullopt;
  const bool in_range = st.U_m <= st.U_max && st.op.U_0 >= 0 && st.op.U_0 <= st.U_max && st.op.U_0c >= 0 &&
                        st.op.U_0c <= st.U_max;
  return verdict_criterion(
      {"The control currents lie within the pump's range", in_range,
       fmt::format("design control current U_m = {}{}; operating currents U_0 = {}, U_0c = {}; range "
                   "0 to {} (I_max − I_0) (p.\u00a0{})",
                   review::render(review::q(review::quantity_kind::current, st.U_m, 3), U),
                   st.U_m > st.U_max ? ", out of range" : "",
                   review::render(review::q(review::quantity_kind::current, st.op.U_0, 3), U),
                   review::render(review::q(review::quantity_kind::current, st.op.U_0c, 3), U),
                   review::render(review::q(review::quantity_kind::current, st.U_max, 3), U),
                   page_ref("dynamics"))});
}

/// 5. The compensated damping at or above its target.
verdict_criterion damping_criterion(const dynamics::dynamics_result& r) {
  const auto& st = r.setup;
  const auto zeta = r.compensated.zeta;
  if (st.K_p_tuned) {
    const bool ok = !zeta || *zeta >= st.target_damping * (1 - 1e-3);
    return verdict_criterion(
        {"The compensated damping meets its target", ok,
         fmt::format("{} against the target ζ = {} (p.\u00a0{})",
                     zeta ? fmt::format("ζ = {:.3f}", *zeta) : std::string("overdamped (no complex pair)"),
                     short_number(st.target_damping), page_ref("dynamics"))});
  }
  return verdict_criterion(
      {"The compensated damping meets its target", std::nullopt,
       fmt::format("not decided: the case gives K_p, not target_damping; with compensation {}, without {} "
                   "(p.\u00a0{})",
                   zeta ? fmt::format("ζ = {:.3f}", *zeta) : std::string("overdamped"),
                   r.uncompensated.zeta ? fmt::format("ζ = {:.3f}", *r.uncompensated.zeta)
                                        : std::string("overdamped"),
                   page_ref("dynamics"))});
}

section verdict_section(const dossier_input& in, const unit_set& U) {
  section s = dossier_section("verdict");
  const auto& F = *in.findings;
  const auto page_of = [&](const review::finding& f) { return evidence_page(f, in); };
  std::vector<verdict_criterion> cs = {rules_criterion(in, U)};
  if (const auto* r = in.dyn) {
    cs.push_back(ratings_criterion(in));
    cs.push_back(speed_criterion(r->setup, U));
    if (auto c = currents_criterion(r->setup, U)) cs.push_back(std::move(*c));
    cs.push_back(damping_criterion(*r));
  }
  std::size_t failed = 0, open = 0;
  for (const auto& c : cs) {
    if (c.pass && !*c.pass) ++failed;
    if (!c.pass) ++open;
  }
  const std::string verdict =
      failed > 0 ? fmt::format("The design does not pass: {} of the {} criteria {}.", failed, cs.size(),
                               failed == 1 ? "fails" : "fail")
      : open > 0 ? fmt::format("The design passes the {} criteria that could be decided; {} could not be.",
                               cs.size() - open, open)
                 : fmt::format("The design passes all {} criteria.", cs.size());
  s.blocks.push_back(note{verdict, failed > 0});
  data_table t;
  t.title = "Criteria";
  t.columns = {{"criterion", "", align::left, 1.6},
               {"result", "", align::left, 0.5},
               {"evidence", "", align::left, 3.4}};
  for (const auto& c : cs) {
    t.rows.push_back({c.what, !c.pass ? "not decided" : *c.pass ? "pass" : "FAIL", c.evidence});
    t.emphasised.push_back(c.pass && !*c.pass);
  }
  s.blocks.push_back(t);
  std::vector<review::finding> deciding;
  for (const auto& f : F)
    if (f.level == review::severity::error) deciding.push_back(f);
  if (!deciding.empty()) {
    s.blocks.push_back(heading{2, "The findings that decide it"});
    for (auto& b : findings_blocks(deciding, U, page_of)) s.blocks.push_back(std::move(b));
  }
  std::size_t warnings = 0, notes = 0;
  for (const auto& f : F) {
    warnings += f.level == review::severity::warning;
    notes += f.level == review::severity::note;
  }
  s.blocks.push_back(paragraph{
      fmt::format(
          "Criteria: every design rule of the chosen components met and no setting above a component's "
          "rating; every large-signal run within the ratings of the pipes, pump, motor and relief valves; "
          "the design speed reachable at full control current with pressure compensation; the control "
          "currents inside the pump's range; the compensated damping at or above the case's "
          "target_damping. Besides the errors above, the findings (p.\u00a0{}) hold {} warning{} and {} "
          "note{}.",
          page_ref("findings"), warnings, warnings == 1 ? "" : "s", notes, notes == 1 ? "" : "s"),
      true, false});
  return s;
}

section findings_section(const dossier_input& in, const unit_set& U) {
  const auto& d = *in.d;
  section s = dossier_section("findings");
  for (auto& b :
       findings_blocks(*in.findings, U, [&](const review::finding& f) { return evidence_page(f, in); }))
    s.blocks.push_back(std::move(b));
  if (in.findings->empty()) s.blocks.push_back(paragraph{"No findings.", false, false});
  data_table t;
  t.title = "Every design rule of the chosen components";
  t.columns = {{"component", "", align::left, 1.2},
               {"rule", "", align::left, 2.6},
               {"value vs limit", "", align::left, 1.8},
               {"margin", "%", align::decimal, 0.7}};
  for (const auto& fam : d.candidates)
    for (const auto& e : fam.entries)
      if (e.chosen)
        for (const auto& r : e.checks) {
          t.rows.push_back({e.id, r.rule, value_vs_limit(r, U), fmt::format("{:+.1f}", 100 * r.margin())});
          // An exact match (a filtration class equal to the one required) is met, not tight.
          t.emphasised.push_back(r.margin() < 0.1 && std::abs(r.margin()) > exact_match);
        }
  s.blocks.push_back(t);
  s.blocks.push_back(
      paragraph{"Rules met with less than 10 % margin are in bold; an exact match of a catalogue class "
                "(margin 0) is not.",
                true, false});
  return s;
}

section appendix_section(const dossier_input& in) {
  const auto& d = *in.d;
  section s = dossier_section("appendix");
  data_table t;
  t.title = "Catalogue rows used";
  t.columns = {
      {"id", "", align::left, 1.0}, {"file:line", "", align::left, 1.2}, {"source", "", align::left, 3.0}};
  const auto add = [&](const std::string& id, const catalogue::row_origin& o) {
    t.rows.push_back(
        {id, fmt::format("{}:{}", std::filesystem::path(o.file).filename().string(), o.line), o.source});
  };
  if (d.cyl) add(d.cyl->id, d.cyl->origin);
  if (d.mot) add(d.mot->id, d.mot->origin);
  add(d.pump.id, d.pump.origin);
  add(d.suction.id, d.suction.origin);
  if (d.delivery.id != d.suction.id) add(d.delivery.id, d.delivery.origin);
  if (d.ret.id != d.suction.id && d.ret.id != d.delivery.id) add(d.ret.id, d.ret.origin);
  if (d.dv) add(d.dv->id, d.dv->origin);
  add(d.rv.id, d.rv.origin);
  if (d.charge) {
    const auto& ch = *d.charge;
    add(ch.pump.id, ch.pump.origin);
    add(ch.filter.id, ch.filter.origin);
    add(ch.relief.id, ch.relief.origin);
    add(ch.check.id, ch.check.origin);
    if (ch.drain && ch.drain->id != d.suction.id) add(ch.drain->id, ch.drain->origin);
  } else {
    add(d.filter.id, d.filter.origin);
  }
  s.blocks.push_back(t);
  s.blocks.push_back(
      heading{2, "The case file as given: " + std::filesystem::path(in.input->path).filename().string()});
  s.blocks.push_back(paragraph{in.input->text, false, true});
  return s;
}

}  // namespace

std::vector<std::string> scenario_names(const dynamics::dynamics_result& r) {
  std::vector<std::string> names;
  for (const auto& run : r.runs)
    if (std::find(names.begin(), names.end(), run.name) == names.end()) names.push_back(run.name);
  return names;
}

series state_series(const dynamics::trajectory& tr, dynamics::model_state x, double scale, std::string label,
                    int colour, line_style style, double width_pt, time_window w) {
  const auto& all = dynamics::samples(tr, x);
  series sr{std::move(label), {}, {}, colour, style, width_pt};
  // A zoom keeps the samples of its window, and its own 2000 buckets.
  std::vector<double> part;
  std::size_t first = 0;
  const bool whole = w.whole() || all.empty() || !(tr.T > 0);
  if (!whole) {
    const double last = static_cast<double>(all.size() - 1);
    const double i0 = std::clamp(std::floor(w.from / tr.T), 0.0, last);
    const double i1 = std::clamp(std::ceil(w.to / tr.T), i0, last);
    first = static_cast<std::size_t>(i0);
    part.assign(all.begin() + static_cast<std::ptrdiff_t>(first),
                all.begin() + static_cast<std::ptrdiff_t>(i1) + 1);
  }
  const auto& y = whole ? all : part;
  // Long runs are plotted through their min/max envelope (transients.csv keeps every sample).
  const auto keep = decimate_minmax(y, 2000);
  sr.x.reserve(keep.size());
  sr.y.reserve(keep.size());
  for (const std::size_t i : keep) {
    sr.x.push_back(static_cast<double>(first + i) * tr.T);
    sr.y.push_back(y[i] / scale);
  }
  return sr;
}

void add_run_series(plot& p, const dynamics::run_result& run, dynamics::model_state x, double scale,
                    const std::string& label, int colour, line_style style, double width_pt, time_window w) {
  series line = state_series(run.tr, x, scale, label, colour, style, width_pt, w);
  if (run.limits.empty()) {
    p.lines.push_back(std::move(line));
    return;
  }
  const double t_x = run.limits.front().first_time;
  series beyond{label + ", beyond its limits", {}, {}, colour, line_style::dotted, 1.1};
  std::size_t cut = 0;
  while (cut < line.x.size() && line.x[cut] < t_x) ++cut;
  const auto from = static_cast<std::ptrdiff_t>(cut > 0 ? cut - 1 : 0);  // joined at the last sample before
  beyond.x.assign(line.x.begin() + from, line.x.end());
  beyond.y.assign(line.y.begin() + from, line.y.end());
  line.x.resize(cut);
  line.y.resize(cut);
  if (line.x.empty()) line.label.clear();
  p.lines.push_back(std::move(line));
  p.lines.push_back(std::move(beyond));
}

kv_table fingerprints(std::vector<std::pair<std::string, std::string>> cases, const dossier_input& in) {
  kv_table fp;
  fp.title = "Input fingerprints (SHA-256)";
  fp.mono_values = true;
  fp.rows = std::move(cases);
  for (const auto& [file, hash] : in.catalogue_sha256)
    fp.rows.push_back({std::filesystem::path(file).filename().string(), hash});
  if (!in.template_sha256.empty()) fp.rows.push_back({"template", in.template_sha256});
  return fp;
}

paragraph sign_off() {
  return {"Signed off — designer: ____________________   checker: ____________________", false, false};
}

bool relief_in_view(const plot& p, double smallest_margin) {
  double peak = 0;
  for (const auto& sr : p.lines)
    for (const double y : sr.y)
      if (std::isfinite(y)) peak = std::max(peak, std::abs(y));
  return peak >= 0.25 * smallest_margin;
}

display_unit state_unit(dynamics::model_state x, const unit_set& U) {
  return x == dynamics::model_state::speed      ? rad_s
         : x == dynamics::model_state::pressure ? U.pressure
                                                : U.flow;
}

section titled_section(std::string id, const std::string& title) {
  section s{std::move(id), title, {}};
  s.blocks.push_back(heading{1, title});
  return s;
}

std::vector<component_description> component_descriptions(const design::design& d, const unit_set& U) {
  std::vector<component_description> v;
  if (d.cyl)
    v.push_back({"cylinder",
                 "Cylinder",
                 d.cyl->id,
                 {{"piston / rod diameter", fq(d.cyl->D_p, U.size, 1) + " / " + fqu(d.cyl->D_r, U.size, 1)},
                  {"maximum stroke", fqu(d.cyl->stroke_max, U.size, 0)},
                  {"pressure rating", fqu(d.cyl->p_max, U.pressure, 0)}},
                 {{"necessary flow (eq. 2.11)", fqu(d.Q_req, U.flow, 3)},
                  {"load pressure (eq. 2.10)", fqu(d.p_load, U.pressure, 3)}}});
  else {
    const auto& m = *d.mot;
    v.push_back(
        {"motor",
         "Motor",
         m.id,
         {{"displacement", fqu(m.D_m, U.displacement, 2) +
                               // the SI value of Table 5.1's D_m; the US dossier shows US units only
                               (same_unit(U.displacement, cm3_rev) ? " (" + e(m.D_m) + " m³/rad)" : "")},
          {"speed / pressure rating", f(m.n_max / rpm, 0) + " rpm / " + fqu(m.p_max, U.pressure, 0)},
          {"efficiencies η_m / η_v", f(m.eta_m, 2) + " / " + f(m.eta_v, 2)},
          {"rotor inertia", g(m.J_m / U.inertia) + " " + U.inertia.print}},
         {{"torque at the motor M + B·Ω (eq. 2.8)", fqu(d.shifted->M_m, U.torque, 3)},
          {"necessary flow", fqu(d.Q_req, U.flow, 3)},
          {"load pressure (eq. 2.13)", fqu(d.p_load, U.pressure, 3)}}});
  }
  const auto& p = d.pump;
  v.push_back(
      {"pump",
       "Pump",
       p.id,
       {{"kind", to_string(p.control) + " " + to_string(p.type) +
                     (p.construction != pump_construction::none ? ", " + to_string(p.construction) : "")},
        {"displacement", fqu(p.D_p, U.displacement, 2)},
        {"speed / pressure rating", f(p.n_max / rpm, 0) + " rpm / " + fqu(p.p_max, U.pressure, 0)},
        {"efficiencies η_v / η_m", f(p.eta_v, 2) + " / " + f(p.eta_m, 2)}},
       {{"theoretical / actual flow", fq(d.Q_th, U.flow, 3) + " / " + fqu(d.Q_p, U.flow, 3)}}});
  const auto pipe = [&](const char* role, const char* title, const catalogue::pipe& x, double Q,
                        const char* at) {
    v.push_back(
        {role,
         title,
         x.id,
         {{"DN, inner / outer diameter",
           fmt::format("DN{} — {} / {}", short_number(x.dn), fq(x.ID, U.size, 1), fqu(x.OD, U.size, 1))},
          {"pressure rating", fqu(x.p_max, U.pressure, 0)}},
         {{std::string("velocity at the ") + at, fqu(design::bore_velocity(Q, x.ID), U.velocity, 3)}}});
  };
  const auto valve = [&](const char* role, const char* title, const std::string& id, double ng, double p_max,
                         double Q_max) {
    v.push_back({role,
                 title,
                 id,
                 {{"nominal size, rating", fmt::format("NG{}, {}, {}", short_number(ng),
                                                       fqu(p_max, U.pressure, 0), fqu(Q_max, U.flow, 0))}},
                 {}});
  };
  const auto filter = [&](const char* role, const char* title, const catalogue::filter& x) {
    v.push_back(
        {role,
         title,
         x.id,
         {{"rating", fmt::format("{}, {}", fqu(x.Q_max, U.flow, 0), fqu(x.filtration, U.filtration, 0))},
          {"loss coefficient K_f (eq. 2.22)", fqu(x.K_f, U.loss_coefficient, 0)}},
         {}});
  };
  if (d.charge) {
    // The charged loop (issue 20): the loop's lines and valves, then the charge circuit.
    const auto& ch = *d.charge;
    pipe("line_a", "Loop line A", *d.line_a, d.Q_p, "pump flow");
    pipe("line_b", "Loop line B", *d.line_b, d.Q_p, "pump flow");
    valve("loop_relief_valve", "Cross-port relief valves (2)", d.rv.id, d.rv.ng, d.rv.p_max, d.rv.Q_max);
    v.push_back(
        {"charge_pump",
         "Charge pump",
         ch.pump.id,
         {{"kind", to_string(ch.pump.control) + " " + to_string(ch.pump.type) + ", on the main pump's shaft"},
          {"displacement", fqu(ch.pump.D_p, U.displacement, 2)},
          {"speed / pressure rating",
           f(ch.pump.n_max / rpm, 0) + " rpm / " + fqu(ch.pump.p_max, U.pressure, 0)},
          {"efficiencies η_v / η_m", f(ch.pump.eta_v, 2) + " / " + f(ch.pump.eta_m, 2)}},
         {{"charge flow (eq. 2.16) / required",
           fq(ch.flow, U.flow, 3) + " / " + fqu(ch.Q_required, U.flow, 3)},
          {"loop leakage + flushing flow", fq(ch.Q_leak, U.flow, 3) + " + " + fqu(ch.Q_flushing, U.flow, 3)},
          {"charge pressure / shaft power",
           fqu(ch.pressure, U.pressure, 1) + " / " + fqu(ch.power, U.power, 3)}}});
    pipe("charge_suction_pipe", "Charge suction pipe", ch.suction, ch.flow, "charge flow");
    filter("charge_filter", "Charge filter", ch.filter);
    valve("charge_relief_valve", "Charge relief valve", ch.relief.id, ch.relief.ng, ch.relief.p_max,
          ch.relief.Q_max);
    valve("check_valve", "Make-up check valves (2)", ch.check.id, ch.check.ng, ch.check.p_max,
          ch.check.Q_max);
    if (ch.Q_flushing > 0)
      v.push_back({"flushing_valve",
                   "Loop flushing valve",
                   "-",
                   {},
                   {{"flow from the low line, to the motor's case", fqu(ch.Q_flushing, U.flow, 3)}}});
    if (ch.drain) pipe("drain_pipe", "Case drain pipe", *ch.drain, ch.Q_drain, "drain flow");
    return v;
  }
  pipe("suction_pipe", "Suction pipe", d.suction, d.Q_p, "pump flow");
  pipe("delivery_pipe", "Delivery pipe", d.delivery, d.Q_p, "pump flow");
  pipe("return_pipe", "Return pipe", d.ret, d.Q_p, "pump flow");
  if (d.dv) valve("directional_valve", "Directional valve", d.dv->id, d.dv->ng, d.dv->p_max, d.dv->Q_max);
  valve("relief_valve", "Relief valve", d.rv.id, d.rv.ng, d.rv.p_max, d.rv.Q_max);
  filter("filter", "Return filter", d.filter);
  return v;
}

namespace {

/// The dossier's sections, one row each, in the default order (templates/default.toml's): the id
/// a template's sections.order names, the title of its heading, whether it needs the dynamic
/// model (a case without [dynamics] leaves it out), and the function that assembles it.
struct section_kind {
  const char* id;
  const char* title;
  bool needs_dynamics;
  section (*make)(const dossier_input&, const dossier_template&);
};

const std::vector<section_kind>& dossier_sections() {
  using T = const dossier_template&;
  using I = const dossier_input&;
  static const std::vector<section_kind> rows = {
      {"title", "Title page", false, [](I in, T t) { return title_section(in, t); }},
      {"verdict", "Verdict", false, [](I in, T t) { return verdict_section(in, units_of(t.units)); }},
      {"requirements", "Requirements", false,
       [](I in, T t) { return requirements_section(in, units_of(t.units)); }},
      {"components", "Selected components", false,
       [](I in, T t) { return components_section(in, units_of(t.units)); }},
      {"losses", "Pressure losses", false, [](I in, T t) { return losses_section(in, t); }},
      {"dynamics", "Dynamic model", true, [](I in, T t) { return dynamics_section(in, units_of(t.units)); }},
      {"frequency", "Frequency response", true, [](I in, T t) { return frequency_section(in, t); }},
      {"transients", "Transients", true, [](I in, T t) { return transients_section(in, t); }},
      {"speed_control", "Speed control", true, [](I in, T t) { return speed_control_section(in, t); }},
      {"cycles", "Duty cycles", true, [](I in, T t) { return cycles_section(in, t); }},
      {"prime_mover", "Prime mover", true, [](I in, T t) { return prime_mover_section(in, t); }},
      {"thermal", "Heat balance", true, [](I in, T t) { return thermal_section(in, t); }},
      {"findings", "Findings", false, [](I in, T t) { return findings_section(in, units_of(t.units)); }},
      {"appendix", "Appendix", false, [](I in, T) { return appendix_section(in); }},
  };
  return rows;
}

const section_kind& section_of(const std::string& id) {
  for (const auto& k : dossier_sections())
    if (id == k.id) return k;
  HSTCAD_CHECK(false, "no dossier section " + id);
  return dossier_sections().front();
}

std::string section_title(const std::string& id) {
  return section_of(id).title;
}

}  // namespace

std::vector<double> continued_phase_deg(const std::vector<dynamics::cplx>& G) {
  std::vector<double> out;
  double prev = 0;
  for (std::size_t i = 0; i < G.size(); ++i) {
    double v = std::arg(G[i]) * 180 / std::numbers::pi;
    if (i > 0) {
      while (v - prev > 180) v -= 360;
      while (v - prev < -180) v += 360;
    }
    out.push_back(v);
    prev = v;
  }
  return out;
}

section dossier_section(const std::string& id) {
  return titled_section(id, section_title(id));
}

const std::vector<std::string>& known_sections() {
  static const std::vector<std::string> ids = [] {
    std::vector<std::string> v;
    for (const auto& k : dossier_sections()) v.emplace_back(k.id);
    return v;
  }();
  return ids;
}

document assemble(const dossier_input& in, const dossier_template& t) {
  document doc;
  const auto& c = *in.input;
  doc.meta.title = "Design dossier: " + (c.title.empty() ? c.name : c.title);
  doc.meta.author = t.title.designer;
  doc.meta.subject = fmt::format("hstcad {} design of {} ({} circuit, {})", in.tool_version, c.name,
                                 to_string(c.circuit), to_string(c.actuator));
  doc.meta.keywords = "hydrostatic transmission, hydraulic circuit, design dossier, " + c.name;
  doc.meta.case_name = c.name;
  doc.meta.revision = t.title.revision;
  doc.meta.date = in.date;
  for (const auto& id : t.sections) {
    const section_kind& k = section_of(id);
    if (k.needs_dynamics && !in.dyn) continue;
    // A case without duty cycles has no "Duty cycles" section (its dossier stays as it was).
    if (std::string_view(k.id) == "cycles" && in.dyn->cycles.empty()) continue;
    if (std::string_view(k.id) == "speed_control" && !in.dyn->speed_control.requested) continue;
    if (std::string_view(k.id) == "prime_mover" && !in.dyn->large_signal.params.prime_mover.active())
      continue;
    if (std::string_view(k.id) == "thermal" && !in.dyn->thermal.requested) continue;
    doc.sections.push_back(k.make(in, t));
  }
  return doc;
}

}  // namespace hstcad::report
