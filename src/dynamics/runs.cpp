#include "dynamics/runs.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "casefile/case_file.hpp"
#include "core/error.hpp"
#include "core/strings.hpp"
#include "dynamics/linearise.hpp"
#include "units/display.hpp"

namespace hstcad::dynamics {

namespace {

constexpr std::size_t max_steps = 10'000'000;
/// All runs of a case together: 2e7 samples of three doubles and a flag, about 500 MB, the most
/// a dossier should hold in memory (and twice for a comparison).
constexpr std::size_t max_total_steps = 20'000'000;
/// A step of less than this share of its basis (U_m, or the motor's torque) is lost in round-off
/// against the metrics' thresholds; more than max_step_share (case_file.hpp) means nothing the
/// pump or the load can do.
constexpr double min_step_share = 1e-6;
/// A steady pressure deviation below this share of P_0 has no overshoot worth a number [-].
constexpr double small_pressure_share = 0.05;

struct scenario {
  std::string name;
  double du = 0, dm = 0;
  std::optional<double> duration;  ///< given by the scenario or the caller
  bool unc = true, comp = true;
  location where;
  std::string field;  ///< the case key that set the duration, for messages
  bool reactive = false;
};

double amount(const std::optional<step_amount>& a, double basis) {
  return a ? si_amount(*a, basis) : 0.0;
}

/// Checks an absolute step against what its basis can mean [A] or [N*m].
void check_step(problem_list& problems, const scenario_request& r, const std::optional<step_amount>& a,
                const std::string& field, double basis, const char* unit, const std::string& basis_name) {
  if (!a || a->percent || a->value == 0) return;
  const double x = std::abs(a->value);
  if (!(x <= max_step_share * basis))
    problems.add(r.where, field, fmt::format("{} {}", short_number(a->value), unit),
                 fmt::format("a step may be at most {} times {} = {} {} in size",
                             short_number(max_step_share), basis_name, short_number(basis), unit));
  else if (x < min_step_share * basis)
    problems.add(r.where, field, fmt::format("{} {}", short_number(a->value), unit),
                 fmt::format("a step must be at least {} of {} = {} {} in size, or zero",
                             short_number(min_step_share), basis_name, short_number(basis), unit));
}

std::vector<scenario> scenarios(const case_file& c, const dynamics_setup& s, std::optional<double> duration) {
  std::vector<scenario> out;
  if (c.dynamics.scenarios.empty()) {
    for (double pct : {10.0, 20.0, 50.0})
      out.push_back({fmt::format("u +{:.0f} % U_m", pct), pct / 100 * s.U_m, 0, duration, true, true,
                     c.dynamics.where, "dynamics"});
    for (double pct : {10.0, 50.0})
      out.push_back({fmt::format("m +{:.0f} % M", pct), 0, pct / 100 * s.p.M, duration, true, true,
                     c.dynamics.where, "dynamics"});
    return out;
  }
  // Absolute steps are bounded by what the percentage form allows of the same basis. The torque's
  // basis is the larger of M and the motor's torque at the rated pressure, so a load with M = 0
  // can still be stepped.
  const double torque_basis = std::max(s.p.M, s.p.D_m * s.p.eta_m * c.p_s);
  problem_list problems;
  for (std::size_t i = 0; i < c.dynamics.scenarios.size(); ++i) {
    const auto& r = c.dynamics.scenarios[i];
    check_step(problems, r, r.current, fmt::format("dynamics.scenario[{}].current", i), s.U_m, "A", "U_m");
    check_step(problems, r, r.torque, fmt::format("dynamics.scenario[{}].torque", i), torque_basis, "N*m",
               "the larger of M and D_m·η_m·p_s");
    out.push_back({r.name, amount(r.current, s.U_m), amount(r.torque, s.p.M),
                   r.duration ? r.duration : duration, r.uncompensated, r.compensated, r.where,
                   fmt::format("dynamics.scenario[{}].duration", i), r.reactive});
  }
  problems.throw_if_any();
  return out;
}

}  // namespace

std::vector<limit_crossing> check_limits(const trajectory& tr_in, model_kind model, const dynamics_setup& s,
                                         const std::vector<double>& du) {
  struct tracker {
    limit_kind kind;
    double bound;
    bool above;  ///< crossed when the value exceeds the bound (else when it falls below)
    std::optional<double> first;
    double extreme = 0;
    void see(double v, double t) {
      const bool out = above ? v > bound : v < bound;
      if (!out) return;
      if (!first) {
        first = t;
        extreme = v;
      }
      extreme = above ? std::max(extreme, v) : std::min(extreme, v);
    }
  };
  std::vector<tracker> tr = {{limit_kind::pump_flow_max, s.Q_pump_max, true, {}},
                             {limit_kind::pump_flow_reversed, 0.0, false, {}},
                             {limit_kind::inlet_pressure_below_zero, 0.0, false, {}},
                             {limit_kind::motor_speed_reversed, 0.0, false, {}}};
  const double T = tr_in.T;
  // The current's range is known where the pump has control data (U_max = I_max − I_0 of eq. B.1).
  const double U_0 = model == model_kind::compensated ? s.op.U_0c : s.op.U_0;
  tracker high{limit_kind::control_current_range, s.U_max, true, {}},
      low{limit_kind::control_current_range, 0.0, false, {}};
  for (std::size_t k = 0; k < tr_in.w.size(); ++k) {
    const double t = static_cast<double>(k) * T;
    tr[0].see(s.op.Q_0 + tr_in.q[k], t);
    tr[1].see(s.op.Q_0 + tr_in.q[k], t);
    tr[2].see(s.op.P_0 + tr_in.p[k], t);
    tr[3].see(s.op.Omega_0 + tr_in.w[k], t);
    if (s.U_max > 0 && k < du.size()) {
      high.see(U_0 + du[k], t);
      low.see(U_0 + du[k], t);
    }
  }
  std::vector<limit_crossing> out;
  for (const auto* x : {&high, &low})
    if (x->first) out.push_back({x->kind, *x->first, x->extreme, x->bound});
  for (const auto& x : tr)
    if (x.first) out.push_back({x.kind, *x.first, x.extreme, x.bound});
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.first_time < b.first_time; });
  return out;
}

