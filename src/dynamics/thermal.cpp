#include "dynamics/thermal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "design/select.hpp"
#include "dynamics/cycles.hpp"
#include "dynamics/runs.hpp"
#include "units/display.hpp"

namespace hstcad::dynamics {

namespace {

using units::display::cSt;

/// Walther's double logarithm of a viscosity [m2/s]: log10(log10(ν/cSt + 0.7)) (ASTM D341).
double walther_z(double nu) {
  return std::log10(std::log10(nu / cSt + 0.7));
}

/// The run's energies as mean powers, its lines' loss at the case's viscosity (K_t0, the loss
/// table's coefficient the run's estimate was made with) [W].
heat_source source_of(const cycle_run& run, bool steady, double K_t0) {
  heat_source h;
  h.name = run.name;
  h.model = run.model;
  h.steady = steady;
  h.duration = run.duration;
  const auto& E = run.energy;
  const double t = run.duration;
  h.pump = E.pump / t;
  h.motor = E.motor / t;
  h.relief = E.relief / t;
  h.charge = E.charge / t;
  h.lines_nominal = E.lines_estimate / t;
  h.flow_cubed = K_t0 > 0 ? h.lines_nominal / K_t0 : 0.0;
  h.lines = h.lines_nominal;
  h.total = h.pump + h.motor + h.relief + h.charge + h.lines;
  return h;
}

/// Every source's lines' loss and P̄ at the loss table's K_t [Pa*s2/m6] (eq. 3.1: the loss is
/// K_t·|q_p|³); the index of the hottest.
std::size_t at_coefficient(std::vector<heat_source>& sources, double K_t) {
  std::size_t hottest = 0;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    auto& h = sources[i];
    h.lines = K_t * h.flow_cubed;
    h.total = h.pump + h.motor + h.relief + h.charge + h.lines;
    if (h.total > sources[hottest].total) hottest = i;
  }
  return hottest;
}

/// The steady temperature without a cooler, T_a + P̄(ν(T))/G, by fixed-point iteration of
/// T → ν → K_t → P̄ → T to thermal_tolerance; sets the sources at the last ν. Fails (a failure
/// in `out`) when it does not converge in thermal_max_iterations.
void converge(const case_file& c, const design::design& d, thermal_result& out) {
  const auto& w = *out.walther;
  const double T_a = out.in.T_ambient;
  double T = T_a + out.sources[out.hottest].total / out.G;
  for (int k = 1; k <= thermal_max_iterations; ++k) {
    const double K_t = losses::tabulate(c, d, w.nu(T)).total_coefficient;
    out.hottest = at_coefficient(out.sources, K_t);
    const double T_next = T_a + out.sources[out.hottest].total / out.G;
    out.iterations = k;
    const bool done = std::abs(T_next - T) < thermal_tolerance;
    T = T_next;
    if (done) {
      out.T_steady = T;
      return;
    }
  }
  out.failure = fmt::format(
      "the oil temperature did not converge in {} iterations of temperature, viscosity and line loss "
      "(last {:.2f} K)",
      thermal_max_iterations, T);
}

/// T(t) = T_∞ + (T_0 − T_∞)·exp(−t/τ) on [0, horizon], 201 samples [s], [K].
temperature_curve exponential(double T_0, double T_inf, double tau, double horizon) {
  temperature_curve out;
  constexpr int n = 200;
  for (int k = 0; k <= n; ++k) {
    const double t = horizon * k / n;
    out.t.push_back(t);
    out.T.push_back(T_inf + (T_0 - T_inf) * std::exp(-t / tau));
  }
  return out;
}

/// The lumped model's mass, heat capacity and conductance from the inputs and the layout's lines.
void lumped_model(const case_file& c, const design::design& d, thermal_result& out) {
  out.lines = layout_lines(c, d);
  for (const auto& l : out.lines) {
    out.V_lines += l.volume();
    out.A_lines += l.surface();
  }
  const auto& in = out.in;
  out.m_oil = c.oil.rho * (in.V_reservoir + out.V_lines);
  out.C = out.m_oil * in.c_oil + in.m_steel * steel_specific_heat;
  out.G = in.h * (in.A_reservoir + out.A_lines);
}

/// The cooler, the working temperature and viscosity, the time constant and the curves, once the
/// steady temperature without a cooler is known.
void cooler_and_curves(const case_file& c, const design::design& d, thermal_result& out) {
  const auto& in = out.in;
  out.ETD = in.T_max - in.T_ambient;
  out.cooler_needed = out.T_steady > in.T_max;
  out.T_work = out.cooler_needed ? in.T_max : out.T_steady;
  out.nu_work = out.walther ? out.walther->nu(out.T_work) : c.oil.nu;
  out.table = losses::tabulate(c, d, out.nu_work);
  if (out.walther) out.hottest = at_coefficient(out.sources, out.table.total_coefficient);
  out.P = out.sources[out.hottest].total;
  if (out.cooler_needed) {
    out.Q_cooler = out.P - out.G * out.ETD;
    out.G_cooler = out.Q_cooler / out.ETD;
  } else {
    out.margin = in.T_max - out.T_steady;
  }
  for (auto& h : out.sources) h.ripple_bound = h.total * h.duration / out.C;
  const double T_0 = *in.T_start;
  out.tau = out.C / (out.G + out.G_cooler);
  const double gap = std::abs(T_0 - out.T_work);
  out.warm_up = gap > 1 ? out.tau * std::log(gap) : 0.0;  // |T_0 − T_work|·e^{−t/τ} = 1 K
  const double horizon = 5 * out.tau;  // five time constants: within 1 % of the working temperature
  out.curve = exponential(T_0, out.T_work, out.tau, horizon);
  if (out.cooler_needed) out.uncooled = exponential(T_0, out.T_steady, out.C / out.G, horizon);
}

}  // namespace

