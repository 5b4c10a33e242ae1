// Closed-loop speed control (issue 23, item 2; thesis §VI, conclusion iv: "If the deviation in the
// motor speed is not tolerable, then by means of the closed loop control it may be reduced or
// completely overcome"). A discrete PI controller on the motor speed, sampled at the [dynamics]
// step T, sets the pump's control current:
//
//   e_k = ω_ref,k − ω_k,   u_k = u_0 + K_P·e_k + I_k,   I_k+1 = I_k + K_P·T/T_i·e_k
//
// with u_k held over the step (zero-order hold) and clamped to the pump's range; the integral
// stops where the clamp holds u and e drives it further (conditional integration, the anti-windup).
// It is tuned on the linear model (eq. 4.22 / 4.27, or the charged layout's Jacobian) for a stated
// crossover ω_c and phase margin φ_m of the loop L(s) = C(s)·G(s)·e^{−sT/2}, with C(s) =
// K_P·(1 + 1/(T_i·s)) and G(s) = ω_m/u; e^{−sT/2} is the hold's delay. docs/dynamics.md §11.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dynamics/frequency.hpp"
#include "dynamics/large_signal.hpp"
#include "dynamics/model.hpp"
#include "dynamics/model_kind.hpp"

namespace hstcad {
struct speed_control_request;
}