namespace {

bool all_finite(const trajectory& tr) {
  for (const auto* v : {&tr.w, &tr.p, &tr.q})
    for (const double x : *v)
      if (!std::isfinite(x)) return false;
  return true;
}

/// One scenario on one model for `steps` steps, measured.
run_result run_one(const scenario& sc, const model_analysis& m, const dynamics_setup& s,
                   const relief_valve& rv, std::size_t steps) {
  run_result run;
  run.name = sc.name;
  run.model = m.model;
  run.du = sc.du;
  run.dm = sc.dm;
  run.reactive = sc.reactive;
  run.duration = static_cast<double>(steps) * s.T;
  run.duration_given = sc.duration.has_value();
  if (s.clip == clip_method::exact)
    simulate_exact_clip(m.lm, m.dm, sc.du, sc.dm, steps, rv, run.tr);
  else
    run.tr = simulate(m.dm, sc.du, sc.dm, steps, rv);
  // −A⁻¹(B·u + C·m), solved in the scaled states where A is well conditioned.
  const vec3 sc_ = default_scaling();
  const mat3 As = sc_.asDiagonal() * m.lm.A * sc_.cwiseInverse().asDiagonal();
  const vec3 rhs = sc_.asDiagonal() * (m.lm.B * sc.du + m.lm.C * sc.dm);
  run.x_ss = sc_.cwiseInverse().asDiagonal() * vec3(-As.partialPivLu().solve(rhs));
  const bool opened = run.tr.relief_open_time > 0;
  const vec3 tiny = negligible_levels(s);
  run.speed = measure(run.tr.w, s.T, run.x_ss[0], opened, tiny[0]);
  run.pressure = measure(run.tr.p, s.T, run.x_ss[1], opened, tiny[1]);
  // A pressure overshoot is a share of the steady deviation: of a deviation below 5 % of P_0 (a
  // torque step the compensator nearly cancels, a current step at constant load) it is a large
  // number about a small pressure and says nothing of the load on the lines; the peak does.
  if (run.pressure.overshoot_pct && run.pressure.reference &&
      std::abs(*run.pressure.reference) < small_pressure_share * s.op.P_0) {
    run.pressure.overshoot_pct.reset();
    run.pressure.why += fmt::format("{}no overshoot: the steady deviation is below {:.0f} % of P_0",
                                    run.pressure.why.empty() ? "" : "; ", 100 * small_pressure_share);
  }
  run.flow = measure(run.tr.q, s.T, run.x_ss[2], opened, tiny[2]);
  run.limits = check_limits(run.tr, run.model, s, std::vector<double>(run.tr.w.size(), run.du));
  return run;
}

std::size_t steps_of(double duration, double T) {
  return static_cast<std::size_t>(std::max(1.0, std::round(duration / T)));
}

}  // namespace

