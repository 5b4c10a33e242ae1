// The dossier's "Heat balance" section (issue 23, item 4): the heat each run puts into the oil, the
// lumped model of the oil, reservoir and lines, the cooler the drive needs with its rating, the oil's
// temperature over time, its viscosity–temperature line (Walther, ASTM D341) with the working point,
// and the loss table at the working temperature beside the nominal one. docs/dossier.md describes it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "report/cells.hpp"
#include "report/sections.hpp"

namespace hstcad::report {

namespace {

using namespace cells;

/// A temperature with its unit, absolute: "65.0 °C".
std::string temp(double T, const unit_set& U) {
  return f(T / U.temperature, 1) + " " + U.temperature.print;
}

/// A temperature difference with its unit: "25.0 K".
std::string temp_step(double dT, const unit_set& U) {
  return f(dT / U.temperature_step, 1) + " " + U.temperature_step.print;
}

std::string viscosity_text(double nu) {
  return g(nu / cSt, 4) + " cSt";
}

kv_table model_table(const dynamics::thermal_result& h, const case_file& c, const unit_set& U) {
  const auto& in = h.in;
  kv_table t;
  t.title = "Inputs and the lumped model";
  t.rows = {
      {"hottest ambient T_a", temp(in.T_ambient, U)},
      {"maximum oil temperature T_max", temp(in.T_max, U)},
      {"oil at the start T_start", temp(*in.T_start, U)},
      {"oil in the reservoir V_res", fqu(in.V_reservoir, U.volume, 1)},
      {"reservoir surface A_res", g(in.A_reservoir, 4) + " m²"},
      {"oil in the lines V_lines (π/4·d_i²·L)", fqu(h.V_lines, U.volume, 2)},
      {"lines' outer surface A_lines (π·d_o·L)", g(h.A_lines, 4) + " m²"},
      {"oil mass m_oil = ρ·(V_res + V_lines)", g(h.m_oil, 4) + " kg at ρ = " + fqu(c.oil.rho, U.density, 1)},
      {"reservoir steel m_steel (c = 460 J/(kg·K))", g(in.m_steel, 4) + " kg"},
      {"heat capacity C = m_oil·c_oil + m_steel·c_steel",
       g(h.C / 1e3, 4) + " kJ/K (c_oil = " + g(in.c_oil, 4) + " J/(kg·K))"},
      {"convection to still air G = h·(A_res + A_lines)",
       g(h.G, 4) + " W/K (h = " + g(in.h, 3) + " W/(m²·K))"},
  };
  return t;
}

data_table sources_table(const dynamics::thermal_result& h, const unit_set& U) {
  data_table t;
  t.title = "Heat into the oil, mean over each run repeated back to back";
  const std::string P = U.power.print;
  t.columns = {{"run", "", align::left, 2.4, false},
               {"model", "", align::left, 1.2, true},
               {"t", "s", align::decimal, 0.6},
               {"pump", P, align::decimal, 0.7},
               {"motor", P, align::decimal, 0.7},
               {"relief", P, align::decimal, 0.7},
               {"charge", P, align::decimal, 0.7},
               {"lines", P, align::decimal, 0.7},
               {"P̄", P, align::decimal, 0.7},
               {"ripple", std::string("≤ ") + U.temperature_step.print, align::decimal, 0.7}};
  for (std::size_t i = 0; i < h.sources.size(); ++i) {
    const auto& s = h.sources[i];
    t.rows.push_back({s.name, to_string(s.model), g(s.duration, 4), fq(s.pump, U.power, 3),
                      fq(s.motor, U.power, 3), fq(s.relief, U.power, 3), fq(s.charge, U.power, 3),
                      fq(s.lines, U.power, 3), fq(s.total, U.power, 3),
                      f(s.ripple_bound / U.temperature_step, 2)});
    t.emphasised.push_back(i == h.hottest);
  }
  return t;
}

kv_table cooler_table(const dynamics::thermal_result& h, const unit_set& U) {
  kv_table t;
  t.title = h.cooler_needed ? "The cooler the drive needs" : "No cooler needed";
  const auto& src = h.sources[h.hottest];
  t.rows = {
      {"sized on", fmt::format("{} ({}): P̄ = {}", src.name, to_string(src.model), fqu(h.P, U.power, 3))},
      {"steady oil without a cooler T_a + P̄/G", temp(h.T_steady, U)}};
  if (h.cooler_needed) {
    t.rows.push_back({"entering temperature difference ETD = T_max − T_a", temp_step(h.ETD, U)});
    t.rows.push_back({"heat the cooler rejects Q_c = P̄ − G·ETD", fqu(h.Q_cooler, U.power, 3)});
    t.rows.push_back({"cooler rating Q_c/ETD", g(h.G_cooler / U.conductance, 4) + " " + U.conductance.print +
                                                   " (" + g(h.G_cooler, 4) + " W/K)"});
  } else {
    t.rows.push_back({"margin to T_max", temp_step(h.margin, U)});
  }
  t.rows.push_back({"working temperature", temp(h.T_work, U)});
  t.rows.push_back({"time constant C/(G + G_c)", g(h.tau / 60, 4) + " min"});
  t.rows.push_back({"warm-up to within 1 K", g(h.warm_up / 60, 4) + " min"});
  t.rows.push_back({"viscosity at the working temperature", viscosity_text(h.nu_work)});
  t.rows.push_back({"viscosity at the start", viscosity_text(h.nu_start)});
  if (h.T_nominal) t.rows.push_back({"the case's nominal viscosity holds at", temp(*h.T_nominal, U)});
  if (h.walther) t.rows.push_back({"iterations of T → ν → line loss → P̄", std::to_string(h.iterations)});
  return t;
}

figure temperature_figure(const dynamics::thermal_result& h, const unit_set& U, double height) {
  figure fg;
  fg.height_mm = height;
  fg.svg_name = "thermal-temperature";
  fg.p.title = "oil temperature from the start";
  fg.p.x = {"time", "min", 0.0, h.curve.t.back() / 60};
  fg.p.y = {"oil temperature", U.temperature.print, std::nullopt, std::nullopt};
  const auto curve = [&](const dynamics::temperature_curve& c, std::string label, int colour, line_style st) {
    series sr{std::move(label), {}, {}, colour, st, 1.2};
    for (std::size_t k = 0; k < c.t.size(); ++k) {
      sr.x.push_back(c.t[k] / 60);
      sr.y.push_back(c.T[k] / U.temperature);
    }
    return sr;
  };
  fg.p.lines.push_back(
      curve(h.curve, h.cooler_needed ? "with the cooler" : "natural convection", 3, line_style::solid));
  if (h.cooler_needed) fg.p.lines.push_back(curve(h.uncooled, "without a cooler", 2, line_style::dashed));
  fg.p.limits.push_back({h.in.T_max / U.temperature, "T_max"});
  fg.p.limits.push_back({h.in.T_ambient / U.temperature, "ambient"});
  fg.caption = fmt::format(
      "C·dT/dt = P̄ − (G + G_c)·(T − T_a) with P̄ of the hottest run; τ = {} min{}.", g(h.tau / 60, 3),
      h.cooler_needed ? fmt::format(", {} min without the cooler", g(h.C / h.G / 60, 3)) : "");
  return fg;
}

figure walther_figure(const dynamics::thermal_result& h, const case_file& c, const unit_set& U,
                      double height) {
  const auto& w = *h.walther;
  const auto& pts = c.viscosity_points;
  double lo = std::min({pts[0].T, *h.in.T_start, h.T_work}) - 10;
  double hi = std::max({pts[1].T, h.T_work}) + 10;
  figure fg;
  fg.height_mm = height;
  fg.svg_name = "thermal-viscosity";
  fg.p.title = "viscosity–temperature line (Walther, ASTM D341)";
  fg.p.x = {"oil temperature", U.temperature.print, lo / U.temperature, hi / U.temperature};
  fg.p.y = {"kinematic viscosity", "cSt", 0.0, std::nullopt};
  series sr{"Walther's line", {}, {}, 3, line_style::solid, 1.2};
  constexpr int n = 120;
  for (int k = 0; k <= n; ++k) {
    const double T = lo + (hi - lo) * k / n;
    sr.x.push_back(T / U.temperature);
    sr.y.push_back(w.nu(T) / cSt);
  }
  fg.p.lines.push_back(std::move(sr));
  for (const auto& p : pts) fg.p.markers.push_back({p.T / U.temperature, p.nu / cSt, "given", 0});
  fg.p.markers.push_back({h.T_work / U.temperature, h.nu_work / cSt, "working", 2});
  fg.p.markers.push_back({*h.in.T_start / U.temperature, h.nu_start / cSt, "start", 4});
  fg.p.limits.push_back({10.0, "10 cSt"});
  fg.caption = fmt::format("log10(log10(ν + 0.7)) = A − B·log10(T), ν in cSt, T in K: A = {}, B = {}.",
                           g(w.A, 6), g(w.B, 6));
  return fg;
}

data_table losses_beside(const dossier_input& in, const dynamics::thermal_result& h, const unit_set& U) {
  const auto& nom = *in.losses;
  const auto& hot = h.table;
  data_table t;
  t.title = fmt::format("Pressure losses at {} ({}) beside the nominal {}", viscosity_text(hot.nu),
                        temp(h.T_work, U), viscosity_text(nom.nu));
  t.columns = {{"item", "", align::left, 2.0},
               {"Re", "nominal", align::decimal, 0.8},
               {"Re", "working", align::decimal, 0.8},
               {"Δp", std::string(U.pressure.print) + ", nominal", align::decimal, 1},
               {"Δp", std::string(U.pressure.print) + ", working", align::decimal, 1}};
  for (std::size_t i = 0; i < nom.items.size() && i < hot.items.size(); ++i) {
    const auto& a = nom.items[i];
    const auto& b = hot.items[i];
    t.rows.push_back({a.label, a.pipe ? f(a.Re, 0) : "", b.pipe ? f(b.Re, 0) : "", fq(a.dp, U.pressure, 5),
                      fq(b.dp, U.pressure, 5)});
  }
  t.rows.push_back({"total (all but the suction line)", "", "", fq(nom.total, U.pressure, 5),
                    fq(hot.total, U.pressure, 5)});
  t.rows.push_back({"pump pressure (eq. 2.28)", "", "", fq(nom.pump_pressure, U.pressure, 5),
                    fq(hot.pump_pressure, U.pressure, 5)});
  return t;
}

}  // namespace

section thermal_section(const dossier_input& in, const dossier_template& tpl) {
  section s = dossier_section("thermal");
  const auto& h = in.dyn->thermal;
  const auto& c = *in.input;
  const unit_set& U = units_of(tpl.units);
  s.blocks.push_back(paragraph{
      "The oil, the reservoir's steel and the lines are one lumped heat capacity C, cooled by natural "
      "convection and radiation to still air through the reservoir's surface and the lines' outer surface, "
      "G = h·(A_res + A_lines). Heat enters as the mean power P̄ of each run's losses that end in the oil: "
      "the pump's and the motor's leakage and torque loss, the cross-port relief valves, the charge relief "
      "and the check valves, and the lines' pressure loss (eq. 3.1). The load's viscous and Coulomb "
      "friction heat the gearbox and the load and are not counted. Without a cooler the oil settles at "
      "T_ss = T_a + P̄/G; where that exceeds T_max at the hottest ambient, the cooler must reject "
      "Q_c = P̄ − G·(T_max − T_a) at an entering temperature difference ETD = T_max − T_a. The viscosity "
      "at the working temperature (Walther's line through the oil's two points) is fed back into the loss "
      "table, whose line loss changes P̄, until the temperature moves less than 0.01 K.",
      false, false});
  if (!h.made()) {
    s.blocks.push_back(note{"The heat balance was not made: " + h.failure, true});
    return s;
  }
  if (h.sources.front().steady)
    s.blocks.push_back(
        paragraph{"The case has no duty cycle: each model is held at its operating state for "
                  "1 s with constant inputs, and its mean powers are the steady ones.",
                  true, false});
  s.blocks.push_back(model_table(h, c, U));
  s.blocks.push_back(sources_table(h, U));
  s.blocks.push_back(cooler_table(h, U));
  const double height = tpl.plot_height_mm;
  s.blocks.push_back(temperature_figure(h, U, height));
  if (h.walther)
    s.blocks.push_back(walther_figure(h, c, U, height));
  else
    s.blocks.push_back(
        note{"The case's [oil] has no viscosity_points: the viscosity stays at its nominal "
             "value and the loss table is not recomputed.",
             false});
  s.blocks.push_back(losses_beside(in, h, U));
  return s;
}

}  // namespace hstcad::report
