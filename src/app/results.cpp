#include "app/results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <map>
#include <numbers>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

#include "casefile/parameters.hpp"
#include "core/memory.hpp"
#include "core/strings.hpp"
#include "core/version.hpp"
#include "design/geometry.hpp"

namespace hstcad::app {

json number_or_null(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

json results_json(const design_run& r, const dynamics::dynamics_result* dyn) {
  json j = results_json(r);
  if (dyn) j["dynamics"] = dynamics_json(*dyn);
  // Only where the case has [thermal] (issue 23): the results of a case without it stay as they were.
  if (dyn && dyn->thermal.requested) j["thermal"] = thermal_json(dyn->thermal, r.d.charge.has_value());
  return j;
}

namespace {

/// The value of `row` in `s`, as results.json records it: a number in SI, null for an optional
/// value not given, a word as written, a boolean.
template <class S>
json parameter_json(const casefile::parameter<S>& row, const S& s) {
  return std::visit(
      [&](const auto& field) -> json {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<F, casefile::word_field<S>>) {
          return field.get(s);
        } else {
          const auto& v = s.*field;
          using M = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<M, double> || std::is_same_v<M, bool> ||
                        std::is_same_v<M, std::string>)
            return v;
          else
            return v ? json(*v) : json(nullptr);
        }
      },
      row.field);
}

/// A number for JSON: null when not finite (JSON has no NaN).
json num(double x) {
  return number_or_null(x);
}

/// Appends ",x" to a CSV row: 9 significant digits, or an empty cell when x is not finite, so that
/// no "nan" or "inf" reaches a spreadsheet or a parser.
/// A sample's time, 12 significant digits, appended to `row` (the first cell of a row).
void time_cell(std::string& row, double t) {
  char b[32];
  row.append(b, std::to_chars(b, b + sizeof b, t, std::chars_format::general, 12).ptr);
}

void cell(std::string& row, double x) {
  row += ',';
  if (!std::isfinite(x)) return;
  // %.9g by the standard library's shortest-digits conversion, on the stack: the same characters
  // as fmt's "{:.9g}", at a fraction of the cost (it is most of writing transients.csv).
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 9);
  row.append(buf, r.ptr);
}

/// A loss item's label in ASCII for losses.csv: "P→A" becomes "P->A", so that a spreadsheet that
/// guesses a legacy encoding for a file without a byte-order mark shows it intact.
std::string ascii_label(const std::string& label) {
  constexpr std::string_view arrow = "→";
  std::string out;
  out.reserve(label.size());
  for (std::size_t from = 0;;) {
    const std::size_t at = label.find(arrow, from);
    out.append(label, from, at == std::string::npos ? std::string::npos : at - from);
    if (at == std::string::npos) break;
    out += "->";
    from = at + arrow.size();
  }
  return out;
}

json origin(const catalogue::row_origin& o) {
  return {{"file", o.file}, {"line", o.line}, {"source", o.source}};
}

json pipe_json(const catalogue::pipe& p, double Q) {
  return {{"id", p.id},
          {"dn_mm", p.dn},
          {"inner_diameter_m", p.ID},
          {"outer_diameter_m", p.OD},
          {"wall_thickness_m", p.t()},
          {"max_pressure_pa", p.p_max},
          {"elastic_modulus_pa", p.E},
          {"velocity_m_s", num(design::bore_velocity(Q, p.ID))},
          {"catalogue", origin(p.origin)}};
}

/// The SI unit a rule check's values are in: that of its display unit's dimension, "-" for a pure
/// number.
std::string si_unit(const units::display::display_unit& u) {
  return u.dims == units::dim::none ? "-" : units::si_unit_of(u.dims);
}

json checks_json(const design::candidate& c) {
  json a = json::array();
  for (const auto& r : c.checks)
    a.push_back({{"rule", r.rule},
                 {"actual", num(r.actual)},
                 {"limit", num(r.limit)},
                 {"comparison", r.at_least ? ">=" : "<="},
                 {"unit", si_unit(r.unit)},
                 {"margin", num(r.margin())},
                 {"ok", r.ok()}});
  return a;
}

json loss_item_json(const losses::loss_item& it) {
  json j = {{"id", it.id},
            {"label", it.label},
            {"return_side", it.return_side},
            {"flow_m3_s", num(it.Q)},
            {"dp_pa", num(it.dp)},
            {"coefficient_pa_s2_m6", num(it.coefficient)}};
  // The charged loop's rows say which direction of travel they belong to (docs/results.md).
  if (it.direction)
    j["direction"] = it.direction == 'A' ? "a_high" : it.direction == 'B' ? "b_high" : "charge";
  if (it.pipe) {
    j["length_m"] = it.L;
    j["t_joints"] = it.n_T;
    j["l_joints"] = it.n_L;
    j["inner_diameter_m"] = it.d;
    j["velocity_m_s"] = num(it.v);
    j["reynolds"] = num(it.Re);
    j["regime"] = losses::to_string(it.flow_regime);
    j["friction_factor"] = num(it.f);
    j["k_pipe"] = num(it.K_pipe);
    j["k_joints"] = num(it.K_joints);
    j["k_contraction"] = num(it.K_contraction);
    j["k_expansion"] = num(it.K_expansion);
  }
  return j;
}

json losses_json(const losses::loss_table& t, bool charged) {
  json items = json::array();
  for (const auto& it : t.items) items.push_back(loss_item_json(it));
  json j = {{"viscosity_m2_s", t.nu},
            {"items", items},
            {"total_pa", num(t.total)},
            {"total_coefficient_pa_s2_m6", num(t.total_coefficient)},
            {"return_correction", num(t.return_correction)},
            {"delivery_side_pa", num(t.delivery_side)},
            {"return_side_pa", num(t.return_side)},
            {"pump_inlet_pressure_pa", num(t.inlet_pressure)},
            {"pump_pressure_pa", num(t.pump_pressure)},
            {"relief_setting_pa", num(t.relief_setting)},
            {"hydraulic_power_w", num(t.hydraulic_power)},
            {"shaft_power_w", num(t.shaft_power)}};
  if (charged) {
    j["pump_pressure_a_high_pa"] = num(t.pump_pressure_a);
    j["pump_pressure_b_high_pa"] = num(t.pump_pressure_b);
    j["charge_outlet_pressure_pa"] = num(t.charge_outlet);
    j["charge_power_w"] = num(t.charge_power);
  }
  return j;
}

json valve_json(const catalogue::relief_valve& v) {
  return {{"id", v.id},
          {"ng", v.ng},
          {"max_pressure_pa", v.p_max},
          {"max_flow_m3_s", v.Q_max},
          {"catalogue", origin(v.origin)}};
}

