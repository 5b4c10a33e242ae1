// The dossier's "Duty cycles" section (issue 23): for each [[dynamics.cycle]], its profile, the
// drive's speed, line pressures and powers over it on the large-signal model, where its energy
// went (a table and a bar chart) and the cycle's figures. docs/dossier.md describes it.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "report/cells.hpp"
#include "report/plot_layout.hpp"
#include "report/sections.hpp"

namespace hstcad::report {

namespace {

using namespace cells;

/// Energies are printed in kJ in both unit systems: the cycle's energy is a sum of powers over
/// seconds, and kJ is what an engineer compares with a cooler's or an engine's figures.
constexpr double kJ = 1e3;

figure time_figure(const std::string& title, const std::string& label, const std::string& unit, double height,
                   std::string svg, double duration) {
  figure f;
  f.height_mm = height;
  f.svg_name = std::move(svg);
  f.p.title = title;
  f.p.x = {"time", "s", 0.0, duration};  // the cycle, whatever the legend leaves of the width
  f.p.y = {label, unit, std::nullopt, std::nullopt};
  return f;
}

/// One component's energy as the table and the bar chart show it.
struct energy_row {
  const char* label;
  double dynamics::cycle_energies::*field;
};

const std::array<energy_row, 7> bar_rows = {{{"pump losses", &dynamics::cycle_energies::pump},
                                             {"motor losses", &dynamics::cycle_energies::motor},
                                             {"relief valves", &dynamics::cycle_energies::relief},
                                             {"charge circuit", &dynamics::cycle_energies::charge},
                                             {"Coulomb friction", &dynamics::cycle_energies::friction},
                                             {"viscous friction", &dynamics::cycle_energies::viscous},
                                             {"work on the load (net)", &dynamics::cycle_energies::load}}};

/// The energies of each model's run as vertical bars, one group per component.
figure energy_bars(const std::vector<const dynamics::cycle_run*>& runs, double height,
                   const std::string& svg) {
  figure f;
  f.height_mm = height;
  f.svg_name = svg;
  f.p.title = "where the cycle's energy went";
  std::string legend;
  for (std::size_t i = 0; i < bar_rows.size(); ++i)
    legend += fmt::format("{}{} {}", i ? ", " : "", i + 1, bar_rows[i].label);
  f.p.x = {"component", "", 0.4, static_cast<double>(bar_rows.size()) + 0.6, false, 1.0};
  f.p.y = {"energy", "kJ", std::nullopt, std::nullopt};
  const double width = runs.size() > 1 ? 0.3 : 0.0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const auto* run = runs[r];
    const bool comp = run->model == dynamics::model_kind::compensated;
    const double dx = runs.size() > 1 ? (r == 0 ? -width / 2 : width / 2) : 0.0;
    series bars{to_string(run->model), {}, {}, comp ? 3 : 2, line_style::solid, 9.0};
    for (std::size_t i = 0; i < bar_rows.size(); ++i) {
      const double x = static_cast<double>(i + 1) + dx, y = run->energy.*bar_rows[i].field / kJ;
      // Each bar a stroke from zero to its value, the strokes broken apart by NaN.
      bars.x.insert(bars.x.end(), {x, x, std::numeric_limits<double>::quiet_NaN()});
      bars.y.insert(bars.y.end(), {0.0, y, std::numeric_limits<double>::quiet_NaN()});
    }
    f.p.lines.push_back(std::move(bars));
  }
  f.p.limits.push_back({0.0, ""});
  f.caption =
      "Components: " + legend + ". A negative net work on the load is work the load did on the drive.";
  return f;
}

std::string energy_cell(double joules) {
  return g(joules / kJ, 4);
}

data_table energy_table(const std::vector<const dynamics::cycle_run*>& runs, const unit_set& U) {
  data_table t;
  t.title = "The cycle's energy and figures (large-signal model)";
  t.columns.push_back({"quantity", "", align::left, 2.4, false});
  for (const auto* run : runs) t.columns.push_back({to_string(run->model), "", align::right, 1, true});
  const auto row = [&](const std::string& label, const std::string& unit, auto value) {
    std::vector<std::string> cells{unit.empty() ? label : label + " [" + unit + "]"};
    for (const auto* run : runs) cells.push_back(run->ran() ? value(*run) : std::string("—"));
    t.rows.push_back(std::move(cells));
  };
  row("from the prime mover, net", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.prime_mover); });
  row("supplied by the prime mover", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.supplied); });
  row("given back to its shaft", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.regenerated); });
  row("work done on the load", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.load_out); });
  row("work the load did on the drive", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.load_in); });
  for (const auto& b : bar_rows)
    if (b.field != &dynamics::cycle_energies::load)
      row(b.label, "kJ", [&b](const dynamics::cycle_run& r) { return energy_cell(r.energy.*b.field); });
  row("stored (kinetic and oil), change", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.stored); });
  row("lines, estimated outside the model (eq. 3.1)", "kJ",
      [](const dynamics::cycle_run& r) { return energy_cell(r.energy.lines_estimate); });
  row("energy balance residual", "", [](const dynamics::cycle_run& r) { return e(r.energy.residual); });
  row("efficiency: work on the load / supplied", "%", [](const dynamics::cycle_run& r) {
    return r.efficiency ? f(100 * *r.efficiency, 1) : std::string("—");
  });
  row("peak pressure, either line", U.pressure.print,
      [&U](const dynamics::cycle_run& r) { return fq(r.peak_pressure, U.pressure, 0); });
  row("RMS pressure, higher line", U.pressure.print,
      [&U](const dynamics::cycle_run& r) { return fq(r.rms_pressure, U.pressure, 0); });
  row("time above the pressure limit", "s", [](const dynamics::cycle_run& r) { return g(r.time_above, 4); });
  row("peak power from the prime mover", U.power.print,
      [&U](const dynamics::cycle_run& r) { return fq(r.peak_power, U.power, 2); });
  row("peak power given back", U.power.print,
      [&U](const dynamics::cycle_run& r) { return fq(r.peak_regeneration, U.power, 2); });
  return t;
}

