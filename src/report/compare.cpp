#include "report/compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include "core/strings.hpp"
#include "report/cells.hpp"

namespace hstcad::report {

namespace {

using namespace cells;

std::string file_name(const case_file& c) {
  return std::filesystem::path(c.path).filename().string();
}

/// The gear ratio N between motor and load (eq. 2.6); 1 for a straight drive [-].
double gear_ratio(const case_file& c) {
  return c.rot && c.rot->red ? c.rot->red->N : 1.0;
}

/// "B/A − 1" as a signed percentage, or "-" where it has no meaning.
std::string change(double a, double b) {
  if (a == 0 || !std::isfinite(a) || !std::isfinite(b)) return "-";
  return fmt::format("{:+.1f}", 100 * (b / a - 1));
}
std::string change(const std::optional<double>& a, const std::optional<double>& b) {
  return a && b ? change(*a, *b) : "-";
}

/// Every key of the elements of `a`, then of `b`, each once, in the order first met: the rows of
/// a table that sets two designs side by side. `keep` chooses the elements that count.
template <class T, class Key, class Keep>
std::vector<std::string> keys_of_both(const std::vector<T>& a, const std::vector<T>& b, Key key, Keep keep) {
  std::vector<std::string> keys;
  for (const auto* v : {&a, &b})
    for (const auto& x : *v) {
      const std::string& k = std::invoke(key, x);
      if (keep(x) && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  return keys;
}
template <class T, class Key>
std::vector<std::string> keys_of_both(const std::vector<T>& a, const std::vector<T>& b, Key key) {
  return keys_of_both(a, b, key, [](const T&) { return true; });
}

/// The first element of `v` whose key is `k`, or null where that design has none.
template <class T, class Key>
const T* with_key(const std::vector<T>& v, const std::string& k, Key key) {
  const auto it = std::find_if(v.begin(), v.end(), [&](const T& x) { return std::invoke(key, x) == k; });
  return it == v.end() ? nullptr : &*it;
}

/// The two designs' names for headers: "A" and "B", with the case names in the title table.
constexpr const char* name_a = "A";
constexpr const char* name_b = "B";

// ---- key figures -----------------------------------------------------------------------------

struct figure_of {
  std::string key, label, unit;
  std::optional<double> value;  ///< none where the design has no such figure (no settled current step)
  int decimals;
};

/// The key figures of one design, in display units.
std::vector<figure_of> figures_of(const dossier_input& in, const unit_set& U) {
  const auto& d = *in.d;
  const auto& t = *in.losses;
  std::vector<figure_of> v;
  // A value in U's unit for its kind, as finely as `si_decimals` print it in SI (psi: one fewer).
  const auto in_u = [&](std::string key, std::string label, const display_unit& u, double si,
                        int si_decimals) {
    v.push_back({std::move(key), std::move(label), u.print, si / u, decimals_in(u, si_decimals)});
  };
  if (d.mot) {
    in_u("motor_displacement", "motor displacement", U.displacement, d.mot->D_m, 2);
    v.push_back({"motor_speed", "motor speed (updated)", "rpm", d.Omega_m / rpm, 1});
    v.push_back({"gear_ratio", "gear ratio N (eq. 2.6)", "", gear_ratio(*in.input), 2});
    in_u("motor_torque", "torque at the motor M + B·Ω (eq. 2.8)", U.torque, d.shifted->M_m, 3);
  }
  if (d.cyl) {
    in_u("piston_diameter", "piston diameter", U.size, d.cyl->D_p, 1);
    in_u("rod_diameter", "rod diameter", U.size, d.cyl->D_r, 1);
  }
  in_u("load_pressure", d.cyl ? "load pressure (eq. 2.10)" : "load pressure (eq. 2.13)", U.pressure, d.p_load,
       3);
  in_u("necessary_flow", "necessary flow", U.flow, d.Q_req, 3);
  in_u("pump_displacement", "pump displacement", U.displacement, d.pump.D_p, 2);
  in_u("pump_flow", "pump flow Q_p", U.flow, d.Q_p, 3);
  v.push_back({"delivery_dn", "delivery pipe DN", "", d.delivery.dn, 0});
  in_u("total_losses", "total pressure losses (eq. 3.1)", U.pressure, t.total, 4);
  in_u("loss_coefficient", "loss coefficient K_t (eq. 3.1, 3.2)", U.loss_coefficient, t.total_coefficient, 0);
  in_u("pump_pressure", "pump pressure (eq. 2.28)", U.pressure, t.pump_pressure, 3);
  in_u("relief_setting", "relief valve setting", U.pressure, t.relief_setting, 3);
  in_u("hydraulic_power", "hydraulic power ΔP_p·Q_p (eq. 2.27)", U.power, t.hydraulic_power, 4);
  in_u("shaft_power", "shaft power ΔP_p·Q_p/η_t (eq. 2.17, 2.18)", U.power, t.shaft_power, 4);
  if (in.dyn) {
    const auto& r = *in.dyn;
    for (const auto* m : {&r.uncompensated, &r.compensated}) {
      if (m->omega_n)
        v.push_back({"omega_n_" + to_string(m->model), "ω_n of the dominant pair, " + to_string(m->model),
                     "rad/s", *m->omega_n, 3});
      if (m->zeta)
        v.push_back(
            {"zeta_" + to_string(m->model), "damping ratio ζ, " + to_string(m->model), "", *m->zeta, 4});
    }
    // The worst overshoot as the dynamics stage defines it (current steps, both models, settled
    // runs only): after a torque step the speed's final value is small or zero (conclusion iii),
    // and an overshoot relative to it says little.
    // Only runs within the limits of the linear model: beyond them its relief energy is not physical.
    const std::optional<double> worst_energy =
        dynamics::largest_relief_energy(dynamics::linear_relief_energies(r));
    v.push_back({"worst_speed_overshoot",
                 "worst speed overshoot of the current steps (settled, within limits)", "%",
                 r.worst_overshoot, 1});
    v.push_back({"worst_relief_energy", "largest relief energy of a run within the limits (eq. 4.40)", "J",
                 worst_energy, 1});
  }
  return v;
}

// ---- sections --------------------------------------------------------------------------------

section title_section(const dossier_input& a, const dossier_input& b, const dossier_template& t) {
  section s{"title", "Title page", {}};
  s.blocks.push_back(heading{0, "Design comparison"});
  const auto title = [](const case_file& c) { return c.title.empty() ? c.name : c.title; };
  s.blocks.push_back(heading{2, fmt::format("{} and {}", a.input->name, b.input->name)});
  data_table designs;
  designs.title = "The two designs";
  designs.columns = {{"", "", align::left, 0.3},
                     {"case", "", align::left, 1.1},
                     {"title", "", align::left, 3.0},
                     {"case file", "", align::left, 1.3}};
  designs.rows = {{name_a, a.input->name, title(*a.input), file_name(*a.input)},
                  {name_b, b.input->name, title(*b.input), file_name(*b.input)}};
  s.blocks.push_back(designs);
  kv_table tb;
  tb.title = "Title block";
  tb.rows = {{"project", t.title.project},
             {"designer", t.title.designer},
             {"checker", t.title.checker},
             {"revision", t.title.revision},
             {"date", a.date},
             {"tool", "hstcad " + a.tool_version}};
  s.blocks.push_back(tb);
  s.blocks.push_back(fingerprints(
      {{"A: " + file_name(*a.input), a.case_sha256}, {"B: " + file_name(*b.input), b.case_sha256}}, a));
  s.blocks.push_back(contents{});
  s.blocks.push_back(sign_off());
  return s;
}

section requirements_section(const dossier_input& a, const dossier_input& b) {
  section s = titled_section("requirements", "Task and requirements");
  const auto diff = task_differences(*a.input, *b.input);
  if (diff.empty())
    s.blocks.push_back(
        note{"Both cases describe the same task: the same circuit, actuator kind, load and operating "
             "speed. They differ only in how the task is met.",
             false});
  else {
    std::string text =
        "Warning: the cases do not describe the same task, so the comparison sets different "
        "requirements side by side. Differences: ";
    for (std::size_t i = 0; i < diff.size(); ++i) text += (i ? "; " : "") + diff[i];
    s.blocks.push_back(note{text + ".", true});
  }
  s.blocks.push_back(
      paragraph{"Every value as written in the two case files; rows where the designs differ are in bold.",
                true, false});
  data_table tab;
  tab.columns = {
      {"field", "", align::left, 2.0}, {name_a, "", align::left, 1.6}, {name_b, "", align::left, 1.6}};
  const auto written = [](const case_file& c, const std::string& field) -> std::string {
    const auto* gv = with_key(c.given, field, &given_value::field);
    return gv ? gv->written : "-";
  };
  for (const auto& field : keys_of_both(a.input->given, b.input->given, &given_value::field)) {
    const std::string wa = written(*a.input, field), wb = written(*b.input, field);
    tab.rows.push_back({field, wa, wb});
    tab.emphasised.push_back(wa != wb);
  }
  s.blocks.push_back(tab);
  return s;
}

section components_section(const dossier_input& a, const dossier_input& b, const unit_set& U) {
  section s = titled_section("components", "Components and key figures");
  s.blocks.push_back(paragraph{
      "Each design's components as selected by §3.2 steps 1–8 from the same catalogues, described "
      "as in each design's dossier; the rows where the two designs chose different entries are in bold.",
      false, false});
  data_table tab;
  tab.title = "Selected components";
  tab.columns = {
      {"component", "", align::left, 1.6}, {name_a, "", align::left, 2.1}, {name_b, "", align::left, 2.1}};
  // Each role either design has, in the order of the circuit (§3.2 steps 1–8): a row of the two
  // entries' ids, then the rows of their descriptions as the dossiers' tables give them.
  const auto ca = component_descriptions(*a.d, U), cb = component_descriptions(*b.d, U);
  using row = std::pair<std::string, std::string>;
  for (const char* role : {"cylinder", "motor", "pump", "suction_pipe", "delivery_pipe", "return_pipe",
                           "directional_valve", "relief_valve", "filter"}) {
    const auto* xa = with_key(ca, role, &component_description::role);
    const auto* xb = with_key(cb, role, &component_description::role);
    if (!xa && !xb) continue;
    tab.rows.push_back({(xa ? xa : xb)->title, xa ? xa->id : "-", xb ? xb->id : "-"});
    tab.emphasised.push_back(!xa || !xb || xa->id != xb->id);
    const std::vector<row> none;
    const auto& ra = xa ? xa->ratings : none;
    const auto& rb = xb ? xb->ratings : none;
    for (const auto& label : keys_of_both(ra, rb, &row::first)) {
      const auto* va = with_key(ra, label, &row::first);
      const auto* vb = with_key(rb, label, &row::first);
      tab.rows.push_back({label, va ? va->second : "-", vb ? vb->second : "-"});
      tab.emphasised.push_back(false);
    }
  }
  s.blocks.push_back(tab);

  data_table kf;
  kf.title = "Key figures";
  kf.columns = {{"quantity", "", align::left, 2.6},
                {"unit", "", align::left, 0.9},
                {name_a, "", align::decimal, 1.0},
                {name_b, "", align::decimal, 1.0},
                {"B/A − 1", "%", align::decimal, 0.8}};
  for (const auto& k : key_figures(a, b, U))
    kf.rows.push_back(
        {k.label, k.unit, metric_cell(k.a, k.decimals), metric_cell(k.b, k.decimals), change(k.a, k.b)});
  s.blocks.push_back(kf);
  return s;
}

figure loss_vs_flow(const dossier_input& a, const dossier_input& b, double height, const unit_set& U) {
  figure fig;
  fig.svg_name = "losses-vs-flow";
  fig.height_mm = height;
  fig.caption = fmt::format(
      "Total pressure loss ΔP_t = K_t·Q² (eq. 3.1) of both designs; K_t = {} (A) and {} (B) "
      "{}. The markers are the pump flows.",
      fq(a.losses->total_coefficient, U.loss_coefficient, 0),
      fq(b.losses->total_coefficient, U.loss_coefficient, 0), U.loss_coefficient.print);
  fig.p.title = "Total pressure loss vs flow";
  fig.p.x = {"flow", U.flow.print, 0.0, std::nullopt};
  fig.p.y = {"total loss", U.pressure.print, 0.0, std::nullopt};
  const double q_max = 1.5 * std::max(a.d->Q_p, b.d->Q_p);
  int colour = 0;
  for (const auto* in : {&a, &b}) {
    const double K = in->losses->total_coefficient;
    series sr{
        colour == 0 ? "A" : "B", {}, {}, colour, colour == 0 ? line_style::solid : line_style::dashed, 1.4};
    for (int i = 0; i <= 60; ++i) {
      const double q = q_max * i / 60;
      sr.x.push_back(q / U.flow);
      sr.y.push_back(K * q * q / U.pressure);
    }
    fig.p.lines.push_back(std::move(sr));
    fig.p.markers.push_back({in->d->Q_p / U.flow, in->losses->total / U.pressure,
                             fmt::format("{} {}, {}", colour == 0 ? "A" : "B", fqu(in->d->Q_p, U.flow, 1),
                                         fqu(in->losses->total, U.pressure, 2)),
                             colour});
    ++colour;
  }
  return fig;
}

section losses_section(const dossier_input& a, const dossier_input& b, const dossier_template& tpl,
                       const unit_set& U) {
  section s = titled_section("losses", "Pressure losses");
  s.blocks.push_back(
      paragraph{fmt::format("Per line and component of each design (§2.3.5–2.3.8, §3.4), at ν = {} cSt "
                            "(A) and {} cSt (B). Items are matched by name; \"-\" marks an item one "
                            "design does not have.",
                            short_number(a.losses->nu / cSt), short_number(b.losses->nu / cSt)),
                false, false});
  data_table tab;
  tab.columns = {{"item", "", align::left, 2.0},
                 {"Q A", U.flow.print, align::decimal, 0.9},
                 {"Δp A", U.pressure.print, align::decimal, 0.9},
                 {"Q B", U.flow.print, align::decimal, 0.9},
                 {"Δp B", U.pressure.print, align::decimal, 0.9},
                 {"Δp B − A", U.pressure.print, align::decimal, 0.9}};
  for (const auto& label : keys_of_both(a.losses->items, b.losses->items, &losses::loss_item::label)) {
    const auto* ia = with_key(a.losses->items, label, &losses::loss_item::label);
    const auto* ib = with_key(b.losses->items, label, &losses::loss_item::label);
    tab.rows.push_back(
        {label, ia ? fq(ia->Q, U.flow, 3) : "-", ia ? fq(ia->dp, U.pressure, 5) : "-",
         ib ? fq(ib->Q, U.flow, 3) : "-", ib ? fq(ib->dp, U.pressure, 5) : "-",
         ia && ib ? fmt::format("{:+.{}f}", (ib->dp - ia->dp) / U.pressure, decimals_in(U.pressure, 5))
                  : "-"});
  }
  tab.rows.push_back({"total (all but the suction line)", "", fq(a.losses->total, U.pressure, 5), "",
                      fq(b.losses->total, U.pressure, 5),
                      fmt::format("{:+.{}f}", (b.losses->total - a.losses->total) / U.pressure,
                                  decimals_in(U.pressure, 5))});
  tab.emphasised.assign(tab.rows.size(), false);
  tab.emphasised.back() = true;
  s.blocks.push_back(tab);
  s.blocks.push_back(loss_vs_flow(a, b, tpl.plot_height_mm, U));
  return s;
}

section dynamics_section(const dossier_input& a, const dossier_input& b, const unit_set& U) {
  section s = titled_section("dynamics", "Dynamic models");
  s.blocks.push_back(
      paragraph{"The parameters of both linear models (§4.1, Table 5.1 layout) and their poles. As in "
                "§5.2, each design is linearised at its own operating point for the same load speed.",
                false, false});
  const auto& ra = *a.dyn;
  const auto& rb = *b.dyn;
  data_table t;
  t.title = "Parameters (Table 5.1 layout)";
  t.columns = {{"symbol", "", align::left, 0.6}, {"parameter", "", align::left, 2.4},
               {"unit", "", align::left, 0.9},   {name_a, "", align::right, 1.0},
               {name_b, "", align::right, 1.0},  {"B/A − 1", "%", align::decimal, 0.8}};
  for (const auto& key : keys_of_both(ra.setup.table, rb.setup.table, &dynamics::parameter_row::key)) {
    const auto* pa = with_key(ra.setup.table, key, &dynamics::parameter_row::key);
    const auto* pb = with_key(rb.setup.table, key, &dynamics::parameter_row::key);
    const auto* any = pa ? pa : pb;
    t.rows.push_back({any->symbol, any->label, any->unit, pa ? g(pa->si, 5) : "-", pb ? g(pb->si, 5) : "-",
                      pa && pb ? change(pa->si, pb->si) : "-"});
  }
  s.blocks.push_back(t);
  kv_table op;
  op.title = "Operating points (§5.2)";
  for (const auto* in : {&a, &b}) {
    const auto& st = in->dyn->setup;
    const std::string who = in == &a ? "A" : "B";
    op.rows.push_back({who + ": motor speed Ω_0, load speed Ω_0/N",
                       fmt::format("{} rad/s, {} rad/s", g(st.op.Omega_0, 5),
                                   g(st.op.Omega_0 / gear_ratio(*in->input), 5))});
    op.rows.push_back(
        {who + ": inlet pressure P_0, relief setting",
         fmt::format("{}, {}", fqu(st.op.P_0, U.pressure, 3), fqu(st.relief_setting, U.pressure, 3))});
  }
  s.blocks.push_back(op);
  data_table poles;
  poles.title = "Poles and damping";
  poles.columns = {{"design", "", align::left, 0.5},
                   {"model", "", align::left, 1.2},
                   {"poles", "1/s", align::left, 2.8},
                   {"ω_n", "rad/s", align::decimal, 0.8},
                   {"ζ", "", align::decimal, 0.7}};
  for (const auto* in : {&a, &b})
    for (const auto* m : {&in->dyn->uncompensated, &in->dyn->compensated})
      poles.rows.push_back({in == &a ? "A" : "B", to_string(m->model),
                            pole_text(m->eigenvalues[0]) + ", " + pole_text(m->eigenvalues[1]) + ", " +
                                pole_text(m->eigenvalues[2]),
                            m->omega_n ? f(*m->omega_n, 3) : "overdamped", m->zeta ? f(*m->zeta, 4) : "-"});
  s.blocks.push_back(poles);
  return s;
}

/// A state of the transients as the comparison plots it. The speed is the load's, ω_m/N, so that a
/// straight drive and a reductor drive are compared at the same shaft.
struct state_view {
  const char* id;
  const char* label;
};
using dynamics::model_state;
/// How the comparison names a state: the speed is the load's (dynamics::info for the others).
state_view view_of(model_state x) {
  if (x == model_state::speed) return {"load speed", "load speed deviation"};
  return {dynamics::info(x).key, dynamics::info(x).label};
}

/// The display scale of state x for a case: divide the SI deviation by it.
double scale_of(model_state x, const case_file& c, const unit_set& U) {
  return x == model_state::speed      ? gear_ratio(c)
         : x == model_state::pressure ? U.pressure.scale
                                      : U.flow.scale;
}

section frequency_section(const dossier_input& a, const dossier_input& b, const dossier_template& tpl,
                          const unit_set& U) {
  section s = titled_section("frequency", "Frequency response");
  const double Na = gear_ratio(*a.input), Nb = gear_ratio(*b.input);
  s.blocks.push_back(paragraph{
      fmt::format("The Bode responses of both designs and both models in the same axes (each computed "
                  "exactly from its A, B and C): design A in blue, B in orange; compensated solid, "
                  "uncompensated dashed. The speeds are the load's, ω_m/N (N = {} and {}), per A "
                  "of control current and per {} of torque at each design's motor.",
                  short_number(Na), short_number(Nb), U.torque.print),
      false, false});
  for (auto& fig :
       bode_figures({{&a.dyn->frequency, "A ", 0, 0, Na, false}, {&b.dyn->frequency, "B ", 1, 1, Nb, false}},
                    tpl, "compare-bode", U))
    s.blocks.push_back(std::move(fig));
  data_table t;
  t.title = "Figures of the frequency response";
  t.columns = {{"model", "", align::left, 1.1},
               {"transfer function", "", align::left, 1.3},
               {"bandwidth A", "rad/s", align::decimal, 0.8},
               {"bandwidth B", "rad/s", align::decimal, 0.8},
               {"M_r A", "dB", align::decimal, 0.6},
               {"M_r B", "dB", align::decimal, 0.6},
               {"phase margin A", "°", align::decimal, 0.8},
               {"phase margin B", "°", align::decimal, 0.8}};
  const auto &fa = a.dyn->frequency, &fb = b.dyn->frequency;
  for (const auto model : dynamics::model_kinds) {
    const bool comp = model == dynamics::model_kind::compensated;
    const auto& ma = comp ? fa.compensated : fa.uncompensated;
    const auto& mb = comp ? fb.compensated : fb.uncompensated;
    for (std::size_t k = 0; k < ma.tfs.size() && k < mb.tfs.size(); ++k)
      t.rows.push_back({to_string(model), ma.tfs[k].name, metric_cell(ma.tfs[k].bandwidth, 3),
                        metric_cell(mb.tfs[k].bandwidth, 3), metric_cell(ma.tfs[k].resonant_peak_db, 2),
                        metric_cell(mb.tfs[k].resonant_peak_db, 2),
                        comp && k == 0 ? metric_cell(fa.loop.phase_margin_deg, 1) : "",
                        comp && k == 0 ? metric_cell(fb.loop.phase_margin_deg, 1) : ""});
  }
  s.blocks.push_back(t);
  s.blocks.push_back(
      paragraph{"The phase margins are those of the compensation loop L(s) = K_p·K_q·P(s) of each design.",
                true, false});
  return s;
}

/// The figure of state x in scenario `name` (the `scenario_no`-th both designs have), both designs
/// and both models in the same axes.
figure compared_state_figure(const dossier_input& a, const dossier_input& b, model_state x,
                             const std::string& name, int scenario_no, const dossier_template& tpl,
                             const unit_set& U) {
  figure fig;
  fig.height_mm = tpl.plot_height_mm * 0.75;
  fig.svg_name = fmt::format("scenario-{}-{}", scenario_no, dynamics::info(x).key);
  fig.p.title = fmt::format("{}{} — {}", view_of(x).label, x == model_state::speed ? " ω_m/N" : "", name);
  fig.p.x = {"time", "s", 0.0, std::nullopt};
  fig.p.y = {view_of(x).label, state_unit(x, U).print, std::nullopt, std::nullopt};
  // The large-signal runs first, as wide bands under the linear curves (sky blue for A, orange
  // for B), so that both show where the models agree; then the linear runs, each dotted beyond
  // the first limit it crosses.
  for (const auto* in : {&a, &b}) {
    const double sc = scale_of(x, *in->input, U);
    for (const auto& run : in->dyn->large_signal.runs)
      if (run.name == name && run.ran())
        fig.p.lines.push_back(
            state_series(run.dev, x, sc, fmt::format("{} large-signal, {}", in == &a ? "A" : "B", run.model),
                         in == &a ? 5 : 4, line_style::solid, 3.0));
  }
  for (const auto* in : {&a, &b}) {
    const int colour = in == &a ? 0 : 1;
    const double sc = scale_of(x, *in->input, U);
    for (const auto& run : in->dyn->runs) {
      if (run.name != name) continue;
      const bool comp = run.model == dynamics::model_kind::compensated;
      add_run_series(fig.p, run, x, sc, fmt::format("{} {}", colour == 0 ? "A" : "B", run.model), colour,
                     comp ? line_style::solid : line_style::dashed, comp ? 1.3 : 1.1);
    }
  }
  if (x == model_state::pressure) {
    const double ma = (a.dyn->setup.relief_setting - a.dyn->setup.op.P_0) / U.pressure;
    const double mb = (b.dyn->setup.relief_setting - b.dyn->setup.op.P_0) / U.pressure;
    if (relief_in_view(fig.p, std::min(ma, mb))) {
      fig.p.limits.push_back({ma, "relief A"});
      fig.p.limits.push_back({mb, "relief B"});
    } else {
      fig.caption =
          fmt::format("The relief settings, {} (A) and {} (B) above P_0, are off the scale.",
                      fqu(ma * U.pressure.scale, U.pressure, 1), fqu(mb * U.pressure.scale, U.pressure, 1));
    }
  }
  return fig;
}

/// The metrics of scenario `name`, design A beside design B.
data_table compared_metrics_table(const std::vector<compared_metric>& metrics, const std::string& name) {
  data_table m;
  m.title = "Metrics";
  m.columns = {{"model", "", align::left, 1.1},
               {"state", "", align::left, 0.8},
               {"unit", "", align::left, 0.5},
               {"peak A", "", align::decimal, 0.8},
               {"peak B", "", align::decimal, 0.8},
               {"overshoot A", "%", align::decimal, 0.8},
               {"overshoot B", "%", align::decimal, 0.8},
               {"settling A", "s", align::decimal, 0.8},
               {"settling B", "s", align::decimal, 0.8}};
  for (const auto& x : metrics) {
    if (x.scenario != name || !x.in_a || !x.in_b) continue;
    const auto settle = [](const std::optional<double>& v) {
      return v ? f(*v, 3) : std::string("not settled");
    };
    m.rows.push_back({x.model, x.state, x.unit, metric_cell(x.peak_a, 4), metric_cell(x.peak_b, 4),
                      metric_cell(x.overshoot_a, 1), metric_cell(x.overshoot_b, 1), settle(x.settling_a),
                      settle(x.settling_b)});
  }
  return m;
}

section transients_section(const dossier_input& a, const dossier_input& b, const dossier_template& tpl,
                           const unit_set& U) {
  section s = titled_section("transients", "Transients");
  s.blocks.push_back(
      paragraph{"Deviations from each design's operating point after the same step, both designs and both "
                "models in the same axes (cf. thesis Fig. 5.2–5.18): design A in blue, B in orange; "
                "compensated solid, uncompensated dashed. Current steps are percentages of each "
                "design's own U_m, torque steps of its own M (§5.2). The speed is the load's, ω_m/N. "
                "The dashed red lines are each design's relief setting as a deviation from its P_0. The "
                "wide bands are the large-signal runs (A sky blue, B orange); a linear curve goes on "
                "thin and dotted where its run leaves what the pump and the motor can do.",
                false, false});
  const auto na = scenario_names(*a.dyn), nb = scenario_names(*b.dyn);
  std::vector<std::string> only;
  for (const auto& n : na)
    if (std::find(nb.begin(), nb.end(), n) == nb.end()) only.push_back("“" + n + "” (A only)");
  for (const auto& n : nb)
    if (std::find(na.begin(), na.end(), n) == na.end()) only.push_back("“" + n + "” (B only)");
  if (!only.empty()) {
    std::string text = "Scenarios of one design only are not plotted here (see that design's own dossier): ";
    for (std::size_t i = 0; i < only.size(); ++i) text += (i ? ", " : "") + only[i];
    s.blocks.push_back(note{text + ".", false});
  }
  const auto metrics = compared_metrics(a, b, U);
  int scenario_no = 0;
  for (const auto& name : na) {
    if (std::find(nb.begin(), nb.end(), name) == nb.end()) continue;
    ++scenario_no;
    if (scenario_no > 1) s.blocks.push_back(page_break{});
    s.blocks.push_back(heading{2, fmt::format("Scenario “{}”", name)});
    for (const model_state x : dynamics::model_states)
      s.blocks.push_back(compared_state_figure(a, b, x, name, scenario_no, tpl, U));
    s.blocks.push_back(compared_metrics_table(metrics, name));
    std::string relief;
    for (const auto* in : {&a, &b})
      for (const auto& run : in->dyn->runs)
        if (run.name == name)
          relief += fmt::format("{}{} {}: relief valve open {} s, {} J", relief.empty() ? "" : "; ",
                                in == &a ? "A" : "B", run.model, f(run.tr.relief_open_time, 3),
                                g(run.tr.relief_energy, 4));
    s.blocks.push_back(paragraph{relief + " (eq. 4.39–4.40).", true, false});
  }
  return s;
}

section findings_section(const dossier_input& a, const dossier_input& b, const unit_set& U) {
  section s = titled_section("findings", "Findings");
  s.blocks.push_back(paragraph{
      "Each design's own review (§2.3 rules, catalogue margins), then the dynamic findings.", false, false});
  // The figures an engineer weighs first, with the design that has the lower value: facts, not a
  // verdict (a higher ζ is better damped, a lower relief energy wastes less).
  data_table glance;
  glance.title = "At a glance";
  glance.columns = {{"quantity", "", align::left, 2.6},
                    {"unit", "", align::left, 0.8},
                    {name_a, "", align::decimal, 1.0},
                    {name_b, "", align::decimal, 1.0},
                    {"lower", "", align::left, 0.6}};
  for (const auto& k : key_figures(a, b, U)) {
    static const char* const keys[] = {"pump_displacement",     "pump_pressure",      "total_losses",
                                       "shaft_power",           "zeta_uncompensated", "zeta_compensated",
                                       "worst_speed_overshoot", "worst_relief_energy"};
    if (std::find(std::begin(keys), std::end(keys), k.key) == std::end(keys) || !k.a || !k.b) continue;
    // Equal where the two print the same: a difference below half the last digit shown is round-off.
    const bool tie = std::abs(*k.a - *k.b) < 0.5 * std::pow(10.0, -k.decimals);
    const std::string lower = tie ? "equal" : *k.a < *k.b ? name_a : name_b;
    glance.rows.push_back(
        {k.label, k.unit, metric_cell(k.a, k.decimals), metric_cell(k.b, k.decimals), lower});
  }
  s.blocks.push_back(glance);
  // The runs the relief energy leaves out, named (issue 22): beyond the linear model's limits.
  std::string excluded;
  for (const auto* in : {&a, &b}) {
    if (!in->dyn) continue;
    std::string runs;
    for (const auto& run : in->dyn->runs)
      if (!run.limits.empty())
        runs += fmt::format("{}{} ({})", runs.empty() ? "" : ", ", run.name, run.model);
    if (!runs.empty())
      excluded += fmt::format("{}{}: {}", excluded.empty() ? "" : "; ", in == &a ? "A" : "B", runs);
  }
  if (!excluded.empty())
    s.blocks.push_back(
        paragraph{"The largest relief energy leaves out the runs beyond the linear model's limits, "
                  "where its response is not physical: " +
                      excluded + ".",
                  true, false});
  for (const auto* in : {&a, &b}) {
    const std::string who = in == &a ? "A" : "B";
    s.blocks.push_back(heading{2, fmt::format("{}: {}", who, in->input->name)});
    for (auto& blk : findings_blocks(*in->findings, U)) s.blocks.push_back(std::move(blk));
    if (in->dyn) {
      const auto& r = *in->dyn;
      if (r.uncompensated.zeta && *r.uncompensated.zeta < 0.3)
        s.blocks.push_back(
            note{fmt::format("Warning: uncompensated response oscillatory, ζ = {} (thesis conclusion i); "
                             "with pressure compensation ζ = {}.",
                             f(*r.uncompensated.zeta, 3),
                             r.compensated.zeta ? f(*r.compensated.zeta, 3) : std::string("overdamped")),
                 true});
    }
    if (in->findings->empty() && !in->dyn) s.blocks.push_back(paragraph{"No warnings.", false, false});
  }
  if (!a.dyn || !b.dyn) {
    std::string why;
    for (const auto* in : {&a, &b})
      if (!in->dyn)
        why += fmt::format("{}{} ({}) has no dynamic model", why.empty() ? "" : "; ", in == &a ? "A" : "B",
                           in->input->name);
    s.blocks.push_back(
        note{"The dynamics are compared only when both cases are closed-circuit motor drives with a "
             "[dynamics] table: " +
                 why + ".",
             false});
  }
  return s;
}

section appendix_section(const dossier_input& a, const dossier_input& b) {
  section s = titled_section("appendix", "Appendix");
  for (const auto* in : {&a, &b}) {
    s.blocks.push_back(heading{
        2, fmt::format("{}: the case file as given: {}", in == &a ? "A" : "B", file_name(*in->input))});
    s.blocks.push_back(paragraph{in->input->text, false, true});
  }
  return s;
}

}  // namespace

std::vector<key_figure> key_figures(const dossier_input& a, const dossier_input& b, const unit_set& U) {
  const auto fa = figures_of(a, U), fb = figures_of(b, U);
  std::vector<key_figure> out;
  for (const auto& key : keys_of_both(fa, fb, &figure_of::key)) {
    const auto* xa = with_key(fa, key, &figure_of::key);
    const auto* xb = with_key(fb, key, &figure_of::key);
    const figure_of& x = xa ? *xa : *xb;
    out.push_back(
        {x.key, x.label, x.unit, xa ? xa->value : std::nullopt, xb ? xb->value : std::nullopt, x.decimals});
  }
  // One order whatever the kinds of A and B: the actuator's figures first.
  static const char* const order[] = {"motor_displacement", "motor_speed",     "gear_ratio",
                                      "motor_torque",       "piston_diameter", "rod_diameter"};
  const auto rank = [](const std::string& key) {
    const auto it = std::find(std::begin(order), std::end(order), key);
    return it == std::end(order) ? std::size(order) : static_cast<std::size_t>(it - std::begin(order));
  };
  std::stable_sort(out.begin(), out.end(),
                   [&](const key_figure& x, const key_figure& y) { return rank(x.key) < rank(y.key); });
  return out;
}

std::vector<std::string> task_differences(const case_file& a, const case_file& b) {
  std::vector<std::string> out;
  if (a.circuit != b.circuit)
    out.push_back(fmt::format("circuit: {} vs {}", to_string(a.circuit), to_string(b.circuit)));
  if (a.actuator != b.actuator)
    out.push_back(fmt::format("actuator: {} vs {}", to_string(a.actuator), to_string(b.actuator)));
  const auto is_task = [](const std::string& field) {
    return field.starts_with("load.") || field == "dynamics.operating_speed";
  };
  const auto task_fields = keys_of_both(a.given, b.given, &given_value::field,
                                        [&](const given_value& gv) { return is_task(gv.field); });
  for (const auto& field : task_fields) {
    const auto* ga = with_key(a.given, field, &given_value::field);
    const auto* gb = with_key(b.given, field, &given_value::field);
    // The same requirement however it is written: "210 rpm" equals "21.99 rad/s" in SI. Words
    // (a motor type) have no SI unit and compare as written.
    bool same = ga && gb;
    if (same && ga->si_unit.empty() && gb->si_unit.empty())
      same = ga->written == gb->written;
    else if (same)
      same = ga->si_unit == gb->si_unit &&
             std::abs(ga->si - gb->si) <= 1e-9 * std::max(std::abs(ga->si), std::abs(gb->si));
    if (!same)
      out.push_back(
          fmt::format("{}: {} vs {}", field, ga ? ga->written : "not given", gb ? gb->written : "not given"));
  }
  return out;
}

std::vector<compared_metric> compared_metrics(const dossier_input& a, const dossier_input& b,
                                              const unit_set& U) {
  std::vector<compared_metric> out;
  for (const auto* in : {&a, &b}) {
    if (!in->dyn) continue;
    const bool is_a = in == &a;
    for (const auto& run : in->dyn->runs)
      for (const model_state x : dynamics::model_states) {
        auto it = std::find_if(out.begin(), out.end(), [&](const compared_metric& m) {
          return m.scenario == run.name && m.model == to_string(run.model) && m.state == view_of(x).id;
        });
        if (it == out.end()) {
          out.push_back({run.name,
                         to_string(run.model),
                         view_of(x).id,
                         state_unit(x, U).print,
                         {},
                         {},
                         {},
                         {},
                         {},
                         {},
                         false,
                         false});
          it = std::prev(out.end());
        }
        const auto& met = dynamics::metrics_of(run, x);
        const double sc = scale_of(x, *in->input, U);
        (is_a ? it->in_a : it->in_b) = true;
        (is_a ? it->peak_a : it->peak_b) = met.peak / sc;
        (is_a ? it->overshoot_a : it->overshoot_b) = met.overshoot_pct;
        (is_a ? it->settling_a : it->settling_b) = met.settled ? met.settling_time : std::nullopt;
      }
  }
  return out;
}

document assemble_comparison(const dossier_input& a, const dossier_input& b, const dossier_template& t) {
  document doc;
  doc.meta.title = fmt::format("Design comparison: {} and {}", a.input->name, b.input->name);
  doc.meta.author = t.title.designer;
  doc.meta.subject =
      fmt::format("hstcad {} comparison of {} (A) and {} (B)", a.tool_version, a.input->name, b.input->name);
  doc.meta.keywords = "hydrostatic transmission, design comparison, " + a.input->name + ", " + b.input->name;
  doc.meta.case_name = a.input->name + " vs " + b.input->name;
  doc.meta.revision = t.title.revision;
  doc.meta.date = a.date;
  doc.meta.kind = "design comparison";
  const bool dyn = a.dyn && b.dyn;
  const unit_set& U = units_of(t.units);
  for (const auto& id : t.sections) {
    if (id == "title")
      doc.sections.push_back(title_section(a, b, t));
    else if (id == "requirements")
      doc.sections.push_back(requirements_section(a, b));
    else if (id == "components")
      doc.sections.push_back(components_section(a, b, U));
    else if (id == "losses")
      doc.sections.push_back(losses_section(a, b, t, U));
    else if (id == "dynamics" && dyn)
      doc.sections.push_back(dynamics_section(a, b, U));
    else if (id == "frequency" && dyn)
      doc.sections.push_back(frequency_section(a, b, t, U));
    else if (id == "transients" && dyn)
      doc.sections.push_back(transients_section(a, b, t, U));
    else if (id == "findings")
      doc.sections.push_back(findings_section(a, b, U));
    else if (id == "appendix")
      doc.sections.push_back(appendix_section(a, b));
  }
  return doc;
}

}  // namespace hstcad::report
