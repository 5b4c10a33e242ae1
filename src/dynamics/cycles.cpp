#include "dynamics/cycles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "casefile/case_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/strings.hpp"
#include "dynamics/runs.hpp"

namespace hstcad::dynamics {

namespace {

/// The cycle's points in SI: the amounts as written, and problems for an absolute amount beyond its
/// basis. With `command = "absolute"` they are the current above I_0 and the load torque at the
/// motor; deviations_from turns them into the deviations from a model's operating state.
large_signal::input_profile profile_of(const cycle_request& q, std::size_t index, const dynamics_setup& s,
                                       double torque_basis, problem_list& problems) {
  large_signal::input_profile in;
  // A share of the current is of U_m for a deviation (as a scenario's step) and of the pump's
  // range U_max for an absolute current (100 % is full stroke).
  // A speed command is a share of the operating speed Ω_0 (the motor's), or a rotational speed.
  const double current_basis = q.speed ? s.op.Omega_0 : q.absolute && s.U_max > 0 ? s.U_max : s.U_m;
  for (std::size_t i = 0; i < q.points.size(); ++i) {
    const auto& pt = q.points[i];
    in.t.push_back(pt.t);
    in.du.push_back(si_amount(pt.current, current_basis));
    in.dM.push_back(si_amount(pt.torque, s.p.M));
    const auto check = [&](const step_amount& a, double basis, const char* unit, const char* what,
                           const char* basis_name, int col) {
      if (a.percent || std::abs(a.value) <= max_step_share * basis) return;
      const std::string field =
          q.file.empty() ? fmt::format("dynamics.cycle[{}].points[{}][{}]", index, i, col)
                         : fmt::format("dynamics.cycle[{}].file, point {}, column {}", index, i, col + 1);
      problems.add(q.where, field, fmt::format("{} {}", short_number(a.value), unit),
                   fmt::format("a duty cycle's {} may be at most {} times {} = {} {} in size", what,
                               short_number(max_step_share), basis_name, short_number(basis), unit));
    };
    if (q.absolute && pt.current.percent && !(s.U_max > 0))
      problems.add(q.where,
                   q.file.empty() ? fmt::format("dynamics.cycle[{}].points[{}][1]", index, i)
                                  : fmt::format("dynamics.cycle[{}].file, point {}, column 2", index, i),
                   fmt::format("{} %", short_number(pt.current.value)),
                   "an absolute current as a share of the pump's range needs the pump's control data (I_0, "
                   "I_max); give it in A");
    if (q.speed)
      check(pt.current, current_basis, "rad/s", "speed command", "Ω_0", 1);
    else
      check(pt.current, current_basis, "A", "current", q.absolute && s.U_max > 0 ? "U_max" : "U_m", 1);
    check(pt.torque, torque_basis, "N*m", "torque", "the larger of M and D_m·η_m·p_s", 2);
  }
  return in;
}

/// An absolute profile as deviations from the operating state `op`: Δu = u − u_0, and for an active
/// load ΔM = M − M (the shifted load torque of the operating point); a reactive torque is its size
/// either way.
large_signal::input_profile deviations_from(large_signal::input_profile in,
                                            const large_signal::operating_state& op, double M,
                                            bool reactive) {
  for (auto& u : in.du) u -= op.u;
  if (!reactive)
    for (auto& m : in.dM) m -= M;
  return in;
}

}  // namespace

std::vector<double> command_samples(const cycle_run& c, bool current) {
  std::vector<double> out;
  const std::size_t n = c.abs.omega.size();
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [du, dM] = c.profile.at(c.abs.T * static_cast<double>(k));
    out.push_back(current ? du : dM);
  }
  return out;
}

