// The large-signal model of the closed PVMF circuit (issue 10): the drive as it behaves at its
// limits, with the thesis's linear model (§4.1.4–4.1.5) as its linearisation. See
// docs/dynamics.md §9 for every equation; in short, with gauge pressures g_A, g_B of the two
// main lines, Δp = g_A − g_B:
//
//   J·ω̇   = D_m·η_m·Δp − B·ω − M_a − M_c·s(ω)                 eq. 4.19 with Coulomb friction (6)
//   τ_p·φ̇_s = K_s·u − φ_s,  φ = φ_s − K_p·Δp                   eq. 4.17, 4.24 (1)
//   q_p   = K_q·tan φ (swash plate) or K_q·sin φ (bent axis), φ ∈ [0, φ_max]   eq. 4.16, B.2/B.6 (1)
//   ġ_A   = β(g_A)/V_A·(q_p − Q_m − Q_l − Q_rAB + Q_rBA + Q_cA)  eq. 4.7–4.12 (2)
//   ġ_B   = β(g_B)/V_B·(Q_m + Q_l − q_p + Q_rAB − Q_rBA + Q_cB)
//
// with Q_m = D_m·ω (and the laminar leakage Q_l = K_l·Δp, 5) or the thesis's D_m·ω/η_v, the
// cross-port relief flows Q_r (3), the make-up flows Q_c of the charge circuit (4), and
// 1/β(g) = 1/β_o + 1/β_p + s/(κ·(g + p_atm)) (eq. 4.8–4.10 at the line's own pressure, 2).
// With every effect off (effects::thesis()) the model is eq. 4.19–4.21 / 4.27: line B held at
// its initial pressure, β = β_e, q_p = K_q·φ, Q_m = D_m·ω/η_v, the relief valve an ideal clip.
//
// Solved by Boost.Odeint's rosenbrock4 (an L-stable, error-controlled Rosenbrock method for
// stiff systems: the valves make the pressures stiff), sampled on the linear run's grid.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/model.hpp"

namespace hstcad::dynamics {
struct dynamics_setup;
}
namespace hstcad::design {
struct design;
}

