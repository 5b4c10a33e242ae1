// Step-response metrics of one sampled signal: what a reviewer reads off a transient plot.
//
// peak: the sample of largest magnitude (signed) and its time; final: the last sample;
// overshoot: (peak − final)/|final| in percent when the peak lies beyond the final value;
// rise time: from the first crossing of 10 % to the first crossing of 90 % of the final value;
// settling time: the time after which the signal stays within ±2 % of the final value. A signal
// whose final value is still more than 2 % from its linear steady state, or that leaves the band
// within the last tenth of the run, has not settled: that is an answer (`settled == false`), not
// a number. Signals that return to zero (a torque step on the uncompensated speed) use 2 % of
// their peak as the band and have no rise time.
#pragma once

#include <optional>
#include <vector>

namespace hstcad::dynamics {

struct signal_metrics {
  double peak = 0;       ///< signed sample of largest magnitude [signal unit]
  double peak_time = 0;  ///< [s]
  double final = 0;      ///< last sample [signal unit]
  double steady_state = 0;  ///< linear steady state −A⁻¹(B·u + C·m) [signal unit]
  std::optional<double> overshoot_pct;  ///< [%]; none when the final value is ~0
  std::optional<double> rise_time;      ///< 10–90 % [s]; none when undefined
  bool settled = false;
  std::optional<double> settling_time;  ///< 2 % [s]; none when not settled
};

/// Metrics of y sampled at t_k = k·T. `clipped`: the run was held by the relief valve, so the
/// linear steady state is not the reference for "settled".
signal_metrics measure(const std::vector<double>& y, double T, double steady_state, bool clipped);

}  // namespace hstcad::dynamics
