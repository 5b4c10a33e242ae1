// The frequency response of the linear HST models and the pressure-compensation design chart.
//
// For each model (eq. 4.22 without, eq. 4.27 with compensation) and each transfer function
//   speed_per_current     ω_m/u   [rad/s per A]      G = e₁ᵀ·(jωI − A)⁻¹·B
//   pressure_per_current  p_i/u   [Pa per A]         G = e₂ᵀ·(jωI − A)⁻¹·B
//   speed_per_torque      ω_m/m   [rad/s per N·m]    G = e₁ᵀ·(jωI − A)⁻¹·C
// computed exactly from A, B, C (no fitting, no simulation), with
//   DC gain      G(0) = −eᵀ·A⁻¹·b (the steady state of a unit step)
//   bandwidth    the first ω where |G| falls 3 dB below |G(0)| (ω_m/u; none where G(0) = 0)
//   resonance    M_r = max|G|/|G(0)| in dB and its frequency, where the maximum lies above ω → 0
//                (none when |G| only falls); where G(0) = 0 (the torque on the uncompensated
//                speed) M_r is none and the frequency is that of the largest |G|
// and the ZOH model's response G_d(e^{jωT}) = eᵀ·(e^{jωT}I − G)⁻¹·H up to the Nyquist frequency
// π/T, which shows whether the step size T is fine enough.
//
// The compensation loop: with eq. 4.25 as corrected, the pump delivers q_p = q̃ − K_p·K_q·p_i,
// where q̃ follows the control current through the lag τ_p alone. Breaking the loop at the
// feedback K_p·K_q·p_i gives the return ratio
//   L(s) = K_p·K_q·P(s),  P(s) = e₂ᵀ·(sI − A₂)⁻¹·[0, β_e/V]ᵀ,  A₂ = [[−B/J, D_m·η_m/J], [−D_m·β_e/(V·η_v),
//   0]]
// (the (ω_m, p_i) block of eq. 4.22 driven by the pump flow), and 1 + L(s) = 0 is the
// compensated pair's characteristic equation of eq. B.9/B.10. Its phase margin is read where
// |L| = 1, as the angular distance of ∠L (wrapped into (−180°, 180°]) from −180°, 180° − |∠L|;
// its gain margin, −20·log₁₀|L|, where the unwrapped ∠L crosses −180° (never, for this L: a zero
// over a second-order denominator keeps the phase above −180°).
//
// The K_p chart: for K_p from 0 to well past the chosen value, the compensated model's poles, its
// dominant damping ratio, the steady speed droop under a load step Δω_ss/Δm (thesis conclusion
// iii) and the peak pressure deviation of a +10 % U_m step (linear, without the relief valve).
#pragma once

#include <array>
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/discretize.hpp"
#include "dynamics/model_kind.hpp"
#include "dynamics/parameters.hpp"