namespace hstcad::dynamics::large_signal {

/// The effects of the large-signal model, each switchable: six of issue 10, five of issue 21
/// (four quadrants).
struct effects {
  bool pump_limits = true;       ///< 1: swivel angle in [0, φ_max], current in [0, U_max], tan/sin flow
  bool both_lines = true;        ///< 2: both lines compressible, β at the line's own pressure
  bool relief_flow = true;       ///< 3: cross-port relief valves with a pressure–flow characteristic
  bool charge_circuit = true;    ///< 4: make-up check valves from the charge pressure
  bool laminar_leakage = true;   ///< 5: leakage K_l·Δp instead of the speed-proportional D_m·ω/η_v
  bool coulomb_friction = true;  ///< 6: M_c opposes motion instead of acting as a constant torque
  /// 7: the losses of the motor and of the pump oppose the power flow in every quadrant (torque
  /// loss against the motion, leakage from the higher line to the lower), and the pressure
  /// compensator senses the load pressure through a shuttle, |Δp|, and de-strokes towards zero.
  bool four_quadrant = true;
  bool over_centre = true;    ///< 8: swivel in [−φ_max, φ_max], current in [−U_max, U_max] (with 1)
  bool finite_charge = true;  ///< 9: the charge pump's flow Q_cp and its relief limit the make-up (with 4)
  bool cavitation = true;  ///< 10: gas release below p_gas keeps each line above the vapour pressure (with 2)
  bool servo_rate_limit = true;  ///< 11: |φ̇_s| ≤ φ_max/T_swivel, the catalogue's minimum swivel time (with 1)
  /// Every effect off: the thesis's model, eq. 4.19–4.21 / 4.27.
  static effects thesis() {
    return {false, false, false, false, false, false, false, false, false, false, false};
  }
};

/// The default setting: every effect but 5. The laminar leakage is an alternative to the
/// thesis's speed-proportional η_v flow, not a limit: it changes the small-signal damping and
/// the droop under load (docs/dynamics.md §9.5), so it is chosen, not assumed.
inline effects defaults() {
  effects e;
  e.laminar_leakage = false;
  return e;
}

/// The prime mover that drives the pump (issue 23, item 3; docs/dynamics.md §12; thesis §VI names
/// it as the model's extension). The thesis's is a constant speed, the default; an electric motor
/// or a diesel engine makes the pump's speed a state of the model,
///   J_e·ω̇_e = T_e(ω_e) − i·(T_p + T_cp),  ω_p = i·ω_e,
/// with the pump's and the charge pump's shaft torques T_p, T_cp (their flows in proportion to
/// ω_p/ω_p,0, the design's pump speed at which K_q holds, eq. B.2).
struct prime_mover {
  enum class kind { constant_speed, electric, diesel };
  kind type = kind::constant_speed;
  double J = 0;           ///< inertia on the prime mover's shaft, the pump's rotor referred to it [kg*m2]
  double ratio = 1;       ///< i: the pump's speed over the prime mover's [-]
  double pump_speed = 0;  ///< ω_p,0: the pump speed of the design, at which K_q and Q_cp hold [rad/s]
  // An induction motor (Kloss): T_e = 2·T_b·s·s_b/(s² + s_b²), s = 1 − ω_e/ω_sync.
  double synchronous_speed = 0;  ///< ω_sync [rad/s]
  double breakdown_torque = 0;   ///< T_b, the pull-out torque [N*m]
  double breakdown_slip = 0;     ///< s_b, from the rated point: s_r·(k + √(k² − 1)), k = T_b/T_r [-]
  double rated_torque = 0;       ///< T_r, the continuous rating (electric and diesel) [N*m]
  // A diesel engine with a droop governor: fuel f = clamp((ω_hi − ω_e)/(ω_hi − ω_r), 0, 1) and
  // T_e = f·(T_full(ω_e) + T_f) − T_f; below the curve's lowest speed T_full falls linearly to 0.
  std::vector<double> curve_speed, curve_torque;  ///< the full-load torque curve [rad/s], [N*m]
  double rated_speed = 0;      ///< ω_r: full fuel from here down (the governor's full-load speed) [rad/s]
  double high_idle = 0;        ///< ω_hi = ω_r·(1 + δ): no fuel from here up [rad/s]
  double motoring_torque = 0;  ///< T_f: the engine's friction with no fuel (engine braking) [N*m]
  /// The anti-stall limiter: the pump's command times a = clamp((ω_e − ω_as + Δω_as)/Δω_as, 0, 1),
  /// de-stroking it as the prime mover's speed falls below ω_as; ω_as = 0: none [rad/s].
  double anti_stall_speed = 0;
  double anti_stall_band = 0;  ///< Δω_as: the pump fully de-stroked at ω_as − Δω_as [rad/s]
  bool active() const { return type != kind::constant_speed; }
};

/// The prime mover's torque at its speed ω_e [N*m] (zero for the constant speed).
double prime_mover_torque(const prime_mover& m, double omega);
/// The speed below which the prime mover has stalled: the electric motor's pull-out speed
/// ω_sync·(1 − s_b), the diesel's lowest speed of its torque curve [rad/s].
double stall_speed(const prime_mover& m);
/// The anti-stall limiter's factor a(ω_e) on the pump's command, in [0, 1] [-].
double anti_stall_factor(const prime_mover& m, double omega);

/// Everything the model needs, SI. `lin` holds the twelve parameters of the linear model; the
/// rest are the large-signal model's own (docs/dynamics.md §9.2 gives each default's source).
struct parameters {
  hst_parameters lin;
  double Omega_0 = 0;       ///< operating motor speed [rad/s]
  double M_c = 0;           ///< the part of lin.M that is Coulomb friction (eq. 2.5: M_fl/N + M_fr) [N*m]
  bool bent_axis = false;   ///< q_p = K_q·sin φ (B.6) instead of K_q·tan φ (B.2)
  double phi_max = 0;       ///< swivel range [rad]
  double U_max = 0;         ///< control current range above I_0 (eq. B.1) [A]
  double V_B = 0;           ///< oil volume of line B [m3]
  double beta_o = 0;        ///< oil bulk modulus (eq. 4.8) [Pa]
  double beta_p = 0;        ///< pipe bulk modulus t·E/D (eq. 4.10) [Pa]
  double air_fraction = 0;  ///< s of eq. 4.8 [-]
  double kappa = 1.4;       ///< polytropic exponent of the air (eq. 4.9: 1 isothermal, 1.4 adiabatic) [-]
  double p_atm = 1e5;       ///< ambient pressure, the zero of the gauge pressures [Pa]
  double P_set = 0;         ///< relief setting, above the other line's pressure (as the linear model's) [Pa]
  double relief_override = 0;  ///< pressure rise above P_set at which the valve passes its rated flow [Pa]
  double relief_flow = 0;      ///< the relief valve's rated flow [m3/s]
  /// The relief valves' dynamics (with effect 3; thesis §VI names them as the thesis's own
  /// extension): each valve's flow capacity y follows its static characteristic through a
  /// first-order lag, τ_r·ẏ = Q_r(Δp) − y, and passes y·tanh(Δp/Δp_s) (an open valve passes flow
  /// the way the pressure drives it, so its power Δp·q is never negative). 0: the static valve [s].
  double relief_time_constant = 0;
  double Q_pump_max =
      0;  ///< the pump's flow at full swivel D_p·n·η_v: the flow scale of the integrator [m3/s]
  double p_charge = 0;           ///< charge pressure, gauge [Pa]
  double check_cracking = 0;     ///< cracking pressure of the make-up check valves [Pa]
  double check_conductance = 0;  ///< make-up flow per pressure beyond cracking [m3/(s*Pa)]
  double omega_smooth = 0;       ///< speed below which Coulomb friction is smoothed (tanh) [rad/s]
  // Issue 21: four quadrants.
  double eta_vp = 1;                ///< the pump's volumetric efficiency (K_q is net of it, eq. B.2) [-]
  double eta_mp = 1;                ///< the pump's mechanical efficiency [-]
  double motor_rated_speed = 0;     ///< where the motor's η_v is rated: its maximum speed; 0 unknown [rad/s]
  double motor_rated_pressure = 0;  ///< ... and its maximum pressure; 0 unknown [Pa]
  double pump_rated_pressure = 0;   ///< where the pump's η_v is rated (full swivel); 0 unknown [Pa]
  double pressure_smoothing = 0;    ///< Δp below which the sign of a leakage is smoothed (tanh) [Pa]
  double charge_flow = 0;           ///< Q_cp, the charge pump's flow (effect 9) [m3/s]
  double charge_relief_override = 0;  ///< rise from the charge relief's cracking to p_c at Q_cp [Pa]
  double vapour_pressure = 0;         ///< p_v, absolute: no line falls to it (effect 10) [Pa]
  double gas_release_pressure = 0;    ///< p_gas, absolute: gas comes out of solution below it [Pa]
  double gas_release_compliance = 0;  ///< c_v: released gas per volume of oil, dV/V = c_v·d(ln(p − p_v)) [-]
  double swivel_rate_max = 0;         ///< φ_max/T_swivel (effect 11); 0 unknown [rad/s]
  /// The share of the motor's laminar leakage (effect 5) that leaves the loop through the case
  /// drain: f_e·K_l·g of each line to the case, the rest K_l·(1 − f_e)·Δp across [-].
  double case_drain_share = 0;
  /// The integrator's speed scale (what counts as a large speed error); 0: |Ω_0|. A duty cycle that
  /// starts at rest (Ω_0 = 0) keeps the design's speed here [rad/s].
  double speed_scale = 0;
  struct prime_mover prime_mover;  ///< the pump's drive; constant speed by default
};

/// β at gauge pressure g [Pa]: eq. 4.8 with the air term of eq. 4.9 at the line's absolute
/// pressure, as the model's effect 2 uses it.
double bulk_modulus(const parameters& p, double g);

/// Where the runs start: the steady state of the model at Ω_0 (all derivatives zero).
struct operating_state {
  double omega = 0;  ///< [rad/s]
  double g_A = 0;    ///< gauge pressure of line A [Pa]
  double g_B = 0;    ///< gauge pressure of line B [Pa]
  double phi_s = 0;  ///< servo angle [rad]
  double phi = 0;    ///< swivel angle [rad]
  double u = 0;      ///< control current above I_0 [A]
  double M_a = 0;    ///< active load torque (lin.M less the Coulomb part when effect 6 is on) [N*m]
  double K_l = 0;    ///< the motor's laminar leakage coefficient (effect 5) [m3/(s*Pa)]
  double K_lp = 0;   ///< the pump's laminar leakage coefficient (effects 5 and 7) [m3/(s*Pa)]
  double g_c = 0;    ///< gauge pressure of the charge gallery (effect 9) [Pa]
  /// The prime mover's speed where its torque carries the pump's (with a prime mover; else the
  /// design's, ω_p,0/i) [rad/s].
  double omega_e = 0;
};

/// Throws std::invalid_argument (a message for the caller to place) when the operating point
/// needs a swivel angle beyond φ_max or a current beyond U_max.
operating_state operating(const parameters& p, const effects& e, bool compensated);

/// One large-signal run: a step Δu [A] and ΔM [N*m] at t = 0 from the operating state, sampled at
/// t_k = k·T, k = 0..steps. Absolute values (gauge pressures), not deviations.
struct run {
  double T = 0;
  std::vector<double> omega;     ///< motor speed [rad/s]
  std::vector<double> g_A, g_B;  ///< gauge pressures of the lines [Pa]
  std::vector<double> phi;       ///< swivel angle [rad]
  std::vector<double> q_p;       ///< pump flow [m3/s]
  std::vector<double> q_relief;  ///< relief flow, both valves, A→B positive [m3/s]
  std::vector<double> q_makeup;  ///< make-up flow into both lines [m3/s]
  std::vector<double> g_c;       ///< gauge pressure of the charge gallery (effect 9; else p_c) [Pa]
  /// The prime mover's power: the pump's shaft (Δp·q_p with its leakage and torque loss) and the
  /// charge pump's g_c·Q_cp; negative where the pump, driven by the load, motors its shaft [W].
  std::vector<double> P_input;
  std::vector<double> P_load;  ///< the power the motor delivers to the load, (M_a + M_r·s(ω))·ω [W]
  /// The control current above I_0 the pump is given: the profile's, or the speed controller's
  /// output after its clamp, u[k] the one held over the step that ends at t_k (u[0] = u_0) [A].
  std::vector<double> u;
  /// With a prime mover only (else empty): its speed ω_e and torque T_e [rad/s], [N*m], and the
  /// anti-stall limiter's factor a [-].
  std::vector<double> omega_e, T_e, anti_stall;
  /// With a prime mover: ∫T_e·ω_e dt, what it gave its shaft; ∫i·(T_p + T_cp)·ω_e dt, what the
  /// pumps took; the change of its kinetic energy; and (given − taken − stored)/max(|each|) [J], [-].
  double E_engine = 0, E_engine_load = 0, dE_engine_kinetic = 0, engine_residual = 0;
  /// Energies over the run [J], integrated with the states (those outside the loop: by the
  /// trapezoidal rule on the samples). Into the loop: the pump's hydraulic energy Δp·q_p and the charge
  /// circuit's g·Q_c. Dissipated in the loop: relief, motor leakage, motor torque loss, viscous,
  /// friction; the load's work (negative where it drives the motor); stored: kinetic, oil. Outside
  /// the loop, each ≥ 0: the pump's leakage and torque loss (its shaft energy is E_pump + both),
  /// the charge relief's and the check valves' losses (the charge pump's E_charge_pump is
  /// E_charge + both).
  double E_pump = 0, E_charge = 0, E_relief = 0, E_leak = 0, E_motor_loss = 0, E_viscous = 0, E_load = 0,
         E_friction = 0, dE_kinetic = 0, dE_oil = 0;
  double E_pump_leak = 0, E_pump_loss = 0, E_charge_relief = 0, E_check = 0, E_charge_pump = 0;
  /// The prime mover's energy and the load's work split by sign (issue 23): ∫max(P, 0) dt and
  /// ∫min(P, 0) dt of P_input and P_load [J].
  double E_input_positive = 0, E_input_negative = 0, E_load_positive = 0, E_load_negative = 0;
  /// (in − out − stored)/max(in, |each term|): signed, relative [-].
  double energy_residual = 0;
  std::size_t steps = 0;     ///< the steps the integrator took [-]
  double shortest_step = 0;  ///< the shortest of them but the last [s]
  /// The first time each effect acted, or negative when it did not [s]: the swivel angle or the
  /// current at a limit; a relief valve passing flow; the anti-cavitation check valve feeding the
  /// high-pressure line (the charge circuit's holding flow into the low line does not count);
  /// the load pressure changing sign (the load drives the motor and the lines swap roles); the
  /// motor turning against its operating direction faster than ω_s; a line's absolute pressure
  /// below p_gas (cavitation); the charge relief closed, the whole charge flow taken by the loop
  /// (charge flow short); the servo at its rate limit.
  double first_swivel_limit = -1, first_relief = -1, first_makeup = -1, first_line_swap = -1,
         first_reversed = -1, first_cavitation = -1, first_charge_short = -1, first_rate_limit = -1;
  /// With a prime mover: its speed below stall_speed, and the anti-stall limiter acting (a < 1) [s].
  double first_stall = -1, first_anti_stall = -1;
  /// The motor at rest (|ω| < ω_s) for at least `stop_dwell`: when the first such rest began and
  /// how long it lasted [s]; negative when it never rested that long.
  double first_stopped = -1, stopped_for = -1;
};

/// The shortest rest that counts as stopped: 0.1 s (and at least ten samples), so that a motor
/// passing through zero when it reverses is not reported as held [s].
inline constexpr double stop_dwell = 0.1;

/// The integrator's tolerances and its work budget (issue 25: every run ends in bounded time).
/// A run that needs more steps than `max_steps`, a step shorter than `min_step`, or more wall
/// time than `max_seconds` stops with a budget_exceeded naming which, where and why.
struct solver_options {
  double rel_tol = 1e-7;  ///< relative tolerance of the scaled states [-]
  double abs_tol = 1e-9;  ///< absolute tolerance of the scaled states [-]
  /// The most steps the stepper may take in one run; 0: the default, step_budget(samples) [-].
  std::size_t max_steps = 0;
  /// The shortest step the stepper may take, but for the last one, which ends on the last sample;
  /// 0: the default, 1e-9 of the sample step [s].
  double min_step = 0;
  double max_seconds = 60;  ///< the most wall time one run may take [s]
};

/// The default step budget of a run of `samples` samples: 10 000 steps and 2 a sample. The ten
/// runs of design 2 take 1 509 steps for their 100 010 samples (docs/dynamics.md §9.7), 0.015 a
/// sample; a run that needs a hundred times that is a model made stiff by a parameter near a
/// switch, not a result worth waiting for [-].
std::size_t step_budget(std::size_t samples);

/// A run stopped by its work budget: a per-run failure (the case goes on), never a hang.
struct budget_exceeded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Inputs that vary in time (issue 23, duty cycles): the deviations Δu [A] and ΔM [N*m] from the
/// operating point at breakpoints t_0 = 0 ≤ t_1 ≤ … [s], linear between them and held after the
/// last. Two breakpoints at the same time are a jump; a value at t = 0 other than zero is a step
/// at t = 0. The integrator ends each of its steps on a breakpoint, so that no step straddles a
/// kink of the inputs.
struct input_profile {
  std::vector<double> t, du, dM;
  /// A step at t = 0: the profile of a step scenario.
  static input_profile step(double du, double dM) { return {{0.0}, {du}, {dM}}; }
  /// The deviations at time t (t within [t_i, t_i+1]: the segment's linear value; at a jump, the
  /// later value) [A], [N*m].
  std::pair<double, double> at(double t) const;
};

/// A discrete PI controller on the motor speed (issue 23, docs/dynamics.md §11): at each sample
/// t_k = k·T it sets the control current for the step that follows (zero-order hold),
///   e_k = Ω_0 + Δω_ref(t_k) − ω_k,  u_k = u_0 + K_P·e_k + I_k,  I_k+1 = I_k + K_P·T/T_i·e_k,
/// with u_k clamped to the pump's range (effect 1: [0, U_max], or [−U_max, U_max] with effect 8)
/// and the integral held while the clamp holds u and e drives it further (anti-windup by
/// conditional integration). With a controller the profile's current column is not used.
struct speed_controller {
  double K_P = 0;  ///< [A*s/rad]
  double T_i = 0;  ///< [s]
  /// Δω_ref(t) [rad/s] in the profile's `du` column (its `dM` unused): breakpoints from t = 0.
  input_profile reference = input_profile::step(0, 0);
  bool anti_windup = true;  ///< off: the integral runs on whatever the clamp does (to show windup)
};

/// `reactive`: the torque step ΔM ≥ 0 opposes the motion (|ΔM|·tanh(ω/ω_s): friction, a stall,
/// a cutting force) instead of keeping its sign (gravity, an overrunning load).
run simulate(const parameters& p, const effects& e, bool compensated, double du, double dM, double T,
             std::size_t steps, const solver_options& o = {}, bool reactive = false);

/// As simulate, with inputs that follow `in` (a duty cycle, issue 23). With `reactive` every ΔM of
/// the profile is at least zero. A step's profile gives the step run's samples exactly.
run simulate(const parameters& p, const effects& e, bool compensated, const input_profile& in, double T,
             std::size_t steps, const solver_options& o = {}, bool reactive = false,
             const speed_controller* pi = nullptr);

/// The parameters for a design's dynamics setup, with the defaults of docs/dynamics.md §9.2:
/// line B as large as line A, the relief valve passing the pump's full flow Q_p,max at 10 %
/// over its setting, a charge pressure of 20 bar with check valves cracking at 0.5 bar and
/// passing Q_p,max 1 bar beyond, a charge pump of 15 % of Q_p,max (thesis §2.2: 10 to 15 % of
/// the largest system flow), Coulomb friction smoothed below 1 % of Ω_0. `M_c` is the Coulomb
/// part of the shifted load torque [N*m]; `bent_axis` the pump's construction. Without the
/// components' data: an ideal pump (η = 1), no servo rate limit, leakage sized at Ω_0.
/// (Defined in large_signal_setup.cpp: this header is also compiled as C++17.)
parameters from_setup(const dynamics_setup& s, double M_c, bool bent_axis, double p_atm);

/// Sets the charge pressure p_c and, with it, the charge relief's override Δp_cr = 10 % of p_c
/// (a direct relief valve, as the main reliefs): the one place that ties the two.
void set_charge_pressure(parameters& p, double p_charge);

/// As from_setup, with the selected components' data (issue 21): the relief valve's rated flow
/// (catalogue), the pump's efficiencies, maximum pressure and minimum swivel time, the motor's
/// rated point (maximum speed and pressure) for the laminar leakage.
parameters from_design(const dynamics_setup& s, const design::design& d, double M_c, double p_atm);

/// The right-hand side at a state, for the linearisation (linearise.hpp) and tests: x = [ω, g_A,
/// g_B, φ_s] with the inputs u (absolute, above I_0) and M_a (active load torque). Returns
/// [ω̇, ġ_A, ġ_B, φ̇_s] in [rad/s2, Pa/s, Pa/s, rad/s] and, fifth, the pump's flow q_p into line A
/// [m3/s] (net of its leakage with effect 7), the third state of the linear model.
std::vector<double> derivative(const parameters& p, const effects& e, bool compensated,
                               const operating_state& op, const std::vector<double>& x, double u, double M_a);

}  // namespace hstcad::dynamics::large_signal