json filter_json(const catalogue::filter& f) {
  return {{"id", f.id},
          {"max_flow_m3_s", f.Q_max},
          {"filtration_m", f.filtration},
          {"loss_coefficient_pa_s2_m6", f.K_f},
          {"max_pressure_pa", f.p_max},
          {"catalogue", origin(f.origin)}};
}

}  // namespace

namespace {

/// The load shifted to the motor shaft (eq. 2.3–2.7).
json shifted_load_json(const design::shifted_load& s) {
  return {{"gear_ratio", s.N}, {"inertia_kg_m2", s.J},           {"viscous_friction_n_m_s_rad", s.B},
          {"torque_n_m", s.M}, {"motor_speed_rad_s", s.Omega_m}, {"motor_torque_n_m", s.M_m}};
}

/// The actuator, a cylinder or a motor, as chosen.
json actuator_json(const design::design& d, const case_file& c) {
  json act;
  if (d.cyl) {
    const auto& y = *d.cyl;
    act = {{"kind", "cylinder"},           {"id", y.id},
           {"type", to_string(y.type)},    {"piston_diameter_m", y.D_p},
           {"rod_diameter_m", y.D_r},      {"piston_area_m2", d.A_p},
           {"annulus_area_m2", d.A_ann},   {"max_stroke_m", y.stroke_max},
           {"max_pressure_pa", y.p_max},   {"design_force_n", c.cyl->F * c.cyl->friction_factor},
           {"catalogue", origin(y.origin)}};
  } else {
    const auto& m = *d.mot;
    act = {{"kind", "motor"},
           {"id", m.id},
           {"type", to_string(m.type)},
           {"displacement_m3_rad", m.D_m},
           {"max_speed_rad_s", m.n_max},
           {"max_pressure_pa", m.p_max},
           {"inertia_kg_m2", m.J_m},
           {"mechanical_efficiency", m.eta_m},
           {"volumetric_efficiency", m.eta_v},
           {"catalogue", origin(m.origin)}};
  }
  return act;
}

/// The pump as chosen, at the case's speed.
json pump_json(const design::design& d, const case_file& c) {
  const auto& p = d.pump;
  json pj = {{"id", p.id},
             {"type", to_string(p.type)},
             {"control", to_string(p.control)},
             {"construction", to_string(p.construction)},
             {"displacement_m3_rad", p.D_p},
             {"max_speed_rad_s", p.n_max},
             {"max_pressure_pa", p.p_max},
             {"volumetric_efficiency", p.eta_v},
             {"mechanical_efficiency", p.eta_m},
             {"speed_rad_s", c.pump.n},
             {"theoretical_flow_m3_s", d.Q_th},
             {"actual_flow_m3_s", d.Q_p}};
  if (p.ctrl)
    pj["control_data"] = {{"max_swivel_angle_rad", p.ctrl->phi_max},
                          {"control_current_min_a", p.ctrl->I_0},
                          {"control_current_max_a", p.ctrl->I_max},
                          {"min_swivel_time_s", p.ctrl->T_swivel}};
  pj["catalogue"] = origin(p.origin);
  return pj;
}

/// The charged loop's lines, charge pump and charge circuit, into `des`: `delivery` and `return` are
/// lines A and B, `suction` the charge pump's.
void charged_loop_json(json& des, const design::design& d) {
  const auto& ch = *d.charge;
  des["pipes"]["suction"] = pipe_json(d.suction, ch.flow);
  des["pipes"]["line_a"] = pipe_json(*d.line_a, d.Q_p);
  des["pipes"]["line_b"] = pipe_json(*d.line_b, d.Q_p);
  if (ch.drain) des["pipes"]["drain"] = pipe_json(*ch.drain, ch.Q_drain);
  des["charge_pump"] = {{"id", ch.pump.id},
                        {"type", to_string(ch.pump.type)},
                        {"displacement_m3_rad", ch.pump.D_p},
                        {"max_speed_rad_s", ch.pump.n_max},
                        {"max_pressure_pa", ch.pump.p_max},
                        {"volumetric_efficiency", ch.pump.eta_v},
                        {"mechanical_efficiency", ch.pump.eta_m},
                        {"flow_m3_s", ch.flow},
                        {"power_w", ch.power},
                        {"catalogue", origin(ch.pump.origin)}};
  des["charge_circuit"] = {{"charge_pressure_pa", ch.pressure},
                           {"flow_fraction", ch.fraction},
                           {"main_pump_max_flow_m3_s", ch.Q_max},
                           {"leakage_m3_s", ch.Q_leak},
                           {"flushing_flow_m3_s", ch.Q_flushing},
                           {"required_flow_m3_s", ch.Q_required},
                           {"drain_flow_m3_s", ch.drain ? json(ch.Q_drain) : json(nullptr)},
                           {"loop_max_pressure_pa", d.p_loop_max},
                           {"filter", filter_json(ch.filter)},
                           {"relief_valve", valve_json(ch.relief)},
                           {"check_valve", valve_json(ch.check)}};
}

/// Every candidate of every family with its rule checks.
json candidates_json(const design::design& d) {
  json cands = json::object();
  for (const auto& fam : d.candidates) {
    const std::string& key = fam.family;
    if (!cands.contains(key)) cands[key] = json::array();
    for (const auto& e : fam.entries)
      cands[key].push_back({{"id", e.id},
                            {"role", fam.role},
                            {"chosen", e.chosen},
                            {"feasible", e.feasible()},
                            {"checks", checks_json(e)}});
  }
  return cands;
}

/// The design rules, one entry a row of casefile::rules_parameters(); those of the charged loop
/// after the thesis's, in a charged loop only.
json rules_json(const design_rules& R, bool charged) {
  json rules = json::object();
  for (const bool of_charged : {false, true})
    for (const auto& row : casefile::rules_parameters())
      if (row.charged_only == of_charged && (!of_charged || charged))
        rules[casefile::json_key(row)] = parameter_json(row, R);
  return rules;
}

}  // namespace

