// The simulation stage as a whole (thesis §4.3, HSTSIM): both models of one design, their poles
// and damping, and every step scenario run on each model with the relief valve, measured.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/metrics.hpp"
#include "dynamics/parameters.hpp"
#include "dynamics/simulate.hpp"

namespace hstcad::dynamics {

/// One of the two models with its modal analysis.
struct model_analysis {
  std::string name;  ///< "uncompensated" or "compensated"
  linear_model lm;
  discrete_model dm;
  std::array<std::complex<double>, 3> eigenvalues{};  ///< sorted by real part, slowest first [1/s]
  bool oscillatory = false;            ///< has a complex pair
  std::optional<double> omega_n;       ///< natural frequency of the dominant pair [rad/s]
  std::optional<double> zeta;          ///< its damping ratio [-]
  appendix_b_estimate estimate;        ///< eq. B.9/B.10 (τ_p neglected)
};

struct run_result {
  std::string name;   ///< scenario name
  std::string model;  ///< "uncompensated" or "compensated"
  double du = 0;      ///< current step [A]
  double dm = 0;      ///< torque step [N*m]
  double duration = 0;  ///< [s]
  trajectory tr;
  vec3 x_ss = vec3::Zero();  ///< linear steady state −A⁻¹(B·u + C·m)
  signal_metrics speed, pressure, flow;
};

struct dynamics_result {
  dynamics_setup setup;
  model_analysis uncompensated, compensated;
  std::vector<run_result> runs;
};

/// The modal analysis of a continuous model (eigenvalues of A computed on the scaled matrix).
model_analysis analyse(std::string name, const linear_model& lm, const hst_parameters& p, double T);

/// Derives the parameters, builds and discretises both models and runs every scenario of the case
/// (or the default ones). `step` overrides the case's step size; `duration` the length of the runs
/// whose scenario gives none (default_duration otherwise). Throws input_error for a step
/// size not below the fastest time constant or a run longer than 1e7 steps.
dynamics_result run_dynamics(const case_file& c, const design::design& d, const losses::loss_table& t,
                             std::optional<double> step = std::nullopt,
                             std::optional<double> duration = std::nullopt);

/// The length of a run whose scenario gives none: 3 s for a slow pump control (τ_p ≥ 0.2 s),
/// else 1 s, the time spans of the thesis's Fig. 5.2–5.18 [s].
double default_duration(const hst_parameters& p);

}  // namespace hstcad::dynamics