void cycle_blocks(section& s, const std::vector<const dynamics::cycle_run*>& runs, int number,
                  const dossier_input& in, const dossier_template& tpl) {
  const unit_set& U = units_of(tpl.units);
  const auto& r = *in.dyn;
  const auto* first = runs.front();
  const double h = tpl.plot_height_mm * 0.62;
  const std::string stem = fmt::format("cycle-{}", number);
  const auto& ls = r.large_signal;
  // The commands: the control current above I_0 and the load torque, absolute.
  figure cf = time_figure("control current — " + first->name, "current above I_0", "A", h, stem + "-current",
                          first->duration);
  figure tf = time_figure("load torque at the motor — " + first->name, "torque", U.torque.print, h,
                          stem + "-torque", first->duration);
  figure wf = time_figure("motor speed — " + first->name, "speed", U.angular_velocity.print, h,
                          stem + "-speed", first->duration);
  figure pf = time_figure("line pressures — " + first->name, "gauge pressure", U.pressure.print, h,
                          stem + "-pressures", first->duration);
  figure ef =
      time_figure("power — " + first->name, "power", U.power.print, h, stem + "-power", first->duration);
  bool any = false;
  for (const auto* run : runs) {
    if (!run->ran()) continue;
    any = true;
    const bool comp = run->model == dynamics::model_kind::compensated;
    const auto& a = run->abs;
    const line_style style = comp ? line_style::solid : line_style::dashed;
    const std::string m = to_string(run->model);
    // Each model's control current from its own starting state (deviations from two operating
    // points differ; absolute commands coincide); the torque once, the same for both.
    cf.p.lines.push_back(sampled("u, " + m, a.u, a.T, 0.0, 1.0, comp ? 3 : 2, style));
    if (run->speed && wf.p.lines.empty())
      wf.p.lines.push_back(sampled("speed command", dynamics::command_samples(*run, true), a.T, 0.0,
                                   U.angular_velocity.scale, 0, line_style::dotted));
    if (tf.p.lines.empty())
      tf.p.lines.push_back(sampled("M", dynamics::command_samples(*run, false), a.T, ls.params.lin.M,
                                   U.torque.scale, 0, line_style::solid));
    wf.p.lines.push_back(
        sampled("ω, " + m, a.omega, a.T, 0.0, U.angular_velocity.scale, comp ? 3 : 2, style));
    if (run->linear.ran())  // the linear model's run of the cycle, from the same operating speed
      wf.p.lines.push_back(sampled("ω linear, " + m, run->linear.tr.w, a.T, a.omega.front(),
                                   U.angular_velocity.scale, comp ? 3 : 2, line_style::dotted));
    pf.p.lines.push_back(sampled("p_A, " + m, a.g_A, a.T, 0.0, U.pressure.scale, comp ? 3 : 2, style));
    pf.p.lines.push_back(sampled("p_B, " + m, a.g_B, a.T, 0.0, U.pressure.scale, comp ? 5 : 4, style));
    ef.p.lines.push_back(
        sampled("prime mover, " + m, a.P_input, a.T, 0.0, U.power.scale, comp ? 3 : 2, style));
    ef.p.lines.push_back(sampled("load, " + m, a.P_load, a.T, 0.0, U.power.scale, comp ? 5 : 4, style));
  }
  s.blocks.push_back(
      heading{2, fmt::format("Cycle “{}”: {} points over {} s, {} load", first->name, first->profile.t.size(),
                             g(first->duration, 4), first->reactive ? "reactive" : "active")});
  const char* start = first->from_rest ? "at rest, the load held by the pump" : "at the operating point";
  s.blocks.push_back(paragraph{
      fmt::format(
          "The profile{} gives {}, linear between its points. The large-signal model runs it from its "
          "steady state {}, on the {} s grid; the current plotted is each model's own, above I_0.{}",
          first->file.empty() ? "" : " (read from " + first->file + ")",
          first->speed      ? "the motor speed command, which each model's PI speed loop follows (the Speed "
                              "control section), and the load torque as a deviation"
          : first->absolute ? "the control current above I_0 and the load torque at the motor themselves"
                            : "the control current and the load torque as deviations from the state the "
                              "cycle starts in",
          start, g(r.setup.T, 3),
          first->linear.ran()
              ? " The linear model runs the cycle too (the speed dotted, eq. 4.36 with the "
                "relief clipped after each step); where it parts from the large-signal run, the "
                "drive has left the operating point's neighbourhood."
              : ""),
      false, false});
  for (const auto* run : runs)
    if (!run->ran())
      s.blocks.push_back(
          note{fmt::format("The {} run was not made: {}", to_string(run->model), run->failure), true});
  if (!any) return;
  pf.p.limits.push_back({(ls.params.p_charge + ls.params.P_set) / U.pressure, "relief opens (p_c + P_set)"});
  pf.p.limits.push_back({first->pressure_limit / U.pressure, "pressure limit"});
  wf.p.limits.push_back({0.0, "at rest"});
  ef.p.limits.push_back({0.0, ""});
  for (auto* fig : {&cf, &tf, &wf, &pf, &ef}) s.blocks.push_back(std::move(*fig));
  s.blocks.push_back(energy_bars(runs, h, stem + "-energy"));
  s.blocks.push_back(energy_table(runs, U));
  std::vector<std::string> acted;
  for (const auto* run : runs)
    for (const auto& ev : run->effects)
      acted.push_back(fmt::format("{} ({}, from {} s)", dynamics::describe_effect(ev.effect),
                                  to_string(run->model), g(ev.first_time, 4)));
  if (!acted.empty()) {
    std::string text = "Effects that acted: ";
    for (std::size_t i = 0; i < acted.size(); ++i) text += (i ? "; " : "") + acted[i];
    s.blocks.push_back(paragraph{text + ".", true, false});
  }
}

}  // namespace

