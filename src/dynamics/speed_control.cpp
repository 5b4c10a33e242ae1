#include "dynamics/speed_control.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "casefile/case_file.hpp"
#include "core/parallel.hpp"
#include "dynamics/discretize.hpp"
#include "dynamics/runs.hpp"

namespace hstcad::dynamics {

namespace {

constexpr double pi = std::numbers::pi;

/// ∠P(jω) continued along ω from ∠P(0) (0 or ±π, by the sign of the DC gain), unwrapped on a log
/// grid of 400 points from ω/1000 [rad].
double continued_phase(const linear_model& lm, double T, double omega) {
  double phase = std::arg(speed_plant(lm, T, omega * 1e-3));
  for (int i = 1; i <= 400; ++i) {
    const double w = omega * std::pow(10.0, -3.0 + 3.0 * i / 400);
    const double next = std::arg(speed_plant(lm, T, w));
    double step = next - std::remainder(phase, 2 * pi);
    step = std::remainder(step, 2 * pi);  // the smallest turn from the last point
    phase += step;
  }
  return phase;
}

}  // namespace

cplx speed_plant(const linear_model& lm, double T, double omega) {
  return frequency_response(lm, 0, lm.B, omega) * std::exp(cplx(0, -omega * T / 2));
}

cplx loop_gain(const linear_model& lm, double T, const pi_gains& g, double omega) {
  const cplx C = g.K_P * (1.0 + 1.0 / (cplx(0, omega) * g.T_i));
  return C * speed_plant(lm, T, omega);
}

pi_gains tune_pi(const linear_model& lm, double T, double crossover, double phase_margin) {
  if (!(crossover > 0) || !std::isfinite(crossover))
    throw std::invalid_argument(fmt::format("a crossover of {:.4g} rad/s is not above zero", crossover));
  const cplx P = speed_plant(lm, T, crossover);
  const double phase = continued_phase(lm, T, crossover);
  const double phi_C = -pi + phase_margin - phase;  // the controller's phase at ω_c
  if (!(phi_C > -pi / 2 && phi_C < 0))
    throw std::invalid_argument(fmt::format(
        "at the crossover {:.4g} rad/s the drive's speed response lags {:.1f}°, so that a phase margin of "
        "{:.1f}° needs the controller's phase at {:.1f}°, which a PI controller gives only between −90° and "
        "0° "
        "(a lag of less than 90°, never a lead); a {} crossover or a {} phase margin can be met",
        crossover, -phase * 180 / pi, phase_margin * 180 / pi, phi_C * 180 / pi,
        phi_C <= -pi / 2 ? "higher" : "lower", phi_C <= -pi / 2 ? "larger" : "smaller"));
  pi_gains g;
  g.T_i = 1 / (crossover * std::tan(-phi_C));
  g.K_P = std::cos(phi_C) / std::abs(P);
  return g;
}

std::optional<double> closed_loop_bandwidth(const linear_model& lm, double T, const pi_gains& g,
                                            double omega_hint) {
  const double level = 1 / std::sqrt(2.0);
  const auto closed = [&](double w) {
    const cplx l = loop_gain(lm, T, g, w);
    return std::abs(l / (1.0 + l));
  };
  double below = omega_hint * 1e-3;
  for (int i = 1; i <= 1200; ++i) {
    const double w = omega_hint * std::pow(10.0, -3.0 + 6.0 * i / 1200);
    if (closed(w) < level) {
      double a = below, b = w;
      for (int k = 0; k < 200 && b - a > 1e-10 * b; ++k) {
        const double m = std::sqrt(a * b);
        (closed(m) < level ? b : a) = m;
      }
      return std::sqrt(a * b);
    }
    below = w;
  }
  return std::nullopt;
}

double crossover_for_bandwidth(const linear_model& lm, double T, double bandwidth, double phase_margin) {
  // The bandwidth a crossover gives, or none where no PI meets the margin there.
  const auto reached = [&](double wc) -> std::optional<double> {
    try {
      return closed_loop_bandwidth(lm, T, tune_pi(lm, T, wc, phase_margin), wc);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
  };
  double lo_bw = std::numeric_limits<double>::infinity(), hi_bw = 0, below = 0;
  for (int i = 0; i <= 240; ++i) {
    const double wc = bandwidth / 30 * std::pow(90.0, i / 240.0);
    const auto bw = reached(wc);
    if (!bw) {
      below = 0;  // a gap: the bracket restarts beyond it
      continue;
    }
    lo_bw = std::min(lo_bw, *bw);
    hi_bw = std::max(hi_bw, *bw);
    if (*bw >= bandwidth && below > 0) {
      double a = below, b = wc;
      for (int k = 0; k < 200 && b - a > 1e-12 * b; ++k) {
        const double m = std::sqrt(a * b);
        const auto at = reached(m);
        (at && *at >= bandwidth ? b : a) = m;
      }
      return b;
    }
    if (*bw < bandwidth) below = wc;
  }
  throw std::invalid_argument(
      hi_bw > 0
          ? fmt::format("no crossover from {:.4g} to {:.4g} rad/s gives a closed-loop bandwidth of {:.4g} "
                        "rad/s with a phase margin of {:.1f}°: the PI loops that meet the margin there "
                        "reach {:.4g} to {:.4g} rad/s{}",
                        bandwidth / 30, 3 * bandwidth, bandwidth, phase_margin * 180 / pi, lo_bw, hi_bw,
                        lo_bw < bandwidth && bandwidth < hi_bw
                            ? ", but pass this one only where the bandwidth jumps (a lightly damped "
                              "resonance lifts the closed loop) or across crossovers no PI tunes"
                            : "")
          : fmt::format("no crossover from {:.4g} to {:.4g} rad/s meets a phase margin of {:.1f}° with a PI "
                        "controller, so no bandwidth of {:.4g} rad/s is reached",
                        bandwidth / 30, 3 * bandwidth, phase_margin * 180 / pi, bandwidth));
}

speed_loop analyse_speed_loop(model_kind model, const linear_model& lm, double T, const pi_gains& g,
                              const std::vector<double>& omega) {
  speed_loop s;
  s.model = model;
  s.pi = g;
  const auto L = [&](double w) { return loop_gain(lm, T, g, w); };
  s.margins = margins_of(L, omega);
  // The sampled closed loop, exactly as it runs: states [x (the model's, scaled), I].
  const discrete_model dm = discretize(lm, T);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  const Eigen::RowVector3d c = Eigen::RowVector3d(1, 0, 0);  // ω, the first state, unscaled (scale 1)
  M.topLeftCorner<3, 3>() = dm.G - g.K_P * dm.H * c;
  M.topRightCorner<3, 1>() = dm.H;
  M.bottomLeftCorner<1, 3>() = -g.K_P * T / g.T_i * c;
  M(3, 3) = 1;
  const Eigen::EigenSolver<Eigen::Matrix4d> es(M);
  s.stable = es.info() == Eigen::Success;
  for (int k = 0; k < 4; ++k) {
    s.closed_loop_poles.push_back(es.eigenvalues()(k));
    s.stable = s.stable && std::abs(es.eigenvalues()(k)) < 1;
  }
  for (std::size_t i = 0; i < omega.size(); ++i) {
    const cplx l = s.margins.L[i];
    const double S = 1 / std::abs(1.0 + l);
    if (S > s.sensitivity_peak) {
      s.sensitivity_peak = S;
      s.sensitivity_peak_frequency = omega[i];
    }
    s.closed_loop.push_back(l / (1.0 + l));
    if (!s.closed_loop_bandwidth && std::abs(s.closed_loop.back()) < std::pow(10.0, -3.0 / 20))
      s.closed_loop_bandwidth = omega[i];
  }
  return s;
}

speed_control_result analyse_speed_control(const speed_control_request& q, const dynamics_result& r) {
  speed_control_result out;
  out.requested = q.present && q.enabled && (q.crossover || q.bandwidth);
  if (!out.requested) return out;
  for (const auto* m : {&r.uncompensated, &r.compensated}) {
    speed_loop loop;
    double crossover = q.crossover.value_or(0);
    try {
      if (q.bandwidth) crossover = crossover_for_bandwidth(m->lm, r.setup.T, *q.bandwidth, q.phase_margin);
      const pi_gains g = tune_pi(m->lm, r.setup.T, crossover, q.phase_margin);
      loop = analyse_speed_loop(m->model, m->lm, r.setup.T, g, r.frequency.omega);
      const cplx P = speed_plant(m->lm, r.setup.T, crossover);
      loop.plant_gain_at_crossover = std::abs(P);
      loop.plant_phase_at_crossover = continued_phase(m->lm, r.setup.T, crossover);
    } catch (const std::invalid_argument& e) {
      loop.model = m->model;
      loop.failure = e.what();
    }
    loop.crossover_target = crossover;
    loop.bandwidth_target = q.bandwidth;
    loop.phase_margin_target = q.phase_margin;
    out.loops.push_back(std::move(loop));
  }
  return out;
}

namespace {

/// The run on the linear model: x_k+1 = G·x_k + H·Δu_k + Q·ΔM (eq. 4.36) in deviations from the
/// operating point, with the PI's Δu_k = K_P·e_k + I_k, e_k = Δω_ref − x_k[0] (no clamp: the linear
/// model has no range), or Δu = 0 open loop.
void linear_speed_run(speed_control_run& run, const linear_model& lm, double T, std::size_t steps,
                      const pi_gains& g) {
  const discrete_model dm = discretize(lm, T);
  vec3 x = vec3::Zero();
  double integral = 0;
  run.linear_speed.assign(1, 0.0);
  run.linear_speed.reserve(steps + 1);
  run.linear_peak_error = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double e = run.d_reference - x(0);
    const double du = run.controlled ? g.K_P * e + integral : 0.0;
    if (run.controlled) integral += g.K_P * T / g.T_i * e;
    x = dm.G * x + dm.H * du + dm.Q * run.d_torque;
    run.linear_speed.push_back(x(0));
    run.linear_peak_error = std::max(run.linear_peak_error, std::abs(run.d_reference - x(0)));
  }
  run.linear_final_error = run.d_reference - x(0);
}

}  // namespace

void run_speed_control(dynamics_result& r, unsigned threads, double load_share, double speed_share) {
  auto& sc = r.speed_control;
  const auto& ls = r.large_signal;
  if (!sc.requested || !ls.enabled) return;
  const auto& p = ls.params;
  std::vector<speed_control_run> runs;
  std::vector<pi_gains> gains;
  double crossover = std::numeric_limits<double>::infinity();  // the slowest loop sets the runs' length
  for (const auto& loop : sc.loops) {
    if (!loop.tuned() || !loop.stable) continue;
    crossover = std::min(crossover, loop.crossover_target);
    for (const auto& [name, controlled, dM, dw] :
         {std::tuple{"load step, open loop", false, load_share * p.lin.M, 0.0},
          std::tuple{"load step, PI", true, load_share * p.lin.M, 0.0},
          std::tuple{"speed step, PI", true, 0.0, speed_share * p.Omega_0}}) {
      speed_control_run run;
      run.name = name;
      run.model = loop.model;
      run.controlled = controlled;
      run.d_torque = dM;
      run.d_reference = dw;
      runs.push_back(std::move(run));
      gains.push_back(loop.pi);
    }
  }
  if (runs.empty()) return;
  sc.duration = std::max(1.0, round_up_125(20 / crossover));
  const auto steps = static_cast<std::size_t>(std::llround(sc.duration / r.setup.T));
  run_parallel(runs.size(), threads, [&](std::size_t k) {
    auto& run = runs[k];
    const large_signal::speed_controller controller{
        gains[k].K_P, gains[k].T_i, large_signal::input_profile::step(run.d_reference, 0), true};
    run.failure = completed_run(run.abs, steps, [&] {
      return large_signal::simulate(p, ls.effects, run.model == model_kind::compensated,
                                    large_signal::input_profile::step(0, run.d_torque), r.setup.T, steps,
                                    ls.solver, false, run.controlled ? &controller : nullptr);
    });
    linear_speed_run(run, run.model == model_kind::compensated ? r.compensated.lm : r.uncompensated.lm,
                     r.setup.T, steps, gains[k]);
    if (!run.ran()) return;
    const double ref = p.Omega_0 + run.d_reference;
    run.final_error = ref - run.abs.omega.back();
    for (std::size_t i = 1; i < run.abs.omega.size(); ++i) {
      run.peak_error = std::max(run.peak_error, std::abs(ref - run.abs.omega[i]));
      const double u = run.abs.u[i];
      const bool at_limit = p.U_max > 0 && (u >= p.U_max * (1 - 1e-12) || u <= -p.U_max * (1 - 1e-12) ||
                                            (!ls.effects.over_centre && u <= 0));
      run.saturated_time += at_limit ? r.setup.T : 0.0;
    }
  });
  sc.runs = std::move(runs);
}

}  // namespace hstcad::dynamics
