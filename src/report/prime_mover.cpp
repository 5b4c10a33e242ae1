// The dossier's "Prime mover" section (issue 23, item 3): the prime mover of [prime_mover], its
// torque curve with the operating points of the runs on it, its speed over the duty cycles and the
// runs' figures against its rating. docs/dossier.md describes it.
#include "dynamics/prime_mover.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "report/cells.hpp"
#include "report/sections.hpp"

namespace hstcad::report {

namespace {

using namespace cells;
namespace ls = dynamics::large_signal;

/// A run with its prime mover's samples and summary, as the section lists it.
struct engine_run {
  std::string label;        ///< "scenario “m +50 % M” (compensated)"
  std::string short_label;  ///< "cycle 2, compensated": the plots' legends
  const ls::run* abs;
  const dynamics::prime_mover_summary* e;
  bool cycle;
};

std::vector<engine_run> runs_of(const dynamics::dynamics_result& r) {
  std::vector<std::string> names;  // the cycles in order, numbered as the Duty cycles section does
  for (const auto& c : r.cycles)
    if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
  std::vector<engine_run> out;
  for (const auto& run : dynamics::prime_mover_runs(r)) {
    const std::string m = to_string(run.model);
    const auto number = std::find(names.begin(), names.end(), *run.name) - names.begin() + 1;
    out.push_back({fmt::format("{} “{}” ({})", run.cycle ? "cycle" : "scenario", *run.name, m),
                   run.cycle ? fmt::format("cycle {}, {}", number, m) : std::string(), run.abs, run.summary,
                   run.cycle});
  }
  return out;
}

data_table data_of(const ls::prime_mover& m, std::optional<double> droop_limit, const unit_set& U) {
  data_table t;
  t.title = "The prime mover";
  t.columns = {{"quantity", "", align::left, 2.6, false}, {"value", "", align::right, 1, false}};
  const auto row = [&t](const std::string& label, const std::string& value) {
    t.rows.push_back({label, value});
  };
  const auto speed = [&U](double w) { return fq(w, U.speed, 0) + " " + U.speed.print; };
  const auto torque = [&U](double T) { return fq(T, U.torque, 1) + " " + U.torque.print; };
  const bool electric = m.type == ls::prime_mover::kind::electric;
  row("kind", electric ? "induction motor (Kloss)" : "diesel engine, droop governor");
  row("inertia on its shaft, the pump's referred [kg·m²]", g(m.J, 4));
  row("pump speed / its speed, i", g(m.ratio, 4));
  row("the design's pump speed (K_q, Q_cp hold at it)", speed(m.pump_speed));
  if (electric) {
    row("synchronous speed", speed(m.synchronous_speed));
    row("rated torque T_r", torque(m.rated_torque));
    row("breakdown (pull-out) torque T_b", torque(m.breakdown_torque));
    row("breakdown slip s_b (through the rated point)", g(m.breakdown_slip, 4));
  } else {
    row("full-load governed speed ω_r", speed(m.rated_speed));
    row("high idle ω_r·(1 + droop)", speed(m.high_idle));
    row("full-load torque at ω_r (its rating)", torque(m.rated_torque));
    row("motoring (friction) torque without fuel", torque(m.motoring_torque));
  }
  row("stall speed", speed(ls::stall_speed(m)));
  row("anti-stall limiter", m.anti_stall_speed > 0
                                ? fmt::format("from {} down to {}", speed(m.anti_stall_speed),
                                              speed(m.anti_stall_speed - m.anti_stall_band))
                                : std::string("none"));
  row("speed droop limit", droop_limit ? f(100 * *droop_limit, 1) + " %" : std::string("none"));
  return t;
}

/// The torque curve from standstill to beyond the highest speed any run reached, with each run's
/// path of (speed, torque) over it.
figure curve_figure(const ls::prime_mover& m, const std::vector<engine_run>& runs, const unit_set& U,
                    double height) {
  figure f;
  f.height_mm = height;
  f.svg_name = "prime-mover-curve";
  f.p.title = "torque against speed, with the duty cycles' paths";
  const bool electric = m.type == ls::prime_mover::kind::electric;
  double top = electric ? m.synchronous_speed * 1.02 : m.high_idle * 1.02, bottom = ls::stall_speed(m);
  for (const auto& r : runs) {
    top = std::max(top, r.e->omega_max * 1.02);
    bottom = std::min(bottom, r.e->omega_min);
  }
  bottom *= 0.9;
  f.p.x = {"speed", U.speed.print, bottom / U.speed, top / U.speed};
  f.p.y = {"torque", U.torque.print, std::nullopt, std::nullopt};
  series curve{"available torque", {}, {}, 0, line_style::solid, 1.6};
  for (int k = 0; k <= 400; ++k) {
    const double w = bottom + (top - bottom) * k / 400;
    curve.x.push_back(w / U.speed);
    curve.y.push_back(ls::prime_mover_torque(m, w) / U.torque);
  }
  f.p.lines.push_back(std::move(curve));
  int colour = 2;
  for (const auto& r : runs) {
    if (!r.cycle) continue;  // the step runs stay near their operating point: the table lists them
    series path{r.short_label, {}, {}, colour++, line_style::dashed, 1.0};
    const auto& a = *r.abs;
    const std::size_t n = a.omega_e.size(), stride = std::max<std::size_t>(1, n / 1500);
    for (std::size_t k = 0; k < n; k += stride) {
      path.x.push_back(a.omega_e[k] / U.speed);
      path.y.push_back(a.T_e[k] / U.torque);
    }
    f.p.lines.push_back(std::move(path));
    if (colour > 9) break;  // the legend's room
  }
  f.p.limits.push_back({m.rated_torque / U.torque, "rating"});
  f.p.limits.push_back({0.0, ""});
  f.caption = electric ? "Kloss's equation through the rated point; above the synchronous speed the motor "
                         "generates (negative torque). Dashed: each duty cycle's path (numbered as in the "
                         "Duty cycles section)."
                       : "The governor line from the high idle down to the full-load curve, which the table "
                         "gives; without fuel the engine brakes with its friction torque. Dashed: each duty "
                         "cycle's path (numbered as in the Duty cycles section).";
  return f;
}

figure speed_figure(const std::vector<engine_run>& runs, const unit_set& U, double height, double stall,
                    double anti_stall) {
  figure f;
  f.height_mm = height;
  f.svg_name = "prime-mover-speed";
  f.p.title = "speed over the duty cycles";
  double t_end = 0;
  for (const auto& r : runs)
    if (r.cycle) t_end = std::max(t_end, r.abs->T * static_cast<double>(r.abs->omega_e.size() - 1));
  f.p.x = {"time", "s", 0.0, t_end};
  f.p.y = {"speed", U.speed.print, std::nullopt, std::nullopt};
  int colour = 2;
  for (const auto& r : runs)
    if (r.cycle) {
      const line_style style = colour % 2 ? line_style::dashed : line_style::solid;
      f.p.lines.push_back(
          sampled(r.short_label, r.abs->omega_e, r.abs->T, 0.0, U.speed.scale, colour++, style));
    }
  f.p.limits.push_back({stall / U.speed, "stall"});
  if (anti_stall > 0) f.p.limits.push_back({anti_stall / U.speed, "anti-stall"});
  f.caption = "Numbered as in the Duty cycles section.";
  return f;
}

data_table runs_table(const std::vector<engine_run>& runs, const unit_set& U) {
  data_table t;
  t.title = "The prime mover in each run (large-signal model)";
  t.columns = {{"run", "", align::left, 3.0, false},
               {"speed at start", U.speed.print, align::right, 1, false},
               {"lowest", U.speed.print, align::right, 1, false},
               {"droop", "%", align::right, 0.8, false},
               {"peak torque", U.torque.print, align::right, 1, false},
               {"RMS torque", U.torque.print, align::right, 1, false},
               {"over rating", "s", align::right, 0.9, false},
               {"anti-stall", "s", align::right, 0.9, false},
               {"stalled at", "s", align::right, 0.9, false}};
  for (const auto& r : runs) {
    const auto& e = *r.e;
    t.rows.push_back({r.label, fq(e.omega_0, U.speed, 0), fq(e.omega_min, U.speed, 0), f(100 * e.droop, 2),
                      fq(e.torque_peak, U.torque, 1), fq(e.torque_rms, U.torque, 1), g(e.time_over_rating, 3),
                      g(e.time_anti_stall, 3), e.first_stall >= 0 ? g(e.first_stall, 4) : std::string("—")});
    t.emphasised.push_back(e.first_stall >= 0 || e.overloaded || e.droop_exceeded);
  }
  return t;
}

}  // namespace

section prime_mover_section(const dossier_input& in, const dossier_template& tpl) {
  section s = dossier_section("prime_mover");
  const auto& r = *in.dyn;
  const auto& m = r.large_signal.params.prime_mover;
  const unit_set& U = units_of(tpl.units);
  s.blocks.push_back(paragraph{
      "The pump is driven by the prime mover of [prime_mover] instead of the thesis's constant speed: its "
      "speed is a state of the large-signal model, J_e·dω_e/dt = T_e(ω_e) − i·(T_p + T_cp), and the pumps' "
      "flows follow their speed. Each run starts where its torque carries the pumps' at the operating "
      "point, a speed of its own below the design's pump speed; the linear model keeps the speed there. A "
      "run is overloaded when its final torque (a step) or its RMS torque (a duty cycle) lies above the "
      "rating.",
      false, false});
  s.blocks.push_back(data_of(m, r.large_signal.speed_droop_limit, U));
  const auto runs = runs_of(r);
  if (runs.empty()) {
    s.blocks.push_back(note{"No large-signal run with the prime mover was made.", true});
    return s;
  }
  const double h = tpl.plot_height_mm * 0.75;
  s.blocks.push_back(curve_figure(m, runs, U, h));
  if (std::any_of(runs.begin(), runs.end(), [](const engine_run& x) { return x.cycle; }))
    s.blocks.push_back(speed_figure(runs, U, h * 0.8, ls::stall_speed(m), m.anti_stall_speed));
  s.blocks.push_back(runs_table(runs, U));
  return s;
}

}  // namespace hstcad::report