json results_json(const design_run& r) {
  const auto& c = r.input;
  const auto& d = r.d;
  json j;
  j["schema_version"] = results_schema_version;
  j["tool"] = {{"name", "hstcad"}, {"version", version()}};
  j["case"] = {{"name", c.name},
               {"path", c.path},
               {"title", c.title},
               {"job", c.job},
               {"date", c.date.empty() ? json(nullptr) : json(c.date)},
               {"project", c.project},
               {"designer", c.designer},
               {"checker", c.checker},
               {"revision", c.revision},
               {"circuit", to_string(c.circuit)},
               {"actuator", to_string(c.actuator)},
               {"catalogues", r.lib.dir}};
  const bool charged = d.charge.has_value();
  if (charged) j["case"]["loop"] = to_string(d.loop);  // the thesis layout keeps its keys as before

  json des;
  des["rated_pressure_pa"] = d.p_s;
  if (!d.cyl) des["shifted_load"] = shifted_load_json(*d.shifted);
  des["actuator"] = actuator_json(d, c);
  des["load_pressure_pa"] = d.p_load;
  des["required_flow_m3_s"] = d.Q_req;
  des["pump"] = pump_json(d, c);
  des["return_flow_m3_s"] = d.Q_ret;
  if (d.cyl) {
    des["velocity_forward_m_s"] = d.v_forward;
    des["velocity_backward_m_s"] = d.v_backward;
  } else {
    des["motor_speed_rad_s"] = d.Omega_m;
  }
  des["pipes"] = {{"suction", pipe_json(d.suction, d.Q_p)},
                  {"delivery", pipe_json(d.delivery, d.Q_p)},
                  {"return", pipe_json(d.ret, d.Q_p)}};
  if (charged) charged_loop_json(des, d);
  if (d.dv)
    des["directional_valve"] = {{"id", d.dv->id},
                                {"ng", d.dv->ng},
                                {"max_pressure_pa", d.dv->p_max},
                                {"max_flow_m3_s", d.dv->Q_max},
                                {"catalogue", origin(d.dv->origin)}};
  else
    des["directional_valve"] = nullptr;
  des["relief_valve"] = valve_json(d.rv);
  des["filter"] = filter_json(d.filter);
  des["candidates"] = candidates_json(d);
  des["rules"] = rules_json(c.rules, charged);
  j["design"] = des;
  j["losses"] = losses_json(r.losses, charged);
  json f = json::array();
  for (const auto& x : r.findings)
    f.push_back({{"severity", review::to_string(x.level)},
                 {"code", x.code},
                 {"subject", x.subject},
                 {"message", x.text()}});
  j["findings"] = f;
  if (!r.sweep.empty()) {
    json s = json::array();
    for (const auto& t : r.sweep) s.push_back(losses_json(t, charged));
    j["viscosity_sweep"] = s;
  }
  return j;
}

namespace {

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(num(m(i, k)));
    rows.push_back(row);
  }
  return rows;
}

json model_json(const dynamics::model_analysis& m) {
  json re = json::array(), im = json::array();
  for (const auto& e : m.eigenvalues) {
    re.push_back(num(e.real()));
    im.push_back(num(e.imag()));
  }
  return {{"a", matrix_json(m.lm.A)},
          {"b", matrix_json(m.lm.B)},
          {"c", matrix_json(m.lm.C)},
          {"eigenvalues_re", re},
          {"eigenvalues_im", im},
          {"oscillatory", m.oscillatory},
          {"natural_frequency_rad_s", number_or_null(m.omega_n)},
          {"damping_ratio", number_or_null(m.zeta)},
          {"appendix_b",
           {{"natural_frequency_rad_s", num(m.estimate.omega_0)}, {"damping_ratio", num(m.estimate.zeta)}}},
          {"discrete",
           {{"step_size_s", m.dm.T},
            {"g", matrix_json(m.dm.G)},
            {"h", matrix_json(m.dm.H)},
            {"q", matrix_json(m.dm.Q)}}}};
}

/// The metrics of one state; `u` is the state's SI unit as a key suffix ("rad_s", "pa", "m3_s").
json metrics_json(const dynamics::signal_metrics& m, const std::string& u) {
  json out = json::object();
  for (const auto& f : dynamics::metric_fields())
    out[dynamics::metric_key(f, u)] = std::visit(
        [](const auto& v) -> json {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::monostate>)
            return nullptr;
          else if constexpr (std::is_same_v<V, double>)
            return num(v);
          else
            return v;
        },
        f.value(m));
  return out;
}

/// The metrics of every state of a run (linear or large-signal), by the state's key.
template <class Run>
json state_metrics_json(const Run& run) {
  json out = json::object();
  for (const auto x : dynamics::model_states)
    out[dynamics::info(x).key] =
        metrics_json(dynamics::metrics_of(run, x), units::json_unit(dynamics::info(x).dimension));
  return out;
}

json limits_json(const std::vector<dynamics::limit_crossing>& v) {
  json out = json::array();
  for (const auto& x : v)
    out.push_back({{"limit", dynamics::to_string(x.limit)},
                   {"first_time_s", num(x.first_time)},
                   {"extreme_si", num(x.extreme)},
                   {"bound_si", num(x.bound)}});
  return out;
}

json frequency_json(const dynamics::frequency_result& f) {
  json fr = json::object();
  for (const auto* m : {&f.uncompensated, &f.compensated}) {
    json tfs = json::object();
    for (const auto& tf : m->tfs)
      tfs[tf.name] = {{"dc_gain", num(tf.dc_gain)},
                      {"unit", tf.unit},
                      {"bandwidth_rad_s", number_or_null(tf.bandwidth)},
                      {"phase_at_bandwidth_deg", number_or_null(tf.phase_at_bandwidth_deg)},
                      {"resonant_peak_db", number_or_null(tf.resonant_peak_db)},
                      {"resonant_frequency_rad_s", number_or_null(tf.resonant_frequency)}};
    fr[to_string(m->model)] = tfs;
  }
  fr["compensation_loop"] = {{"gain_margin_db", number_or_null(f.loop.gain_margin_db)},
                             {"phase_crossover_rad_s", number_or_null(f.loop.phase_crossover)},
                             {"phase_margin_deg", number_or_null(f.loop.phase_margin_deg)},
                             {"gain_crossover_rad_s", number_or_null(f.loop.gain_crossover)}};
  fr["grid_rad_s"] = {{"from", f.omega.empty() ? json(nullptr) : num(f.omega.front())},
                      {"to", f.omega.empty() ? json(nullptr) : num(f.omega.back())},
                      {"points", f.omega.size()}};
  fr["nyquist_rad_s"] = num(f.nyquist);
  return fr;
}

json kp_chart_json(const dynamics::kp_chart& c) {
  json pts = json::array();
  for (const auto& k : c.points)
    pts.push_back({{"kp_rad_pa", num(k.K_p)},
                   {"damping_ratio", num(k.zeta)},
                   {"speed_droop_rad_s_per_n_m", num(k.droop)},
                   {"peak_pressure_pa", num(k.peak_pressure)}});
  return {{"chosen_kp_rad_pa", num(c.chosen)},
          {"target_damping", num(c.target_damping)},
          {"target_given", c.target_given},
          {"band_kp_from_rad_pa", number_or_null(c.band_from)},
          {"band_kp_to_rad_pa", number_or_null(c.band_to)},
          {"points", pts}};
}

}  // namespace

