// The large-signal runs of a design (issue 10): every run of the linear model (run_dynamics) again
// on the large-signal model of large_signal.hpp, on the same time grid, from the large-signal
// model's own operating state, measured by the same metrics, and set against its linear partner.
//
// Deviations. The large-signal series are absolute; the metrics and the overlays use their
// deviations from the first sample (the operating state): ω − ω_0, the load pressure
// Δp − Δp_0 with Δp = p_A − p_B (the pressure the motor's torque follows, which the linear
// model's p_i stands for: the thesis holds the return line at zero), and q_p − q_p,0. The
// reference of overshoot, rise and settling is the run's own final value when it has settled
// (metrics.hpp, measure_against_final): the large-signal model has no linear steady state.
//
// Departures. For speed, pressure and flow: the peak deviation, and the final value, of the
// large-signal run against the linear run's. A departure is relative to the linear value, or,
// for a final value of a signal that returns to zero (|final| < 2 % of its peak), to the linear
// peak. Above 10 % it is a finding (review/dynamics_review.cpp) naming the effects that acted.
#pragma once

#include <string>
#include <vector>

#include "dynamics/large_signal.hpp"
#include "dynamics/metrics.hpp"
#include "dynamics/model_kind.hpp"
#include "dynamics/model_state.hpp"
#include "dynamics/parameters.hpp"
#include "dynamics/prime_mover.hpp"
#include "dynamics/simulate.hpp"

namespace hstcad {
struct case_file;
namespace design {
struct design;
}
}  // namespace hstcad

namespace hstcad::dynamics {

struct dynamics_result;
struct run_result;

/// An effect that acted during a large-signal run and when it first did.
struct effect_event {
  /// "swivel_limit", "relief_flow", "makeup_flow", "stopped", "line_swap", "motor_reversed",
  /// "cavitation", "charge_short", "servo_rate_limit"
  std::string effect;
  double first_time = 0;  ///< [s]
};

/// Where the large-signal run departs from its linear partner.
struct departure {
  model_state state = model_state::speed;
  std::string what;     ///< "peak" or "final"
  double linear = 0;    ///< the linear run's value (a deviation) [SI]
  double large = 0;     ///< the large-signal run's [SI]
  double relative = 0;  ///< |large − linear| / basis (see above) [-]
};

struct large_signal_run {
  std::string name;  ///< the scenario
  model_kind model = model_kind::uncompensated;
  double du = 0, dm = 0;  ///< the steps [A], [N*m]
  bool reactive = false;  ///< the torque step opposes the motion (scenario `load = "reactive"`)
  std::string failure;    ///< why the run could not be completed; empty when it was
  large_signal::run abs;  ///< absolute series, energies, first times
  /// Deviations from the first sample on the linear run's grid (see above); `open` marks the
  /// samples where a relief valve passes flow, `relief_energy` is ∫ Δp·Q_relief dt and
  /// `relief_open_time` the time it passed flow.
  trajectory dev;
  signal_metrics speed, pressure, flow;
  std::vector<effect_event> effects;          ///< in order of first time
  std::vector<departure> departures;          ///< every comparison, above the threshold or not
  double bulk_modulus_at_operating = 0;       ///< β of line A at its operating pressure [Pa]
  std::optional<prime_mover_summary> engine;  ///< with a [prime_mover]: its run
  bool ran() const { return failure.empty(); }
};

struct large_signal_result {
  bool enabled = false;  ///< [dynamics.large_signal] enabled (the default)
  std::string not_run;   ///< why no run was made at all; empty otherwise
  std::string setting;   ///< "defaults" or "thesis", before the case's switches
  large_signal::effects effects;
  large_signal::parameters params;
  large_signal::solver_options solver;
  std::vector<parameter_row> table;         ///< the model's own parameters, as the linear table
  std::vector<large_signal_run> runs;       ///< one per linear run, in the same order
  double departure_threshold = 0.1;         ///< a departure above this is a finding [-]
  std::optional<double> speed_droop_limit;  ///< [prime_mover] speed_droop_limit [-]
};

/// The most samples the large-signal runs of a case take in all: 2e6, ten runs of 200 s at 1 ms.
/// Each sample costs an evaluation of the model and 16 columns of transients.csv (about 200
/// bytes); beyond this the linear runs are made and the large-signal model is not, with the
/// reason (a case with poles so slow that its runs last minutes wants a larger step).
inline constexpr std::size_t max_large_signal_samples = 2'000'000;

/// An effect_event's effect in words, for the dossier and the findings.
std::string describe_effect(const std::string& effect);

/// One effect of the large-signal model (docs/dynamics.md §9.1, 1–11): its name (the key of
/// [dynamics.large_signal] and of results.json's settings), its switch in the model, and the
/// case's choice over the setting.
struct effect_switch {
  const char* name;
  bool large_signal::effects::*on;
  std::optional<bool> large_signal_request::*chosen;
};

/// Every effect, in the order of §9.1.
const std::vector<effect_switch>& effect_switches();

/// The effects that are on, by name ("pump_limits, both_lines, …"), or "none (the thesis's model)".
std::string describe(const large_signal::effects& e);

/// The large-signal model's settings and parameters for a case: the [dynamics.large_signal]
/// table over the defaults of docs/dynamics.md §9.2. Throws input_error for a combination the
/// model cannot use (pump limits without a known swivel range).
large_signal_result large_signal_setup(const case_file& c, const design::design& d, const dynamics_setup& s);

/// Runs every linear run of `r` on the large-signal model set up in r.large_signal (settings and
/// parameters filled), in place. `solver` replaces the tolerances (for the tolerance check).
/// The runs are spread over `threads` threads (0: every core); the results are the same.
void run_large_signal(dynamics_result& r, const large_signal::solver_options* solver = nullptr,
                      unsigned threads = 1);

/// Makes a run with `simulate` (a call of large_signal::simulate) into `out`: the reason it was not
/// completed (the operating point beyond the pump's range, the integrator giving up, fewer
/// samples than `steps` + 1), said and not fatal; empty when it was.
template <class Simulate>
std::string completed_run(large_signal::run& out, std::size_t steps, const Simulate& simulate) {
  try {
    out = simulate();
  } catch (const std::exception& e) {
    return e.what();
  }
  if (out.omega.size() != steps + 1)
    return "the integrator stopped after " + std::to_string(out.omega.size()) + " of " +
           std::to_string(steps + 1) + " samples";
  return "";
}

/// The effects that acted in a run, in order of first time.
std::vector<effect_event> effect_events(const large_signal::run& a);

/// One large-signal run with the same scenario, model and grid as `lin`, measured and compared.
large_signal_run run_large_signal_one(const large_signal_result& ls, const dynamics_setup& s,
                                      const run_result& lin);

}  // namespace hstcad::dynamics
