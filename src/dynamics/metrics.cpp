#include "dynamics/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace hstcad::dynamics {

std::string to_string(reference_kind k) {
  switch (k) {
    case reference_kind::linear_steady_state:
      return "linear_steady_state";
    case reference_kind::final_value:
      return "final_value";
    case reference_kind::none:
      return "none";
  }
  return "none";
}

namespace {

/// The first time s·y reaches s·level (s = ±1, the direction of the reference), interpolated
/// linearly between the samples around it [s]; none when it never does.
std::optional<double> first_crossing(const std::vector<double>& y, double T, double level, double s) {
  for (std::size_t k = 0; k < y.size(); ++k)
    if (s * y[k] >= s * level) {
      if (k == 0) return 0.0;
      const double frac = (level - y[k - 1]) / (y[k] - y[k - 1]);
      return (static_cast<double>(k - 1) + std::clamp(frac, 0.0, 1.0)) * T;
    }
  return std::nullopt;
}

/// The time after which y stays within centre ± band, interpolated to where the last excursion
/// re-enters the band [s]; none when the last sample lies outside it.
std::optional<double> settling_time(const std::vector<double>& y, double T, double centre, double band) {
  const std::size_t n = y.size();
  if (std::abs(y[n - 1] - centre) > band) return std::nullopt;
  std::size_t k = n - 1;
  while (k > 0 && std::abs(y[k - 1] - centre) <= band) --k;
  if (k == 0) return 0.0;  // never outside the band
  // Sample k − 1 is outside, sample k inside: where does the deviation cross ±band?
  const double d0 = y[k - 1] - centre, d1 = y[k] - centre;
  const double edge = d0 > 0 ? band : -band;
  const double frac = d1 == d0 ? 1.0 : (edge - d0) / (d1 - d0);
  return (static_cast<double>(k - 1) + std::clamp(frac, 0.0, 1.0)) * T;
}

/// The reference a run is measured against.
enum class reference_rule {
  linear,       ///< the linear steady state
  final_value,  ///< the final value, if the run settled about it
};

signal_metrics measure_with(const std::vector<double>& y, double T, double steady_state, reference_rule rule,
                            const char* unsettled_why, double negligible_below, const metric_options& o) {
  HSTCAD_CHECK(y.size() >= 2 && T > 0, "measure needs two samples or more and a positive step");
  signal_metrics m;
  m.steady_state = steady_state;
  m.final = y.back();
  std::size_t ipk = 0;
  for (std::size_t k = 1; k < y.size(); ++k)
    if (std::abs(y[k]) > std::abs(y[ipk])) ipk = k;
  m.peak = y[ipk];
  m.peak_time = static_cast<double>(ipk) * T;
  const double excursion = std::abs(m.peak);
  const double duration = static_cast<double>(y.size() - 1) * T;

  if (!(excursion > negligible_below)) {
    m.negligible = true;
    m.settled = true;
    m.reference_from = reference_kind::none;
    m.why = "no response: zero but for round-off";
    return m;
  }

  if (rule == reference_rule::linear) {
    m.reference = steady_state;
    m.reference_from = reference_kind::linear_steady_state;
  } else {
    // The clipped run's true final value is not the linear one. Its final value serves when the
    // run has settled about it: held within the band over the last fifth of the run.
    const bool ret = std::abs(m.final) < o.returns_below * excursion;
    const double centre = ret ? 0.0 : m.final;
    const double band = o.band * (ret ? excursion : std::abs(m.final));
    const auto ts = settling_time(y, T, centre, band);
    if (ts && *ts <= (1 - o.settled_tail) * duration) {
      m.reference = m.final;
      m.reference_from = reference_kind::final_value;
    } else {
      m.reference_from = reference_kind::none;
      m.settled = false;
      m.why = unsettled_why;
      return m;
    }
  }

  const double ref = *m.reference;
  m.returns = std::abs(ref) < o.returns_below * excursion;
  const double centre = m.returns ? 0.0 : ref;
  const double band = o.band * (m.returns ? excursion : std::abs(ref));
  m.settling_time = settling_time(y, T, centre, band);
  m.settled = m.settling_time.has_value();
  const auto add_why = [&](const std::string& w) { m.why += (m.why.empty() ? "" : "; ") + w; };
  if (m.returns) add_why("returns to zero: no overshoot or rise");
  if (!m.settled) add_why("not settled: the last sample lies outside the 2 % band");
  if (m.returns) return m;

  const double s = ref > 0 ? 1.0 : -1.0;
  double extreme = s * y[0];
  for (const double v : y) extreme = std::max(extreme, s * v);
  m.overshoot_pct = 100 * std::max(0.0, (extreme - std::abs(ref)) / std::abs(ref));
  const auto t_from = first_crossing(y, T, o.rise_from * ref, s);
  const auto t_to = first_crossing(y, T, o.rise_to * ref, s);
  if (t_from && t_to)
    m.rise_time = *t_to - *t_from;
  else
    add_why("does not reach 90 % of the reference: no rise time");
  return m;
}

}  // namespace

