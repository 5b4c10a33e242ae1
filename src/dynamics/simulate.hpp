// The step-response recurrence (eq. 4.36) with the relief valve of §4.3.4: after each step, if
// the absolute pressure P_0 + p exceeds the setting, p is held at the setting, the sample counts
// as open, and the dissipated energy E = ∫ P_set·(q_p − D_m/η_v·ω_m) dt (eq. 4.39–4.40) is
// integrated over the open samples by the trapezoid rule.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "dynamics/discretize.hpp"

namespace hstcad::dynamics {

/// The relief valve as the simulation sees it.
struct relief_valve {
  double P_set = 0;           ///< setting, absolute as P_0 [Pa]
  double P_0 = 0;             ///< operating-point pressure the deviations are taken from [Pa]
  double D_m_over_eta_v = 0;  ///< useful-flow factor of eq. 4.39 [m3/rad]
};

/// Deviations after a step at t = 0 from x = 0, sampled at t_k = k·T, k = 0..steps.
struct trajectory {
  double T = 0;                     ///< [s]
  std::vector<double> w, p, q;      ///< ω_m [rad/s], p_i [Pa], q_p [m3/s]; steps + 1 samples each
  std::vector<unsigned char> open;  ///< 1 where the relief valve held the pressure
  double relief_energy = 0;         ///< E of eq. 4.40 [J]
  double relief_open_time = 0;      ///< number of open samples × T [s]
};

/// Runs `steps` steps of eq. 4.36 with constant u [A] and m [N*m].
trajectory simulate(const discrete_model& dm, double u, double m, std::size_t steps,
                    const std::optional<relief_valve>& rv);

/// The same into `out`, reusing its vectors' storage: for repeated runs (sweeps, long runs)
/// where allocating and first touching fresh memory would cost more than the recurrence.
void simulate(const discrete_model& dm, double u, double m, std::size_t steps,
              const std::optional<relief_valve>& rv, trajectory& out);

}  // namespace hstcad::dynamics
