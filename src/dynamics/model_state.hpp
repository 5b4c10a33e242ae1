// The states of the linear model (eq. 4.19–4.21: x = [Δω_m, ΔP, ΔQ_p]), declared once (issue 24):
// the enum, its name table (the key of results.json, the transients' figure names and the
// departures; the label of the plots) and the dimension of each. The samples of a trajectory and
// the metrics of a run are looked up by it, never by an index 0, 1, 2.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dynamics/simulate.hpp"
#include "units/units.hpp"

namespace hstcad::dynamics {

enum class model_state {
  speed,     ///< Δω_m, the motor speed deviation [rad/s]
  pressure,  ///< ΔP, the inlet (delivery line) pressure deviation [Pa]
  flow,      ///< ΔQ_p, the pump flow deviation [m3/s]
};

/// Every state, in the order of the state vector.
inline constexpr std::array<model_state, 3> model_states = {model_state::speed, model_state::pressure,
                                                            model_state::flow};

/// One row of the name table.
struct model_state_info {
  const char* key;    ///< "speed": results.json's metrics, figure names, departures
  const char* label;  ///< "motor speed deviation": plot titles and axes
  units::dimension dimension;
};

inline const model_state_info& info(model_state s) {
  static const std::array<model_state_info, 3> table = {{
      {"speed", "motor speed deviation", units::dim::rotational_speed},
      {"pressure", "inlet pressure deviation", units::dim::pressure},
      {"flow", "pump flow deviation", units::dim::volume_flow},
  }};
  return table[static_cast<std::size_t>(s)];
}

inline std::string to_string(model_state s) {
  return info(s).key;
}

/// The samples of state `s` in `tr` [SI].
inline const std::vector<double>& samples(const trajectory& tr, model_state s) {
  switch (s) {
    case model_state::speed:
      return tr.w;
    case model_state::pressure:
      return tr.p;
    case model_state::flow:
      break;
  }
  return tr.q;
}

/// The metrics of state `s` of a run, linear (run_result) or large-signal (large_signal_run).
template <class Run>
auto& metrics_of(Run& run, model_state s) {
  switch (s) {
    case model_state::speed:
      return run.speed;
    case model_state::pressure:
      return run.pressure;
    case model_state::flow:
      break;
  }
  return run.flow;
}

}  // namespace hstcad::dynamics
