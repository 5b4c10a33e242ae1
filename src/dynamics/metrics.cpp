#include "dynamics/metrics.hpp"

#include <cmath>

#include "core/error.hpp"

namespace hstcad::dynamics {

signal_metrics measure(const std::vector<double>& y, double T, double steady_state, bool clipped) {
  HSTCAD_CHECK(!y.empty() && T > 0, "measure needs samples and a positive step");
  signal_metrics m;
  m.steady_state = steady_state;
  m.final = y.back();
  std::size_t ipk = 0;
  for (std::size_t k = 1; k < y.size(); ++k)
    if (std::abs(y[k]) > std::abs(y[ipk])) ipk = k;
  m.peak = y[ipk];
  m.peak_time = static_cast<double>(ipk) * T;

  const double scale = std::max(std::abs(m.final), std::abs(m.peak));
  if (scale == 0) {  // the signal never moved
    m.settled = true;
    m.settling_time = 0.0;
    return m;
  }
  // A signal whose reference value is near zero relative to its excursion returns to its start
  // (a torque step on the uncompensated speed): overshoot and rise time do not apply. The
  // reference is the linear steady state unless the relief valve clipped the run.
  const double reference = clipped ? m.final : steady_state;
  const bool returns = std::abs(reference) < 0.02 * std::abs(m.peak);

  if (!returns) {
    const double excess = (m.peak - m.final) / std::abs(m.final) * (m.final > 0 ? 1 : -1);
    m.overshoot_pct = std::max(0.0, 100 * excess);
    // 10–90 % rise time, first crossings in the direction of the final value.
    const double s = m.final > 0 ? 1 : -1;
    std::optional<double> t10, t90;
    for (std::size_t k = 0; k < y.size() && !t90; ++k) {
      const double v = s * y[k] / std::abs(m.final);
      if (!t10 && v >= 0.1) t10 = static_cast<double>(k) * T;
      if (v >= 0.9) t90 = static_cast<double>(k) * T;
    }
    if (t10 && t90) m.rise_time = *t90 - *t10;
  }

  const double band = 0.02 * (returns ? std::abs(m.peak) : std::abs(m.final));
  std::size_t last_out = 0;
  bool ever_out = false;
  for (std::size_t k = 0; k < y.size(); ++k)
    if (std::abs(y[k] - m.final) > band) {
      last_out = k;
      ever_out = true;
    }
  const std::size_t n = y.size();
  const bool late = ever_out && last_out + 1 >= n - n / 10;
  const double ref = returns ? std::abs(m.peak) : std::abs(steady_state);
  const bool off_steady = !clipped && std::abs(m.final - steady_state) > 0.02 * ref;
  m.settled = !late && !off_steady;
  if (m.settled) m.settling_time = ever_out ? static_cast<double>(last_out + 1) * T : 0.0;
  return m;
}

}  // namespace hstcad::dynamics