namespace {

/// /dynamics/large_signal (docs/results.md): what was used, and each run beside its linear partner.
/// /dynamics/large_signal/settings: the setting, the effects, the solver, the threshold.
json large_signal_settings_json(const dynamics::large_signal_result& ls) {
  json effects = json::object();
  for (const auto& sw : dynamics::effect_switches()) effects[sw.name] = ls.effects.*sw.on;
  return {{"enabled", ls.enabled},
          {"setting", ls.setting},
          {"effects", effects},
          {"pump_construction", ls.params.bent_axis ? "bent_axis" : "swash_plate"},
          {"solver",
           {{"method", "rosenbrock4 (Boost.Odeint), dense output"},
            {"relative_tolerance", num(ls.solver.rel_tol)},
            {"absolute_tolerance", num(ls.solver.abs_tol)}}},
          {"departure_threshold", num(ls.departure_threshold)},
          {"not_run", ls.not_run.empty() ? json(nullptr) : json(ls.not_run)}};
}

/// The integrator's work over a large-signal run (issue 25: its budget).
json integrator_json(const dynamics::large_signal::run& a) {
  return {{"steps", a.steps},
          {"steps_per_sample", num(static_cast<double>(a.steps) /
                                   static_cast<double>(std::max<std::size_t>(1, a.omega.size() - 1)))},
          {"shortest_step_s", num(a.shortest_step)}};
}

/// The effects that acted, with their first times (and how long the motor stayed at rest).
json effects_json(const std::vector<dynamics::effect_event>& effects, const dynamics::large_signal::run& a) {
  json acted = json::array();
  for (const auto& ev : effects)
    acted.push_back({{"effect", ev.effect},
                     {"first_time_s", num(ev.first_time)},
                     {"duration_s", ev.effect == "stopped" ? json(num(a.stopped_for)) : json(nullptr)}});
  return acted;
}

/// Each rating of a selected component the run goes beyond.
json ratings_json(const dynamics::large_signal::run& a, const dynamics::component_ratings& rated) {
  json beyond = json::array();
  for (const auto& c : dynamics::check_ratings(a, rated))
    beyond.push_back({{"quantity", c.quantity},
                      {"unit", dynamics::si_unit(c)},
                      {"value_si", num(c.value)},
                      {"rating_si", num(c.limit)},
                      {"component", c.component},
                      {"first_time_s", num(c.first_time)}});
  return beyond;
}

/// What a completed large-signal run adds to its entry: energies, integrator, effects, ratings,
/// extremes, departures and metrics.
void completed_run_json(json& j, const dynamics::large_signal_run& run,
                        const dynamics::large_signal_result& ls, const dynamics::component_ratings& rated) {
  const auto& a = run.abs;
  const auto extremes = [](json& out, const std::string& key, const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    out["min_" + key] = num(*lo);
    out["max_" + key] = num(*hi);
  };
  json x = json::object();
  extremes(x, "line_a_pressure_gauge_pa", a.g_A);
  extremes(x, "line_b_pressure_gauge_pa", a.g_B);
  extremes(x, "swivel_angle_rad", a.phi);
  extremes(x, "motor_speed_rad_s", a.omega);
  extremes(x, "charge_pressure_gauge_pa", a.g_c);
  json dep = json::array();
  for (const auto& d : run.departures)
    dep.push_back({{"state", dynamics::to_string(d.state)},
                   {"what", d.what},
                   {"linear_si", num(d.linear)},
                   {"large_signal_si", num(d.large)},
                   {"relative", num(d.relative)},
                   {"above_threshold", d.relative > ls.departure_threshold}});
  j["relief_energy_j"] = num(a.E_relief);
  j["relief_open_time_s"] = num(run.dev.relief_open_time);
  j["energy_balance_residual"] = num(a.energy_residual);
  j["integrator"] = integrator_json(a);
  j["energies_j"] = {{"pump", num(a.E_pump)},
                     {"charge", num(a.E_charge)},
                     {"relief", num(a.E_relief)},
                     {"leakage", num(a.E_leak)},
                     {"motor_loss", num(a.E_motor_loss)},
                     {"viscous", num(a.E_viscous)},
                     {"load", num(a.E_load)},
                     {"friction", num(a.E_friction)},
                     {"kinetic_change", num(a.dE_kinetic)},
                     {"oil_change", num(a.dE_oil)},
                     {"pump_leakage", num(a.E_pump_leak)},
                     {"pump_loss", num(a.E_pump_loss)},
                     {"charge_pump", num(a.E_charge_pump)},
                     {"charge_relief", num(a.E_charge_relief)},
                     {"check_valves", num(a.E_check)}};
  j["effects"] = effects_json(run.effects, a);
  j["ratings"] = ratings_json(a, rated);
  j["extremes"] = x;
  j["departures"] = dep;
  j["metrics"] = state_metrics_json(run);
}

/// The speed loops of [dynamics.speed_control] (issue 23): docs/results.md "/dynamics/speed_control".
json speed_control_json(const dynamics::speed_control_result& sc) {
  constexpr double deg = 180 / std::numbers::pi;
  json loops = json::array();
  for (const auto& l : sc.loops) {
    json j = {{"model", to_string(l.model)},
              {"crossover_target_rad_s", num(l.crossover_target)},
              {"bandwidth_target_rad_s", number_or_null(l.bandwidth_target)},
              {"phase_margin_target_deg", num(l.phase_margin_target * deg)},
              {"tuned", l.tuned()},
              {"failure", l.tuned() ? json(nullptr) : json(l.failure)}};
    if (l.tuned()) {
      json poles = json::array();
      for (const auto& z : l.closed_loop_poles) poles.push_back({num(z.real()), num(z.imag())});
      j["kp_a_s_rad"] = num(l.pi.K_P);
      j["ti_s"] = num(l.pi.T_i);
      j["ki_a_rad"] = num(l.pi.K_P / l.pi.T_i);
      j["plant_gain_at_crossover_rad_s_a"] = num(l.plant_gain_at_crossover);
      j["plant_phase_at_crossover_deg"] = num(l.plant_phase_at_crossover * deg);
      j["gain_crossover_rad_s"] = number_or_null(l.margins.gain_crossover);
      j["phase_margin_deg"] = number_or_null(l.margins.phase_margin_deg);
      j["phase_crossover_rad_s"] = number_or_null(l.margins.phase_crossover);
      j["gain_margin_db"] = number_or_null(l.margins.gain_margin_db);
      j["sensitivity_peak"] = num(l.sensitivity_peak);
      j["sensitivity_peak_rad_s"] = num(l.sensitivity_peak_frequency);
      j["closed_loop_bandwidth_rad_s"] = number_or_null(l.closed_loop_bandwidth);
      j["stable"] = l.stable;
      j["closed_loop_poles_z"] = poles;
    }
    loops.push_back(std::move(j));
  }
  json runs = json::array();
  for (const auto& run : sc.runs) {
    json j = {{"name", run.name},
              {"model", to_string(run.model)},
              {"controlled", run.controlled},
              {"step_torque_n_m", num(run.d_torque)},
              {"step_reference_rad_s", num(run.d_reference)},
              {"completed", run.ran()},
              {"failure", run.ran() ? json(nullptr) : json(run.failure)}};
    if (run.ran()) {
      j["final_speed_error_rad_s"] = num(run.final_error);
      j["peak_speed_error_rad_s"] = num(run.peak_error);
      j["saturated_time_s"] = num(run.saturated_time);
      j["linear"] = {{"final_speed_error_rad_s", num(run.linear_final_error)},
                     {"peak_speed_error_rad_s", num(run.linear_peak_error)}};
      j["energy_balance_residual"] = num(run.abs.energy_residual);
      j["integrator"] = integrator_json(run.abs);
    }
    runs.push_back(std::move(j));
  }
  return {{"loops", loops}, {"duration_s", num(sc.duration)}, {"runs", runs}};
}

json prime_mover_run_json(const dynamics::prime_mover_summary& e) {
  return {{"operating_speed_rad_s", num(e.omega_0)},
          {"operating_torque_n_m", num(e.torque_0)},
          {"min_speed_rad_s", num(e.omega_min)},
          {"max_speed_rad_s", num(e.omega_max)},
          {"peak_torque_n_m", num(e.torque_peak)},
          {"rms_torque_n_m", num(e.torque_rms)},
          {"final_torque_n_m", num(e.torque_final)},
          {"peak_power_w", num(e.power_peak)},
          {"time_over_rating_s", num(e.time_over_rating)},
          {"time_anti_stall_s", num(e.time_anti_stall)},
          {"stall_time_s", e.first_stall >= 0 ? json(num(e.first_stall)) : json(nullptr)},
          {"speed_droop", num(e.droop)},
          {"overloaded", e.overloaded},
          {"droop_beyond_limit", e.droop_exceeded},
          {"energy_j",
           {{"given", num(e.E_engine)}, {"to_pumps", num(e.E_pumps)}, {"stored_change", num(e.dE_kinetic)}}},
          {"energy_balance_residual", num(e.residual)}};
}

/// The prime mover of [prime_mover] (issue 23): docs/results.md "/dynamics/prime_mover".
json prime_mover_json(const dynamics::dynamics_result& r) {
  const auto& ls = r.large_signal;
  const auto& m = ls.params.prime_mover;
  json j = {
      {"kind", dynamics::kind_name(m)},
      {"inertia_kg_m2", num(m.J)},
      {"ratio", num(m.ratio)},
      {"design_pump_speed_rad_s", num(m.pump_speed)},
      {"rated_torque_n_m", num(m.rated_torque)},
      {"stall_speed_rad_s", num(dynamics::large_signal::stall_speed(m))},
      {"anti_stall_speed_rad_s", m.anti_stall_speed > 0 ? json(num(m.anti_stall_speed)) : json(nullptr)},
      {"anti_stall_band_rad_s", m.anti_stall_speed > 0 ? json(num(m.anti_stall_band)) : json(nullptr)},
      {"speed_droop_limit", number_or_null(ls.speed_droop_limit)}};
  if (m.type == dynamics::large_signal::prime_mover::kind::electric) {
    j["synchronous_speed_rad_s"] = num(m.synchronous_speed);
    j["breakdown_torque_n_m"] = num(m.breakdown_torque);
    j["breakdown_slip"] = num(m.breakdown_slip);
  } else {
    json curve = json::array();
    for (std::size_t i = 0; i < m.curve_speed.size(); ++i)
      curve.push_back({{"speed_rad_s", num(m.curve_speed[i])}, {"torque_n_m", num(m.curve_torque[i])}});
    j["torque_curve"] = curve;
    j["rated_speed_rad_s"] = num(m.rated_speed);
    j["high_idle_rad_s"] = num(m.high_idle);
    j["motoring_torque_n_m"] = num(m.motoring_torque);
  }
  json runs = json::array();
  for (const auto& run : dynamics::prime_mover_runs(r)) {
    json k = prime_mover_run_json(*run.summary);
    k["source"] = run.cycle ? "cycle" : "scenario";
    k["name"] = *run.name;
    k["model"] = to_string(run.model);
    runs.push_back(std::move(k));
  }
  j["runs"] = runs;
  return j;
}

/// The duty cycles' entries (issue 23): each run's summary, docs/results.md "/dynamics/cycles".
json cycles_json(const std::vector<dynamics::cycle_run>& cycles, const dynamics::component_ratings& rated) {
  json out = json::array();
  for (const auto& run : cycles) {
    json j = {{"name", run.name},
              {"model", to_string(run.model)},
              {"load", run.reactive ? "reactive" : "active"},
              {"command", run.absolute ? "absolute" : "deviation"},
              {"start", run.from_rest ? "rest" : "operating_point"},
              {"heat_balance", run.heat_balance},
              {"points", run.profile.t.size()},
              {"file", run.file.empty() ? json(nullptr) : json(run.file)},
              {"duration_s", num(run.duration)},
              {"completed", run.ran()},
              {"failure", run.ran() ? json(nullptr) : json(run.failure)}};
    if (run.ran()) {
      const auto& E = run.energy;
      const auto& a = run.abs;
      j["energies_j"] = {{"prime_mover", num(E.prime_mover)},
                         {"supplied", num(E.supplied)},
                         {"regenerated", num(E.regenerated)},
                         {"load", num(E.load)},
                         {"load_out", num(E.load_out)},
                         {"load_in", num(E.load_in)},
                         {"pump", num(E.pump)},
                         {"motor", num(E.motor)},
                         {"relief", num(E.relief)},
                         {"charge_circuit", num(E.charge)},
                         {"friction", num(E.friction)},
                         {"viscous", num(E.viscous)},
                         {"stored_change", num(E.stored)},
                         {"lines_estimate", num(E.lines_estimate)}};
      j["energy_balance_residual"] = num(E.residual);
      j["efficiency"] = number_or_null(run.efficiency);
      j["pressure"] = {{"peak_gauge_pa", num(run.peak_pressure)},
                       {"rms_gauge_pa", num(run.rms_pressure)},
                       {"limit_gauge_pa", num(run.pressure_limit)},
                       {"time_above_limit_s", num(run.time_above)}};
      j["power"] = {{"peak_w", num(run.peak_power)}, {"peak_regeneration_w", num(run.peak_regeneration)}};
      j["integrator"] = integrator_json(a);
      j["effects"] = effects_json(run.effects, a);
      j["ratings"] = ratings_json(a, rated);
      const auto& L = run.linear;
      j["linear"] = {{"applies", L.ran()},
                     {"not_applied_because", L.ran() ? json(nullptr) : json(L.not_run)},
                     {"limits", limits_json(L.limits)},
                     {"relief_open_time_s", num(L.tr.relief_open_time)},
                     {"final_speed_deviation_rad_s", L.ran() ? json(num(L.tr.w.back())) : json(nullptr)},
                     {"peak_speed_difference_rad_s", num(L.peak_speed_difference)},
                     {"final_speed_difference_rad_s", num(L.final_speed_difference)}};
    }
    out.push_back(std::move(j));
  }
  return out;
}

/// The heat balance's inputs, as the case gives them with the defaults filled in (issue 23, item 4).
json thermal_inputs_json(const thermal_request& in) {
  return {{"ambient_temperature_k", num(in.T_ambient)},
          {"max_oil_temperature_k", num(in.T_max)},
          {"reservoir_volume_m3", num(in.V_reservoir)},
          {"reservoir_surface_m2", num(in.A_reservoir)},
          {"convection_coefficient_w_m2_k", num(in.h)},
          {"specific_heat_j_kg_k", num(in.c_oil)},
          {"start_temperature_k", number_or_null(in.T_start)},
          {"reservoir_mass_kg", num(in.m_steel)},
          {"steel_specific_heat_j_kg_k", num(dynamics::steel_specific_heat)}};
}

/// Each run's mean heat powers into the oil [W].
json heat_sources_json(const std::vector<dynamics::heat_source>& sources) {
  json out = json::array();
  for (const auto& h : sources)
    out.push_back({{"name", h.name},
                   {"model", to_string(h.model)},
                   {"steady", h.steady},
                   {"duration_s", num(h.duration)},
                   {"pump_w", num(h.pump)},
                   {"motor_w", num(h.motor)},
                   {"relief_w", num(h.relief)},
                   {"charge_circuit_w", num(h.charge)},
                   {"lines_w", num(h.lines)},
                   {"lines_nominal_w", num(h.lines_nominal)},
                   {"total_w", num(h.total)},
                   {"ripple_bound_k", num(h.ripple_bound)}});
  return out;
}

}  // namespace

