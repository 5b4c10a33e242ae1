#include "dynamics/large_signal_runs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "casefile/case_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/strings.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "units/display.hpp"

namespace hstcad::dynamics {

namespace {

using units::display::bar;

large_signal::effects effects_of(const large_signal_request& q, loop_layout loop) {
  large_signal::effects e =
      q.setting == "thesis" ? large_signal::effects::thesis() : large_signal::defaults();
  // The charged loop as it is built (issue 21, item 2): its leakage is pressure-driven, calibrated
  // to the catalogue's η_v at the rated point, unless the case chooses the thesis's form.
  if (q.setting != "thesis" && loop == loop_layout::charged) e.laminar_leakage = true;
  for (const auto& sw : effect_switches())
    if (const auto& v = q.*sw.chosen) e.*sw.on = *v;
  return e;
}

/// y − y[0], or (y − z) − (y[0] − z[0]) when z is given.
std::vector<double> deviation(const std::vector<double>& y, const std::vector<double>* z = nullptr) {
  std::vector<double> d;
  d.reserve(y.size());  // not value-initialised: every element is written once
  const double y0 = y.front() - (z ? z->front() : 0.0);
  for (std::size_t k = 0; k < y.size(); ++k) d.push_back(y[k] - (z ? (*z)[k] : 0.0) - y0);
  return d;
}

/// The comparisons of the module comment, for one state.
void compare(std::vector<departure>& out, model_state state, const signal_metrics& lin,
             const signal_metrics& big) {
  if (lin.negligible) return;
  const double peak = std::abs(lin.peak);
  out.push_back({state, "peak", lin.peak, big.peak, std::abs(big.peak - lin.peak) / peak});
  const bool returns = std::abs(lin.final) < 0.02 * peak;
  const double basis = returns ? peak : std::abs(lin.final);
  out.push_back({state, "final", lin.final, big.final, std::abs(big.final - lin.final) / basis});
}

}  // namespace

std::string describe_effect(const std::string& effect) {
  if (effect == "swivel_limit") return "the swivel angle or control current at its limit";
  if (effect == "relief_flow") return "the relief valve's flow";
  if (effect == "makeup_flow") return "make-up flow into the high-pressure line";
  if (effect == "stopped")
    return fmt::format("the motor at rest (held for {} s or more)", short_number(large_signal::stop_dwell));
  if (effect == "line_swap") return "the load driving the motor (the lines swap roles)";
  if (effect == "motor_reversed") return "the motor turning backwards";
  if (effect == "cavitation") return "cavitation (a line below the gas-release pressure)";
  if (effect == "charge_short")
    return "the charge flow short (the charge relief closed, the charge pressure falling)";
  if (effect == "servo_rate_limit") return "the pump's servo at its rate limit";
  if (effect == "prime_mover_stall") return "the prime mover stalled (below its pull-out or lowest speed)";
  if (effect == "anti_stall") return "the anti-stall limiter de-stroking the pump";
  return effect;
}

const std::vector<effect_switch>& effect_switches() {
  using E = large_signal::effects;
  using Q = large_signal_request;
  static const std::vector<effect_switch> rows = {
      {"pump_limits", &E::pump_limits, &Q::pump_limits},
      {"both_lines", &E::both_lines, &Q::both_lines},
      {"relief_flow", &E::relief_flow, &Q::relief_flow},
      {"charge_circuit", &E::charge_circuit, &Q::charge_circuit},
      {"laminar_leakage", &E::laminar_leakage, &Q::laminar_leakage},
      {"coulomb_friction", &E::coulomb_friction, &Q::coulomb_friction},
      {"four_quadrant", &E::four_quadrant, &Q::four_quadrant},
      {"over_centre", &E::over_centre, &Q::over_centre},
      {"finite_charge", &E::finite_charge, &Q::finite_charge},
      {"cavitation", &E::cavitation, &Q::cavitation},
      {"servo_rate_limit", &E::servo_rate_limit, &Q::servo_rate_limit},
  };
  return rows;
}

std::string describe(const large_signal::effects& e) {
  std::string out;
  for (const auto& sw : effect_switches())
    if (e.*sw.on) out += (out.empty() ? "" : ", ") + std::string(sw.name);
  return out.empty() ? "none (the thesis's model)" : out;
}

namespace {

/// M_c, the Coulomb part of M: eq. 2.5's dry-friction terms, M_fl/N + M_fr, unless the case gives
/// it; and where it comes from. More than M is an input error.
std::pair<double, std::string> coulomb_friction(const case_file& c, const dynamics_setup& s) {
  const auto& q = c.dynamics.large_signal;
  double M_c = 0;
  std::string M_c_source = "eq. 2.5: M_fl/N + M_fr";
  if (c.rot) {
    const auto red = c.rot->red.value_or(reductor{});
    M_c = c.rot->M_fl / red.N + red.M_fr;
  }
  if (q.friction_torque) {
    M_c = *q.friction_torque;
    M_c_source = "given";
  }
  if (M_c > s.p.M)
    throw_input(
        q.present ? q.where : c.dynamics.where,
        q.friction_torque ? "dynamics.large_signal.friction_torque" : "dynamics.load_torque",
        fmt::format("{} N*m", short_number(q.friction_torque ? M_c : s.p.M)),
        fmt::format(
            "the Coulomb friction M_c = {} N·m cannot exceed the load torque M = {} N·m it is part of",
            short_number(M_c), short_number(s.p.M)));
  return {M_c, M_c_source};
}

/// The effects the parameters cannot carry: an input error naming the key to change.
void check_effects(const large_signal_result& ls, const case_file& c) {
  const auto& q = c.dynamics.large_signal;
  const auto& p = ls.params;
  if (ls.effects.pump_limits && !(p.phi_max > 0 && p.U_max > 0))
    throw_input(q.present ? q.where : c.dynamics.where, "dynamics.large_signal.pump_limits", "true",
                "the pump's swivel range and current range are not known (kq and ks are given outright, "
                "without the pump's control data): set pump_limits = false");
  if (ls.effects.charge_circuit && ls.effects.finite_charge && !(p.p_charge > 0))
    throw_input(q.present ? q.where : c.dynamics.where, "dynamics.large_signal.charge_pressure", "0 bar",
                "the finite charge circuit (finite_charge) needs a charge pressure above zero: its relief "
                "sets it");
  if (ls.effects.coulomb_friction && !(p.omega_smooth > 0))
    throw_input(q.present ? q.where : c.dynamics.where, "dynamics.large_signal.friction_smoothing_speed", "0",
                "the Coulomb friction needs a smoothing speed above zero");
}

/// The prime mover of [prime_mover] (docs/dynamics.md §12), or the constant speed without one.
large_signal::prime_mover prime_mover_of(const case_file& c) {
  large_signal::prime_mover m;
  const auto& q = c.prime_mover;
  if (!q.present) return m;
  m.J = q.inertia.value_or(0);
  m.ratio = q.ratio;
  m.pump_speed = c.pump.n;
  if (q.kind == "electric") {
    m.type = large_signal::prime_mover::kind::electric;
    m.synchronous_speed = q.synchronous_speed.value_or(0);
    m.rated_torque = q.rated_torque.value_or(0);
    m.breakdown_torque = q.breakdown_torque.value_or(0);
    // Kloss's equation through the rated point: T_r/T_b = 2/(s_r/s_b + s_b/s_r), the root on the
    // stable side, s_b = s_r·(k + √(k² − 1)) with k = T_b/T_r.
    const double s_r = 1 - q.rated_speed.value_or(0) / m.synchronous_speed,
                 k = m.breakdown_torque / m.rated_torque;
    m.breakdown_slip = s_r * (k + std::sqrt(k * k - 1));
  } else {
    m.type = large_signal::prime_mover::kind::diesel;
    m.curve_speed = q.curve_speed;
    m.curve_torque = q.curve_torque;
    m.rated_speed = q.rated_speed.value_or(0);
    m.high_idle = m.rated_speed * (1 + q.droop.value_or(0));
    m.motoring_torque = q.motoring_torque.value_or(0);
    m.rated_torque = large_signal::prime_mover_torque(m, m.rated_speed);  // the curve at ω_r
  }
  m.anti_stall_speed = q.anti_stall_speed.value_or(0);
  m.anti_stall_band = q.anti_stall_band.value_or(0);
  return m;
}

/// The large-signal parameters as the dossier and results.json list them, each given or derived.
void parameter_rows(large_signal_result& ls, const case_file& c, const design::design& d,
                    const dynamics_setup& s, const std::string& M_c_source) {
  const auto& q = c.dynamics.large_signal;
  const auto& p = ls.params;
  const auto row = [&](std::string key, std::string symbol, std::string label, double v, std::string unit,
                       bool given, std::string source) {
    ls.table.push_back(
        {std::move(key), std::move(symbol), std::move(label), v, std::move(unit), given, std::move(source)});
  };
  row("line_b_volume_m3", "V_B", "oil volume of line B", p.V_B, "m3", q.line_b_volume.has_value(),
      q.line_b_volume ? "given" : "default: as line A, V");
  row("oil_bulk_modulus_pa", "β_o", "bulk modulus of the oil", p.beta_o, "Pa", false,
      s.beta_o > 0 ? "as the linear model (eq. 4.8)" : "β_e given: no air term");
  row("air_fraction", "s", "volumetric share of air", p.air_fraction, "-", false,
      "as the linear model (eq. 4.8)");
  row("polytropic_exponent", "κ", "polytropic exponent of the air", p.kappa, "-",
      q.polytropic_exponent.has_value(),
      q.polytropic_exponent
          ? "given"
          : (c.dynamics.air == air_process::isothermal
                 ? "isothermal (eq. 4.9)"
                 : fmt::format("adiabatic, {} (eq. 4.9)", short_number(adiabatic_exponent_air))));
  row("ambient_pressure_pa", "p_atm", "ambient pressure, the zero of the gauge pressures", p.p_atm, "Pa",
      false, "[rules] p_atm");
  row("relief_setting_pa", "P_set", "relief setting (load pressure)", p.P_set, "Pa", s.relief_given,
      "as the linear model");
  row("relief_override_pa", "Δp_r", "rise over P_set at the rated relief flow", p.relief_override, "Pa",
      q.relief_override.has_value(), q.relief_override ? "given" : "default: 10 % of P_set");
  row("relief_rated_flow_m3_s", "Q_r", "rated relief flow", p.relief_flow, "m3/s",
      q.relief_rated_flow.has_value(),
      q.relief_rated_flow ? "given" : fmt::format("the selected valve {} (catalogue)", d.rv.id));
  row("relief_time_constant_s", "τ_r", "relief valves' time constant (first-order lag of their flow)",
      p.relief_time_constant, "s", q.relief_time_constant.has_value(),
      q.relief_time_constant ? "given" : "default: 0, the static characteristic");
  row("charge_pressure_pa", "p_c", "charge pressure (gauge)", p.p_charge, "Pa", q.charge_pressure.has_value(),
      q.charge_pressure ? "given"
      : d.charge        ? fmt::format("the charge relief's setting (design, {})", d.charge->relief.id)
                        : "default: 2e6 Pa (Series 90, A4VG)");
  row("charge_flow_m3_s", "Q_cp", "charge pump flow", p.charge_flow, "m3/s", q.charge_flow.has_value(),
      q.charge_flow ? "given"
      : d.charge    ? fmt::format("the selected charge pump {} (design)", d.charge->pump.id)
                    : "default: 15 % of Q_p,max (thesis §2.2: 10 to 15 %)");
  row("charge_relief_override_pa", "Δp_cr", "charge relief's rise from cracking to p_c at Q_cp",
      p.charge_relief_override, "Pa", false, "10 % of p_c");
  row("check_cracking_pressure_pa", "p_crack", "cracking pressure of the check valves", p.check_cracking,
      "Pa", q.check_cracking_pressure.has_value(), q.check_cracking_pressure ? "given" : "default: 5e4 Pa");
  row("check_conductance_m3_s_pa", "K_c", "check valve flow per pressure beyond cracking",
      p.check_conductance, "m3/(s*Pa)", q.check_full_flow_pressure.has_value(),
      q.check_full_flow_pressure ? "Q_p,max over the given full-flow pressure"
                                 : "default: Q_p,max at 1e5 Pa");
  row("vapour_pressure_pa", "p_v", "vapour pressure (absolute): no line reaches it", p.vapour_pressure, "Pa",
      q.vapour_pressure.has_value(), q.vapour_pressure ? "given" : "default: 1e3 Pa");
  row("gas_release_pressure_pa", "p_gas", "gas-release pressure (absolute): cavitation below it",
      p.gas_release_pressure, "Pa", q.gas_release_pressure.has_value(),
      q.gas_release_pressure ? "given" : "default: 3e4 Pa");
  row("gas_release_compliance", "c_v", "gas released per volume, dV/V = c_v·d ln(p − p_v)",
      p.gas_release_compliance, "-", false, "default: 0.01");
  row("case_drain_share", "f_e", "share of the motor's laminar leakage to the case drain", p.case_drain_share,
      "-", q.case_drain_share.has_value(), q.case_drain_share ? "given" : "default: none");
  row("pump_volumetric_efficiency", "η_vp", "pump's volumetric efficiency", p.eta_vp, "-", false,
      "the pump (catalogue)");
  row("pump_mechanical_efficiency", "η_mp", "pump's mechanical efficiency", p.eta_mp, "-", false,
      "the pump (catalogue)");
  row("swivel_rate_max_rad_s", "φ̇_max", "servo rate limit, φ_max/T_swivel", p.swivel_rate_max, "rad/s", false,
      p.swivel_rate_max > 0 ? "the pump's minimum swivel time (catalogue)" : "unknown: no limit");
  row("pressure_smoothing_pa", "Δp_s", "pressure band of a leakage's sign (tanh)", p.pressure_smoothing, "Pa",
      false, "1 % of P_set");
  row("swivel_range_rad", "φ_max", "swivel range of the pump", p.phi_max, "rad", false,
      "the pump (eq. B.2/B.6)");
  row("current_range_a", "U_max", "control current range, I_max − I_0", p.U_max, "A", false,
      "the pump (eq. B.1)");
  row("friction_torque_n_m", "M_c", "Coulomb part of the load torque", p.M_c, "N*m",
      q.friction_torque.has_value(), M_c_source);
  row("friction_smoothing_speed_rad_s", "ω_s", "speed below which the friction is smoothed (tanh)",
      p.omega_smooth, "rad/s", q.friction_smoothing_speed.has_value(),
      q.friction_smoothing_speed ? "given" : "default: 1 % of Ω_0");
  row("relative_tolerance", "rtol", "integrator's relative tolerance (scaled states)", ls.solver.rel_tol, "-",
      q.relative_tolerance.has_value(), q.relative_tolerance ? "given" : "default");
  row("absolute_tolerance", "atol", "integrator's absolute tolerance (scaled states)", ls.solver.abs_tol, "-",
      q.absolute_tolerance.has_value(), q.absolute_tolerance ? "given" : "default");
}

}  // namespace

large_signal_result large_signal_setup(const case_file& c, const design::design& d, const dynamics_setup& s) {
  large_signal_result ls;
  const auto& q = c.dynamics.large_signal;
  ls.enabled = q.enabled;
  ls.setting = q.setting;
  ls.effects = effects_of(q, c.loop);
  if (!ls.enabled) {
    ls.not_run = "switched off in [dynamics.large_signal] (enabled = false)";
    // The charged layout's linear model is this model's Jacobian: its parameters are still needed.
    if (c.loop != loop_layout::charged) return ls;
  }
  const auto [M_c, M_c_source] = coulomb_friction(c, s);
  auto& p = ls.params;
  p = large_signal::from_design(s, d, M_c, c.rules.p_atm);
  if (q.line_b_volume) p.V_B = *q.line_b_volume;
  if (q.relief_override) p.relief_override = *q.relief_override;
  if (q.relief_rated_flow) p.relief_flow = *q.relief_rated_flow;
  if (q.relief_time_constant) p.relief_time_constant = *q.relief_time_constant;
  if (p.relief_time_constant > 0 && !ls.effects.relief_flow)
    throw_input(
        q.where, "dynamics.large_signal.relief_time_constant",
        fmt::format("{} s", short_number(p.relief_time_constant)),
        "the relief valves' dynamics lag their pressure–flow characteristic: they need relief_flow = true");
  if (q.charge_pressure) large_signal::set_charge_pressure(p, *q.charge_pressure);
  if (q.charge_flow) p.charge_flow = *q.charge_flow;
  if (q.vapour_pressure) p.vapour_pressure = *q.vapour_pressure;
  if (q.gas_release_pressure) p.gas_release_pressure = *q.gas_release_pressure;
  if (q.case_drain_share) p.case_drain_share = *q.case_drain_share;
  if (p.case_drain_share > 0 && !ls.effects.laminar_leakage)
    throw_input(q.where, "dynamics.large_signal.case_drain_share", short_number(p.case_drain_share),
                "the case drain is a share of the laminar leakage: it needs laminar_leakage = true");
  if (q.check_cracking_pressure) p.check_cracking = *q.check_cracking_pressure;
  const double full_flow = q.check_full_flow_pressure.value_or(1 * bar);
  p.check_conductance = s.Q_pump_max / full_flow;
  if (q.polytropic_exponent)
    p.kappa = *q.polytropic_exponent;
  else if (c.dynamics.air == air_process::isothermal)
    p.kappa = 1;
  if (q.friction_smoothing_speed) p.omega_smooth = *q.friction_smoothing_speed;
  p.prime_mover = prime_mover_of(c);
  ls.speed_droop_limit = c.prime_mover.speed_droop_limit;
  if (q.relative_tolerance) ls.solver.rel_tol = *q.relative_tolerance;
  if (q.absolute_tolerance) ls.solver.abs_tol = *q.absolute_tolerance;
  check_effects(ls, c);
  parameter_rows(ls, c, d, s, M_c_source);
  return ls;
}

std::vector<effect_event> effect_events(const large_signal::run& a) {
  std::vector<effect_event> out;
  for (const auto& [name, t] :
       {std::pair{"swivel_limit", a.first_swivel_limit}, std::pair{"relief_flow", a.first_relief},
        std::pair{"makeup_flow", a.first_makeup}, std::pair{"stopped", a.first_stopped},
        std::pair{"line_swap", a.first_line_swap}, std::pair{"motor_reversed", a.first_reversed},
        std::pair{"cavitation", a.first_cavitation}, std::pair{"charge_short", a.first_charge_short},
        std::pair{"servo_rate_limit", a.first_rate_limit}, std::pair{"prime_mover_stall", a.first_stall},
        std::pair{"anti_stall", a.first_anti_stall}})
    if (t >= 0) out.push_back({name, t});
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& x, const auto& y) { return x.first_time < y.first_time; });
  return out;
}

