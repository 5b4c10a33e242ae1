// Step-response metrics of one sampled signal: what a reviewer reads off a transient plot, by
// the usual definitions (those of MATLAB's `stepinfo` and python-control's `step_info`), all
// measured against a reference value, never against the last sample of the run:
//
//   reference   the linear steady state −A⁻¹(B·Δu + C·Δm) when the relief valve never opened
//               during the run; when it opened, the run's final value, provided the run has
//               settled about it (it stays within the band over the last fifth of the run);
//               otherwise there is no reference, and overshoot and rise are none.
//   overshoot   100·max(0, (extreme of y in the direction of the reference − reference)/|reference|)
//   rise        from the first crossing of 10 % to the first crossing of 90 % of the reference,
//               each crossing time interpolated linearly between samples
//   settling    the time after which y stays within ±2 % of |reference| about the reference,
//               interpolated; a run whose last sample lies outside the band is not settled
//   peak        the sample of largest |y| (the largest excursion) and its time
//
// Two kinds of signal have fewer metrics:
//   returning   |reference| < 2 % of the largest excursion: the signal returns to zero (the
//               uncompensated speed after a torque step). Overshoot and rise are none; settling
//               is measured in a band of 2 % of the largest excursion about zero.
//   negligible  the largest excursion is below the caller's round-off threshold (the
//               uncompensated pump flow after a torque step is zero but for 1e-19 wiggles): no
//               metrics at all, and nothing to settle.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hstcad::dynamics {

/// What overshoot, rise and settling were measured against.
enum class reference_kind {
  linear_steady_state,  ///< −A⁻¹(B·Δu + C·Δm): the relief valve never opened
  final_value,          ///< the run's last sample: the valve opened and the run settled
  none,                 ///< the valve opened and the run has not settled, or the signal is negligible
};
std::string to_string(reference_kind k);

struct signal_metrics {
  double peak = 0;          ///< signed sample of largest magnitude [signal unit]
  double peak_time = 0;     ///< [s]
  double final = 0;         ///< last sample [signal unit]
  double steady_state = 0;  ///< linear steady state −A⁻¹(B·Δu + C·Δm) [signal unit]
  reference_kind reference_from = reference_kind::linear_steady_state;
  std::optional<double> reference;      ///< the value the metrics below are measured against
  bool returns = false;                 ///< returns to zero: no overshoot, no rise
  bool negligible = false;              ///< zero but for round-off: no metrics
  std::optional<double> overshoot_pct;  ///< [%]
  std::optional<double> rise_time;      ///< 10–90 % [s]
  bool settled = false;                 ///< true for a negligible signal (nothing to settle)
  std::optional<double> settling_time;  ///< 2 % [s]; none when not settled or negligible
  std::string why;  ///< why overshoot or rise or settling are none, when one is; else empty
};

/// The definitions' constants, in one place.
struct metric_options {
  double band = 0.02;                     ///< settling band, share of |reference| [-]
  double returns_below = 0.02;            ///< |reference| below this share of the excursion: returning [-]
  double rise_from = 0.1, rise_to = 0.9;  ///< rise-time levels, shares of the reference [-]
  double settled_tail = 0.2;  ///< with a final-value reference: share of the run held in the band [-]
};

/// The unit of a metric's value: the signal's own, or a fixed one.
enum class metric_unit {
  signal,   ///< the state's SI unit (rad/s, Pa, m3/s)
  second,   ///< [s]
  percent,  ///< [%]
  none,     ///< a flag or a word
};

/// A metric's value as a record holds it: none (null), a number, a flag or a word.
using metric_value = std::variant<std::monostate, double, bool, std::string>;

/// One field of signal_metrics as results.json records it (issue 24): its key (with the unit's
/// suffix, metric_key), the JSON type docs/results.md gives it, and its value.
struct metric_field {
  const char* key;  ///< e.g. "peak"; "peak_rad_s" for the speed
  metric_unit unit;
  const char* type;  ///< docs/results.md's P column: "n", "n|null", "b", "s", "s|null"
  metric_value (*value)(const signal_metrics&);
};

/// Every field, in the order results.json writes them.
const std::vector<metric_field>& metric_fields();

/// The key of `f` for a signal whose SI unit suffix is `unit` ("rad_s"): "peak_rad_s",
/// "peak_time_s", "overshoot_pct", "settled".
std::string metric_key(const metric_field& f, const std::string& unit);

/// Metrics of y sampled at t_k = k·T [s]. `steady_state`: the linear steady state of the signal;
/// `relief_opened`: the relief valve opened during the run; `negligible_below`: a largest
/// excursion at or below this [signal unit] is round-off.
signal_metrics measure(const std::vector<double>& y, double T, double steady_state, bool relief_opened,
                       double negligible_below, const metric_options& o = {});

/// Metrics of a run that has no linear steady state to refer to (a large-signal run, issue 10):
/// measured against the run's final value when the run has settled about it (held within the
/// band over the last fifth of the run), with no reference otherwise. `steady_state` is reported
/// as given (the linear run's, for comparison) and is not the reference.
signal_metrics measure_against_final(const std::vector<double>& y, double T, double steady_state,
                                     double negligible_below, const metric_options& o = {});

}  // namespace hstcad::dynamics
