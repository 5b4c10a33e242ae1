// The prime mover over a large-signal run (issue 23, item 3; docs/dynamics.md §12): its speed and
// torque against its rating, the anti-stall limiter's work, and whether it stalled, was overloaded
// or drooped beyond the case's limit. The model itself is in large_signal.hpp (prime_mover).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dynamics/large_signal.hpp"
#include "dynamics/model_kind.hpp"

namespace hstcad::dynamics {

struct dynamics_result;

/// One run of the prime mover, from its samples.
struct prime_mover_summary {
  double omega_0 = 0;       ///< its speed at the start, where its torque carries the pumps' [rad/s]
  double torque_0 = 0;      ///< its torque there [N*m]
  double omega_min = 0;     ///< the lowest speed of the run [rad/s]
  double omega_max = 0;     ///< the highest [rad/s]
  double torque_peak = 0;   ///< the largest |T_e| [N*m]
  double torque_rms = 0;    ///< the RMS of T_e over the run (trapezoidal) [N*m]
  double torque_final = 0;  ///< T_e at the run's end [N*m]
  double power_peak = 0;    ///< the largest T_e·ω_e [W]
  /// The time above its rating: the electric motor's torque above T_r; the diesel on its full-load
  /// curve (full fuel, below its governed speed ω_r) [s].
  double time_over_rating = 0;
  double time_anti_stall = 0;  ///< the time the limiter de-stroked the pump (a < 1) [s]
  double first_stall = -1;     ///< when the speed fell below the stall speed; negative: never [s]
  double droop = 0;            ///< 1 − ω_min/ω_0 [-]
  /// The run's torque beyond the rating the way that matters for its length: a duty cycle's RMS
  /// (the cycle repeated heats the machine by it), a step run's final torque (where it settles).
  bool overloaded = false;
  bool droop_exceeded = false;  ///< droop beyond the case's speed_droop_limit
  double E_engine = 0, E_pumps = 0, dE_kinetic = 0, residual = 0;  ///< from the run [J], [-]
};

/// The summary of a completed run `a` of a model with a prime mover `m`; `cycle` chooses the
/// overload rule (RMS for a cycle, the final torque for a step run), `droop_limit` the case's limit
/// (none: no such check).
prime_mover_summary summarise_prime_mover(const large_signal::prime_mover& m, const large_signal::run& a,
                                          bool cycle, std::optional<double> droop_limit);

/// A completed large-signal run with its prime mover: a scenario's or a duty cycle's.
struct prime_mover_run {
  bool cycle = false;       ///< a duty cycle's run (else a scenario's)
  const std::string* name;  ///< the scenario or the cycle
  model_kind model = model_kind::uncompensated;
  const large_signal::run* abs;
  const prime_mover_summary* summary;
};

/// Every completed run of `r` that carries its prime mover: the large-signal scenario runs in their
/// order, then the duty cycles in theirs. Empty without a [prime_mover]. The order results.json,
/// prime_mover.csv and the dossier list them in.
std::vector<prime_mover_run> prime_mover_runs(const dynamics_result& r);

/// The prime mover's kind as the case names it: "electric", "diesel", or "constant_speed".
std::string kind_name(const large_signal::prime_mover& m);

}  // namespace hstcad::dynamics
