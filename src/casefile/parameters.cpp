#include "casefile/parameters.hpp"

#include "units/display.hpp"

namespace hstcad::casefile {

namespace {

namespace dim = units::dim;
using toml_reading::closed;
using toml_reading::positive_up_to;
using toml_reading::range;
using units::display::bar;
using units::display::cSt;
using units::display::lpm;
using units::display::rpm;
using units::display::um;

template <class S, class F>
parameter<S> quantity(std::string key, units::dimension d, range r, F S::*field, std::string source) {
  return {std::move(key), parameter_kind::quantity, d, std::move(r), {}, field, std::move(source)};
}
template <class S, class F>
parameter<S> number(std::string key, range r, F S::*field, std::string source) {
  return {std::move(key), parameter_kind::number, dim::none, std::move(r), {}, field, std::move(source)};
}
template <class S, class F>
parameter<S> flag(std::string key, F S::*field, std::string source) {
  return {std::move(key), parameter_kind::flag, dim::none, {}, {}, field, std::move(source)};
}
template <class S, class F>
parameter<S> word(std::string key, std::vector<std::string> words, F S::*field, std::string source) {
  return {std::move(key), parameter_kind::word, dim::none, {}, std::move(words), field, std::move(source)};
}
template <class S>
parameter<S> word(std::string key, std::vector<std::string> words, word_field<S> field, std::string source) {
  return {std::move(key), parameter_kind::word, dim::none, {}, std::move(words), field, std::move(source)};
}
template <class S>
parameter<S> charged(parameter<S> p) {
  p.charged_only = true;
  return p;
}
template <class S>
parameter<S> required(parameter<S> p) {
  p.required = true;
  return p;
}
/// An absolute temperature's range, printed in °C: [lo, hi] in degC.
range celsius(double lo, double hi) {
  range r = closed(lo * units::display::degC, hi * units::display::degC, units::display::degC.symbol, 1);
  r.offset = units::display::degC.offset;
  return r;
}

}  // namespace

const std::vector<parameter<cylinder_load>>& cylinder_load_parameters() {
  using Y = cylinder_load;
  static const std::vector<parameter<Y>> rows = {
      required(quantity("force", dim::force, positive_up_to(1e8, "N"), &Y::F, "eq. 2.9")),
      required(number("friction_factor", closed(1, 3), &Y::friction_factor, "§5.1")),
      required(quantity("velocity", dim::velocity, positive_up_to(10, "m/s"), &Y::v, "eq. 2.11")),
      required(quantity("stroke", dim::length, positive_up_to(20, "m"), &Y::stroke, "§2.3.1.1")),
  };
  return rows;
}

const std::vector<parameter<rotational_load>>& motor_load_parameters() {
  using M = rotational_load;
  static const std::vector<parameter<M>> rows = {
      required(quantity("torque", dim::torque, closed(0, 1e7, "N*m"), &M::M_l, "eq. 2.5")),
      required(quantity("speed", dim::rotational_speed, positive_up_to(20000 * rpm, rpm.symbol, rpm.scale),
                        &M::Omega_l, "eq. 2.7")),
      required(quantity("inertia", dim::inertia, closed(0, 1e6, "kg*m2"), &M::J_l, "eq. 2.3")),
      required(quantity("viscous_friction", dim::viscous_friction, closed(0, 1e6, "N*m*s/rad"), &M::B_l,
                        "eq. 2.4")),
      required(quantity("dry_friction", dim::torque, closed(0, 1e7, "N*m"), &M::M_fl, "eq. 2.5")),
  };
  return rows;
}

const std::vector<parameter<reductor>>& reductor_parameters() {
  using N = reductor;
  static const std::vector<parameter<N>> rows = {
      required(number("ratio", positive_up_to(1000), &N::N, "eq. 2.6")),
      required(quantity("inertia_load_side", dim::inertia, closed(0, 1e6, "kg*m2"), &N::J_r1, "eq. 2.3")),
      required(quantity("inertia_motor_side", dim::inertia, closed(0, 1e6, "kg*m2"), &N::J_r2, "eq. 2.3")),
      required(quantity("viscous_friction", dim::viscous_friction, closed(0, 1e6, "N*m*s/rad"), &N::B_r,
                        "eq. 2.4")),
      required(quantity("dry_friction", dim::torque, closed(0, 1e7, "N*m"), &N::M_fr, "eq. 2.5")),
  };
  return rows;
}

const std::vector<parameter<oil>>& oil_parameters() {
  using O = oil;
  static const std::vector<parameter<O>> rows = {
      required(quantity("viscosity", dim::kinematic_viscosity, closed(1e-6, 1e-2, cSt.symbol, cSt.scale),
                        &O::nu, "eq. 2.26")),
      required(quantity("density", dim::density, closed(500, 2000, "kg/m3"), &O::rho, "eq. 2.23")),
  };
  return rows;
}

const std::vector<parameter<design_rules>>& rules_parameters() {
  using R = design_rules;
  static const std::vector<parameter<R>> rows = {
      // The charged loop (docs/case-format.md#the-charged-loop), read first.
      charged(number("charge_flow_fraction", closed(0.05, 1), &R::charge_flow_fraction, "§2.2")),
      charged(quantity("charge_pressure", dim::pressure, closed(5 * bar, 60 * bar, bar.symbol, bar.scale),
                       &R::p_charge, "§2.2")),
      charged(quantity("flushing_flow", dim::volume_flow, closed(0, 1000 * lpm, lpm.symbol, lpm.scale),
                       &R::Q_flushing, "§2.2")),
      charged(quantity("drain_flow", dim::volume_flow, positive_up_to(1000 * lpm, lpm.symbol, lpm.scale),
                       &R::Q_drain, "§2.3.4 i")),
      charged(word("loop_lines", {"tubes", "hoses"},
                   word_field<R>{[](R& r, const std::string& w) { r.loop_hoses = w == "hoses"; },
                                 [](const R& r) { return std::string(r.loop_hoses ? "hoses" : "tubes"); }},
                   "§2.3.4")),
      // The thesis's constants (§2.3).
      quantity("suction_velocity_max", dim::velocity, positive_up_to(20, "m/s"), &R::v_suction_max,
               "§2.3.4 i"),
      quantity("delivery_velocity_max", dim::velocity, positive_up_to(30, "m/s"), &R::v_delivery_max,
               "§2.3.4 ii"),
      number("pump_margin_hst", closed(1, 2), &R::pump_margin_hst, "§2.3.3"),
      number("relief_factor", closed(1, 2), &R::relief_factor, "CADHST (Appendix E)"),
      quantity("filtration_max", dim::length, positive_up_to(1e-3, um.symbol, um.scale), &R::filtration_max,
               "§2.3.6"),
      number("directional_valve_size_ratio", positive_up_to(2), &R::dv_size_ratio, "eq. 2.19"),
      number("relief_valve_size_ratio", positive_up_to(2), &R::rv_size_ratio, "eq. 2.21"),
      number("t_joint_coefficient", closed(0, 10), &R::K_T, "§2.3.7"),
      number("l_joint_coefficient", closed(0, 10), &R::K_L, "§2.3.7"),
      number("contraction_coefficient", closed(0, 10), &R::K_contraction, "§2.3.7, Appendix A (FKC)"),
      number("expansion_coefficient", closed(0, 10), &R::K_expansion, "§2.3.7, Appendix A (FKE)"),
      number("transition_reynolds", closed(1000, 5000), &R::Re_transition, "eq. 2.24/2.25"),
      quantity("ambient_pressure", dim::pressure, closed(0.5e5, 1.1e5, bar.symbol, bar.scale), &R::p_atm,
               "CADHST"),
      quantity("gravity", units::dimension{{1, 0, -2, 0, 0}}, closed(9, 10.5, "m/s2"), &R::g, "CADHST"),
  };
  return rows;
}

const std::vector<parameter<dynamics_request>>& dynamics_parameters() {
  using D = dynamics_request;
  static const std::vector<parameter<D>> rows = {
      // Inputs of the derivations.
      quantity("operating_speed", dim::rotational_speed, positive_up_to(20000 * rpm, rpm.symbol, rpm.scale),
               &D::operating_speed, "§5.2, eq. 2.7"),
      quantity("oil_bulk_modulus", dim::pressure, closed(1e8, 1e10, "Pa"), &D::oil_bulk_modulus, "eq. 4.8"),
      number("air_fraction", closed(0, 0.5), &D::air_fraction, "eq. 4.8"),
      word("air_process", {"isothermal", "adiabatic"},
           word_field<D>{[](D& d, const std::string& w) {
                           d.air = w == "isothermal" ? air_process::isothermal : air_process::adiabatic;
                         },
                         [](const D& d) { return to_string(d.air); }},
           "eq. 4.9"),
      quantity("air_pressure", dim::pressure, positive_up_to(1000 * bar, bar.symbol, bar.scale),
               &D::air_pressure, "eq. 4.9"),
      quantity("added_volume", dim::volume, closed(0, 10, "m3"), &D::added_volume, "eq. 4.10"),
      quantity("basis_current", dim::current, positive_up_to(100, "A"), &D::basis_current, "eq. 4.24"),
      number("target_damping", positive_up_to(2), &D::target_damping, "eq. B.9/B.10"),
      quantity("step", dim::time, closed(1e-6, 1, "s"), &D::step, "eq. 4.33–4.36"),  // 1 us to 1 s
      word("relief_clip", {"exact", "per_step"}, &D::relief_clip, "§4.3.4"),
      // Overrides of derived parameters.
      quantity("inertia", dim::inertia, positive_up_to(1e6, "kg*m2"), &D::J, "eq. 2.3"),
      quantity("viscous_friction", dim::viscous_friction, closed(0, 1e6, "N*m*s/rad"), &D::B, "eq. 2.4"),
      quantity("load_torque", dim::torque, closed(0, 1e7, "N*m"), &D::M, "eq. 2.5"),
      quantity("displacement", dim::displacement, positive_up_to(1e-2, "m3/rad"), &D::D_m,
               "the chosen motor"),
      number("mechanical_efficiency", positive_up_to(1), &D::eta_m, "the chosen motor"),
      number("volumetric_efficiency", positive_up_to(1), &D::eta_v, "the chosen motor"),
      quantity("bulk_modulus", dim::pressure, positive_up_to(1e11, "Pa"), &D::beta_e, "eq. 4.8–4.10"),
      quantity("volume", dim::volume, closed(1e-6, 10, "m3"), &D::V, "eq. 4.10"),  // 1 cm3 to 10 m3 of oil
      quantity("kq", dim::flow_gain, positive_up_to(1, "m3/(rad*s)"), &D::K_q, "eq. B.2/B.6"),
      quantity("ks", dim::angle_per_current, positive_up_to(1e3, "rad/A"), &D::K_s, "eq. B.5/B.7, B.1"),
      quantity("tau_p", dim::time, positive_up_to(100, "s"), &D::tau_p, "eq. B.8"),
      quantity("kp", dim::angle_per_pressure, closed(0, 1e-3, "rad/Pa"), &D::K_p, "eq. B.9/B.10"),
      quantity("relief_setting", dim::pressure, positive_up_to(1000 * bar, bar.symbol, bar.scale),
               &D::relief_setting, "CADHST (Appendix E)"),
  };
  return rows;
}

const std::vector<parameter<speed_control_request>>& speed_control_parameters() {
  using C = speed_control_request;
  constexpr double deg = 3.14159265358979323846 / 180;
  static const std::vector<parameter<C>> rows = {
      flag("enabled", &C::enabled, "dynamics.md §11"),
      quantity("crossover", dim::rotational_speed, positive_up_to(1e4, "rad/s"), &C::crossover,
               "dynamics.md §11"),
      quantity("bandwidth", dim::rotational_speed, positive_up_to(1e4, "rad/s"), &C::bandwidth,
               "dynamics.md §11.2"),
      quantity("phase_margin", dim::angle, closed(10 * deg, 89 * deg, "deg", deg), &C::phase_margin,
               "dynamics.md §11"),
  };
  return rows;
}

const std::vector<parameter<prime_mover_request>>& prime_mover_parameters() {
  using P = prime_mover_request;
  const auto rpm_range = positive_up_to(1e5 * rpm.scale, rpm.symbol, rpm.scale);
  static const std::vector<parameter<P>> rows = {
      required(word("kind", {"electric", "diesel"}, &P::kind, "dynamics.md §12")),
      required(
          quantity("inertia", dim::inertia, positive_up_to(1e4, "kg*m2"), &P::inertia, "dynamics.md §12")),
      number("ratio", closed(0.05, 20), &P::ratio, "dynamics.md §12"),
      quantity("synchronous_speed", dim::rotational_speed, rpm_range, &P::synchronous_speed,
               "dynamics.md §12.1"),
      quantity("rated_speed", dim::rotational_speed, rpm_range, &P::rated_speed, "dynamics.md §12.1"),
      quantity("rated_torque", dim::torque, positive_up_to(1e6, "N*m"), &P::rated_torque,
               "dynamics.md §12.1"),
      quantity("breakdown_torque", dim::torque, positive_up_to(1e6, "N*m"), &P::breakdown_torque,
               "dynamics.md §12.1"),
      number("droop", closed(0.005, 0.5), &P::droop, "dynamics.md §12.1"),
      quantity("motoring_torque", dim::torque, closed(0, 1e6, "N*m"), &P::motoring_torque,
               "dynamics.md §12.1"),
      quantity("anti_stall_speed", dim::rotational_speed, rpm_range, &P::anti_stall_speed,
               "dynamics.md §12.1"),
      quantity("anti_stall_band", dim::rotational_speed, rpm_range, &P::anti_stall_band, "dynamics.md §12.1"),
      number("speed_droop_limit", closed(0.001, 0.9), &P::speed_droop_limit, "dynamics.md §12.3"),
  };
  return rows;
}

const std::vector<parameter<thermal_request>>& thermal_parameters() {
  using T = thermal_request;
  static const std::vector<parameter<T>> rows = {
      required(quantity("ambient_temperature", dim::temperature, celsius(-50, 70), &T::T_ambient,
                        "dynamics.md §13.3")),
      required(
          quantity("max_oil_temperature", dim::temperature, celsius(0, 150), &T::T_max, "dynamics.md §13.4")),
      required(quantity("reservoir_volume", dim::volume, positive_up_to(10, "m3"), &T::V_reservoir,
                        "dynamics.md §13.3")),
      required(quantity("reservoir_surface", dim::area, positive_up_to(100, "m2"), &T::A_reservoir,
                        "dynamics.md §13.3")),
      quantity("convection_coefficient", dim::heat_transfer_coefficient, closed(1, 100, "W/(m2*K)"), &T::h,
               "dynamics.md §13.3"),
      quantity("specific_heat", dim::specific_heat, closed(1000, 3000, "J/(kg*K)"), &T::c_oil,
               "dynamics.md §13.3"),
      quantity("start_temperature", dim::temperature, celsius(-50, 150), &T::T_start, "dynamics.md §13.5"),
      quantity("reservoir_mass", dim::mass, closed(0, 1e5, "kg"), &T::m_steel, "dynamics.md §13.3"),
  };
  return rows;
}

const std::vector<parameter<large_signal_request>>& large_signal_parameters() {
  using L = large_signal_request;
  // The floors of the valves' and the friction's keys are numerical traps, not physics (issue 25,
  // docs/case-format.md): each makes a characteristic so steep that the integrator crawls.
  static const std::vector<parameter<L>> rows = {
      flag("enabled", &L::enabled, "dynamics.md §9"),
      word("setting", {"defaults", "thesis"}, &L::setting, "dynamics.md §9.1; thesis: eq. 4.19–4.21, 4.27"),
      flag("pump_limits", &L::pump_limits, "dynamics.md §9.1 effect 1"),
      flag("both_lines", &L::both_lines, "dynamics.md §9.1 effect 2"),
      flag("relief_flow", &L::relief_flow, "dynamics.md §9.1 effect 3"),
      flag("charge_circuit", &L::charge_circuit, "dynamics.md §9.1 effect 4"),
      flag("laminar_leakage", &L::laminar_leakage, "dynamics.md §9.1 effect 5"),
      flag("coulomb_friction", &L::coulomb_friction, "dynamics.md §9.1 effect 6"),
      flag("four_quadrant", &L::four_quadrant, "dynamics.md §9.1 effect 7"),
      flag("over_centre", &L::over_centre, "dynamics.md §9.1 effect 8"),
      flag("finite_charge", &L::finite_charge, "dynamics.md §9.1 effect 9"),
      flag("cavitation", &L::cavitation, "dynamics.md §9.1 effect 10"),
      flag("servo_rate_limit", &L::servo_rate_limit, "dynamics.md §9.1 effect 11"),
      quantity("charge_flow", dim::volume_flow, positive_up_to(10000 * lpm, lpm.symbol, lpm.scale),
               &L::charge_flow, "§2.2"),
      quantity("vapour_pressure", dim::pressure, positive_up_to(0.9 * bar, bar.symbol, bar.scale),
               &L::vapour_pressure, "dynamics.md §9.1 effect 10"),
      quantity("gas_release_pressure", dim::pressure, positive_up_to(0.99 * bar, bar.symbol, bar.scale),
               &L::gas_release_pressure, "dynamics.md §9.1 effect 10"),
      number("case_drain_share", closed(0, 0.99), &L::case_drain_share, "dynamics.md §9.1 effect 5"),
      quantity("line_b_volume", dim::volume, closed(1e-6, 10, "m3"), &L::line_b_volume, "eq. 4.10"),
      quantity("relief_override", dim::pressure, closed(0.1 * bar, 1000 * bar, bar.symbol, bar.scale),
               &L::relief_override, "dynamics.md §9.1 effect 3"),
      quantity("relief_rated_flow", dim::volume_flow, positive_up_to(10000 * lpm, lpm.symbol, lpm.scale),
               &L::relief_rated_flow, "the selected relief valve"),
      quantity("relief_time_constant", dim::time, closed(0, 1, "s"), &L::relief_time_constant, "thesis §VI"),
      quantity("charge_pressure", dim::pressure, closed(0, 100 * bar, bar.symbol, bar.scale),
               &L::charge_pressure, "§2.2"),
      quantity("check_cracking_pressure", dim::pressure, closed(0, 20 * bar, bar.symbol, bar.scale),
               &L::check_cracking_pressure, "dynamics.md §9.1 effect 4"),
      quantity("check_full_flow_pressure", dim::pressure,
               closed(0.01 * bar, 100 * bar, bar.symbol, bar.scale), &L::check_full_flow_pressure,
               "dynamics.md §9.1 effect 4"),
      number("polytropic_exponent", closed(1, adiabatic_exponent_air), &L::polytropic_exponent, "eq. 4.9"),
      quantity("friction_torque", dim::torque, closed(0, 1e7, "N*m"), &L::friction_torque, "eq. 2.5"),
      quantity("friction_smoothing_speed", dim::rotational_speed,
               closed(0.01 * rpm, 1000 * rpm, rpm.symbol, rpm.scale), &L::friction_smoothing_speed,
               "dynamics.md §9.1 effect 6"),
      number("relative_tolerance", closed(1e-10, 1e-3), &L::relative_tolerance, "dynamics.md §9.7"),
      number("absolute_tolerance", closed(1e-12, 1e-3), &L::absolute_tolerance, "dynamics.md §9.7"),
  };
  return rows;
}

}  // namespace hstcad::casefile
