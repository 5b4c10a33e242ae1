// The simulation stage as a whole (thesis §4.3, HSTSIM): both models of one design, their poles
// and damping, and every step scenario run on each model with the relief valve, measured.
#pragma once

#include <array>
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/cycles.hpp"
#include "dynamics/frequency.hpp"
#include "dynamics/large_signal_runs.hpp"
#include "dynamics/limits.hpp"
#include "dynamics/metrics.hpp"
#include "dynamics/model_kind.hpp"
#include "dynamics/parameters.hpp"
#include "dynamics/simulate.hpp"
#include "dynamics/speed_control.hpp"
#include "dynamics/thermal.hpp"

namespace hstcad::dynamics {

/// One of the two models with its modal analysis.
struct model_analysis {
  model_kind model = model_kind::uncompensated;
  linear_model lm;
  discrete_model dm;
  std::array<std::complex<double>, 3> eigenvalues{};  ///< sorted by real part, slowest first [1/s]
  bool oscillatory = false;                           ///< has a complex pair
  std::optional<double> omega_n;                      ///< natural frequency of the dominant pair [rad/s]
  std::optional<double> zeta;                         ///< its damping ratio [-]
  appendix_b_estimate estimate;                       ///< eq. B.9/B.10 (τ_p neglected)
};

/// The absolute series of a linear trajectory against the hardware's limits, the control current
/// being u_0 + du(t) of the model's operating point (a step's constant, a cycle's profile).
std::vector<limit_crossing> check_limits(const trajectory& tr, model_kind model, const dynamics_setup& s,
                                         const std::vector<double>& du);

struct run_result {
  std::string name;  ///< scenario name
  model_kind model = model_kind::uncompensated;
  double du = 0;                ///< current step [A]
  double dm = 0;                ///< torque step [N*m]
  bool reactive = false;        ///< the torque step opposes the motion (the large-signal model's)
  double duration = 0;          ///< [s]
  bool duration_given = false;  ///< the scenario (or the caller) fixed it; else chosen to settle
  trajectory tr;
  vec3 x_ss = vec3::Zero();  ///< linear steady state −A⁻¹(B·u + C·m)
  signal_metrics speed, pressure, flow;
  std::vector<limit_crossing> limits;  ///< in order of first crossing
  /// For a run that ends unsettled: the duration that would settle it (a doubling of the run
  /// up to the duration cap), none when even the cap does not [s].
  std::optional<double> settles_within;
  /// For a run clipped per step (clip_method::per_step) that opened the valve: the same run with
  /// the exact clip, its final speed deviation [rad/s] and relief energy [J], to show how far the
  /// step-size-dependent clip is off.
  std::optional<double> exact_clip_final_speed, exact_clip_relief_energy;
  bool settled() const;  ///< every state settled (a negligible state counts as settled)
};

struct dynamics_result {
  dynamics_setup setup;
  model_analysis uncompensated, compensated;
  std::vector<run_result> runs;
  double duration_cap = 0;  ///< longest run a default duration may grow to [s]
  /// The worst speed overshoot of the current steps (Δm = 0) among the settled runs that crossed
  /// no limit, per model and over both: the figure of index.csv and the comparison [%].
  std::optional<double> worst_overshoot_uncompensated, worst_overshoot_compensated, worst_overshoot;
  /// Samples per period of the fastest oscillation, 2π/(ω_d·T); none without a complex pole [-].
  std::optional<double> samples_per_period;
  /// The linear model at any K_p: eq. 4.22 / 4.27, or the charged layout's Jacobian.
  linear_family linear;
  frequency_result frequency;          ///< Bode responses, the compensation loop and the K_p chart
  large_signal_result large_signal;    ///< every run again on the large-signal model (issue 10)
  std::vector<cycle_run> cycles;       ///< the case's duty cycles on the large-signal model (issue 23)
  speed_control_result speed_control;  ///< the PI speed loops of [dynamics.speed_control] (issue 23)
  thermal_result thermal;              ///< the heat balance of [thermal] (issue 23, item 4)
};

/// A run as the largest-relief-energy figure sees it.
struct run_relief_energy {
  std::string name;  ///< the scenario
  model_kind model = model_kind::uncompensated;
  double energy = 0;          ///< E of eq. 4.40, or ∫Δp·Q_relief dt of a large-signal run [J]
  bool within_limits = true;  ///< the run crossed none of the linear model's limits
};

/// The largest relief energy over `runs`, counting only those within the linear model's limits:
/// beyond them the linear response, and so its relief energy, is not physical. None when no run
/// counts. The runs left out are appended to `excluded` (when given) as "scenario (model)", joined
/// by "; ". The one definition behind index.csv's max_relief_energy_j and
/// max_relief_energy_large_signal_j, the comparison's worst_relief_energy and an exploration's
/// relief-energy criteria (issue 24).
std::optional<double> largest_relief_energy(const std::vector<run_relief_energy>& runs,
                                            std::string* excluded = nullptr);

/// The linear runs of `r` as that figure sees them: all, or those `keep` selects.
std::vector<run_relief_energy> linear_relief_energies(
    const dynamics_result& r, const std::function<bool(const run_result&)>& keep = {});

/// The completed large-signal runs of `r` as that figure sees them (within limits: the
/// large-signal model has none): all, or those `keep` selects.
std::vector<run_relief_energy> large_signal_relief_energies(
    const dynamics_result& r, const std::function<bool(const large_signal_run&)>& keep = {});

/// Frees the samples of every run (the linear trajectories, the large-signal series) and keeps
/// what is computed from them: metrics, energies, limits, effects. For a case whose dossier is
/// written and whose figures are still wanted (an exploration's top alternatives, issue 25).
void drop_samples(dynamics_result& r);

/// The round-off level of each state [SI]: a state whose largest excursion stays below it has
/// not responded (the uncompensated pump flow after a torque step).
vec3 negligible_levels(const dynamics_setup& s);

/// The modal analysis of a continuous model (eigenvalues of A computed on the scaled matrix).
model_analysis analyse(model_kind model, const linear_model& lm, const hst_parameters& p, double T);

/// A step size T given outside the case file, with the words its messages and the parameter table
/// use for it: the caller's ("--step", given in "command line"), not the model's (issue 24).
struct step_override {
  double T = 0;          ///< [s]
  std::string field;     ///< its name in a message, "--step"
  std::string given_in;  ///< where it was given: the message's place and the parameter table's source
};

/// Derives the parameters, builds and discretises both models and runs every scenario of the case
/// (or the default ones). `step` overrides the case's step size; `duration` fixes the length of
/// the runs whose scenario gives none (chosen to settle otherwise, see settle_duration). Throws
/// input_error for a step size not below the fastest time constant, a step outside what the
/// pump and the load can mean, a run longer than 1e7 steps or runs of more than 2e7 in all.
/// The large-signal runs are spread over `threads` threads (0: every core; run_large_signal).
dynamics_result run_dynamics(const case_file& c, const design::design& d, const losses::loss_table& t,
                             const std::optional<step_override>& step = std::nullopt,
                             std::optional<double> duration = std::nullopt, unsigned threads = 1);

/// The first duration tried for a run whose scenario gives none: six time constants of the
/// slowest mode of the models run, 6/min|Re λ| (its envelope has decayed to e⁻⁶ = 0.25 %, a margin
/// of 8 over the 2 % band for modes whose amplitude exceeds the step's), rounded up to 1, 2 or
/// 5 × 10ᵏ s and at least 100 steps T. A run that has not settled by then is doubled (see
/// run_dynamics) up to `cap` [s].
double settle_duration(const std::vector<const model_analysis*>& models, double T, double cap);

/// The smallest of 1, 2, 5 × 10ᵏ not below x (x > 0).
double round_up_125(double x);

/// The longest a default duration may grow to: 1e6 steps of T (25 MB of samples per run; the
/// five default scenarios on both models then stay within half the 2e7-step total) and never
/// more than 3600 s, the longest duration a scenario may give [s].
double duration_cap(double T);

}  // namespace hstcad::dynamics