json thermal_json(const dynamics::thermal_result& h, bool charged) {
  json j = {{"made", h.made()}, {"failure", h.made() ? json(nullptr) : json(h.failure)}};
  j["inputs"] = thermal_inputs_json(h.in);
  json lines = json::array();
  for (const auto& l : h.lines)
    lines.push_back({{"id", l.id},
                     {"length_m", num(l.L)},
                     {"outer_diameter_m", num(l.OD)},
                     {"inner_diameter_m", num(l.ID)},
                     {"surface_m2", num(l.surface())},
                     {"volume_m3", num(l.volume())}});
  j["lines"] = lines;
  j["lumped_model"] = {{"lines_volume_m3", num(h.V_lines)},
                       {"lines_surface_m2", num(h.A_lines)},
                       {"oil_mass_kg", num(h.m_oil)},
                       {"heat_capacity_j_k", num(h.C)},
                       {"conductance_w_k", num(h.G)}};
  j["sources"] = heat_sources_json(h.sources);
  if (!h.made()) return j;
  j["hottest"] = h.hottest;
  j["heat_w"] = num(h.P);
  j["steady_temperature_k"] = num(h.T_steady);
  j["cooler"] = {{"needed", h.cooler_needed},
                 {"etd_k", num(h.ETD)},
                 {"heat_rejection_w", num(h.Q_cooler)},
                 {"rating_w_k", num(h.G_cooler)},
                 {"margin_k", num(h.margin)}};
  j["working_temperature_k"] = num(h.T_work);
  j["time_constant_s"] = num(h.tau);
  j["warm_up_s"] = num(h.warm_up);
  j["viscosity"] = {{"walther_a", h.walther ? num(h.walther->A) : json(nullptr)},
                    {"walther_b", h.walther ? num(h.walther->B) : json(nullptr)},
                    {"nominal_temperature_k", number_or_null(h.T_nominal)},
                    {"working_m2_s", num(h.nu_work)},
                    {"start_m2_s", num(h.nu_start)},
                    {"iterations", h.iterations}};
  j["losses_at_working_temperature"] = losses_json(h.table, charged);
  return j;
}