large_signal_run run_large_signal_one(const large_signal_result& ls, const dynamics_setup& s,
                                      const run_result& lin) {
  large_signal_run out;
  out.name = lin.name;
  out.model = lin.model;
  out.du = lin.du;
  out.dm = lin.dm;
  out.reactive = lin.reactive;
  const bool comp = lin.model == model_kind::compensated;
  const std::size_t steps = lin.tr.w.size() - 1;
  out.failure = completed_run(out.abs, steps, [&] {
    return large_signal::simulate(ls.params, ls.effects, comp, lin.du, lin.dm, lin.tr.T, steps, ls.solver,
                                  lin.reactive);
  });
  if (!out.ran()) return out;
  const auto& a = out.abs;
  auto& d = out.dev;
  d.T = lin.tr.T;
  d.w = deviation(a.omega);
  d.p = deviation(a.g_A, &a.g_B);  // the load pressure p_A − p_B
  d.q = deviation(a.q_p);
  const double tiny_flow = 1e-9 * std::max(ls.params.relief_flow, 1e-9);
  d.open.reserve(a.q_relief.size());
  std::size_t open = 0;
  for (const double q : a.q_relief) {
    d.open.push_back(std::abs(q) > tiny_flow ? 1 : 0);
    open += d.open.back();
  }
  d.relief_open_time = static_cast<double>(open) * d.T;
  d.relief_energy = a.E_relief;
  const vec3 tiny = negligible_levels(s);
  out.speed = measure_against_final(d.w, d.T, lin.x_ss[0], tiny[0]);
  out.pressure = measure_against_final(d.p, d.T, lin.x_ss[1], tiny[1]);
  out.flow = measure_against_final(d.q, d.T, lin.x_ss[2], tiny[2]);
  out.effects = effect_events(a);
  for (const model_state x : model_states) compare(out.departures, x, metrics_of(lin, x), metrics_of(out, x));
  out.bulk_modulus_at_operating = large_signal::bulk_modulus(ls.params, a.g_A.front());
  if (ls.params.prime_mover.active())
    out.engine = summarise_prime_mover(ls.params.prime_mover, a, false, ls.speed_droop_limit);
  return out;
}

void run_large_signal(dynamics_result& r, const large_signal::solver_options* solver, unsigned threads) {
  auto& ls = r.large_signal;
  if (!ls.enabled) return;
  if (solver) ls.solver = *solver;
  std::size_t samples = 0;
  for (const auto& lin : r.runs) samples += lin.tr.w.size();
  if (samples > max_large_signal_samples) {
    ls.not_run = fmt::format(
        "the runs would take {} samples of {} s, more than the {} the large-signal model is run for; a "
        "larger "
        "[dynamics] step or shorter scenario durations bring them within it",
        samples, short_number(r.setup.T), max_large_signal_samples);
    return;
  }
  // The runs are independent (each reads the setup and its linear partner, and fills its own
  // entry), so they may run on several threads; the results do not depend on which.
  const std::size_t n = r.runs.size();
  std::vector<large_signal_run> runs(n);
  run_parallel(n, threads, [&](std::size_t k) { runs[k] = run_large_signal_one(ls, r.setup, r.runs[k]); });
  ls.runs = std::move(runs);
}

}  // namespace hstcad::dynamics
