#include "app/summary.hpp"

#include <fmt/format.h>

#include <complex>

#include "report/assemble.hpp"
#include "review/dynamics_review.hpp"
#include "units/display.hpp"

namespace hstcad::app {

namespace {
using namespace units::display;

/// Appends one formatted line.
template <class... Args>
void add(std::string& s, fmt::format_string<Args...> f, Args&&... args) {
  s += fmt::format(f, std::forward<Args>(args)...);
  s += '\n';
}
}  // namespace

std::string design_summary(const design_run& r) {
  const auto& c = r.input;
  const auto& d = r.d;
  const auto& t = r.losses;
  std::string s;
  add(s, "hstcad design: {}{}", c.name, c.title.empty() ? "" : " — " + c.title);
  add(s, "  circuit {}, actuator {}, rated system pressure {:.1f} bar", to_string(c.circuit),
      to_string(c.actuator), c.p_s / bar);
  add(s, "");
  add(s, "Selected components");
  // The rows of the dossier's component tables, one a line.
  for (const auto& comp : report::component_descriptions(d)) {
    add(s, "  {} {}", comp.title, comp.id);
    for (const auto* rows : {&comp.ratings, &comp.duty})
      for (const auto& [label, value] : *rows) add(s, "    {:<40} {}", label, value);
    if (comp.role == "motor") {
      const auto& sh = *d.shifted;
      add(s, "    {:<40} J {:.4g} kg*m2, B {:.4g} N*m*s/rad, M {:.4g} N*m; motor speed {:.2f} rpm",
          "shifted load (eq. 2.3-2.7)", sh.J, sh.B, sh.M, sh.Omega_m / rpm);
    }
  }
  add(s, "");
  add(s, "Updated parameters");
  if (d.cyl) {
    add(s, "  forward velocity {:.3f} m/s, backward velocity {:.3f} m/s, return flow {:.3f} L/min",
        d.v_forward, d.v_backward, d.Q_ret / lpm);
  } else {
    add(s, "  motor speed {:.1f} rpm, return flow {:.3f} L/min", d.Omega_m / rpm, d.Q_ret / lpm);
  }
  add(s, "");
  add(s, "Pressure losses at {:.4g} cSt, {:.1f} kg/m3", t.nu / cSt, c.oil.rho);
  add(s, "  {:<24} {:>10} {:>8} {:>8} {:>9} {:>10} {:>10} {:>14}", "item", "Q [L/min]", "d [mm]", "v [m/s]",
      "Re", "regime", "dp [bar]", "K [bar/(m3/s)2]");
  for (const auto& it : t.items) {
    if (it.pipe)
      add(s, "  {:<24} {:>10.3f} {:>8.2f} {:>8.3f} {:>9.1f} {:>10} {:>10.5f} {:>14.0f}", it.label, it.Q / lpm,
          it.d / mm, it.v, it.Re, losses::to_string(it.flow_regime), it.dp / bar, it.coefficient / coef_bar);
    else
      add(s, "  {:<24} {:>10.3f} {:>8} {:>8} {:>9} {:>10} {:>10.5f} {:>14.0f}", it.label, it.Q / lpm, "", "",
          "", "", it.dp / bar, it.coefficient / coef_bar);
  }
  add(s, "  total pressure losses       {:>12.5f} bar ({})", t.total / bar,
      d.charge ? "the loop, in the larger direction" : "all but the suction line");
  add(s, "  total loss coefficient      {:>12.0f} bar/(m3/s)2 (eq. 3.1, return side x {:.4f})",
      t.total_coefficient / coef_bar, t.return_correction);
  add(s, "  {:<27} {:>12.5f} bar absolute",
      d.charge ? "charge pump inlet pressure" : "pressure at the pump inlet", t.inlet_pressure / bar);
  if (d.charge)
    add(s, "  pump pressure A / B high    {:>12.5f} / {:.5f} bar", t.pump_pressure_a / bar,
        t.pump_pressure_b / bar);
  add(s, "  pump pressure               {:>12.5f} bar", t.pump_pressure / bar);
  add(s, "  relief valve setting        {:>12.5f} bar", t.relief_setting / bar);
  add(s, "  hydraulic power             {:>12.5f} kW (eq. 2.27)", t.hydraulic_power / kW);
  if (d.charge)
    add(s, "  charge pump outlet, power   {:>12.5f} bar, {:.5f} kW (eq. 2.17)", t.charge_outlet / bar,
        t.charge_power / kW);
  add(s, "  shaft power                 {:>12.5f} kW (eq. 2.17, eta_t = {:.4f}){}", t.shaft_power / kW,
      d.pump.eta_v * d.pump.eta_m, d.charge ? ", with the charge pump's" : "");
  if (!r.findings.empty()) {
    add(s, "");
    add(s, "Findings");
    for (const auto& f : r.findings) add(s, "  {:<8} {}", review::to_string(f.level), f.text());
  }
  if (!r.sweep.empty()) {
    add(s, "");
    add(s, "Viscosity sweep (§5.1)");
    add(s, "  {:>10} {:>14} {:>16}", "nu [cSt]", "losses [bar]", "pump p [bar]");
    for (const auto& w : r.sweep)
      add(s, "  {:>10.4g} {:>14.5f} {:>16.5f}", w.nu / cSt, w.total / bar, w.pump_pressure / bar);
  }
  return s;
}

namespace {

std::string opt_num(const std::optional<double>& v, const char* fmtspec) {
  return v ? fmt::format(fmt::runtime(fmtspec), *v) : std::string("-");
}

std::string pole(const std::complex<double>& e) {
  if (e.imag() == 0) return fmt::format("{:.4g}", e.real());
  return fmt::format("{:.4g} {} {:.4g}j", e.real(), e.imag() < 0 ? "-" : "+", std::abs(e.imag()));
}

/// The parameters of the dynamic model, the operating point and the reachable speed.
void parameters_summary(std::string& s, const dynamics::dynamics_result& r) {
  const auto& st = r.setup;
  add(s, "Dynamic model parameters (Table 5.1 layout)");
  add(s, "  {:<7} {:<42} {:>13} {:<11} {}", "symbol", "parameter", "value", "unit", "derived / given");
  for (const auto& row : st.table)
    add(s, "  {:<7} {:<42} {:>13.5g} {:<11} {}", row.symbol, row.label, row.si, row.unit,
        row.given ? "given" : "derived: " + row.source);
  add(s, "  operating point: Omega_0 {:.4g} rad/s, P_0 {:.3f} bar, U_0 {:.4f} A (compensated {:.4f} A)",
      st.op.Omega_0, st.op.P_0 / bar, st.op.U_0, st.op.U_0c);
  if (const auto& R = st.reach; R.known)
    add(s,
        "  at full current U_max {:.4g} A: {:.4g} rad/s uncompensated, {:.4g} rad/s compensated; design "
        "speed {:.4g} rad/s",
        R.U_max, R.uncompensated, R.compensated, R.design_speed);
  add(s, "");
}

/// The poles and the damping of both linear models.
void poles_summary(std::string& s, const dynamics::dynamics_result& r) {
  add(s, "Poles and damping");
  for (const auto* m : {&r.uncompensated, &r.compensated}) {
    add(s, "  {:<14} poles {}, {}, {} 1/s", to_string(m->model), pole(m->eigenvalues[0]),
        pole(m->eigenvalues[1]), pole(m->eigenvalues[2]));
    if (m->oscillatory)
      add(s,
          "  {:<14} dominant pair: omega_n {:.4g} rad/s, zeta {:.4f}; Appendix B estimate omega_0 {:.4g} "
          "rad/s, "
          "zeta {:.4f}",
          "", *m->omega_n, *m->zeta, m->estimate.omega_0, m->estimate.zeta);
    else
      add(s, "  {:<14} overdamped (no complex pair); Appendix B estimate omega_0 {:.4g} rad/s, zeta {:.4f}",
          "", m->estimate.omega_0, m->estimate.zeta);
  }
  add(s, "");
}

/// The frequency response, the compensation loop and the K_p band.
void frequency_summary(std::string& s, const dynamics::dynamics_result& r) {
  add(s, "Frequency response (from A, B, C; grid {:.4g} to {:.4g} rad/s, Nyquist {:.4g} rad/s)",
      r.frequency.omega.empty() ? 0.0 : r.frequency.omega.front(),
      r.frequency.omega.empty() ? 0.0 : r.frequency.omega.back(), r.frequency.nyquist);
  add(s, "  {:<14} {:<21} {:>12} {:<12} {:>12} {:>10} {:>12}", "model", "transfer function", "DC gain",
      "unit", "bandwidth", "M_r", "at");
  for (const auto* m : {&r.frequency.uncompensated, &r.frequency.compensated})
    for (const auto& tf : m->tfs)
      add(s, "  {:<14} {:<21} {:>12.5g} {:<12} {:>12} {:>10} {:>12}", m->model, tf.name, tf.dc_gain, tf.unit,
          opt_num(tf.bandwidth, "{:.4g} rad/s"), opt_num(tf.resonant_peak_db, "{:.2f} dB"),
          opt_num(tf.resonant_frequency, "{:.4g} rad/s"));
  const auto& lp = r.frequency.loop;
  add(s, "  compensation loop K_p·K_q·P(s): phase margin {} at {}, gain margin {}",
      opt_num(lp.phase_margin_deg, "{:.1f} deg"), opt_num(lp.gain_crossover, "{:.4g} rad/s"),
      opt_num(lp.gain_margin_db, "{:.1f} dB"));
  const auto& ch = r.frequency.chart;
  add(s, "  K_p for zeta >= {:.3g}{}: {} to {} rad/Pa (chosen {:.4g} rad/Pa)", ch.target_damping,
      ch.target_given ? "" : " (0.7: no target given)", opt_num(ch.band_from, "{:.4g}"),
      ch.band_from && !ch.band_to ? "beyond the chart" : opt_num(ch.band_to, "{:.4g}"), ch.chosen);
}

/// The runs of both models, each with its metrics, and its large-signal partner.
void runs_summary(std::string& s, const dynamics::dynamics_result& r) {
  const auto& ls = r.large_signal;
  add(s, "");
  if (!ls.not_run.empty())
    add(s, "Large-signal model: not run, {}", ls.not_run);
  else
    add(s,
        "Large-signal model (docs/dynamics.md §9): setting \"{}\", effects {}; rosenbrock4, rtol {:.3g}, "
        "atol {:.3g}",
        ls.setting, dynamics::describe(ls.effects), ls.solver.rel_tol, ls.solver.abs_tol);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const auto& run = r.runs[i];
    add(s, "");
    add(s, "Run \"{}\" on the {} model: du {:.4g} A, dm {:.4g} N*m, {:.4g} s{} in steps of {:.3g} s",
        run.name, run.model, run.du, run.dm, run.duration, run.duration_given ? " (given)" : "", run.tr.T);
    add(s, "  {:<8} {:>12} {:>8} {:>12} {:>12} {:>10} {:>9} {:>12}", "state", "peak", "t_peak", "final",
        "reference", "overshoot", "rise", "settling");
    // The summary prints the speed in rad/s, the pressure in bar and the flow in L/min.
    const auto line = [&](dynamics::model_state x, const dynamics::signal_metrics& m) {
      const std::string name = dynamics::to_string(x);
      const display_unit& u = x == dynamics::model_state::speed      ? rad_s
                              : x == dynamics::model_state::pressure ? bar
                                                                     : lpm;
      const double scale = u.scale;
      const char* unit = u.symbol;
      if (m.negligible) {
        add(s, "  {:<8} {:>12} {:>8} {:>12} {:>12} {:>10} {:>9} {:>12}  [{}]", name, "-", "-", "-", "-", "-",
            "-", "no response", unit);
        return;
      }
      add(s, "  {:<8} {:>12.5g} {:>7.3f}s {:>12.5g} {:>12} {:>10} {:>9} {:>12}  [{}]", name, m.peak / scale,
          m.peak_time, m.final / scale, m.reference ? fmt::format("{:.5g}", *m.reference / scale) : "none",
          opt_num(m.overshoot_pct, "{:.1f}%"), opt_num(m.rise_time, "{:.3f}s"),
          m.settled ? fmt::format("{:.3f}s", *m.settling_time) : "not settled", unit);
    };
    for (const auto x : dynamics::model_states) line(x, dynamics::metrics_of(run, x));
    if (run.tr.relief_open_time > 0)
      add(s, "  relief valve open {:.3f} s, energy dissipated {:.4g} J", run.tr.relief_open_time,
          run.tr.relief_energy);
    for (const auto& x : run.limits)
      add(s, "  limit {} crossed at t = {:.4g} s: {}", dynamics::to_string(x.limit), x.first_time,
          review::render(review::describe(x), units::display::si_units));
    if (i >= ls.runs.size()) continue;
    const auto& big = ls.runs[i];
    if (!big.ran()) {
      add(s, "  large-signal run: not completed, {}", big.failure);
      continue;
    }
    add(s, "  large-signal model:");
    for (const auto x : dynamics::model_states) line(x, dynamics::metrics_of(big, x));
    std::string acted;
    for (const auto& e : big.effects)
      acted += fmt::format("{}{} from {:.4g} s", acted.empty() ? "" : ", ", e.effect, e.first_time);
    add(s, "  relief energy {:.4g} J (from the flow), energy balance residual {:.2e}; {}", big.abs.E_relief,
        big.abs.energy_residual, acted.empty() ? "no limit acted" : acted);
  }
}

/// The duty cycles (issue 23): each run's energies, efficiency, pressures and power.
void cycles_summary(std::string& s, const dynamics::dynamics_result& r) {
  for (const auto& c : r.cycles) {
    add(s, "");
    add(s, "Duty cycle \"{}\" on the {} model (large-signal): {} points, {:.4g} s, {} load", c.name, c.model,
        c.profile.t.size(), c.duration, c.reactive ? "reactive" : "active");
    if (!c.ran()) {
      add(s, "  not completed, {}", c.failure);
      continue;
    }
    const auto& E = c.energy;
    add(s,
        "  prime mover {:.4g} kJ (supplied {:.4g}, given back {:.4g}); load {:.4g} kJ (work on it {:.4g}, by "
        "it {:.4g})",
        E.prime_mover / 1e3, E.supplied / 1e3, E.regenerated / 1e3, E.load / 1e3, E.load_out / 1e3,
        E.load_in / 1e3);
    add(s,
        "  losses [kJ]: pump {:.4g}, motor {:.4g}, relief {:.4g}, charge circuit {:.4g}, friction {:.4g}, "
        "viscous "
        "{:.4g}; stored change {:.4g}; residual {:.2e}; lines (estimated outside the model) {:.4g}",
        E.pump / 1e3, E.motor / 1e3, E.relief / 1e3, E.charge / 1e3, E.friction / 1e3, E.viscous / 1e3,
        E.stored / 1e3, E.residual, E.lines_estimate / 1e3);
    add(s,
        "  efficiency {}; pressure peak {:.5g} bar, RMS {:.5g} bar, {:.4g} s above {:.5g} bar; power peak "
        "{:.4g} kW, given back {:.4g} kW",
        c.efficiency ? fmt::format("{:.1f} %", 100 * *c.efficiency) : std::string("none (nothing supplied)"),
        c.peak_pressure / bar.scale, c.rms_pressure / bar.scale, c.time_above, c.pressure_limit / bar.scale,
        c.peak_power / 1e3, c.peak_regeneration / 1e3);
    if (c.engine)
      add(s,
          "  prime mover: {:.5g} rpm at the start, lowest {:.5g} rpm (droop {:.2f} %), peak torque {:.4g} "
          "N·m, RMS "
          "{:.4g} N·m, anti-stall {:.4g} s{}",
          c.engine->omega_0 / rpm.scale, c.engine->omega_min / rpm.scale, 100 * c.engine->droop,
          c.engine->torque_peak, c.engine->torque_rms, c.engine->time_anti_stall,
          c.engine->first_stall >= 0 ? fmt::format(", stalled at {:.4g} s", c.engine->first_stall) : "");
  }
}

/// The heat balance (issue 23, item 4): the hottest run's heat, the steady temperature, the cooler
/// and the viscosity at the working temperature.
void thermal_summary(std::string& s, const dynamics::thermal_result& h) {
  if (!h.requested) return;
  using units::display::degC;
  add(s, "");
  if (!h.made()) {
    add(s, "Heat balance: not made, {}", h.failure);
    return;
  }
  const auto& src = h.sources[h.hottest];
  add(s,
      "Heat balance on \"{}\" ({} model): {:.4g} kW into the oil (pump {:.4g}, motor {:.4g}, relief {:.4g}, "
      "charge circuit {:.4g}, lines {:.4g})",
      src.name, src.model, h.P / 1e3, src.pump / 1e3, src.motor / 1e3, src.relief / 1e3, src.charge / 1e3,
      src.lines / 1e3);
  add(s,
      "  natural convection {:.4g} W/K, heat capacity {:.4g} kJ/K; steady oil {:.1f} degC at {:.1f} degC "
      "ambient (allowed {:.1f} degC)",
      h.G, h.C / 1e3, h.T_steady / degC, h.in.T_ambient / degC, h.in.T_max / degC);
  if (h.cooler_needed)
    add(s, "  cooler needed: {:.4g} kW at an ETD of {:.1f} K, a rating of {:.4g} kW/K", h.Q_cooler / 1e3,
        h.ETD, h.G_cooler / 1e3);
  else
    add(s, "  no cooler needed: {:.1f} K below the maximum", h.margin);
  add(s,
      "  working {:.1f} degC, viscosity {:.4g} cSt (at the start, {:.1f} degC: {:.4g} cSt); time constant "
      "{:.4g} min, within 1 K after {:.4g} min",
      h.T_work / degC, h.nu_work / 1e-6, *h.in.T_start / degC, h.nu_start / 1e-6, h.tau / 60, h.warm_up / 60);
}

}  // namespace

std::string dynamics_summary(const dynamics::dynamics_result& r) {
  std::string s;
  parameters_summary(s, r);
  poles_summary(s, r);
  frequency_summary(s, r);
  runs_summary(s, r);
  cycles_summary(s, r);
  thermal_summary(s, r.thermal);
  return s;
}

}  // namespace hstcad::app