namespace {

json large_signal_json(const dynamics::large_signal_result& ls, const dynamics::component_ratings& rated) {
  const json settings = large_signal_settings_json(ls);
  json params = json::object();
  for (const auto& row : ls.table) params[row.key] = num(row.si);
  json runs = json::array();
  for (const auto& run : ls.runs) {
    json j = {{"name", run.name},
              {"model", to_string(run.model)},
              {"step_current_a", num(run.du)},
              {"step_torque_n_m", num(run.dm)},
              {"load", run.reactive ? "reactive" : "active"},
              {"completed", run.ran()},
              {"failure", run.ran() ? json(nullptr) : json(run.failure)}};
    if (run.ran()) completed_run_json(j, run, ls, rated);
    runs.push_back(std::move(j));
  }
  return {{"settings", settings}, {"parameters", params}, {"runs", runs}};
}

/// /dynamics/reachable_speed: the steady speed at full control current beside the design speed
/// (docs/results.md); null where the pump's control range is not known.
json reachable_speed_json(const dynamics::dynamics_setup& s) {
  const auto& R = s.reach;
  if (!R.known) return nullptr;
  return {{"full_current_a", num(R.U_max)},
          {"design_speed_rad_s", num(R.design_speed)},
          {"design_load_pressure_pa", num(R.design_load_pressure)},
          {"uncompensated_rad_s", num(R.uncompensated)},
          {"compensated_rad_s", num(R.compensated)},
          {"reaches_design_speed", R.reaches_design_speed()},
          {"largest_kp_rad_pa", number_or_null(R.K_p_max)},
          {"damping_ratio_at_largest_kp", R.K_p_max ? num(R.zeta_at_K_p_max) : json(nullptr)}};
}

}  // namespace

