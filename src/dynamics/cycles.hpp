// Duty cycles (issue 23): the drive over a working cycle. Each [[dynamics.cycle]] of the case is
// a piecewise-linear profile of the control current and the load torque (deviations from the
// operating point, as a scenario's steps), run on the large-signal model (large_signal.hpp) from
// the operating state, on the [dynamics] step's grid, and summed up as an engineer sizes a drive
// for its cycle: the energy from the prime mover, to the load and lost in each component; the
// cycle's efficiency; the high line's peak and RMS pressure and its time above a pressure; the
// peak power. docs/dynamics.md §10 gives every definition.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dynamics/large_signal.hpp"
#include "dynamics/large_signal_runs.hpp"
#include "dynamics/limits.hpp"
#include "dynamics/model_kind.hpp"

namespace hstcad {
struct case_file;
struct cycle_request;
}  // namespace hstcad

namespace hstcad::dynamics {

struct dynamics_result;

/// Where a cycle's energy went [J]. With the prime mover's energy E_in = E_shaft + E_charge_pump:
///   E_in = E_load + E_pump + E_motor + E_relief + E_charge + E_friction + E_viscous + ΔE_stored
/// to the integrator's tolerance (docs/dynamics.md §10.2).
struct cycle_energies {
  double prime_mover = 0;  ///< the pump's shaft and the charge pump's, net
  double supplied = 0;     ///< ∫max(P_in, 0) dt: what the prime mover gave
  double regenerated = 0;  ///< −∫min(P_in, 0) dt: what the pump, driven by the load, gave back
  double load = 0;         ///< the net work on the load (negative: the load drove the motor)
  double load_out = 0;     ///< ∫max(P_load, 0) dt: the work done on the load
  double load_in = 0;      ///< −∫min(P_load, 0) dt: the work the load did on the drive
  double pump = 0;         ///< the pump's leakage and torque loss
  double motor = 0;        ///< the motor's leakage and torque loss
  double relief = 0;       ///< the cross-port relief valves
  double charge = 0;       ///< the charge relief and the check valves (outside the loop)
  double friction = 0;     ///< Coulomb friction of the motor and the load
  double viscous = 0;      ///< viscous friction B·ω²
  double stored = 0;       ///< the change of kinetic and oil energy over the cycle
  double residual = 0;     ///< (E_in − the rest)/max(|terms|): signed, relative [-]
  /// The lines' loss, which the dynamic model leaves out, estimated from the loss table: ∫K_t·|q_p|³ dt
  /// (eq. 3.1 at the pump's flow, trapezoidal on the samples). Not in the balance above: the
  /// prime mover would supply it on top.
  double lines_estimate = 0;
};

/// The cycle on the linear model (docs/dynamics.md §10.5), where it applies: a cycle from the
/// operating point (a speed command with the model's tuned PI loop, unclamped). The recurrence of eq.
/// 4.36 with the profile's Δu and ΔM at each step's midpoint, the relief valve clipped after each
/// step (§4.3.4), checked against the hardware's limits as a step run is.
struct linear_cycle {
  std::string not_run;                 ///< why the linear model does not apply; empty when it ran
  trajectory tr;                       ///< deviations from the operating point: ω_m, p_i, q_p
  std::vector<limit_crossing> limits;  ///< in order of first crossing
  /// The largest |Δω_linear − Δω_large-signal| over the cycle, and at its end [rad/s].
  double peak_speed_difference = 0, final_speed_difference = 0;
  bool ran() const { return not_run.empty(); }
};

struct cycle_run {
  std::string name;  ///< the cycle
  model_kind model = model_kind::uncompensated;
  bool reactive = false;
  bool absolute = false;     ///< the case gave absolute commands (`command = "absolute"`)
  bool speed = false;        ///< the second column is the motor speed command (`command = "speed"`)
  bool from_rest = false;    ///< the cycle starts at rest (`start = "rest"`)
  bool heat_balance = true;  ///< it counts in [thermal]'s heat balance (`heat_balance`)
  /// The state the run starts from: the operating state at Ω_0, or at rest (filled when it ran).
  large_signal::operating_state start;
  std::string file;  ///< the CSV the points came from, or empty
  /// The deviations Δu [A], ΔM [N*m] at each breakpoint (absolute commands turned into deviations
  /// from the model's operating state); with a speed command, `du` is the motor speed command
  /// itself [rad/s].
  large_signal::input_profile profile;
  double duration = 0;    ///< [s]
  std::string failure;    ///< why the run could not be made; empty when it was
  large_signal::run abs;  ///< the samples, energies and first times
  cycle_energies energy;
  /// E_load_out / E_supplied: the share of what the prime mover gave that reached the load as
  /// work; none when the prime mover gave nothing [-].
  std::optional<double> efficiency;
  double peak_pressure = 0;  ///< the highest gauge pressure of either line [Pa]
  double rms_pressure = 0;  ///< the RMS over the cycle of the higher line's gauge pressure (trapezoidal) [Pa]
  double pressure_limit = 0;  ///< the pressure whose exceedance is timed [Pa]
  double time_above =
      0;  ///< the time the higher line spent above it (trapezoidal weights of the samples) [s]
  double peak_power = 0;         ///< the highest prime-mover power [W]
  double peak_regeneration = 0;  ///< the highest power the pump gave back to its shaft (≥ 0) [W]
  std::vector<effect_event> effects;
  std::optional<prime_mover_summary> engine;  ///< with a [prime_mover]: its run
  linear_cycle linear;                        ///< the same cycle on the linear model
  bool ran() const { return failure.empty(); }
};

/// The profile's command at each sample: Δu(t_k) [A] (`current`) or ΔM(t_k) [N*m].
std::vector<double> command_samples(const cycle_run& c, bool current);

/// Every [[dynamics.cycle]] of the case on the large-signal model set up in r.large_signal, each on
/// the models it names; the runs are spread over `threads` threads (0: every core). A cycle that
/// cannot run (the large-signal model disabled or not run, the operating point out of range,
/// the integrator's budget) carries its failure. Throws input_error for a cycle whose absolute
/// amounts the pump and the load cannot mean, or whose samples exceed max_large_signal_samples.
std::vector<cycle_run> run_cycles(const case_file& c, const dynamics_result& r, unsigned threads = 1);

/// As run_cycles, for the cycles `requests` instead of the case's: the heat balance's steady run at
/// the operating state (thermal.cpp).
std::vector<cycle_run> run_cycles(const case_file& c, const std::vector<cycle_request>& requests,
                                  const dynamics_result& r, unsigned threads);

/// The summary of one completed run (energies, efficiency, pressures, power) from its samples and
/// integrals; `p_limit` [Pa] is the pressure whose exceedance is timed, `charge_pump` whether the
/// model's charge pump is its own (effects 4 and 9: its shaft energy is the prime mover's too),
/// `K_t` the loss table's coefficient of eq. 3.1 [Pa*s2/m6].
void summarise(cycle_run& c, double p_limit, bool charge_pump, double K_t = 0);

}  // namespace hstcad::dynamics
