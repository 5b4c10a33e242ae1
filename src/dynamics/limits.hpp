// The hardware limits a linear run is checked against (runs.cpp, check_limits): shared by the step
// runs and the duty cycles' linear runs.
#pragma once

#include <string>

namespace hstcad::dynamics {

/// The hardware limits a linear run is checked against, in absolute values (operating point +
/// deviation). Beyond the first crossing the linear response is not physical.
enum class limit_kind {
  pump_flow_max,              ///< Q_0 + Δq_p > Q_p,max = D_p·n·η_v (the pump at full swivel)
  pump_flow_reversed,         ///< Q_0 + Δq_p < 0 (the swivel angle would pass through zero)
  control_current_range,      ///< U_0 + Δu outside [0, I_max − I_0] (U counts from I_0, eq. B.1)
  inlet_pressure_below_zero,  ///< P_0 + Δp_i < 0 gauge: the load drives the motor
  motor_speed_reversed,       ///< Ω_0 + Δω_m < 0
};
std::string to_string(limit_kind k);

struct limit_crossing {
  limit_kind limit = limit_kind::pump_flow_max;
  double first_time = 0;  ///< first sample beyond the limit [s]
  double extreme = 0;     ///< the absolute value furthest beyond it during the run [SI]
  double bound = 0;       ///< the limit [SI]
};

}  // namespace hstcad::dynamics
