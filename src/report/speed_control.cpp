// The dossier's "Speed control" section (issue 23, item 2): the PI speed loop of each model, tuned on
// the linear model for the case's crossover and phase margin; its Bode plots (the return ratio and
// the closed loop), margins, sensitivity peak and stability; and its runs on the large-signal
// model: a load step with and without the loop, a speed step with it. docs/dossier.md describes it.
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "report/cells.hpp"
#include "report/plot_layout.hpp"
#include "report/sections.hpp"

namespace hstcad::report {

namespace {

using namespace cells;

constexpr double deg = 180 / std::numbers::pi;

std::string opt(const std::optional<double>& v, int digits) {
  return v ? g(*v, digits) : std::string("—");
}

data_table tuning_table(const dynamics::speed_control_result& sc) {
  data_table t;
  t.title = "The PI speed loop of each model";
  t.columns.push_back({"quantity", "", align::left, 2.4, false});
  for (const auto& l : sc.loops) t.columns.push_back({to_string(l.model), "", align::right, 1, true});
  const auto row = [&](const std::string& label, auto value) {
    std::vector<std::string> cells{label};
    for (const auto& l : sc.loops) cells.push_back(l.tuned() ? value(l) : std::string("not tuned"));
    t.rows.push_back(std::move(cells));
  };
  using L = dynamics::speed_loop;
  if (!sc.loops.empty() && sc.loops.front().bandwidth_target)
    row("target closed-loop bandwidth [rad/s]", [](const L& l) { return g(*l.bandwidth_target, 4); });
  row(sc.loops.empty() || !sc.loops.front().bandwidth_target ? "target crossover ω_c [rad/s]"
                                                             : "crossover ω_c for it [rad/s]",
      [](const L& l) { return g(l.crossover_target, 4); });
  row("target phase margin [°]", [](const L& l) { return g(l.phase_margin_target * deg, 3); });
  row("plant |G| at ω_c [rad/(s·A)]", [](const L& l) { return g(l.plant_gain_at_crossover, 4); });
  row("plant phase at ω_c [°]", [](const L& l) { return g(l.plant_phase_at_crossover * deg, 4); });
  row("K_P [A·s/rad]", [](const L& l) { return g(l.pi.K_P, 4); });
  row("T_i [s]", [](const L& l) { return g(l.pi.T_i, 4); });
  row("gain crossover [rad/s]", [](const L& l) { return opt(l.margins.gain_crossover, 4); });
  row("phase margin [°]", [](const L& l) { return opt(l.margins.phase_margin_deg, 3); });
  row("gain margin [dB]", [](const L& l) { return opt(l.margins.gain_margin_db, 3); });
  row("sensitivity peak M_s [-]", [](const L& l) { return g(l.sensitivity_peak, 3); });
  row("closed-loop bandwidth [rad/s]", [](const L& l) { return opt(l.closed_loop_bandwidth, 3); });
  row("sampled loop stable", [](const L& l) { return std::string(l.stable ? "yes" : "NO"); });
  return t;
}

/// |L| and |T| in dB, and ∠L, over ω, both models.
std::vector<figure> bode(const dynamics::speed_control_result& sc, const std::vector<double>& omega,
                         double height) {
  figure mag, ph;
  mag.height_mm = ph.height_mm = height;
  mag.svg_name = "speed-loop-magnitude";
  ph.svg_name = "speed-loop-phase";
  mag.p.title = "speed loop: return ratio L and closed loop T = L/(1 + L)";
  ph.p.title = "speed loop: phase of L";
  mag.p.x = ph.p.x = {"ω", "rad/s", std::nullopt, std::nullopt, true};
  mag.p.y = {"magnitude", "dB", std::nullopt, std::nullopt, false, 20.0};
  ph.p.y = {"phase", "°", std::nullopt, std::nullopt, false, 45.0};
  for (const auto& l : sc.loops) {
    if (!l.tuned()) continue;
    const bool comp = l.model == dynamics::model_kind::compensated;
    const line_style style = comp ? line_style::solid : line_style::dashed;
    const std::string m = to_string(l.model);
    series sl{"|L|, " + m, {}, {}, comp ? 3 : 2, style, 1.2},
        st{"|T|, " + m, {}, {}, comp ? 5 : 4, style, 1.2}, sp{"∠L, " + m, {}, {}, comp ? 3 : 2, style, 1.2};
    const std::vector<double> phase = continued_phase_deg(l.margins.L);
    for (std::size_t i = 0; i < omega.size() && i < l.margins.L.size(); ++i) {
      sl.x.push_back(omega[i]);
      sl.y.push_back(20 * std::log10(std::abs(l.margins.L[i])));
      st.x.push_back(omega[i]);
      st.y.push_back(20 * std::log10(std::abs(l.closed_loop[i])));
      sp.x.push_back(omega[i]);
      sp.y.push_back(phase[i]);
    }
    mag.p.lines.push_back(std::move(sl));
    mag.p.lines.push_back(std::move(st));
    ph.p.lines.push_back(std::move(sp));
    if (l.margins.gain_crossover)
      mag.p.markers.push_back({*l.margins.gain_crossover, 0.0, "ω_c", comp ? 3 : 2});
  }
  mag.p.limits.push_back({0.0, "0 dB"});
  mag.p.limits.push_back({-3.0, "−3 dB"});
  ph.p.limits.push_back({-180.0, "−180°"});
  return {std::move(mag), std::move(ph)};
}

}  // namespace

section speed_control_section(const dossier_input& in, const dossier_template& tpl) {
  section s = dossier_section("speed_control");
  const auto& r = *in.dyn;
  const auto& sc = r.speed_control;
  const unit_set& U = units_of(tpl.units);
  s.blocks.push_back(paragraph{
      fmt::format(
          "A discrete PI controller on the motor speed, sampled every {} s, sets the pump's control "
          "current: u_k = u_0 + K_P·e_k + I_k with I_k+1 = I_k + K_P·T/T_i·e_k, the current held over the "
          "step and clamped to the pump's range, the integral held while the clamp holds (anti-windup). "
          "It is tuned on each model's linear speed response G(s) = ω_m/u for the crossover and phase "
          "margin of the case, with the hold's delay e^(−sT/2) in the loop L = K_P·(1 + 1/(T_i·s))·G. "
          "The stability is that of the sampled loop as it runs (its four poles inside the unit circle).",
          g(r.setup.T, 3)),
      false, false});
  for (const auto& l : sc.loops)
    if (!l.tuned())
      s.blocks.push_back(
          note{fmt::format("The {} model's loop is not tuned: {}.", to_string(l.model), l.failure), true});
    else if (!l.stable)
      s.blocks.push_back(
          note{fmt::format("The {} model's sampled loop is unstable at these gains: its margins at "
                           "ω_c do not hold over the whole response.",
                           to_string(l.model)),
               true});
  s.blocks.push_back(tuning_table(sc));
  for (auto& f : bode(sc, r.frequency.omega, tpl.plot_height_mm * 0.62)) s.blocks.push_back(std::move(f));
  if (sc.runs.empty()) return s;
  // The runs, per model: the speed and the current over time.
  for (const auto& l : sc.loops) {
    std::vector<const dynamics::speed_control_run*> runs;
    for (const auto& run : sc.runs)
      if (run.model == l.model && run.ran()) runs.push_back(&run);
    if (runs.empty()) continue;
    const std::string m = to_string(l.model);
    const double h = tpl.plot_height_mm * 0.55, W = r.large_signal.params.Omega_0;
    figure lf, wf, uf;
    lf.height_mm = wf.height_mm = uf.height_mm = h;
    lf.svg_name = "speed-loop-" + m + "-load-step";
    wf.svg_name = "speed-loop-" + m + "-speed-step";
    uf.svg_name = "speed-loop-" + m + "-current";
    lf.p.title = "load step: speed deviation ω − Ω_0, " + m;
    wf.p.title = "speed step: speed deviation ω − Ω_0, " + m;
    uf.p.title = "control current above I_0, large-signal model, " + m;
    lf.p.x = wf.p.x = uf.p.x = {"time", "s", 0.0, sc.duration};
    lf.p.y = wf.p.y = {"Δω", U.angular_velocity.print, std::nullopt, std::nullopt};
    uf.p.y = {"current", "A", std::nullopt, std::nullopt};
    int colour = 2;
    std::string droop;
    for (const auto* run : runs) {
      const line_style style = run->controlled ? line_style::solid : line_style::dashed;
      auto& speed_plot = run->d_reference != 0 ? wf : lf;
      speed_plot.p.lines.push_back(
          sampled(run->name, run->abs.omega, run->abs.T, -W, U.angular_velocity.scale, colour, style));
      speed_plot.p.lines.push_back(sampled(run->name + ", linear", run->linear_speed, run->abs.T, 0.0,
                                           U.angular_velocity.scale, colour, line_style::dotted));
      uf.p.lines.push_back(sampled(run->name, run->abs.u, run->abs.T, 0.0, 1.0, colour, style));
      ++colour;
      droop +=
          fmt::format("{}{}: final speed error {} rad/s, peak {} rad/s{} (linear model: {} and {} rad/s)",
                      droop.empty() ? "" : "; ", run->name, g(run->final_error, 3), g(run->peak_error, 3),
                      run->saturated_time > 0
                          ? fmt::format(", the current at a limit for {} s", g(run->saturated_time, 3))
                          : std::string(),
                      g(run->linear_final_error, 3), g(run->linear_peak_error, 3));
    }
    lf.p.limits.push_back({0.0, "Ω_0"});
    wf.p.limits.push_back({runs.back()->d_reference / U.angular_velocity.scale, "reference"});
    if (r.large_signal.params.U_max > 0) uf.p.limits.push_back({r.large_signal.params.U_max, "U_max"});
    s.blocks.push_back(page_break{});
    s.blocks.push_back(heading{2, fmt::format("Runs of the {} model's loop", m)});
    for (auto* fig : {&lf, &wf, &uf}) s.blocks.push_back(std::move(*fig));
    s.blocks.push_back(paragraph{
        fmt::format("A load step of {} N·m and a speed step of {} rad/s at t = 0 from the operating point "
                    "(Ω_0 = {} rad/s), on the large-signal model (solid with the PI, dashed without) and on "
                    "the linear model with the same PI, unclamped (dotted). {}.",
                    g(runs.front()->d_torque > 0 ? runs.front()->d_torque : 0.0, 3),
                    g(runs.back()->d_reference, 3), g(r.large_signal.params.Omega_0, 4), droop),
        true, false});
  }
  return s;
}

}  // namespace hstcad::report
