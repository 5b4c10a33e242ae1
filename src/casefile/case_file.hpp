// A design case: what the engineer asks for, read from a TOML case file and converted to SI.
//
// The file describes the circuit (open with a directional valve, Fig. 3.1, or closed HST,
// Fig. 3.2), the actuator and its load (a cylinder: eq. 2.9–2.11; a motor with an optional
// reductor: eq. 2.1–2.8), the rated system pressure, the pump and its prime mover, the oil,
// and the five lines of the layout. Quantities are strings with units ("100 bar"); plain
// numbers are dimensionless. Reading collects every problem of the file and throws them as
// one input_error, each as `file:line:column: field: value: rule`. docs/case-format.md is the
// reference of every key.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "catalogue/kinds.hpp"
#include "core/error.hpp"
#include "units/units.hpp"

namespace hstcad {

/// The most [[dynamics.scenario]] entries a case may have: 100. The thesis runs six; each scenario
/// costs two runs, three plots and a page of the dossier.
inline constexpr std::size_t max_scenarios = 100;

/// A quantity as the user wrote it and in SI, kept for the dossier's requirements page.
struct given_value {
  std::string field;         ///< dotted key, e.g. "load.force"
  std::string written;       ///< as written, e.g. "60000 N" or "1.15"
  double si = 0;             ///< value in SI
  std::string si_unit;       ///< e.g. "N"; "-" for a plain number, "" for a text or a boolean
  units::dimension dims{};   ///< of a quantity; dim::none otherwise
  double written_scale = 1;  ///< SI per unit of the unit it was written in (bar: 1e5) [SI/unit]
};

/// Translational load on a differential cylinder (§2.3.1.1, §2.3.2.1).
struct cylinder_load {
  double F = 0;                ///< load force [N]
  double friction_factor = 1;  ///< cylinder friction: the design force is F·factor (§5.1) [-]
  double v = 0;                ///< maximum forward velocity [m/s]
  double stroke = 0;           ///< stroke [m]
  cylinder_type type = cylinder_type::ab;
};

/// The reductor between motor and load (Fig. 2.6); absent means N = 1 and no losses.
struct reductor {
  double N = 1;     ///< gear ratio, motor speed / load speed (eq. 2.6) [-]
  double J_r1 = 0;  ///< inertia on the load side [kg*m2]
  double J_r2 = 0;  ///< inertia on the motor side [kg*m2]
  double B_r = 0;   ///< viscous friction [N*m*s/rad]
  double M_fr = 0;  ///< dry friction torque [N*m]
};

/// Rotational load driven by a hydraulic motor (§2.3.1.2).
struct rotational_load {
  double M_l = 0;      ///< load torque [N*m]
  double Omega_l = 0;  ///< maximum load speed [rad/s]
  double J_l = 0;      ///< load inertia [kg*m2]
  double B_l = 0;      ///< load viscous friction [N*m*s/rad]
  double M_fl = 0;     ///< load dry friction torque [N*m]
  motor_type type = motor_type::axial_piston;
  std::optional<reductor> red;
};

struct pump_request {
  pump_type type{};
  pump_control control{};
  pump_construction construction = pump_construction::none;
  double n = 0;  ///< prime mover speed [rad/s]
};

/// One of the oil's two viscosity points (issue 23, the heat balance): its kinematic viscosity at a
/// temperature, e.g. an ISO VG grade's at 40 and 100 °C, for Walther's equation (ASTM D341).
struct viscosity_point {
  double T = 0;   ///< temperature [K]
  double nu = 0;  ///< kinematic viscosity [m2/s]
};

struct oil {
  double nu = 0;   ///< kinematic viscosity [m2/s]
  double rho = 0;  ///< density [kg/m3]
};

/// The five lines of Fig. 3.1/3.2, in the thesis's order LN1..LN5, and the case drain line of the
/// charged loop (optional, `[layout.drain]`).
enum class line_id { suction = 0, delivery = 1, line_a = 2, line_b = 3, ret = 4, drain = 5 };
std::string to_string(line_id id);

struct line_layout {
  bool present = false;
  double L = 0;  ///< pipe length [m]
  int n_T = 0;   ///< number of T joints [-]
  int n_L = 0;   ///< number of L joints (elbows) [-]
};

/// The thesis's design constants (§2.3), each overridable in `[rules]`; results list them.
struct design_rules {
  double v_suction_max = 1.5;     ///< §2.3.4 i: suction (and return) line velocity limit [m/s]
  double v_delivery_max = 4.5;    ///< §2.3.4 ii: delivery line velocity limit [m/s]
  double pump_margin_hst = 1.1;   ///< §2.3.3: pump capacity over the largest demand in HST circuits [-]
  double relief_factor = 1.1;     ///< relief setting over pump pressure (CADHST, Appendix E) [-]
  double filtration_max = 10e-6;  ///< §2.3.6: return filter rating [m]
  double dv_size_ratio = 0.5;     ///< eq. 2.19: NG_dv >= ratio·DN_delivery [-]
  double rv_size_ratio = 0.4;     ///< eq. 2.21: NG_rv >= DN_delivery/2.5 [-]
  double K_T = 0.1;               ///< §2.3.7: loss coefficient of a T joint [-]
  double K_L = 1.3;               ///< §2.3.7: loss coefficient of an L joint [-]
  double K_contraction = 0.5;     ///< §2.3.7: entry from tank or cylinder into a pipe [-]
  double K_expansion = 1.0;       ///< §2.3.7: exit from a pipe into tank or cylinder [-]
  double Re_transition = 2500;    ///< eq. 2.24/2.25: laminar below, turbulent above [-]
  double p_atm = 1e5;             ///< ambient pressure at the tank surface (CADHST: 1 bar) [Pa]
  double g = 9.81;                ///< gravity (CADHST) [m/s2]
  // The charged loop only (case.loop = "charged"; docs/case-format.md#the-charged-loop).
  /// §2.2: the boost (charge) pump delivers 10–15 % of the maximum system flow [-]
  double charge_flow_fraction = 0.15;
  double p_charge = 20e5;  ///< charge relief setting, gauge (Series 90 / A4VG: about 20 bar) [Pa]
  double Q_flushing = 0;   ///< flow the loop flushing valve takes from the low line; 0: none [m3/s]
  /// Flow of the case drain line; nullopt: the leakage of the pump and the motor, and the flushing
  /// flow, which leaves through the motor's case [m3/s]
  std::optional<double> Q_drain;
  bool loop_hoses = false;  ///< loop lines from hoses.csv instead of tubes.csv [-]
};

/// The layout of a closed circuit (issue 20). `thesis`: what the thesis's program CADHST designs
/// (job 3): the pump draws from the tank, the motor returns through a return filter, the return line
/// is sized as a suction line. `charged`: the loop as it is built (§2.2, Fig. 2.3–2.4): a charge
/// pump makes up the leakage through check valves, both loop lines are delivery lines (§2.3.4),
/// cross-port relief valves, a charge relief and a charge filter.
enum class loop_layout { thesis, charged };
std::string to_string(loop_layout v);
std::optional<loop_layout> parse_loop_layout(std::string_view s);
std::vector<std::string> words_loop_layout();

/// A sweep of the oil viscosity (§5.1): `n` values from `from` to `to`, inclusive [m2/s].
struct viscosity_sweep {
  double from = 0, to = 0;
  int n = 0;
};

/// A step size given either absolutely or as a percentage of a basis (U_m for the current,
/// the shifted load torque M for the torque).
struct step_amount {
  bool percent = false;
  double value = 0;  ///< [A] or [N*m] when absolute; the percentage when percent
};

/// The amount in SI: a percentage's share of `basis`, or the absolute value as it is.
inline double si_amount(const step_amount& a, double basis) {
  return a.percent ? a.value / 100 * basis : a.value;
}

/// An absolute step (a scenario's, a duty cycle's point) may be at most this multiple of its basis:
/// what the percentage form's ±1000 % allows [-].
inline constexpr double max_step_share = 10;

/// One step scenario of the simulation (§4.3.1): steps in u and m at t = 0, alone or together.
struct scenario_request {
  std::string name;
  std::optional<step_amount> current;             ///< step in the pump control current
  std::optional<step_amount> torque;              ///< step in the load torque
  std::optional<double> duration;                 ///< [s]; default 3 s if τ_p >= 0.2 s, else 1 s
  bool uncompensated = true, compensated = true;  ///< which models to run
  /// `load = "reactive"`: the torque step opposes the motion (friction, a stall, a cutting force)
  /// and never drives the motor; "active" (the default) keeps its sign like gravity (issue 21).
  bool reactive = false;
  location where;
};

/// The most duty cycles a case may have: 20 (issue 23). Each is a large-signal run per model, its
/// plots and a dossier page.
inline constexpr std::size_t max_cycles = 20;
/// The most breakpoints one duty cycle may have: 100 000 (a measured cycle of 100 s at 1 kHz).
/// Each is a segment the integrator starts afresh.
inline constexpr std::size_t max_cycle_points = 100000;
/// The longest a duty cycle may last: 3600 s, as a scenario [s].
inline constexpr double max_cycle_duration = 3600;

/// One breakpoint of a duty cycle: the deviations from the operating point at a time, each as a
/// scenario's step gives it (a share of U_m or of M, or absolute).
struct cycle_point {
  double t = 0;                 ///< [s]
  step_amount current, torque;  ///< `current` is the speed command with `command = "speed"`
};

/// A duty cycle (issue 23): the control current and the load torque as piecewise-linear
/// profiles in time, run on the large-signal model from the operating point.
struct cycle_request {
  std::string name;
  std::vector<cycle_point> points;  ///< t from 0, never decreasing; equal times are a jump
  std::string file;                 ///< the CSV the points were read from; empty when given inline
  bool uncompensated = true, compensated = true;  ///< which models to run
  bool reactive = false;                          ///< the torque column opposes the motion
  /// `command = "absolute"`: the current column is the control current above I_0 (a share of the
  /// pump's range U_max, or in A) and the torque column the load torque at the motor (a share of M,
  /// or in N·m), instead of deviations from the operating point ("deviation", the default).
  bool absolute = false;
  /// `command = "speed"`: the second column is the motor speed command (a share of Ω_0, or a
  /// rotational speed), which the PI speed loop of [dynamics.speed_control] follows.
  bool speed = false;
  /// `start = "rest"`: the cycle starts at rest, the operating point's load held with the pump at
  /// zero stroke, instead of at the operating point ("operating_point", the default).
  bool from_rest = false;
  /// The cycle counts in the heat balance of [thermal] (a duty repeated back to back); false for an
  /// event such as a snag, run for its transient and left out of the cooler's sizing.
  bool heat_balance = true;
  /// The pressure whose exceedance time is counted (component life); nullopt: the system pressure
  /// p_s [Pa].
  std::optional<double> pressure_limit;
  location where;
};

/// Air in the oil: isothermal (β_a = P) or adiabatic (β_a = γ·P, γ = 1.4), eq. 4.9.
enum class air_process { isothermal, adiabatic };

/// γ of eq. 4.9: the ratio of the specific heats of air, the adiabatic exponent, and so the largest
/// polytropic exponent [dynamics.large_signal] accepts [-].
inline constexpr double adiabatic_exponent_air = 1.4;

/// The [dynamics.large_signal] table: the settings and parameters of the large-signal model
/// (docs/dynamics.md §9, docs/case-format.md). Every parameter not given takes the default that
/// docs/dynamics.md §9.2 derives from the design.
struct large_signal_request {
  bool present = false;
  location where;
  bool enabled = true;               ///< run the large-signal model beside the linear one
  std::string setting = "defaults";  ///< "defaults" (every effect but 5) or "thesis" (none)
  /// Each effect of issue 10 switched on or off over the setting; nullopt: as the setting says.
  std::optional<bool> pump_limits, both_lines, relief_flow, charge_circuit, laminar_leakage, coulomb_friction;
  /// ... and the four-quadrant effects of issue 21.
  std::optional<bool> four_quadrant, over_centre, finite_charge, cavitation, servo_rate_limit;
  std::optional<double> charge_flow;              ///< Q_cp, the charge pump's flow [m3/s]
  std::optional<double> vapour_pressure;          ///< p_v, absolute [Pa]
  std::optional<double> gas_release_pressure;     ///< p_gas, absolute [Pa]
  std::optional<double> case_drain_share;         ///< f_e, the laminar leakage's share to the case [-]
  std::optional<double> line_b_volume;            ///< V_B [m3]
  std::optional<double> relief_override;          ///< pressure rise over P_set at the rated flow [Pa]
  std::optional<double> relief_rated_flow;        ///< the relief valve's rated flow [m3/s]
  std::optional<double> relief_time_constant;     ///< first-order lag of the relief valves' flow [s]
  std::optional<double> charge_pressure;          ///< gauge [Pa]
  std::optional<double> check_cracking_pressure;  ///< [Pa]
  std::optional<double>
      check_full_flow_pressure;               ///< beyond cracking, where a check valve passes Q_p,max [Pa]
  std::optional<double> polytropic_exponent;  ///< κ of the air (eq. 4.9) [-]
  std::optional<double> friction_torque;      ///< M_c, the Coulomb part of M [N*m]
  std::optional<double> friction_smoothing_speed;                ///< ω_s of the tanh [rad/s]
  std::optional<double> relative_tolerance, absolute_tolerance;  ///< of the integrator, scaled states [-]
};

/// The [dynamics] table: the inputs of the dynamic model (thesis ch. IV, Appendix B). Every
/// model parameter may be given outright; those not given are derived from the design.
/// [dynamics.speed_control] (issue 23, item 2): a discrete PI speed controller on the pump's control
/// current, tuned on the linear model for a crossover and a phase margin (docs/dynamics.md §11).
struct speed_control_request {
  bool present = false;
  location where;
  bool enabled = true;              ///< tune and analyse the loop
  std::optional<double> crossover;  ///< ω_c of the loop [rad/s]; this or the bandwidth
  std::optional<double> bandwidth;  ///< the closed loop's −3 dB bandwidth ω_b [rad/s]; this or the crossover
  double phase_margin = 60 * 3.14159265358979323846 / 180;  ///< φ_m [rad]; default 60°
};

struct dynamics_request {
  bool present = false;
  location where;
  // Inputs of the derivations.
  std::optional<double> operating_speed;   ///< load speed Ω_l at the operating point [rad/s]
  std::optional<double> oil_bulk_modulus;  ///< β_o [Pa]
  std::optional<double> air_fraction;      ///< s, volumetric share of air [-]
  air_process air = air_process::adiabatic;
  std::optional<double> air_pressure;    ///< P of eq. 4.9 [Pa]; default: rated system pressure
  double added_volume = 0;               ///< oil volume added to the delivery pipe's [m3]
  std::optional<double> basis_current;   ///< U_m, the basis of % current steps [A]
  std::optional<double> target_damping;  ///< ζ to tune K_p for (eq. B.9/B.10) [-]
  std::optional<double> step;            ///< step size T [s]; default 1 ms
  /// How the linear runs clip at the relief setting: "exact" (default) or "per_step", the
  /// thesis's clip after each step (dynamics/simulate.hpp); nullopt: not given.
  std::optional<std::string> relief_clip;
  // Parameters given outright (override the derivation).
  std::optional<double> J, B, M, D_m, eta_m, eta_v, beta_e, V, K_q, K_s, tau_p, K_p, relief_setting;
  std::vector<scenario_request> scenarios;  ///< empty: the default scenarios
  std::vector<cycle_request> cycles;        ///< duty cycles (issue 23), run on the large-signal model
  large_signal_request large_signal;
  speed_control_request speed_control;
};

/// [thermal] (issue 23, item 4): the heat balance of the drive over its duty cycles, the cooler it
/// needs to stay at or below a maximum oil temperature at the hottest ambient, and the viscosity
/// at that temperature (docs/dynamics.md §13). Every key is a row of thermal_parameters().
struct thermal_request {
  bool present = false;
  location where;
  double T_ambient = 0;           ///< the hottest ambient the drive works in [K]; required
  double T_max = 0;               ///< the highest oil temperature allowed [K]; required
  double V_reservoir = 0;         ///< the oil in the reservoir [m3]; required
  double A_reservoir = 0;         ///< the reservoir's surface that exchanges heat with the air [m2]; required
  double h = 12;                  ///< natural convection and radiation to still air [W/(m2*K)]
  double c_oil = 1880;            ///< the oil's specific heat [J/(kg*K)]
  std::optional<double> T_start;  ///< the oil's temperature at the start; nullopt: the ambient [K]
  double m_steel = 0;             ///< the reservoir's (steel) mass that warms with the oil [kg]
};

/// A pump an exploration tries: a type and, for an axial piston pump, its construction.
struct pump_option {
  pump_type type = pump_type::axial_piston;
  pump_construction construction = pump_construction::none;
};

/// The most alternatives an [explore] table may span: 10 000. Each costs a design and, for an HST
/// with [dynamics], the step runs of both models; more is refused before any work starts.
inline constexpr std::size_t max_alternatives = 10000;

/// The [explore] table: what an exploration may vary, each a list (docs/case-format.md). An empty
/// list keeps the case's own choice. Everything else is the case as written.
struct explore_request {
  bool present = false;
  location where;
  std::vector<motor_type> motor_types;
  std::vector<std::optional<reductor>> drives;  ///< nullopt: a straight drive (no reductor)
  std::vector<pump_option> pumps;
  std::vector<double> system_pressures;  ///< [Pa]
  std::vector<std::string> criteria;     ///< keys of words_explore_criterion(); empty: the default
  /// The number of combinations, each empty list counting as one.
  std::size_t alternatives() const;
};

/// An exploration criterion (docs/explore.md). Its key is tabled once, here (explore_criterion_key);
/// its column in alternatives.csv, its labels, units and sense once, in explore::explore_criteria(),
/// a row an enumerator in this order (checked as that table is built; issue 24).
enum class explore_criterion {
  shaft_power,
  overall_efficiency,
  installed_displacement,
  rule_margin,
  damping_uncompensated,
  damping_compensated,
  overshoot_uncompensated,
  overshoot_compensated,
  relief_energy_uncompensated,
  relief_energy_compensated,
  speed_droop_compensated,
  ls_overshoot_uncompensated,
  ls_overshoot_compensated,
  ls_relief_energy_uncompensated,
  ls_relief_energy_compensated,
};
inline constexpr std::size_t explore_criterion_count =
    static_cast<std::size_t>(explore_criterion::ls_relief_energy_compensated) + 1;

/// The key of `c` in a case file and in explore.json, e.g. "shaft_power".
const std::string& explore_criterion_key(explore_criterion c);

/// The criterion keys an [explore] table may name, in the order of explore_criterion.
std::vector<std::string> words_explore_criterion();

/// The criteria ranked when [explore] names none: shaft power, installed displacement,
/// uncompensated damping ratio and worst compensated overshoot (issue 12).
std::vector<std::string> default_explore_criteria();

/// [prime_mover] (issue 23, item 3; docs/case-format.md): what drives the pump. Absent, the
/// thesis's prime mover of constant speed ([pump] speed). Read by src/casefile/prime_mover.cpp.
struct prime_mover_request {
  bool present = false;
  location where;
  std::string kind;                         ///< "electric" or "diesel"
  std::optional<double> inertia;            ///< on the prime mover's shaft, the pump referred to it [kg*m2]
  double ratio = 1;                         ///< the pump's speed over the prime mover's [-]
  std::optional<double> synchronous_speed;  ///< electric [rad/s]
  std::optional<double>
      rated_speed;  ///< electric: at the rated torque; diesel: the full-load governed speed [rad/s]
  std::optional<double> rated_torque;             ///< electric: the continuous rating [N*m]
  std::optional<double> breakdown_torque;         ///< electric: the pull-out torque [N*m]
  std::optional<double> droop;                    ///< diesel: the governor's droop (ω_hi − ω_r)/ω_r [-]
  std::optional<double> motoring_torque;          ///< diesel: its friction torque without fuel [N*m]
  std::vector<double> curve_speed, curve_torque;  ///< diesel: the full-load torque curve [rad/s], [N*m]
  std::optional<double> anti_stall_speed;         ///< the limiter de-strokes the pump below it [rad/s]
  std::optional<double> anti_stall_band;          ///< ... fully at anti_stall_speed − band [rad/s]
  std::optional<double>
      speed_droop_limit;  ///< a finding when the speed falls further below its operating speed [-]
};

struct case_file {
  std::string path;   ///< the file as given on the command line
  std::string name;   ///< case name: the file stem, e.g. "ex1-cylinder"
  std::string title;  ///< free text from [case]
  std::string job;    ///< the thesis's job number or a project reference
  std::string date;   ///< ISO date of the design, for the dossier; empty if not given
  /// The dossier's title block, over the template's values; empty if not given.
  std::string project, designer, checker, revision;
  circuit_kind circuit = circuit_kind::open;
  actuator_kind actuator = actuator_kind::cylinder;
  double p_s = 0;  ///< rated system pressure [Pa]
  std::optional<cylinder_load> cyl;
  std::optional<rotational_load> rot;
  pump_request pump;
  struct oil oil;
  /// [oil] `viscosity_points`: two points of the oil's viscosity–temperature line, the colder
  /// first; empty when the case gives none (issue 23, the heat balance).
  std::vector<viscosity_point> viscosity_points;
  /// The loop layout of a closed circuit; "thesis" when [case] has no `loop` key.
  loop_layout loop = loop_layout::thesis;
  std::array<line_layout, 6> lines{};
  double h_tank = 0;  ///< height of the tank above the pump (negative: pump above) [m]
  design_rules rules;
  std::optional<viscosity_sweep> sweep;
  dynamics_request dynamics;
  prime_mover_request prime_mover;  ///< [prime_mover]; absent: the thesis's constant speed
  thermal_request thermal;          ///< [thermal] (issue 23): the heat balance and the cooler
  explore_request explore;          ///< [explore]; present only in a case for `hstcad explore`
  std::vector<given_value> given;   ///< every value read, in file order
  std::string text;                 ///< the file as read, for the dossier's appendix
};

/// What an exploration's alternative changes in its case (docs/explore.md).
struct alternative_choice {
  std::optional<motor_type> motor;  ///< a motor case's motor type
  std::optional<reductor> drive;    ///< a motor case's reductor; nullopt: a straight drive
  pump_option pump;
  double p_s = 0;     ///< rated system pressure [Pa]
  std::string title;  ///< the alternative's title, for [case] title
};

/// The case file of an alternative: `c`'s text (TOML) with [explore] removed and the choices of `a`
/// written in (case.title, case.system_pressure, actuator.type, [reductor], pump.type and
/// pump.construction), every number in its shortest exact form, after a comment naming where it
/// comes from. `hstcad dossier` of this text is the alternative's dossier (issue 22, item 8).
std::string alternative_text(const case_file& c, const alternative_choice& a, const std::string& comment);

/// Reads a case file. Throws input_error listing every problem found.
case_file read_case(const std::string& path);

/// Parses case text; `path` is used for messages and the case name.
case_file parse_case(const std::string& text, const std::string& path);

std::string to_string(air_process a);

/// Parses a sweep "20 cSt:100 cSt:9"; throws input_error naming `where` and `field`.
viscosity_sweep parse_viscosity_sweep(const std::string& text, const location& where,
                                      const std::string& field);

}  // namespace hstcad
