// The review of the simulation: the findings about the dynamic model and its runs, in the same
// shape as the design review's (review.hpp), so that results.json /findings, the Findings page
// and the console list every warning from one place:
//
//   uncompensated-oscillatory     the uncompensated dominant pair has ζ < 0.3 (thesis conclusion i)
//   relief-valve-opened           a run reached the relief setting (§4.3.4)
//   linear-limit-crossed          a run's absolute values left what the hardware can do
//                                 (dynamics::limit_kind): the linear response after the first
//                                 crossing is not physical
//   run-not-settled               a run ended outside the 2 % band: with the duration that would
//                                 settle it, or the note that none up to the cap does
//   coarse-step-size              fewer than 20 samples per period of the fastest oscillation
//   basis-current-out-of-range    U_m outside the pump's control range [0, I_max − I_0]
//   operating-current-out-of-range  U_0 or U_0c outside it
//   design-speed-unreachable      at full control current the compensated drive stays below the
//                                 design speed (eq. 4.16–4.24 at rest), with the largest K_p that
//                                 reaches it and its ζ (eq. B.9/B.10)
//   large-signal-beyond-rating    a large-signal run's line pressure, motor speed or relief flow
//                                 goes beyond a selected component's rating (dynamics/ratings.hpp):
//                                 one finding per run listing each crossing, before the run's
//                                 large-signal-departs, which it turns into information
//   large-signal-departs          a linear run departs from its large-signal partner by more than
//                                 10 % in a peak or final value, with the effects that acted
//   large-signal-not-run          (info) the case switched the model off
//   large-signal-run-failed       a large-signal run could not be completed, with the reason
//   large-signal-energy-balance   a large-signal run's energy balance is off by more than 0.5 %
//   thermal-not-made              the heat balance of [thermal] could not be made, with the reason
//   cooler-required               the oil would pass its maximum temperature: the cooler's rating
//   thermal-no-viscosity-points   (note) no [oil] viscosity_points: no viscosity feedback
//   oil-viscosity-at-working-temperature  ν at the working temperature below 10 cSt
//   oil-viscosity-at-cold-start   (note) ν at the start temperature above 1000 cSt
// Every message about a run names its scenario and model.
#pragma once

#include <vector>

#include "dynamics/runs.hpp"
#include "review/review.hpp"

namespace hstcad::review {

struct dynamics_review_options {
  double oscillatory_below = 0.3;        ///< ζ of the uncompensated pair below this is a warning [-]
  double min_samples_per_period = 20;    ///< of the fastest oscillation [-]
  double energy_residual_above = 0.005;  ///< a large-signal run's energy balance off by more is a warning [-]
  /// The least viscosity at the working temperature: 10 cSt, the minimum that makers of axial piston
  /// units commonly state for continuous duty (their data sheets give about 7 to 10 cSt; the higher
  /// end is taken) [m2/s].
  double viscosity_min = 10e-6;
  /// The most viscosity at a cold start: 1000 cSt, the largest the same data sheets allow for a
  /// short start-up at low speed [m2/s].
  double cold_start_viscosity_max = 1000e-6;
};

std::vector<finding> review_dynamics(const dynamics::dynamics_result& r,
                                     const dynamics_review_options& o = {});

/// One sentence naming the crossed limit with its bound and the value reached, in display units.
std::string describe(const dynamics::limit_crossing& x);

/// A rating crossing in words, in display units (bar, rpm, L/min): the quantity, the value it
/// reaches, the rating with its component, and the first time.
std::string describe(const dynamics::rating_crossing& x);

}  // namespace hstcad::review