namespace hstcad::dynamics {

struct dynamics_result;

/// The PI controller's gains.
struct pi_gains {
  double K_P = 0;  ///< proportional gain [A/(rad/s)] = [A*s/rad]
  double T_i = 0;  ///< integral time [s]
};

/// The speed loop of one model, tuned and analysed.
struct speed_loop {
  model_kind model = model_kind::uncompensated;
  double crossover_target = 0;             ///< ω_c asked for, or found for the bandwidth asked for [rad/s]
  std::optional<double> bandwidth_target;  ///< ω_b asked for, when the case gives a bandwidth [rad/s]
  double phase_margin_target = 0;          ///< φ_m asked for [rad]
  std::string failure;                     ///< why no PI meets the target; empty when one does
  pi_gains pi;
  /// The plant at ω_c: |G·e^{−sT/2}| [rad/(s*A)] and its phase [rad], from which the gains follow.
  double plant_gain_at_crossover = 0, plant_phase_at_crossover = 0;
  loop_margins margins;                         ///< of L(jω) on the grid
  double sensitivity_peak = 0;                  ///< M_s = max |1/(1 + L)| [-]
  double sensitivity_peak_frequency = 0;        ///< where it is [rad/s]
  std::optional<double> closed_loop_bandwidth;  ///< where |L/(1 + L)| first falls 3 dB below 1 [rad/s]
  std::vector<cplx> closed_loop;                ///< T(jω) = L/(1 + L) on the grid
  /// The sampled loop as it runs: the plant's zero-order-hold model (eq. 4.33–4.36) with the PI of
  /// the header, x_k+1 = G·x_k + H·u_k, u_k = K_P·e_k + I_k, I_k+1 = I_k + K_P·T/T_i·e_k; its four
  /// poles z [-] and whether every one lies inside the unit circle. The margins of L can look
  /// good at ω_c while a lightly damped resonance crosses |L| = 1 again: this is what decides.
  std::vector<cplx> closed_loop_poles;
  bool stable = false;
  bool tuned() const { return failure.empty(); }
};

/// The PI gains that give the loop with plant P(jω) = G(jω)·e^{−jωT/2} the crossover ω_c and the
/// phase margin φ_m: with φ = ∠P(jω_c) (continued from ∠P(0) = 0 for a plant of positive DC gain),
/// the controller's phase there must be φ_C = −π + φ_m − φ, which a PI gives in (−π/2, 0):
/// T_i = 1/(ω_c·tan(−φ_C)), K_P = cos(φ_C)/|P(jω_c)|. Throws std::invalid_argument, saying why,
/// when φ_C lies outside that range (the plant lags too much at ω_c for the margin, or leads).
pi_gains tune_pi(const linear_model& lm, double T, double crossover, double phase_margin);

/// The −3 dB bandwidth of the closed loop L/(1 + L) of `lm` with the PI `g` at step T: the first ω
/// from ω_hint/1000 up at which |T(jω)| falls to 1/√2, refined by bisection to 1e-10 of itself; none
/// below 1000·ω_hint [rad/s].
std::optional<double> closed_loop_bandwidth(const linear_model& lm, double T, const pi_gains& g,
                                            double omega_hint);

/// The crossover ω_c whose tuned PI (tune_pi, phase margin φ_m) gives the closed loop the bandwidth
/// ω_b: the lowest ω_c of a log grid from ω_b/30 to 3·ω_b at which the bandwidth reaches ω_b, refined
/// by bisection. Throws std::invalid_argument, with the bandwidths a PI reaches, when none does.
double crossover_for_bandwidth(const linear_model& lm, double T, double bandwidth, double phase_margin);

/// The loop of `lm` with the PI `g` at step T on the grid `omega` [rad/s]: its margins, the
/// sensitivity peak and the closed loop's response and bandwidth.
speed_loop analyse_speed_loop(model_kind model, const linear_model& lm, double T, const pi_gains& g,
                              const std::vector<double>& omega);

/// One run of a speed loop on the large-signal model: a load step with and without the PI, and a
/// speed command step with it, each from the operating state.
struct speed_control_run {
  std::string name;  ///< "load step, open loop", "load step, PI", "speed step, PI"
  model_kind model = model_kind::uncompensated;
  bool controlled = false;    ///< the PI closes the loop
  double d_torque = 0;        ///< the load step [N*m]
  double d_reference = 0;     ///< the speed command's step [rad/s]
  std::string failure;        ///< why the run could not be made; empty when it was
  large_signal::run abs;      ///< the samples (with the current u) and first times
  double final_error = 0;     ///< ω_ref − ω at the end: the steady droop [rad/s]
  double peak_error = 0;      ///< the largest |ω_ref − ω| after the step [rad/s]
  double saturated_time = 0;  ///< the time the current spent at a limit of the pump's range [s]
  /// The same run on the linear model (eq. 4.36 with the PI, no clamp): its speed deviation ω − Ω_0
  /// at each sample [rad/s], and its final and peak speed error as above.
  std::vector<double> linear_speed;
  double linear_final_error = 0, linear_peak_error = 0;
  bool ran() const { return failure.empty(); }
};

/// The speed loops of a case's [dynamics.speed_control], one per model, on the frequency grid.
struct speed_control_result {
  bool requested = false;         ///< the case has the table and it is enabled
  std::vector<speed_loop> loops;  ///< uncompensated, compensated
  double duration = 0;            ///< of each run: 20/ω_c rounded up to 1, 2, 5 × 10ᵏ s, at least 1 s [s]
  std::vector<speed_control_run> runs;  ///< three per stable loop, in the loops' order
};

/// The runs of every tuned and stable loop of r.speed_control on the large-signal model set up in
/// r.large_signal (a load step of `load_share`·M, a speed step of `speed_share`·Ω_0), in place; the
/// runs are spread over `threads` threads (0: every core).
void run_speed_control(dynamics_result& r, unsigned threads = 1, double load_share = 0.2,
                       double speed_share = 0.1);

/// Tunes and analyses both models' loops for the case's target: the linear models and the grid of
/// `r` (r.uncompensated, r.compensated, r.frequency.omega), its step r.setup.T. A target no PI
/// meets is the loop's `failure`.
speed_control_result analyse_speed_control(const speed_control_request& q, const dynamics_result& r);

/// G(jω) = ω_m/u of the linear model times the hold's e^{−jωT/2} [rad/(s*A)].
cplx speed_plant(const linear_model& lm, double T, double omega);

/// L(jω) = K_P·(1 + 1/(jω·T_i))·G(jω)·e^{−jωT/2}, the loop of `lm` with the PI `g` [-].
cplx loop_gain(const linear_model& lm, double T, const pi_gains& g, double omega);

}  // namespace hstcad::dynamics
