#include "dynamics/runs.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "core/error.hpp"
#include "core/strings.hpp"

namespace hstcad::dynamics {

namespace {

constexpr std::size_t max_steps = 10'000'000;
/// All runs of a case together: 2e7 samples of three doubles and a flag, about 500 MB, the most
/// a dossier should hold in memory (and twice for a comparison).
constexpr std::size_t max_total_steps = 20'000'000;

struct scenario {
  std::string name;
  double du = 0, dm = 0, duration = 0;
  bool unc = true, comp = true;
  location where;
  std::string field;  ///< the case key that set the duration, for messages
};

double amount(const std::optional<step_amount>& a, double basis) {
  if (!a) return 0;
  return a->percent ? a->value / 100 * basis : a->value;
}

std::vector<scenario> scenarios(const case_file& c, const dynamics_setup& s, std::optional<double> duration) {
  const double default_duration = duration.value_or(dynamics::default_duration(s.p));
  std::vector<scenario> out;
  if (c.dynamics.scenarios.empty()) {
    for (double pct : {10.0, 20.0, 50.0})
      out.push_back({fmt::format("u +{:.0f} % U_m", pct), pct / 100 * s.U_m, 0, default_duration, true, true,
                     c.dynamics.where, "dynamics"});
    for (double pct : {10.0, 50.0})
      out.push_back({fmt::format("m +{:.0f} % M", pct), 0, pct / 100 * s.p.M, default_duration, true, true,
                     c.dynamics.where, "dynamics"});
    return out;
  }
  for (std::size_t i = 0; i < c.dynamics.scenarios.size(); ++i) {
    const auto& r = c.dynamics.scenarios[i];
    out.push_back({r.name, amount(r.current, s.U_m), amount(r.torque, s.p.M), r.duration.value_or(default_duration),
                   r.uncompensated, r.compensated, r.where, fmt::format("dynamics.scenario[{}].duration", i)});
  }
  return out;
}

}  // namespace

double default_duration(const hst_parameters& p) { return p.tau_p >= 0.2 ? 3.0 : 1.0; }

model_analysis analyse(std::string name, const linear_model& lm, const hst_parameters& p, double T) {
  model_analysis a;
  a.name = std::move(name);
  a.lm = lm;
  a.dm = discretize(lm, T);
  // Eigenvalues are invariant under the state scaling; the scaled matrix is well conditioned.
  const vec3 s = default_scaling();
  const mat3 As = s.asDiagonal() * lm.A * s.cwiseInverse().asDiagonal();
  Eigen::EigenSolver<mat3> es(As, false);
  for (int i = 0; i < 3; ++i) a.eigenvalues[i] = es.eigenvalues()[i];
  std::sort(a.eigenvalues.begin(), a.eigenvalues.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  // The dominant pair: the complex pair with the largest real part (slowest decay).
  for (const auto& e : a.eigenvalues)
    if (e.imag() > 1e-9 * std::abs(e)) {
      a.oscillatory = true;
      a.omega_n = std::abs(e);
      a.zeta = -e.real() / std::abs(e);
      break;
    }
  hst_parameters q = p;
  if (a.name == "uncompensated") q.K_p = 0;
  a.estimate = estimate(q);
  return a;
}

dynamics_result run_dynamics(const case_file& c, const design::design& d, const losses::loss_table& t,
                             std::optional<double> step, std::optional<double> duration) {
  dynamics_result r;
  r.setup = derive(c, d, t);
  auto& s = r.setup;
  if (step) s.T = *step;
  for (auto& row : s.table)
    if (row.key == "step_size_s") {
      row.si = s.T;
      row.given = step || c.dynamics.step;
      row.source = step ? "command line" : row.given ? "given" : "default 1 ms";
    }
  r.uncompensated = analyse("uncompensated", uncompensated(s.p), s.p, s.T);
  r.compensated = analyse("compensated", compensated(s.p), s.p, s.T);

  // The step size must resolve the fastest mode: T below the smallest time constant 1/|λ|max.
  double lambda_max = 0;
  for (const auto* m : {&r.uncompensated, &r.compensated})
    for (const auto& e : m->eigenvalues) lambda_max = std::max(lambda_max, std::abs(e));
  const double tau_min = 1 / lambda_max;
  if (!(s.T < tau_min))
    throw_input(step ? location{"command line", 0, 0} : c.dynamics.where, step ? "--step" : "dynamics.step",
                fmt::format("{} s", short_number(s.T)),
                fmt::format("the step size must be below the fastest time constant of the model, {} s "
                            "(1/|λ| of the fastest pole)",
                            short_number(tau_min)));

  const relief_valve rv{s.relief_setting, s.op.P_0, s.p.D_m / s.p.eta_v};
  if (s.relief_setting <= s.op.P_0)
    throw_input(c.dynamics.where, "dynamics.relief_setting", fmt::format("{} bar", short_number(s.relief_setting / 1e5)),
                fmt::format("the relief setting must lie above the operating pressure P_0 = {} bar",
                            short_number(s.op.P_0 / 1e5)));
  const auto runs = scenarios(c, s, duration);
  double total = 0;
  for (const auto& sc : runs) {
    const double n = std::round(sc.duration / s.T);
    if (n > static_cast<double>(max_steps))
      throw_input(sc.where, sc.field, fmt::format("{} s", short_number(sc.duration)),
                  fmt::format("the run \"{}\" would take {} steps of {} s; at most {} are allowed", sc.name,
                              short_number(n), short_number(s.T), max_steps));
    total += n * ((sc.unc ? 1 : 0) + (sc.comp ? 1 : 0));
  }
  if (total > static_cast<double>(max_total_steps))
    throw_input(c.dynamics.where, "dynamics.scenario", fmt::format("{} scenarios", runs.size()),
                fmt::format("the runs would take {} steps of {} s in all; at most {} are allowed", short_number(total),
                            short_number(s.T), max_total_steps));
  for (const auto& sc : runs) {
    const double n = std::round(sc.duration / s.T);
    const auto steps = static_cast<std::size_t>(std::max(1.0, n));
    for (const auto* m : {&r.uncompensated, &r.compensated}) {
      if ((m == &r.uncompensated && !sc.unc) || (m == &r.compensated && !sc.comp)) continue;
      run_result run;
      run.name = sc.name;
      run.model = m->name;
      run.du = sc.du;
      run.dm = sc.dm;
      run.duration = static_cast<double>(steps) * s.T;
      run.tr = simulate(m->dm, sc.du, sc.dm, steps, rv);
      // −A⁻¹(B·u + C·m), solved in the scaled states where A is well conditioned.
      const vec3 sc_ = default_scaling();
      const mat3 As = sc_.asDiagonal() * m->lm.A * sc_.cwiseInverse().asDiagonal();
      const vec3 rhs = sc_.asDiagonal() * (m->lm.B * sc.du + m->lm.C * sc.dm);
      run.x_ss = sc_.cwiseInverse().asDiagonal() * vec3(-As.partialPivLu().solve(rhs));
      const bool clipped = run.tr.relief_open_time > 0;
      run.speed = measure(run.tr.w, s.T, run.x_ss[0], clipped);
      run.pressure = measure(run.tr.p, s.T, run.x_ss[1], clipped);
      run.flow = measure(run.tr.q, s.T, run.x_ss[2], clipped);
      r.runs.push_back(std::move(run));
    }
  }
  return r;
}

}  // namespace hstcad::dynamics