double walther_line::nu(double T) const {
  return (std::pow(10.0, std::pow(10.0, A - B * std::log10(T))) - 0.7) * cSt;
}

double walther_line::temperature(double n) const {
  return std::pow(10.0, (A - walther_z(n)) / B);
}

walther_line fit_walther(const viscosity_point& a, const viscosity_point& b) {
  walther_line w;
  w.B = (walther_z(a.nu) - walther_z(b.nu)) / (std::log10(b.T) - std::log10(a.T));
  w.A = walther_z(a.nu) + w.B * std::log10(a.T);
  return w;
}

double thermal_line::surface() const {
  return std::numbers::pi * OD * L;
}

double thermal_line::volume() const {
  return std::numbers::pi / 4 * ID * ID * L;
}

std::vector<thermal_line> layout_lines(const case_file& c, const design::design& d) {
  std::vector<thermal_line> out;
  const auto add = [&](const char* id, line_id lay, const catalogue::pipe& p) {
    const double L = c.lines[static_cast<int>(lay)].L;
    if (L > 0) out.push_back({id, L, p.OD, p.ID});
  };
  if (d.charge) {
    // As the loss table: [layout.delivery] is line A, [layout.return] line B.
    add("line_a", line_id::delivery, *d.line_a);
    add("line_b", line_id::ret, *d.line_b);
    add("charge_suction", line_id::suction, d.charge->suction);
    if (d.charge->drain) add("case_drain", line_id::drain, *d.charge->drain);
    return out;
  }
  add("suction", line_id::suction, d.suction);
  add("delivery", line_id::delivery, d.delivery);
  if (d.dv) {
    add("line_a", line_id::line_a, d.delivery);
    add("line_b", line_id::line_b, d.delivery);
  }
  add("return", line_id::ret, d.ret);
  return out;
}

thermal_result balance_of(const case_file& c, const design::design& d, const std::vector<cycle_run>& runs,
                          bool steady) {
  thermal_result out;
  out.requested = true;
  out.in = c.thermal;
  out.in.T_start = c.thermal.T_start.value_or(c.thermal.T_ambient);
  lumped_model(c, d, out);
  const double K_t0 = losses::tabulate(c, d, c.oil.nu).total_coefficient;
  std::string why;
  for (const auto& run : runs)
    if (!run.heat_balance)
      continue;  // an event the case leaves out of the heat balance
    else if (run.ran())
      out.sources.push_back(source_of(run, steady, K_t0));
    else if (why.empty())
      why = run.name + " (" + to_string(run.model) + "): " + run.failure;
  if (out.sources.empty()) {
    out.failure = "no run completed for the heat balance" + (why.empty() ? std::string() : "; " + why);
    return out;
  }
  out.hottest = at_coefficient(out.sources, K_t0);
  if (c.viscosity_points.size() == 2) {
    out.walther = fit_walther(c.viscosity_points[0], c.viscosity_points[1]);
    out.T_nominal = out.walther->temperature(c.oil.nu);
    out.nu_start = out.walther->nu(*out.in.T_start);
    converge(c, d, out);
    if (!out.failure.empty()) return out;
  } else {
    out.nu_start = c.oil.nu;
    out.T_steady = out.in.T_ambient + out.sources[out.hottest].total / out.G;
  }
  cooler_and_curves(c, d, out);
  return out;
}

thermal_result heat_balance(const case_file& c, const design::design& d, const dynamics_result& r,
                            unsigned threads) {
  if (!c.thermal.present) return {};
  const bool any =
      std::any_of(r.cycles.begin(), r.cycles.end(), [](const cycle_run& run) { return run.heat_balance; });
  if (any) return balance_of(c, d, r.cycles, false);
  // No duty cycle (or none that counts): the drive held at its operating state for 1 s, on each model, inputs
  // constant; its mean powers are the steady ones (docs/dynamics.md §13.2).
  cycle_request q;
  q.name = "operating point";
  q.points = {cycle_point{0, {}, {}}, cycle_point{1, {}, {}}};
  q.where = c.thermal.where;
  return balance_of(c, d, run_cycles(c, {q}, r, threads), true);
}

}  // namespace hstcad::dynamics
