// The step-response recurrence (eq. 4.36) with the relief valve of §4.3.4, in two forms:
// - per step (the thesis's): after each step, if the absolute pressure P_0 + p exceeds the
//   setting, p is held at the setting, the sample counts as open, and the dissipated energy
//   E = ∫ P_set·(q_p − D_m/η_v·ω_m) dt (eq. 4.39–4.40) is integrated over the open samples by the
//   trapezoid rule. The result depends on the step size: the clip acts once a step, after the
//   pressure has overshot the setting for a whole step (docs/dynamics.md §5.4).
// - exact: the instants the valve opens (p reaches the setting) and closes (the flow it passes
//   falls to zero) are located inside the step, and between them the system is integrated
//   exactly, the closed one by eq. 4.33–4.35, the open one as the reduced system with p held at
//   the setting, whose relief flow and energy are states of the same exponential. A run then
//   converges with the step size: the samples are the exact solution of the clipped model.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/discretize.hpp"

namespace hstcad::dynamics {

/// How a linear run clips the pressure at the relief setting.
enum class clip_method {
  exact,     ///< events located inside the step, the clipped system integrated exactly (default)
  per_step,  ///< the thesis's §4.3.4: p = min(p, p_max) after each step (reproduces its figures)
};
std::string to_string(clip_method c);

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

/// The exact clip: the same run as `simulate` but with the valve's opening and closing located
/// inside the step and the clipped system integrated exactly (the header's second form). `lm`
/// is the continuous model `dm` was discretised from. While open, the valve passes the flow that
/// holds p at the setting, q_r = ṗ/a_pq with ṗ the unclipped rate at p = p_max and a_pq = A(1,2)
/// the pressure's gain from the pump flow (β_e/V): q_p − D_m/η_v·ω_m for eq. 4.22 / 4.27, as eq.
/// 4.39 has it, and with the leakage at the setting for a model that has one. E = ∫ P_set·q_r dt.
void simulate_exact_clip(const linear_model& lm, const discrete_model& dm, double u, double m,
                         std::size_t steps, const relief_valve& rv, trajectory& out);

}  // namespace hstcad::dynamics
