// The heat balance (issue 23, item 4): the heat the drive's losses put into its oil over its duty
// cycles, the oil's temperature from a lumped model of the oil, the reservoir and the lines
// cooled by natural convection to the ambient, the cooler the drive needs to stay at or below a
// maximum oil temperature at the hottest ambient, and the oil's viscosity at its working
// temperature by Walther's equation (ASTM D341), fed back into the loss table. docs/dynamics.md
// §13 gives every definition:
//
//   C·dT/dt = P̄ − (G + G_c)·(T − T_a),  C = m_oil·c_oil + m_steel·c_steel,  G = h·(A_res + A_lines)
//   T_ss = T_a + P̄/G;  a cooler when T_ss > T_max: Q_c = P̄ − G·(T_max − T_a), G_c = Q_c/(T_max − T_a)
//   log10(log10(ν + 0.7)) = A − B·log10(T)   (ν in cSt, T in K)
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "dynamics/model_kind.hpp"
#include "losses/losses.hpp"

namespace hstcad::design {
struct design;
}

namespace hstcad::dynamics {

struct dynamics_result;
struct cycle_run;

/// The specific heat of the reservoir's steel: 460 J/(kg·K), carbon steel near room temperature
/// (the handbook value of 0.46 kJ/(kg·K) for mild steel) [J/(kg*K)].
inline constexpr double steel_specific_heat = 460;

/// Walther's viscosity–temperature line (ASTM D341): log10(log10(ν + 0.7)) = A − B·log10(T), ν in
/// cSt (mm²/s), T in K, through the oil's two viscosity points. ASTM D341 adds terms below 2 cSt,
/// where no hydraulic oil works; they are left out.
struct walther_line {
  double A = 0;  ///< [-]
  double B = 0;  ///< [-]
  /// The kinematic viscosity at temperature T [K] [m2/s].
  double nu(double T) const;
  /// The temperature at which the viscosity is `nu` [m2/s] (the inverse) [K].
  double temperature(double nu) const;
};

/// The line through two points (distinct temperatures, the viscosity falling as T rises).
walther_line fit_walther(const viscosity_point& a, const viscosity_point& b);

/// One pipe of the designed layout, as the heat balance sees it: its oil and its outer surface.
struct thermal_line {
  std::string id;          ///< as the loss table's: "suction", "delivery", "line_a", …
  double L = 0;            ///< length [m]
  double OD = 0;           ///< outer diameter [m]
  double ID = 0;           ///< inner diameter [m]
  double surface() const;  ///< π·OD·L [m2]
  double volume() const;   ///< π/4·ID²·L [m3]
};

/// The pipes of the design's layout (the loss table's lines, each once): in the thesis layout
/// L1, L2, L3, L4 and L5; in the charged loop lines A and B, the charge suction line and the
/// case drain.
std::vector<thermal_line> layout_lines(const case_file& c, const design::design& d);

/// The heat one run makes in the oil, as mean powers over its duration, the run repeated back to
/// back [W]. The load's viscous B·ω² and Coulomb friction heat the gearbox and the load, not the
/// oil, and are not counted.
struct heat_source {
  std::string name;  ///< the duty cycle, or "operating point" for the steady run
  model_kind model = model_kind::uncompensated;
  bool steady = false;  ///< the constant-input run at the operating state (a case without cycles)
  double duration = 0;  ///< [s]
  double pump = 0;      ///< the pump's leakage and torque loss [W]
  double motor = 0;     ///< the motor's leakage and torque loss [W]
  double relief = 0;    ///< the cross-port relief valves [W]
  double charge = 0;    ///< the charge relief and the check valves [W]
  /// The lines' loss estimate (eq. 3.1, cycle_energies::lines_estimate) at the working viscosity,
  /// ∫K_t(ν)·|q_p|³ dt / duration [W].
  double lines = 0;
  double lines_nominal = 0;  ///< the same at the case's viscosity [W]
  double flow_cubed = 0;     ///< ∫|q_p|³ dt / duration, which K_t multiplies [m9/s3]
  double total = 0;          ///< P̄: the sum of the five [W]
  /// The ripple within a cycle neglected by the mean: at most the heat of one cycle over the heat
  /// capacity, P̄·duration/C (the oil can gain no more in a cycle than the cycle makes) [K].
  double ripple_bound = 0;
};

/// The oil's temperature over time from the start, over five time constants C/(G + G_c), 201
/// samples (docs/dynamics.md §13.5).
struct temperature_curve {
  std::vector<double> t;  ///< [s]
  std::vector<double> T;  ///< [K]
};

/// Everything the heat balance gives (docs/results.md "/thermal").
struct thermal_result {
  bool requested = false;  ///< the case has [thermal]
  std::string failure;     ///< why it could not be made (no run completed, no convergence); empty if made
  thermal_request in;      ///< the inputs, the defaults filled in (T_start)
  std::vector<thermal_line> lines;
  double V_lines = 0;  ///< the oil in the lines [m3]
  double A_lines = 0;  ///< the lines' outer surface [m2]
  double m_oil = 0;    ///< ρ·(V_reservoir + V_lines) [kg]
  double C = 0;        ///< heat capacity m_oil·c_oil + m_steel·c_steel [J/K]
  double G = 0;        ///< h·(A_reservoir + A_lines): the natural convection's conductance [W/K]
  std::vector<heat_source> sources;  ///< every run, at the working viscosity
  std::size_t hottest = 0;           ///< the source with the largest P̄, which the cooler is sized on
  double P = 0;                      ///< its P̄ [W]
  double T_steady = 0;               ///< without a cooler: T_a + P̄/G, with the viscosity fed back [K]
  bool cooler_needed = false;        ///< T_steady > T_max
  double ETD = 0;                    ///< T_max − T_a: the cooler's entering temperature difference [K]
  double Q_cooler = 0;               ///< the heat the cooler rejects at T_max: P̄ − G·ETD; 0 if none [W]
  double G_cooler = 0;               ///< its rating Q_c/ETD; 0 if none [W/K]
  double margin = 0;                 ///< T_max − T_steady without a cooler; 0 with one [K]
  double T_work = 0;                 ///< the working temperature: T_max with a cooler, T_steady without [K]
  double tau = 0;                    ///< C/(G + G_c) [s]
  double warm_up = 0;                ///< the time from T_start to within 1 K of T_work [s]
  std::optional<walther_line> walther;  ///< none without [oil] viscosity_points
  double nu_work = 0;                   ///< ν at T_work (the case's viscosity without a line) [m2/s]
  double nu_start = 0;                  ///< ν at T_start [m2/s]
  std::optional<double> T_nominal;      ///< where the case's [oil] viscosity holds [K]
  int iterations = 0;                   ///< of T → ν → line loss → P̄ → T [-]
  losses::loss_table table;             ///< the loss table at ν_work
  temperature_curve curve;              ///< with the cooler (or without, when none is needed)
  temperature_curve uncooled;           ///< without a cooler, when one is needed; empty otherwise
  bool made() const { return requested && failure.empty(); }
};

/// The heat balance of the case's [thermal] over the completed duty cycles of `r` (or, without
/// cycles, a constant-input run of each model at its operating state); r.large_signal must be set
/// up. `requested` false when the case has no [thermal].
thermal_result heat_balance(const case_file& c, const design::design& d, const dynamics_result& r,
                            unsigned threads = 1);

/// The sources and the lumped model of the heat balance, without the runs: for tests and the
/// bench. `runs` are duty cycle runs (those that did not complete are skipped), their lines'
/// estimates made at the case's viscosity; `steady` marks them as the operating point's.
thermal_result balance_of(const case_file& c, const design::design& d, const std::vector<cycle_run>& runs,
                          bool steady);

/// The convergence of the feedback T → ν → P̄ → T: 0.01 K, in at most 100 iterations [K].
inline constexpr double thermal_tolerance = 0.01;
inline constexpr int thermal_max_iterations = 100;

}  // namespace hstcad::dynamics