vec3 negligible_levels(const dynamics_setup& s) {
  return {1e-9 * std::max(s.op.Omega_0, 1.0), 1e-9 * std::max(s.relief_setting, 1e5),
          1e-9 * std::max(s.Q_pump_max, 1e-6)};
}

std::string to_string(limit_kind k) {
  switch (k) {
    case limit_kind::pump_flow_max:
      return "pump_flow_max";
    case limit_kind::pump_flow_reversed:
      return "pump_flow_reversed";
    case limit_kind::control_current_range:
      return "control_current_range";
    case limit_kind::inlet_pressure_below_zero:
      return "inlet_pressure_below_zero";
    case limit_kind::motor_speed_reversed:
      return "motor_speed_reversed";
  }
  return "unknown";
}

bool run_result::settled() const {
  return speed.settled && pressure.settled && flow.settled;
}

double round_up_125(double x) {
  const double e = std::floor(std::log10(x));
  const double base = std::pow(10.0, e);
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * base >= x * (1 - 1e-12)) return m * base;
  return 10 * base;
}

double duration_cap(double T) {
  return std::min(3600.0, 1e6 * T);
}

double settle_duration(const std::vector<const model_analysis*>& models, double T, double cap) {
  double sigma = std::numeric_limits<double>::infinity();
  for (const auto* m : models)
    for (const auto& e : m->eigenvalues) sigma = std::min(sigma, -e.real());
  // A model with a pole on or right of the imaginary axis never settles: the thesis's 3 s span.
  if (!(sigma > 0) || !std::isfinite(sigma)) return std::min(cap, 3.0);
  return std::min(cap, std::max(round_up_125(6 / sigma), round_up_125(100 * T)));
}

model_analysis analyse(model_kind model, const linear_model& lm, const hst_parameters& p, double T) {
  model_analysis a;
  a.model = model;
  a.lm = lm;
  a.dm = discretize(lm, T);
  // Eigenvalues are invariant under the state scaling; the scaled matrix is well conditioned.
  const vec3 s = default_scaling();
  const mat3 As = s.asDiagonal() * lm.A * s.cwiseInverse().asDiagonal();
  Eigen::EigenSolver<mat3> es(As, false);
  for (int i = 0; i < 3; ++i) a.eigenvalues[i] = es.eigenvalues()[i];
  std::sort(a.eigenvalues.begin(), a.eigenvalues.end(),
            [](auto x, auto y) { return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag(); });
  // The dominant pair: the complex pair with the largest real part (slowest decay).
  for (const auto& e : a.eigenvalues)
    if (e.imag() > 1e-9 * std::abs(e)) {
      a.oscillatory = true;
      a.omega_n = std::abs(e);
      a.zeta = -e.real() / std::abs(e);
      break;
    }
  hst_parameters q = p;
  if (a.model == model_kind::uncompensated) q.K_p = 0;
  a.estimate = estimate(q);
  return a;
}