json dynamics_json(const dynamics::dynamics_result& r) {
  const auto& s = r.setup;
  json params = json::object(), table = json::array();
  for (const auto& row : s.table) {
    params[row.key] = num(row.si);
    table.push_back({{"key", row.key},
                     {"symbol", row.symbol},
                     {"label", row.label},
                     {"value", num(row.si)},
                     {"unit", row.unit},
                     {"given", row.given},
                     {"source", row.source}});
  }
  json runs = json::array();
  for (const auto& run : r.runs)
    runs.push_back({{"name", run.name},
                    {"model", to_string(run.model)},
                    {"step_current_a", num(run.du)},
                    {"step_torque_n_m", num(run.dm)},
                    {"duration_s", num(run.duration)},
                    {"duration_given", run.duration_given},
                    {"step_size_s", num(run.tr.T)},
                    {"settled", run.settled()},
                    {"settles_within_s", number_or_null(run.settles_within)},
                    {"relief_energy_j", num(run.tr.relief_energy)},
                    {"relief_open_time_s", num(run.tr.relief_open_time)},
                    {"exact_clip", run.exact_clip_final_speed
                                       ? json{{"final_speed_rad_s", num(*run.exact_clip_final_speed)},
                                              {"relief_energy_j", num(*run.exact_clip_relief_energy)}}
                                       : json(nullptr)},
                    {"limits", limits_json(run.limits)},
                    {"metrics", state_metrics_json(run)}});
  json bulk = {{"oil_pa", num(s.beta_o)},
               {"pipe_pa", num(s.beta_p)},
               {"air_pa", num(s.beta_a)},
               {"air_fraction", num(s.air_fraction)}};
  json j = {
      {"parameters", params},
      {"parameter_table", table},
      {"bulk_modulus_parts", bulk},
      {"pump_control",
       {{"max_flow_m3_s", num(s.Q_pmax)},
        {"max_swivel_angle_rad", num(s.phi_max)},
        {"current_range_a", num(s.U_max)}}},
      {"kp_tuned", s.K_p_tuned},
      {"target_damping", s.K_p_tuned ? num(s.target_damping) : json(nullptr)},
      {"operating_point",
       {{"speed_rad_s", num(s.op.Omega_0)},
        {"pressure_pa", num(s.op.P_0)},
        {"flow_m3_s", num(s.op.Q_0)},
        {"current_a", num(s.op.U_0)},
        {"current_compensated_a", num(s.op.U_0c)}}},
      {"pump_max_flow_m3_s", num(s.Q_pump_max)},
      {"reachable_speed", reachable_speed_json(s)},
      {"duration_cap_s", num(r.duration_cap)},
      {"samples_per_period", number_or_null(r.samples_per_period)},
      {"worst_overshoot_pct",
       {{to_string(dynamics::model_kind::uncompensated), number_or_null(r.worst_overshoot_uncompensated)},
        {to_string(dynamics::model_kind::compensated), number_or_null(r.worst_overshoot_compensated)},
        {"both", number_or_null(r.worst_overshoot)}}},
      {"linear_model", r.linear.thesis ? "thesis" : "jacobian"},
      {"relief_clip", dynamics::to_string(s.clip)},
      {"models",
       {{to_string(r.uncompensated.model), model_json(r.uncompensated)},
        {to_string(r.compensated.model), model_json(r.compensated)}}},
      {"frequency_response", frequency_json(r.frequency)},
      {"kp_chart", kp_chart_json(r.frequency.chart)},
      {"runs", runs},
      {"large_signal", large_signal_json(r.large_signal, s.ratings)}};
  // Only where the case has duty cycles or a speed controller: the results of a case without them
  // stay as they were.
  if (!r.cycles.empty()) j["cycles"] = cycles_json(r.cycles, s.ratings);
  if (r.speed_control.requested) j["speed_control"] = speed_control_json(r.speed_control);
  if (r.large_signal.params.prime_mover.active()) j["prime_mover"] = prime_mover_json(r);
  return j;
}

std::size_t transients_bytes_estimate(const dynamics::dynamics_result& r) {
  std::size_t rows = 0;
  for (const auto& run : r.runs) rows += run.tr.w.size();
  for (const auto& run : r.large_signal.runs)
    if (run.ran()) rows += run.dev.w.size();
  return 512 + 200 * rows;
}

void transients_csv(const dynamics::dynamics_result& r, const byte_sink& sink) {
  // One row per run and sample (long form), linear runs first, then the large-signal runs
  // (docs/results.md): each run's absolute values, then the deviations from its operating point;
  // the large-signal rows add the two lines' gauge pressures, the swivel angle, the relief and
  // make-up flows, which the linear rows leave empty. Formatted into a buffer of 1 MiB that goes
  // to `sink` whenever it is full: the file is never held whole (issue 25).
  constexpr std::size_t chunk = std::size_t{1} << 20;
  const auto& op = r.setup.op;
  std::string out =
      "scenario,model,simulation,t_s,speed_rad_s,load_pressure_pa,flow_m3_s,speed_deviation_rad_s,"
      "load_pressure_deviation_pa,flow_deviation_m3_s,relief_open,line_a_pressure_gauge_pa,line_b_pressure_"
      "gauge_pa,swivel_angle_rad,relief_flow_m3_s,makeup_flow_m3_s,charge_relief_return_m3_s\n";
  out.reserve(chunk + 1024);
  const auto flush_if_full = [&] {
    if (out.size() >= chunk) {
      sink(out);
      out.clear();
    }
  };
  const auto time = [&out](double t) { time_cell(out, t); };
  for (const auto& run : r.runs) {
    const std::string prefix = csv_text(run.name) + ',' + to_string(run.model) + ",linear,";
    const auto& tr = run.tr;
    for (std::size_t k = 0; k < tr.w.size(); ++k) {
      out += prefix;
      time(static_cast<double>(k) * tr.T);
      cell(out, op.Omega_0 + tr.w[k]);
      cell(out, op.P_0 + tr.p[k]);
      cell(out, op.Q_0 + tr.q[k]);
      cell(out, tr.w[k]);
      cell(out, tr.p[k]);
      cell(out, tr.q[k]);
      out += k < tr.open.size() && tr.open[k] ? ",1,,,,,,\n" : ",0,,,,,,\n";
      flush_if_full();
    }
  }
  for (const auto& run : r.large_signal.runs) {
    if (!run.ran()) continue;
    const std::string prefix = csv_text(run.name) + ',' + to_string(run.model) + ",large_signal,";
    const auto& a = run.abs;
    const auto& d = run.dev;
    for (std::size_t k = 0; k < d.w.size(); ++k) {
      out += prefix;
      time(static_cast<double>(k) * d.T);
      cell(out, a.omega[k]);
      cell(out, a.g_A[k] - a.g_B[k]);
      cell(out, a.q_p[k]);
      cell(out, d.w[k]);
      cell(out, d.p[k]);
      cell(out, d.q[k]);
      out += d.open[k] ? ",1" : ",0";
      cell(out, a.g_A[k]);
      cell(out, a.g_B[k]);
      cell(out, a.phi[k]);
      cell(out, a.q_relief[k]);
      // The charge circuit's net flow into the loop, split by its sign: make-up through the check
      // valves (into the loop), and the low line's flow back out through the charge relief where
      // it stands above the charge pressure (the two cannot flow at once: make-up into the high
      // line needs it below the gallery, a return needs the low line above it).
      cell(out, std::max(a.q_makeup[k], 0.0));
      cell(out, std::max(-a.q_makeup[k], 0.0));
      out += '\n';
      flush_if_full();
    }
  }
  if (!out.empty()) sink(out);
}

std::string transients_csv(const dynamics::dynamics_result& r) {
  std::string out;
  reserve_large(out, transients_bytes_estimate(r));  // one allocation for the whole file, in huge pages
  transients_csv(r, [&out](std::string_view chunk) { out += chunk; });
  return out;
}

