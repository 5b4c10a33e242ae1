// The large-signal runs against the ratings of the selected components (issue 21, item 9): where
// a run's line pressures exceed the rating of the line's pipe, of the pump or of the motor, its
// motor speed the motor's maximum speed, or its relief flow the relief valve's rated flow. The
// linear model has its own limits (runs.hpp, limit_kind: what the model can describe); these are
// what the hardware is built for, read from the catalogue rows the design chose.
//
// check_ratings is a pure function of a run's absolute series and the ratings in SI, so that
// the review (a finding per run), the dossier (a line per run) and results.json
// (/dynamics/large_signal/runs/*/ratings) say the same thing.
#pragma once

#include <string>
#include <vector>

namespace hstcad::design {
struct design;
}
namespace hstcad::catalogue {
struct pipe;
}

namespace hstcad::dynamics {

namespace large_signal {
struct run;
}

/// One rating of one component. A rating that is not known (a limit ≤ 0) is not checked.
struct rating {
  std::string component;  ///< what is rated, with its catalogue id: "pipe SCH40-DN20", "motor MR-298"
  double limit = 0;       ///< the rating [SI: Pa, rad/s or m3/s]
};

/// The ratings a large-signal run is checked against, SI.
struct component_ratings {
  rating line_a_pipe;  ///< pressure rating of line A's pipe [Pa]
  rating line_b_pipe;  ///< pressure rating of line B's pipe [Pa]
  rating pump;         ///< the pump's pressure rating, on both lines (both are its ports) [Pa]
  rating motor;        ///< the motor's pressure rating, on both lines [Pa]
  rating motor_speed;  ///< the motor's maximum speed, either direction [rad/s]
  rating relief_flow;  ///< the relief valve's rated flow, either direction [m3/s]
  /// A floor, not a ceiling: the charge pressure below which the charge pump runs short (its
  /// relief's cracking p_c − Δp_cr: the loop takes the whole charge flow and asks for more).
  /// Set with the large-signal model's finite charge circuit (effect 9), else unknown [Pa].
  rating charge_pressure;
};

/// The pipes of the two main lines of a closed circuit: line A, the delivery line of the
/// thesis (d.delivery), and line B, the return (d.ret). The one place that maps lines to pipes.
struct line_pipes {
  const catalogue::pipe& a;
  const catalogue::pipe& b;
};
line_pipes main_line_pipes(const design::design& d);

/// The ratings of a closed-circuit motor design's components (d.mot present).
component_ratings ratings_of(const design::design& d);

/// One quantity of a run beyond one rating.
struct rating_crossing {
  /// "line_a_pressure", "line_b_pressure", "motor_speed", "relief_flow" or "charge_pressure"
  std::string quantity;
  std::string component;  ///< the rated component, as in rating::component
  /// The largest value of the quantity over the run (|ω|, |Q_relief|); the lowest charge pressure [SI]
  double value = 0;
  double limit = 0;       ///< the rating [SI]
  double first_time = 0;  ///< the first sample beyond the rating [s]
};

/// Every rating the run's series go beyond, in the order line A (pipe, pump, motor), line B
/// (pipe, pump, motor), motor speed, relief flow, charge pressure (below its floor). Gauge pressures are
/// compared with the pressure ratings (catalogue ratings are gauge); speed and relief flow by magnitude.
std::vector<rating_crossing> check_ratings(const large_signal::run& a, const component_ratings& r);

/// The SI unit of a crossing's quantity: "Pa", "rad/s" or "m3/s".
const char* si_unit(const rating_crossing& x);

}  // namespace hstcad::dynamics