series sampled(std::string label, const std::vector<double>& y, double T, double offset, double scale,
               int colour, line_style style) {
  series sr{std::move(label), {}, {}, colour, style, 1.2};
  for (const std::size_t i : decimate_minmax(y, 2000)) {
    sr.x.push_back(static_cast<double>(i) * T);
    sr.y.push_back((offset + y[i]) / scale);
  }
  return sr;
}

section cycles_section(const dossier_input& in, const dossier_template& tpl) {
  section s = dossier_section("cycles");
  const auto& cycles = in.dyn->cycles;
  s.blocks.push_back(paragraph{
      "Each duty cycle of the case runs on the large-signal model (the Transients section's, with its "
      "effects) on each model it names. The energy from the prime mover is the pump's shaft energy and the "
      "charge pump's; it goes to the load, to each component's losses and to the change of kinetic and oil "
      "energy, and the balance of the three closes to the integrator's tolerance (the residual). The "
      "efficiency is the work done on the load over what the prime mover supplied; the load's friction "
      "counts "
      "as a loss. Energies are in kJ.",
      false, false});
  int number = 0;
  std::vector<std::string> names;
  for (const auto& c : cycles)
    if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
  for (const auto& name : names) {
    std::vector<const dynamics::cycle_run*> runs;
    for (const auto& c : cycles)
      if (c.name == name) runs.push_back(&c);
    if (number > 0) s.blocks.push_back(page_break{});
    cycle_blocks(s, runs, ++number, in, tpl);
  }
  return s;
}

}  // namespace hstcad::report