std::string cycles_csv(const dynamics::dynamics_result& r) {
  // One row per cycle run and sample (long form, docs/results.md): the commands (deviations from
  // the operating point), the large-signal model's states and flows, and the two powers.
  std::string out =
      "cycle,model,t_s,current_deviation_a,torque_deviation_n_m,speed_command_rad_s,speed_rad_s,"
      "line_a_pressure_gauge_pa,line_b_pressure_gauge_pa,swivel_angle_rad,pump_flow_m3_s,relief_flow_m3_s,"
      "prime_mover_power_w,load_power_w\n";
  const auto time = [&out](double t) { time_cell(out, t); };
  for (const auto& run : r.cycles) {
    if (!run.ran()) continue;
    const std::string prefix = csv_text(run.name) + ',' + to_string(run.model) + ',';
    const auto& a = run.abs;
    for (std::size_t k = 0; k < a.omega.size(); ++k) {
      const double t = static_cast<double>(k) * a.T;
      const auto [command, dM] = run.profile.at(t);
      out += prefix;
      time(t);
      // The current the pump was given (the profile's, or the speed loop's), from the start's.
      cell(out, a.u[k] - run.start.u);
      cell(out, dM);
      if (run.speed)
        cell(out, command);
      else
        out += ',';
      for (const double v :
           {a.omega[k], a.g_A[k], a.g_B[k], a.phi[k], a.q_p[k], a.q_relief[k], a.P_input[k], a.P_load[k]})
        cell(out, v);
      out += '\n';
    }
  }
  return out;
}

std::string prime_mover_csv(const dynamics::dynamics_result& r) {
  // One row per run with a prime mover and sample (long form): its speed and torque, the anti-stall
  // limiter's factor, for every large-signal scenario run and every duty cycle.
  std::string out =
      "source,name,model,t_s,prime_mover_speed_rad_s,prime_mover_torque_n_m,anti_stall_factor\n";
  for (const auto& run : dynamics::prime_mover_runs(r)) {
    const auto& a = *run.abs;
    const std::string prefix = std::string(run.cycle ? "cycle" : "scenario") + ',' + csv_text(*run.name) +
                               ',' + to_string(run.model) + ',';
    for (std::size_t k = 0; k < a.omega_e.size(); ++k) {
      out += prefix;
      time_cell(out, static_cast<double>(k) * a.T);
      for (const double v : {a.omega_e[k], a.T_e[k], a.anti_stall[k]}) cell(out, v);
      out += '\n';
    }
  }
  return out;
}

std::string thermal_csv(const dynamics::dynamics_result& r) {
  // The oil's temperature from the start (docs/results.md): with the cooler the drive needs (or
  // without, when it needs none), and without a cooler where one is needed; empty otherwise.
  std::string out = "t_s,oil_temperature_k,oil_temperature_uncooled_k\n";
  const auto& h = r.thermal;
  const auto time = [&out](double t) { time_cell(out, t); };
  for (std::size_t k = 0; k < h.curve.t.size(); ++k) {
    time(h.curve.t[k]);
    cell(out, h.curve.T[k]);
    if (k < h.uncooled.T.size())
      cell(out, h.uncooled.T[k]);
    else
      out += ',';
    out += '\n';
  }
  return out;
}

std::string frequency_response_csv(const dynamics::dynamics_result& r) {
  // One row per model, transfer function and frequency (long form, as transients.csv): the
  // continuous response, and the discrete (ZOH) one up to the Nyquist frequency.
  const auto& f = r.frequency;
  std::string out =
      "model,transfer_function,gain_unit,omega_rad_s,magnitude_db_re_gain_unit,phase_deg,"
      "discrete_magnitude_db_re_gain_unit,discrete_phase_deg\n";
  // The gains in the units the SI dossier plots them in, bar/A for the pressure (the dB values then
  // agree with the PDF's): dB re 1 gain_unit.
  const auto display = [](const dynamics::transfer_function& tf) -> std::pair<std::string, double> {
    if (tf.unit == "Pa/A") return {"bar/A", units::display::bar.scale};
    return {tf.unit, 1.0};
  };
  const auto deg = [](dynamics::cplx z) { return std::arg(z) * 180 / std::numbers::pi; };
  for (const auto* m : {&f.uncompensated, &f.compensated})
    for (const auto& tf : m->tfs) {
      const auto shown = display(tf);
      const double scale = shown.second;  // a plain name: clang 14's lambdas cannot capture a binding
      const std::string prefix = to_string(m->model) + ',' + tf.name + ',' + csv_text(shown.first);
      const auto db = [scale](dynamics::cplx z) { return 20 * std::log10(std::abs(z) / scale); };
      for (std::size_t i = 0; i < f.omega.size() && i < tf.G.size(); ++i) {
        out += prefix;
        cell(out, f.omega[i]);
        cell(out, db(tf.G[i]));
        cell(out, deg(tf.G[i]));
        if (i < tf.G_discrete.size()) {
          cell(out, db(tf.G_discrete[i]));
          cell(out, deg(tf.G_discrete[i]));
        } else {
          out += ",,";
        }
        out += '\n';
      }
    }
  // The speed loops of [dynamics.speed_control] (issue 23): the return ratio L and the closed loop
  // T = L/(1 + L), per model, continuous only (their hold is in L as e^{-sT/2}).
  for (const auto& loop : r.speed_control.loops) {
    if (!loop.tuned()) continue;
    for (const auto& [name, unit, values] : {std::tuple{"speed_loop_return_ratio", "1", &loop.margins.L},
                                             std::tuple{"speed_loop_closed", "1", &loop.closed_loop}}) {
      const std::string prefix = to_string(loop.model) + ',' + name + ',' + unit;
      for (std::size_t i = 0; i < f.omega.size() && i < values->size(); ++i) {
        out += prefix;
        cell(out, f.omega[i]);
        cell(out, 20 * std::log10(std::abs((*values)[i])));
        cell(out, deg((*values)[i]));
        out += ",,\n";
      }
    }
  }
  return out;
}

std::string losses_csv(const design_run& r) {
  std::string out =
      "id,label,flow_m3_s,length_m,t_joints,l_joints,inner_diameter_m,velocity_m_s,reynolds,regime,"
      "friction_factor,k_pipe,k_joints,k_contraction,k_expansion,coefficient_pa_s2_m6,dp_pa,return_side\n";
  for (const auto& it : r.losses.items) {
    out += csv_text(it.id) + ',' + csv_text(ascii_label(it.label));
    cell(out, it.Q);
    if (it.pipe) {
      cell(out, it.L);
      out += fmt::format(",{},{}", it.n_T, it.n_L);
      cell(out, it.d);
      cell(out, it.v);
      cell(out, it.Re);
      out += ',' + csv_text(losses::to_string(it.flow_regime));
      for (const double x : {it.f, it.K_pipe, it.K_joints, it.K_contraction, it.K_expansion}) cell(out, x);
    } else {
      out += ",,,,,,,,,,,,";  // the twelve pipe-only columns
    }
    cell(out, it.coefficient);
    cell(out, it.dp);
    out += it.return_side ? ",1\n" : ",0\n";
  }
  return out;
}

}  // namespace hstcad::app