void summarise(cycle_run& c, double p_limit, bool charge_pump, double K_t) {
  const auto& a = c.abs;
  auto& E = c.energy;
  // The prime mover: the pump's shaft (its hydraulic energy into the loop with its own losses)
  // and the charge pump's shaft (E_charge_pump = E_charge + its relief + the check valves), or,
  // without a charge pump of its own, the charge flow's energy into the loop.
  E.prime_mover = a.E_pump + a.E_pump_leak + a.E_pump_loss + (charge_pump ? a.E_charge_pump : a.E_charge);
  E.supplied = a.E_input_positive;
  E.regenerated = std::max(0.0, -a.E_input_negative);
  E.load = a.E_load;
  E.load_out = a.E_load_positive;
  E.load_in = std::max(0.0, -a.E_load_negative);
  E.pump = a.E_pump_leak + a.E_pump_loss;
  E.motor = a.E_leak + a.E_motor_loss;
  E.relief = a.E_relief;
  E.charge = a.E_charge_relief + a.E_check;
  E.friction = a.E_friction;
  E.viscous = a.E_viscous;
  E.stored = a.dE_kinetic + a.dE_oil;
  const double rest = E.load + E.pump + E.motor + E.relief + E.charge + E.friction + E.viscous + E.stored;
  double scale = 0;
  for (const double v : {E.prime_mover, E.load, E.pump, E.motor, E.relief, E.charge, E.friction, E.viscous,
                         a.dE_kinetic, a.dE_oil})
    scale = std::max(scale, std::abs(v));
  E.residual = scale > 0 ? (E.prime_mover - rest) / scale : 0.0;
  if (E.supplied > 0) c.efficiency = E.load_out / E.supplied;

  c.pressure_limit = p_limit;
  // The RMS and the time above by the trapezoidal rule on the samples: each sample stands for the
  // step T around it, the first and the last for half of it, so that a pressure above the limit
  // throughout counts the cycle's whole duration.
  double sum_sq = 0, peak = -1e300, above = 0, span = 0, lines = 0;
  const std::size_t n = a.g_A.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double high = std::max(a.g_A[k], a.g_B[k]);
    const double w = (k == 0 || k + 1 == n) ? a.T / 2 : a.T;
    peak = std::max(peak, high);
    sum_sq += w * high * high;
    above += high > p_limit ? w : 0.0;
    span += w;
    const double q = std::abs(a.q_p[k]);
    lines += w * K_t * q * q * q;  // eq. 3.1: ΔP_t·|q_p|
  }
  E.lines_estimate = lines;
  c.peak_pressure = peak;
  c.rms_pressure = span > 0 ? std::sqrt(sum_sq / span) : 0.0;
  c.time_above = above;
  c.peak_power = a.P_input.empty() ? 0.0 : *std::max_element(a.P_input.begin(), a.P_input.end());
  c.peak_regeneration =
      a.P_input.empty() ? 0.0 : std::max(0.0, -*std::min_element(a.P_input.begin(), a.P_input.end()));
  c.effects = effect_events(a);
}

namespace {

/// The cycle on the linear model (linear_cycle): x_k+1 = G·x_k + H·Δu + Q·ΔM (eq. 4.36), the
/// inputs at the step's midpoint (exact for a ramp's mean over the step), the pressure clipped at
/// the relief setting after each step (§4.3.4); against the large-signal run's speed.
linear_cycle linear_cycle_of(const cycle_run& run, const dynamics_result& r) {
  linear_cycle out;
  if (run.from_rest) {
    out.not_run = "it starts at rest, not at the operating point the linear model is taken at";
    return out;
  }
  // A speed command: the model's tuned PI loop (§11) closes the linear loop too, unclamped.
  const speed_loop* loop = nullptr;
  if (run.speed) {
    for (const auto& l : r.speed_control.loops)
      if (l.model == run.model && l.tuned() && l.stable) loop = &l;
    if (!loop) {
      out.not_run = "its speed command needs the model's tuned, stable PI loop";
      return out;
    }
  }
  const auto& s = r.setup;
  const double W_0 = run.abs.omega.front();  // the speed command's zero: the run's starting speed
  double integral = 0;                       // the PI's I_k [A]
  const auto& dm = (run.model == model_kind::compensated ? r.compensated : r.uncompensated).dm;
  const std::size_t n = run.abs.omega.size();
  auto& tr = out.tr;
  tr.T = s.T;
  for (auto* v : {&tr.w, &tr.p, &tr.q}) v->reserve(n);
  tr.open.reserve(n);
  std::vector<double> du;
  du.reserve(n);
  const double p_max = s.relief_setting - s.op.P_0;  // the clip, as a deviation [Pa]
  vec3 x = vec3::Zero();
  std::size_t open = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * s.T;
    tr.w.push_back(x(0));
    tr.p.push_back(x(1));
    tr.q.push_back(x(2));
    // The current of the step from t_k: the profile's (at the step's midpoint), or the PI's on the
    // speed error at t_k, held over the step (the controller of §11.1 without its clamp).
    const double at_t = run.profile.at(t).first;
    const auto [u_mid, m] = run.profile.at(t + s.T / 2);
    double u = u_mid;
    if (loop) {
      const double e = at_t - W_0 - x(0);
      u = loop->pi.K_P * e + integral;
      integral += loop->pi.K_P * s.T / loop->pi.T_i * e;
    }
    du.push_back(loop ? u : at_t);
    const double dw = x(0) - (run.abs.omega[k] - W_0);
    out.peak_speed_difference = std::max(out.peak_speed_difference, std::abs(dw));
    out.final_speed_difference = dw;
    if (k + 1 == n) break;
    x = dm.G * x + dm.H * u + dm.Q * m;
    const bool clipped = x(1) > p_max;
    if (clipped) {
      x(1) = p_max;
      ++open;
    }
    tr.open.push_back(clipped ? 1 : 0);
  }
  tr.open.push_back(0);  // (the last sample starts no step)
  tr.relief_open_time = static_cast<double>(open) * s.T;
  out.limits = check_limits(tr, run.model, s, du);
  return out;
}

}  // namespace