namespace {

/// The models of a case: the parameters derived (ch. IV, Appendix B; K_p tuned on the model the
/// layout runs), the step size, the large-signal setup, the linear family and both linear models
/// analysed and discretised. Inputs that make a model that is not finite are an input error.
void build_models(dynamics_result& r, const case_file& c, const design::design& d,
                  const losses::loss_table& t, const std::optional<step_override>& step) {
  // The charged layout tunes K_p on the model it runs, its large-signal model's Jacobian (eq.
  // B.9/B.10 leave out the laminar leakage, which damps the pair), searched up to three times the
  // K_p that eq. B.9/B.10 give for ζ = 1.
  const kp_tuner on_jacobian = [&](const dynamics_setup& s0) {
    const auto ls = large_signal_setup(c, d, s0);
    const auto fam = large_signal::jacobian_family(ls.params, ls.effects);
    const double K_hi = 3 * std::max(tune_K_p(s0.p, 1.0), tune_K_p(s0.p, s0.target_damping));
    const kp_tune_result k = tune_K_p_on(fam, s0.target_damping, K_hi);
    return kp_tuning{
        k.K_p,
        k.reached
            ? fmt::format("the Jacobian (charged layout) for zeta = {}", short_number(s0.target_damping))
            : fmt::format("the Jacobian (charged layout): zeta = {} at most, below the target {}",
                          short_number(k.zeta), short_number(s0.target_damping))};
  };
  r.setup = derive(c, d, t, c.loop == loop_layout::charged ? on_jacobian : kp_tuner{});
  auto& s = r.setup;
  s.K_t = t.total_coefficient;
  if (step) s.T = step->T;
  for (auto& row : s.table)
    if (row.key == "step_size_s") {
      row.si = s.T;
      row.given = step || c.dynamics.step;
      row.source = step ? step->given_in : row.given ? "given" : "default 1 ms";
    }
  // Every input lies in its range, yet their combination can still make a model that is not
  // finite (or whose exponential overflows): an input error naming the parameters, not exit 4.
  const auto finite_model = [&](const linear_model& lm) {
    return lm.A.allFinite() && lm.B.allFinite() && lm.C.allFinite();
  };
  const auto& P = s.p;
  const std::string inputs = fmt::format(
      "J = {} kg*m2, B = {} N*m*s/rad, D_m = {} m3/rad, eta_m = {}, eta_v = {}, beta_e = {} Pa, V = {} m3, "
      "K_q = {} m3/(rad*s), K_s = {} rad/A, tau_p = {} s, K_p = {} rad/Pa, T = {} s",
      short_number(P.J), short_number(P.B), short_number(P.D_m), short_number(P.eta_m), short_number(P.eta_v),
      short_number(P.beta_e), short_number(P.V), short_number(P.K_q), short_number(P.K_s),
      short_number(P.tau_p), short_number(P.K_p), short_number(s.T));
  const location model_at = c.dynamics.present ? c.dynamics.where : location{c.path, 0, 0};
  for (const double v : {P.J, P.B, P.M, P.D_m, P.eta_m, P.eta_v, P.beta_e, P.V, P.K_q, P.K_s, P.tau_p, P.K_p})
    if (!std::isfinite(v))
      throw_input(model_at, "dynamics", "", "a parameter of the dynamic model is not finite: " + inputs);
  // The charged layout's linear model is its large-signal model's Jacobian (issue 21, item 11;
  // docs/dynamics.md §9.9): the large-signal parameters come first.
  r.large_signal = large_signal_setup(c, d, s);
  const bool jacobian = c.loop == loop_layout::charged;
  r.linear = jacobian ? large_signal::jacobian_family(r.large_signal.params, r.large_signal.effects)
                      : thesis_family(P);
  if (jacobian && s.reach.K_p_max) {
    // The damping at the largest K_p that reaches the design speed, on the model that runs.
    try {
      s.reach.zeta_at_K_p_max = pair_damping(sorted_eigenvalues(r.linear.at(*s.reach.K_p_max).A));
    } catch (const std::invalid_argument&) {
    }
  }
  try {
    linear_model lu, lc;
    if (jacobian) {
      try {
        lu = r.linear.at(0.0);
        lc = r.linear.at(P.K_p);
      } catch (const std::invalid_argument& e) {
        throw_input(
            model_at, "dynamics", "",
            fmt::format("the charged layout's linear model (the large-signal model's Jacobian) cannot "
                        "be taken at the operating point: {}",
                        e.what()));
      }
    } else {
      lu = uncompensated(P);
      lc = compensated(P);
    }
    if (!finite_model(lu) || !finite_model(lc))
      throw_input(model_at, "dynamics", "",
                  "the matrices of the dynamic model are not finite with " + inputs);
    r.uncompensated = analyse(model_kind::uncompensated, lu, P, s.T);
    r.compensated = analyse(model_kind::compensated, lc, P, s.T);
  } catch (const internal_error& e) {
    throw_input(
        model_at, "dynamics", "",
        fmt::format("the dynamic model cannot be built or discretised with {} ({}): the inputs are out of "
                    "physical proportion to each other",
                    inputs, e.reason().empty() ? std::string(e.what()) : e.reason()));
  }
}

/// The step size must resolve the fastest mode: T below the smallest time constant 1/|λ|max.
void check_step_size(const dynamics_result& r, const case_file& c, const std::optional<step_override>& step) {
  const auto& s = r.setup;
  double lambda_max = 0;
  for (const auto* m : {&r.uncompensated, &r.compensated})
    for (const auto& e : m->eigenvalues) lambda_max = std::max(lambda_max, std::abs(e));
  const double tau_min = 1 / lambda_max;
  if (!(s.T < tau_min))
    throw_input(step ? location{step->given_in, 0, 0} : c.dynamics.where,
                step ? step->field : "dynamics.step", fmt::format("{} s", short_number(s.T)),
                fmt::format("the step size must be below the fastest time constant of the model, {} s "
                            "(1/|λ| of the fastest pole)",
                            short_number(tau_min)));
}

/// The first duration of a scenario: as given, or until both models' poles have settled.
double first_duration(const scenario& sc, const dynamics_result& r) {
  std::vector<const model_analysis*> ms;
  if (sc.unc) ms.push_back(&r.uncompensated);
  if (sc.comp) ms.push_back(&r.compensated);
  return sc.duration ? *sc.duration : settle_duration(ms, r.setup.T, r.duration_cap);
}

/// The steps the runs take at their first durations; more than a run's or all runs' budget is an
/// input error before any run starts, naming the step size when the command line gave it.
double check_step_budget(const std::vector<scenario>& runs, const dynamics_result& r, const case_file& c,
                         const std::optional<step_override>& step) {
  const auto& s = r.setup;
  const location step_where = step ? location{step->given_in, 0, 0} : location{};
  double total = 0;
  for (const auto& sc : runs) {
    const double d0 = first_duration(sc, r);
    const double n = std::round(d0 / s.T);
    if (n > static_cast<double>(max_steps))
      throw_input(step ? step_where : sc.where, step ? step->field : sc.field,
                  step ? fmt::format("{} s", short_number(s.T)) : fmt::format("{} s", short_number(d0)),
                  fmt::format("the run \"{}\" would take {} steps of {} s; at most {} are allowed", sc.name,
                              short_number(n), short_number(s.T), max_steps));
    total += n * ((sc.unc ? 1 : 0) + (sc.comp ? 1 : 0));
  }
  if (total > static_cast<double>(max_total_steps))
    throw_input(step ? step_where : c.dynamics.where, step ? step->field : "dynamics.scenario",
                step ? fmt::format("{} s", short_number(s.T)) : fmt::format("{} scenarios", runs.size()),
                fmt::format("the runs would take {} steps of {} s in all; at most {} are allowed",
                            short_number(total), short_number(s.T), max_total_steps));

  return total;
}

/// Runs every scenario on its models. A scenario without a duration runs until every state of its
/// runs on both models has settled: from the pole estimate, doubled while any run is unsettled, up
/// to the cap and within what `total` leaves of the step budget. Both models share the duration,
/// so their curves overlay.
void run_scenarios(dynamics_result& r, const std::vector<scenario>& runs, const relief_valve& rv,
                   double total) {
  const auto& s = r.setup;
  double budget = static_cast<double>(max_total_steps) - total;
  const std::size_t cap_steps = steps_of(r.duration_cap, s.T);
  for (const auto& sc : runs) {
    std::vector<const model_analysis*> ms;
    if (sc.unc) ms.push_back(&r.uncompensated);
    if (sc.comp) ms.push_back(&r.compensated);
    std::size_t steps = steps_of(first_duration(sc, r), s.T);
    std::vector<run_result> done;
    for (;;) {
      done.clear();
      for (const auto* m : ms) done.push_back(run_one(sc, *m, s, rv, steps));
      if (sc.duration) break;
      bool settled = true, finite = true;
      for (const auto& x : done) {
        settled = settled && x.settled();
        finite = finite && all_finite(x.tr);
      }
      const std::size_t next = std::min(cap_steps, 2 * steps);
      const double more = static_cast<double>((next - steps) * ms.size());
      if (settled || !finite || next <= steps || more > budget) break;
      budget -= more;
      steps = next;
    }
    // A run that ends unsettled: how long would it need? Doubled on one trajectory, up to the cap.
    for (auto& x : done) {
      if (x.settled() || !all_finite(x.tr)) continue;
      const model_analysis& m = x.model == model_kind::compensated ? r.compensated : r.uncompensated;
      for (std::size_t n = 2 * steps; n <= cap_steps; n *= 2) {
        const run_result longer = run_one(sc, m, s, rv, n);
        if (longer.settled()) {
          x.settles_within = longer.duration;
          break;
        }
        if (!all_finite(longer.tr)) break;
      }
    }
    for (auto& x : done) {
      // A run kept that was clipped per step and opened the valve: the same run with the exact
      // clip, once, for the finding per-step-relief-clip (not on every doubling tried above).
      if (s.clip == clip_method::per_step && x.tr.relief_open_time > 0) {
        const model_analysis& m = x.model == model_kind::compensated ? r.compensated : r.uncompensated;
        trajectory exact;
        simulate_exact_clip(m.lm, m.dm, x.du, x.dm, x.tr.w.size() - 1, rv, exact);
        x.exact_clip_final_speed = exact.w.back();
        x.exact_clip_relief_energy = exact.relief_energy;
      }
      r.runs.push_back(std::move(x));
    }
  }
}

/// The summary figures of the runs: the worst speed overshoots and the samples per period.
void summarise_runs(dynamics_result& r) {
  const auto& s = r.setup;
  // The worst speed overshoot of the current steps, settled runs within the model's limits only
  // (beyond a limit the response is not physical, and neither is its overshoot).
  for (const auto& run : r.runs) {
    if (run.dm != 0 || run.du == 0 || !run.speed.settled || !run.speed.overshoot_pct || !run.limits.empty())
      continue;
    auto& w = run.model == model_kind::compensated ? r.worst_overshoot_compensated
                                                   : r.worst_overshoot_uncompensated;
    w = std::max(w.value_or(0.0), *run.speed.overshoot_pct);
    r.worst_overshoot = std::max(r.worst_overshoot.value_or(0.0), *run.speed.overshoot_pct);
  }
  double omega_d = 0;
  for (const auto* m : {&r.uncompensated, &r.compensated})
    for (const auto& e : m->eigenvalues) omega_d = std::max(omega_d, std::abs(e.imag()));
  if (omega_d > 0) r.samples_per_period = 2 * std::numbers::pi / (omega_d * s.T);
}

}  // namespace

