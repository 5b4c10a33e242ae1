// The prime mover over a run; see prime_mover.hpp and docs/dynamics.md §12.
#include "dynamics/prime_mover.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "dynamics/runs.hpp"

namespace hstcad::dynamics {

std::string kind_name(const large_signal::prime_mover& m) {
  switch (m.type) {
    case large_signal::prime_mover::kind::electric:
      return "electric";
    case large_signal::prime_mover::kind::diesel:
      return "diesel";
    case large_signal::prime_mover::kind::constant_speed:
      break;
  }
  return "constant_speed";
}

std::vector<prime_mover_run> prime_mover_runs(const dynamics_result& r) {
  std::vector<prime_mover_run> out;
  for (const auto& run : r.large_signal.runs)
    if (run.ran() && run.engine) out.push_back({false, &run.name, run.model, &run.abs, &*run.engine});
  for (const auto& c : r.cycles)
    if (c.ran() && c.engine) out.push_back({true, &c.name, c.model, &c.abs, &*c.engine});
  return out;
}

prime_mover_summary summarise_prime_mover(const large_signal::prime_mover& m, const large_signal::run& a,
                                          bool cycle, std::optional<double> droop_limit) {
  prime_mover_summary s;
  const auto& w = a.omega_e;
  const auto& T = a.T_e;
  if (w.empty()) return s;
  const double dt = a.T;
  s.omega_0 = w.front();
  s.torque_0 = T.front();
  s.omega_min = *std::min_element(w.begin(), w.end());
  s.omega_max = *std::max_element(w.begin(), w.end());
  s.torque_final = T.back();
  double sq = 0;
  const bool diesel = m.type == large_signal::prime_mover::kind::diesel;
  for (std::size_t k = 0; k < w.size(); ++k) {
    // Trapezoidal weights: half a step at each end.
    const double h = (k == 0 || k + 1 == w.size()) ? dt / 2 : dt;
    s.torque_peak = std::max(s.torque_peak, std::abs(T[k]));
    s.power_peak = std::max(s.power_peak, T[k] * w[k]);
    sq += h * T[k] * T[k];
    const bool over = diesel ? w[k] < m.rated_speed && T[k] > 0 : T[k] > m.rated_torque;
    if (over) s.time_over_rating += h;
    if (a.anti_stall[k] < 1) s.time_anti_stall += h;
  }
  const double length = dt * static_cast<double>(w.size() - 1);
  s.torque_rms = length > 0 ? std::sqrt(sq / length) : std::abs(T.front());
  s.first_stall = a.first_stall;
  s.droop = s.omega_0 > 0 ? 1 - s.omega_min / s.omega_0 : 0.0;
  s.overloaded = (cycle ? s.torque_rms : s.torque_final) > m.rated_torque;
  s.droop_exceeded = droop_limit && s.droop > *droop_limit;
  s.E_engine = a.E_engine;
  s.E_pumps = a.E_engine_load;
  s.dE_kinetic = a.dE_engine_kinetic;
  s.residual = a.engine_residual;
  return s;
}

}  // namespace hstcad::dynamics