std::vector<cycle_run> run_cycles(const case_file& c, const dynamics_result& r, unsigned threads) {
  return run_cycles(c, c.dynamics.cycles, r, threads);
}

std::vector<cycle_run> run_cycles(const case_file& c, const std::vector<cycle_request>& requests,
                                  const dynamics_result& r, unsigned threads) {
  std::vector<cycle_run> out;
  if (requests.empty()) return out;
  const auto& s = r.setup;
  const auto& ls = r.large_signal;
  const double torque_basis = std::max(s.p.M, s.p.D_m * s.p.eta_m * c.p_s);
  problem_list problems;
  std::vector<double> limits;
  std::size_t samples = 0;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const auto& q = requests[i];
    const auto profile = profile_of(q, i, s, torque_basis, problems);
    const double duration = q.points.back().t;
    const auto steps = static_cast<std::size_t>(std::ceil(duration / s.T - 1e-9));
    for (const model_kind m : {model_kind::uncompensated, model_kind::compensated}) {
      if (!(m == model_kind::uncompensated ? q.uncompensated : q.compensated)) continue;
      cycle_run run;
      run.name = q.name;
      run.model = m;
      run.reactive = q.reactive;
      run.absolute = q.absolute;
      run.speed = q.speed;
      run.from_rest = q.from_rest;
      run.heat_balance = q.heat_balance;
      run.file = q.file;
      run.profile = profile;
      run.duration = static_cast<double>(steps) * s.T;
      samples += steps + 1;
      out.push_back(std::move(run));
      limits.push_back(q.pressure_limit.value_or(c.p_s));
    }
  }
  problems.throw_if_any();
  if (samples > max_large_signal_samples)
    throw_input(
        c.dynamics.where, "dynamics.cycle", fmt::format("{} samples", samples),
        fmt::format("the duty cycles would take {} samples of {} s, more than the {} the large-signal model "
                    "is run for; a larger [dynamics] step or shorter cycles bring them within it",
                    samples, short_number(s.T), max_large_signal_samples));
  if (!ls.enabled) {
    for (auto& run : out)
      run.failure =
          "a duty cycle runs on the large-signal model, and [dynamics.large_signal] has enabled = false";
    return out;
  }
  // Independent runs, each filling its own entry: the results do not depend on the threads.
  run_parallel(out.size(), threads, [&](std::size_t k) {
    auto& run = out[k];
    const auto steps = static_cast<std::size_t>(std::llround(run.duration / s.T));
    // A start at rest: the model's steady state at Ω_0 = 0, the integrator's speed scale kept.
    large_signal::parameters p = ls.params;
    if (run.from_rest) {
      p.speed_scale = std::abs(p.Omega_0);
      p.Omega_0 = 0;
    }
    const bool comp = run.model == model_kind::compensated;
    // A speed command: the model's PI loop of [dynamics.speed_control] follows it, Δω_ref = ω − Ω_0
    // of this run (Ω_0 = 0 from rest).
    std::optional<large_signal::speed_controller> pi;
    if (run.speed) {
      const speed_loop* loop = nullptr;
      for (const auto& l : r.speed_control.loops)
        if (l.model == run.model && l.tuned() && l.stable) loop = &l;
      if (!loop) {
        run.failure = fmt::format(
            "a speed-commanded cycle needs [dynamics.speed_control] with a tuned, stable loop of the {} "
            "model",
            run.model);
        return;
      }
      large_signal::input_profile ref = run.profile;
      for (auto& w : ref.du) w -= p.Omega_0;
      pi = large_signal::speed_controller{loop->pi.K_P, loop->pi.T_i, ref, true};
    }
    run.failure = completed_run(run.abs, steps, [&] {
      run.start = large_signal::operating(p, ls.effects, comp);
      // Absolute commands: the run takes their deviations from this model's starting state.
      if (run.absolute) run.profile = deviations_from(run.profile, run.start, p.lin.M, run.reactive);
      return large_signal::simulate(p, ls.effects, comp, run.profile, s.T, steps, ls.solver, run.reactive,
                                    pi ? &*pi : nullptr);
    });
    if (!run.ran()) return;
    summarise(run, limits[k], ls.effects.charge_circuit && ls.effects.finite_charge, s.K_t);
    run.linear = linear_cycle_of(run, r);
    if (p.prime_mover.active())
      run.engine = summarise_prime_mover(p.prime_mover, run.abs, true, ls.speed_droop_limit);
  });
  return out;
}

}  // namespace hstcad::dynamics