dynamics_result run_dynamics(const case_file& c, const design::design& d, const losses::loss_table& t,
                             const std::optional<step_override>& step, std::optional<double> duration,
                             unsigned threads) {
  dynamics_result r;
  build_models(r, c, d, t, step);
  check_step_size(r, c, step);
  auto& s = r.setup;
  const relief_valve rv{s.relief_setting, s.op.P_0, s.p.D_m / s.p.eta_v};
  if (s.relief_setting <= s.op.P_0)
    throw_input(c.dynamics.where, "dynamics.relief_setting",
                fmt::format("{} bar", short_number(s.relief_setting / units::display::bar)),
                fmt::format("the relief setting must lie above the operating pressure P_0 = {} bar",
                            short_number(s.op.P_0 / units::display::bar)));
  r.duration_cap = duration_cap(s.T);
  const auto runs = scenarios(c, s, duration);
  if (const auto& ls = r.large_signal; ls.enabled && ls.effects.charge_circuit && ls.effects.finite_charge)
    s.ratings.charge_pressure = {std::string("charge pump"),
                                 ls.params.p_charge - ls.params.charge_relief_override};
  const double total = check_step_budget(runs, r, c, step);
  run_scenarios(r, runs, rv, total);
  summarise_runs(r);
  r.frequency = analyse_frequency(s.p, r.linear, s.T, s.U_m,
                                  s.K_p_tuned ? std::optional<double>(s.target_damping) : std::nullopt);
  r.speed_control = analyse_speed_control(c.dynamics.speed_control, r);
  run_large_signal(r, nullptr, threads);
  run_speed_control(r, threads);
  r.cycles = run_cycles(c, r, threads);
  r.thermal = heat_balance(c, d, r, threads);
  return r;
}