const std::vector<metric_field>& metric_fields() {
  using M = signal_metrics;
  // A negligible signal has no peak: the peak and its time are none.
  static const std::vector<metric_field> rows = {
      {"peak", metric_unit::signal, "n|null",
       [](const M& m) { return m.negligible ? metric_value{} : metric_value{m.peak}; }},
      {"peak_time", metric_unit::second, "n|null",
       [](const M& m) { return m.negligible ? metric_value{} : metric_value{m.peak_time}; }},
      {"final", metric_unit::signal, "n", [](const M& m) { return metric_value{m.final}; }},
      {"steady_state", metric_unit::signal, "n", [](const M& m) { return metric_value{m.steady_state}; }},
      {"reference", metric_unit::signal, "n|null",
       [](const M& m) { return m.reference ? metric_value{*m.reference} : metric_value{}; }},
      {"reference_from", metric_unit::none, "s",
       [](const M& m) { return metric_value{to_string(m.reference_from)}; }},
      {"returns_to_zero", metric_unit::none, "b", [](const M& m) { return metric_value{m.returns}; }},
      {"negligible", metric_unit::none, "b", [](const M& m) { return metric_value{m.negligible}; }},
      {"overshoot", metric_unit::percent, "n|null",
       [](const M& m) { return m.overshoot_pct ? metric_value{*m.overshoot_pct} : metric_value{}; }},
      {"rise_time", metric_unit::second, "n|null",
       [](const M& m) { return m.rise_time ? metric_value{*m.rise_time} : metric_value{}; }},
      {"settled", metric_unit::none, "b", [](const M& m) { return metric_value{m.settled}; }},
      {"settling_time", metric_unit::second, "n|null",
       [](const M& m) { return m.settling_time ? metric_value{*m.settling_time} : metric_value{}; }},
      {"note", metric_unit::none, "s|null",
       [](const M& m) { return m.why.empty() ? metric_value{} : metric_value{m.why}; }},
  };
  return rows;
}

std::string metric_key(const metric_field& f, const std::string& unit) {
  switch (f.unit) {
    case metric_unit::signal:
      return std::string(f.key) + "_" + unit;
    case metric_unit::second:
      return std::string(f.key) + "_s";
    case metric_unit::percent:
      return std::string(f.key) + "_pct";
    case metric_unit::none:
      break;
  }
  return f.key;
}

signal_metrics measure(const std::vector<double>& y, double T, double steady_state, bool relief_opened,
                       double negligible_below, const metric_options& o) {
  return measure_with(
      y, T, steady_state, relief_opened ? reference_rule::final_value : reference_rule::linear,
      "the relief valve opened and the run has not settled: no reference value", negligible_below, o);
}

signal_metrics measure_against_final(const std::vector<double>& y, double T, double steady_state,
                                     double negligible_below, const metric_options& o) {
  return measure_with(y, T, steady_state, reference_rule::final_value,
                      "the run has not settled: no reference value", negligible_below, o);
}

}  // namespace hstcad::dynamics