namespace hstcad::dynamics {

using cplx = std::complex<double>;

/// eᵀ·(jωI − A)⁻¹·b for state k (0 ω_m, 1 p_i, 2 q_p) and input column b, at ω [rad/s].
cplx frequency_response(const linear_model& lm, int k, const vec3& b, double omega);

/// eᵀ·(e^{jωT}I − G)⁻¹·h of the discrete model for state k and input column h.
cplx discrete_response(const discrete_model& dm, int k, const vec3& h, double omega);

struct transfer_function {
  std::string name;                 ///< "speed_per_current", "pressure_per_current" or "speed_per_torque"
  std::string unit;                 ///< SI unit of the gain, e.g. "rad/(s*A)"
  double dc_gain = 0;               ///< G(0) [unit]
  std::optional<double> bandwidth;  ///< [rad/s]
  std::optional<double> phase_at_bandwidth_deg;
  std::optional<double> resonant_peak_db;
  std::optional<double> resonant_frequency;  ///< [rad/s]
  std::vector<cplx> G;                       ///< on the grid
  std::vector<cplx> G_discrete;              ///< on the grid up to π/T; empty beyond
};

/// Margins of the compensation loop's return ratio L(jω).
struct loop_margins {
  std::optional<double> gain_margin_db, phase_crossover;   ///< where ∠L = −180° [dB], [rad/s]
  std::optional<double> phase_margin_deg, gain_crossover;  ///< where |L| = 1 [°], [rad/s]
  std::vector<cplx> L;                                     ///< on the grid
};

struct model_frequency {
  model_kind model = model_kind::uncompensated;
  std::vector<transfer_function> tfs;
};

struct kp_point {
  double K_p = 0;             ///< [rad/Pa]
  std::array<cplx, 3> poles;  ///< [1/s], sorted by real part, slowest first
  double zeta = 1;            ///< of the complex pair; 1 when every pole is real [-]
  double droop = 0;           ///< steady Δω_m per N·m of load step [rad/(s*N*m)], negative
  double peak_pressure = 0;   ///< largest p_i deviation of a +10 % U_m step, linear [Pa]
};

struct kp_chart {
  std::vector<kp_point> points;  ///< K_p ascending, the chosen one included
  double chosen = 0;             ///< the case's K_p [rad/Pa]
  double target_damping = 0;     ///< the case's target, or 0.7 where K_p was given [-]
  bool target_given = false;
  std::optional<double> band_from, band_to;  ///< K_p range with ζ ≥ target [rad/Pa]
};

struct frequency_result {
  std::vector<double> omega;  ///< the log grid [rad/s]
  double nyquist = 0;         ///< π/T [rad/s]
  model_frequency uncompensated, compensated;
  loop_margins loop;
  kp_chart chart;
};

/// The transfer function of state k (0 ω_m, 1 p_i) per input (the current's column B, or with
/// `torque` the torque's C) on the grid `omega` [rad/s], with its figures; the discrete response
/// on the grid points up to `nyquist` [rad/s].
transfer_function analyse_transfer(std::string name, std::string unit, const linear_model& lm,
                                   const discrete_model& dm, int k, bool torque,
                                   const std::vector<double>& omega, double nyquist);

/// The gain and phase margins of a return ratio L(jω) on the grid `omega` [rad/s]: where |L| = 1
/// (refined by bisection) and where its phase, unwrapped along the grid, crosses −180°.
loop_margins margins_of(const std::function<cplx(double)>& loop, const std::vector<double>& omega);

/// The log grid: 400 points from a decade below the slowest pole's |λ| to a decade above the
/// fastest's, and never past π/T.
std::vector<double> frequency_grid(const std::vector<const linear_model*>& models, double T);

/// Everything above for one design's parameters and step size, on the models of `fam` (the
/// thesis's eq. 4.22/4.27, or the charged layout's Jacobian: then the loop's L(s) is
/// det(sI − A_c)/det(sI − A_u) − 1, the same function in any coordinates). `U_m` is the basis of
/// the chart's +10 % step [A].
frequency_result analyse_frequency(const hst_parameters& p, const linear_family& fam, double T, double U_m,
                                   std::optional<double> target_zeta);

/// The compensated model's steady speed droop per N·m of load step at K_p [rad/(s*N*m)].
double kp_droop(const linear_family& fam, double K_p);

/// The eigenvalues of A (computed on the scaled matrix), slowest first [1/s].
std::array<cplx, 3> sorted_eigenvalues(const mat3& A);

/// ζ of the complex pair of three poles, 1 when all are real.
double pair_damping(const std::array<cplx, 3>& poles);

/// K_p tuned on a model family for the dominant pair's damping ζ (the charged layout's Jacobian,
/// where eq. B.9/B.10 do not hold: the laminar leakage damps the pair).
struct kp_tune_result {
  double K_p = 0;        ///< [rad/Pa]
  double zeta = 0;       ///< the damping there [-]
  bool reached = false;  ///< ζ reached the target; else K_p gives the largest ζ searched
};

/// The smallest K_p in [0, K_hi] whose compensated model has ζ ≥ `zeta` (1 when every pole is
/// real): 120 points, the crossing refined by bisection to 1e-9 of K_hi; where none does, the
/// point of the largest ζ. Points where the family cannot be taken are skipped.
kp_tune_result tune_K_p_on(const linear_family& fam, double zeta, double K_hi);

}  // namespace hstcad::dynamics