std::optional<double> largest_relief_energy(const std::vector<run_relief_energy>& runs,
                                            std::string* excluded) {
  std::optional<double> largest;
  for (const auto& run : runs) {
    if (run.within_limits)
      largest = std::max(largest.value_or(0.0), run.energy);
    else if (excluded)
      *excluded += fmt::format("{}{} ({})", excluded->empty() ? "" : "; ", run.name, run.model);
  }
  return largest;
}

std::vector<run_relief_energy> linear_relief_energies(const dynamics_result& r,
                                                      const std::function<bool(const run_result&)>& keep) {
  std::vector<run_relief_energy> out;
  for (const auto& run : r.runs)
    if (!keep || keep(run)) out.push_back({run.name, run.model, run.tr.relief_energy, run.limits.empty()});
  return out;
}

std::vector<run_relief_energy> large_signal_relief_energies(
    const dynamics_result& r, const std::function<bool(const large_signal_run&)>& keep) {
  std::vector<run_relief_energy> out;
  for (const auto& run : r.large_signal.runs)
    if (run.ran() && (!keep || keep(run))) out.push_back({run.name, run.model, run.dev.relief_energy, true});
  return out;
}

void drop_samples(dynamics_result& r) {
  const auto free = [](auto& v) { std::decay_t<decltype(v)>().swap(v); };
  const auto free_trajectory = [&](trajectory& t) {
    free(t.w);
    free(t.p);
    free(t.q);
    free(t.open);
  };
  for (auto& run : r.runs) free_trajectory(run.tr);
  for (auto& run : r.large_signal.runs) {
    free_trajectory(run.dev);
    auto& a = run.abs;
    for (auto* v : {&a.omega, &a.g_A, &a.g_B, &a.phi, &a.q_p, &a.q_relief, &a.q_makeup, &a.g_c, &a.P_input,
                    &a.P_load, &a.u})
      free(*v);
  }
  for (auto& run : r.speed_control.runs) {
    auto& a = run.abs;
    for (auto* v : {&a.omega, &a.g_A, &a.g_B, &a.phi, &a.q_p, &a.q_relief, &a.q_makeup, &a.g_c, &a.P_input,
                    &a.P_load, &a.u})
      free(*v);
  }
  for (auto& run : r.cycles) {
    auto& a = run.abs;
    for (auto* v : {&a.omega, &a.g_A, &a.g_B, &a.phi, &a.q_p, &a.q_relief, &a.q_makeup, &a.g_c, &a.P_input,
                    &a.P_load, &a.u})
      free(*v);
  }
}

}  // namespace hstcad::dynamics
