#include "dynamics/parameters.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "core/strings.hpp"
#include "design/geometry.hpp"
#include "units/display.hpp"

namespace hstcad::dynamics {

namespace {}  // namespace

appendix_b_estimate estimate(const hst_parameters& p) {
  const double w2 =
      p.beta_e / (p.J * p.V) * (p.D_m * p.D_m * p.eta_m / p.eta_v + p.K_q * p.K_p * p.B);  // eq. B.9
  appendix_b_estimate e;
  e.omega_0 = std::sqrt(w2);
  e.zeta = (p.B / p.J + p.beta_e / p.V * p.K_q * p.K_p) / (2 * e.omega_0);  // eq. B.10
  return e;
}

double tune_K_p(const hst_parameters& p, double zeta) {
  // eq. B.9/B.10 squared: (b + a·x)² = 4ζ²·c·(D²·η + B·x), x = K_q·K_p,
  // a = β/V, b = B/J, c = β/(J·V), η = η_m/η_v — a quadratic in x.
  const double a = p.beta_e / p.V, b = p.B / p.J, cc = p.beta_e / (p.J * p.V);
  const double D2eta = p.D_m * p.D_m * p.eta_m / p.eta_v;
  const double qa = a * a, qb = 2 * a * b - 4 * zeta * zeta * cc * p.B,
               qc = b * b - 4 * zeta * zeta * cc * D2eta;
  if (qc >= 0) return 0;                                // the load's own friction already gives at least ζ
  const double disc = qb * qb - 4 * qa * qc;            // > 0 since qa > 0 > qc
  const double x = (-qb + std::sqrt(disc)) / (2 * qa);  // the one positive root
  return x / p.K_q;
}

namespace {

/// Reports a [dynamics] key that is missing although the derivation needs it.
struct key_needed {
  problem_list& problems;
  const location& at;
  template <class T>
  void operator()(const T& v, const char* key, const std::string& why) const {
    if (!v) problems.add(at, std::string("dynamics.") + key, "", "missing key; " + why);
  }
};

/// The load and the motor: J, B, M shifted to the motor (eq. 2.3–2.5) and the chosen motor's
/// D_m, η_m, η_v, unless given.
void load_and_motor(const case_file& c, const design::design& d, hst_parameters& p) {
  const auto& R = c.dynamics;
  // Load and motor.
  const auto& sh = *d.shifted;
  p.J = R.J.value_or(sh.J);
  p.B = R.B.value_or(sh.B);
  p.M = R.M.value_or(sh.M);
  p.D_m = R.D_m.value_or(d.mot->D_m);
  p.eta_m = R.eta_m.value_or(d.mot->eta_m);
  p.eta_v = R.eta_v.value_or(d.mot->eta_v);
}

/// The equivalent bulk modulus β_e (eq. 4.8–4.10) and the oil volume V of the delivery line,
/// unless given.
void bulk_modulus_and_volume(const case_file& c, const design::design& d, dynamics_setup& s,
                             problem_list& problems, const location& at) {
  const auto& R = c.dynamics;
  auto& p = s.p;
  const key_needed need{problems, at};

  // Equivalent bulk modulus, eq. 4.8–4.10.
  if (R.beta_e) {
    p.beta_e = *R.beta_e;
  } else {
    need(R.oil_bulk_modulus, "oil_bulk_modulus", "β_o is needed for β_e (eq. 4.8), or give bulk_modulus");
    need(R.air_fraction, "air_fraction", "s is needed for β_e (eq. 4.8), or give bulk_modulus");
    if (R.oil_bulk_modulus && R.air_fraction) {
      s.beta_o = *R.oil_bulk_modulus;
      s.air_fraction = *R.air_fraction;
      s.beta_p = d.delivery.t() * d.delivery.E / d.delivery.ID;  // eq. 4.10
      const double P = R.air_pressure.value_or(c.p_s);
      s.beta_a = R.air == air_process::adiabatic ? adiabatic_exponent_air * P : P;  // eq. 4.9
      p.beta_e = 1 / (1 / s.beta_o + 1 / s.beta_p + s.air_fraction / s.beta_a);     // eq. 4.8
    }
  }
  // Oil volume of the delivery line.
  const double L_delivery = c.lines[static_cast<int>(line_id::delivery)].L;
  p.V = R.V.value_or(design::circle_area(d.delivery.ID) * L_delivery + R.added_volume);
}

/// The pump control coefficients of Appendix B: K_q, K_s (eq. B.1–B.7) and τ_p (eq. B.8), from
/// the pump's control data unless given; a fixed pump, or one that is not axial piston, needs them given.
void pump_coefficients(const case_file& c, const design::design& d, dynamics_setup& s, problem_list& problems,
                       const location& at) {
  const auto& R = c.dynamics;
  auto& p = s.p;

  // Pump control coefficients, Appendix B.
  const bool derive_pump = !(R.K_q && R.K_s && R.tau_p);
  if (derive_pump && !d.pump.ctrl) {
    problems.add(
        at, "dynamics", "",
        fmt::format("pump {} is fixed-displacement: the model of §4.1.3 needs a variable pump, or kq, ks "
                    "and tau_p given",
                    d.pump.id));
  } else if (derive_pump && d.pump.construction == pump_construction::none && !(R.K_q && R.K_s)) {
    problems.add(
        at, "dynamics", "",
        fmt::format("pump {} is not an axial piston pump: eq. B.2–B.7 need a swash plate or bent axis; "
                    "give kq and ks",
                    d.pump.id));
  } else if (d.pump.ctrl) {
    const auto& k = *d.pump.ctrl;
    s.phi_max = k.phi_max;
    s.U_max = k.I_max - k.I_0;                        // eq. B.1
    s.Q_pmax = d.pump.D_p * c.pump.n * d.pump.eta_v;  // the pump's net flow at full swivel
    const bool bent = d.pump.construction == pump_construction::bent_axis;
    const double g = bent ? std::sin(k.phi_max) : std::tan(k.phi_max);
    p.K_q = R.K_q.value_or(s.Q_pmax / g);        // eq. B.2 / B.6
    p.K_s = R.K_s.value_or(g / s.U_max);         // eq. B.5 / B.7
    p.tau_p = R.tau_p.value_or(k.T_swivel / 4);  // eq. B.8
  }
  if (R.K_q) p.K_q = *R.K_q;
  if (R.K_s) p.K_s = *R.K_s;
  if (R.tau_p) p.tau_p = *R.tau_p;
}

/// The operating point of §5.2 (eq. 2.7, 2.8, 2.13, 4.20–4.24 at rest) and the currents, the
/// relief setting and the step size of the runs. Throws input_error for an operating point the
/// pump cannot hold.
void operating_point_and_currents(const case_file& c, const design::design& d, const losses::loss_table& t,
                                  dynamics_setup& s) {
  const auto& R = c.dynamics;
  auto& p = s.p;
  const auto& sh = *d.shifted;

  // Operating point (§5.2) and currents.
  const reductor red = c.rot->red.value_or(reductor{});
  s.op.Omega_0 = red.N * *R.operating_speed;                                          // eq. 2.7
  s.op.P_0 = (p.M + p.B * s.op.Omega_0) / (p.D_m * p.eta_m);                          // eq. 2.8, 2.13
  const double K = p.K_s * p.K_q;                                                     // eq. B.4
  s.op.U_0 = p.D_m * s.op.Omega_0 / p.eta_v / K;                                      // eq. 4.20/4.21 at rest
  s.op.U_0c = (p.D_m * s.op.Omega_0 / (p.eta_v * p.K_q) + p.K_p * s.op.P_0) / p.K_s;  // eq. 4.24 at rest
  s.op.Q_0 = p.D_m * s.op.Omega_0 / p.eta_v;                                          // eq. 4.20 at rest
  s.Q_pump_max = d.pump.D_p * c.pump.n * d.pump.eta_v;
  // The operating point must be one the pump can hold (the linear model is about it).
  if (s.op.Q_0 > s.Q_pump_max)
    throw_input(
        R.where, "dynamics.operating_speed", short_number(*R.operating_speed) + " rad/s",
        fmt::format("the operating point needs a pump flow D_m·Ω_0/η_v = {} L/min, above the flow of pump {} "
                    "at full swivel, D_p·n·η_v = {} L/min",
                    short_number(s.op.Q_0 / units::display::lpm), d.pump.id,
                    short_number(s.Q_pump_max / units::display::lpm)));
  const double Omega_r = sh.Omega_m;
  const double P_r = (p.M + p.B * Omega_r) / (p.D_m * p.eta_m);
  s.U_rated = p.D_m * Omega_r / p.eta_v / K;
  s.U_m_given = R.basis_current.has_value();
  s.U_m = R.basis_current.value_or((p.D_m * Omega_r / (p.eta_v * p.K_q) + p.K_p * P_r) / p.K_s);
  s.relief_given = R.relief_setting.has_value();
  s.relief_setting = R.relief_setting.value_or(t.relief_setting);
  s.T = R.step.value_or(1e-3);
}

/// The rows of the parameter table, in the layout of Table 5.1, each naming its source.
void parameter_table(const case_file& c, const design::design& d, dynamics_setup& s) {
  const auto& R = c.dynamics;
  auto& p = s.p;
  std::vector<parameter_row>& rows = s.table;
  const auto row = [&](std::string key, std::string sym, std::string label, double v, std::string unit,
                       bool given, std::string src) {
    rows.push_back({std::move(key), std::move(sym), std::move(label), v, std::move(unit), given,
                    given ? std::string("given") : std::move(src)});
  };

  // The Table 5.1 layout (starred rows: what the simulation uses).
  row("inertia_kg_m2", "J", "inertia shifted to the motor", p.J, "kg*m2", R.J.has_value(), "eq. 2.3");
  row("viscous_friction_n_m_s_rad", "B", "viscous friction shifted to the motor", p.B, "N*m*s/rad",
      R.B.has_value(), "eq. 2.4");
  row("load_torque_n_m", "M", "load torque shifted to the motor", p.M, "N*m", R.M.has_value(), "eq. 2.5");
  row("displacement_m3_rad", "D_m", "motor displacement", p.D_m, "m3/rad", R.D_m.has_value(),
      "motor " + d.mot->id);
  row("mechanical_efficiency", "eta_m", "motor mechanical efficiency", p.eta_m, "-", R.eta_m.has_value(),
      "motor " + d.mot->id);
  row("volumetric_efficiency", "eta_v", "motor volumetric efficiency", p.eta_v, "-", R.eta_v.has_value(),
      "motor " + d.mot->id);
  row("bulk_modulus_pa", "beta_e", "equivalent bulk modulus", p.beta_e, "Pa", R.beta_e.has_value(),
      "eq. 4.8–4.10");
  row("volume_m3", "V", "oil volume of the delivery line", p.V, "m3", R.V.has_value(),
      "delivery pipe " + d.delivery.id + " × L_delivery + added volume");
  row("kq_m3_rad_s", "K_q", "pump flow gain", p.K_q, "m3/(rad*s)", R.K_q.has_value(),
      d.pump.construction == pump_construction::bent_axis ? "eq. B.6" : "eq. B.2");
  row("ks_rad_a", "K_s", "pump control gain", p.K_s, "rad/A", R.K_s.has_value(),
      d.pump.construction == pump_construction::bent_axis ? "eq. B.7" : "eq. B.5");
  row("tau_p_s", "tau_p", "pump control time constant", p.tau_p, "s", R.tau_p.has_value(), "eq. B.8");
  row("kp_rad_pa", "K_p", "pressure compensation gain", p.K_p, "rad/Pa", R.K_p.has_value(),
      !s.K_p_tuned           ? std::string("given")
      : s.K_p_source.empty() ? fmt::format("eq. B.9/B.10 for zeta = {}", short_number(s.target_damping))
                             : s.K_p_source);
  row("relief_setting_pa", "P_set", "relief valve setting", s.relief_setting, "Pa", s.relief_given,
      "1.1 × pump pressure (design)");
  row("basis_current_a", "U_m", "design control current with compensation", s.U_m, "A", s.U_m_given,
      "eq. 4.24 at the design speed");
  row("rated_current_a", "U", "control current at the design speed", s.U_rated, "A", false,
      "eq. 4.20/4.21 at the design speed");
  row("step_size_s", "T", "step size", s.T, "s", R.step.has_value(), "default 1 ms");
}

}  // namespace

dynamics_setup derive(const case_file& c, const design::design& d, const losses::loss_table& t,
                      const kp_tuner& tuner) {
  const auto& R = c.dynamics;
  problem_list problems;
  const location at = R.present ? R.where : location{c.path, 0, 0};
  if (!R.present) {
    problems.add(at, "dynamics", "",
                 "missing table [dynamics]: the simulation needs the operating point, "
                 "the oil's bulk modulus and air content, and K_p or target_damping");
    problems.throw_if_any();
  }
  if (!d.mot || !d.shifted)
    throw_input(at, "dynamics", "", "the dynamic model is of an HST with a motor (ch. IV)");
  const key_needed need{problems, at};

  dynamics_setup s;
  auto& p = s.p;
  load_and_motor(c, d, p);
  bulk_modulus_and_volume(c, d, s, problems, at);  // eq. 4.8–4.10
  pump_coefficients(c, d, s, problems, at);        // Appendix B

  need(R.operating_speed, "operating_speed", "the load speed Ω_l at the operating point (§5.2)");
  if (!R.K_p && !R.target_damping)
    problems.add(at, "dynamics.kp", "",
                 "missing key; give kp (rad/Pa) or target_damping to tune it (eq. B.9/B.10)");
  problems.throw_if_any();

  // Physical checks of the values given or derived (the ranges of single keys were checked when
  // the case was read; these are what derivations can still produce).
  const auto positive = [&](double v, const char* key, const char* what) {
    if (!(v > 0) || !std::isfinite(v))
      problems.add(at, std::string("dynamics.") + key, short_number(v),
                   std::string(what) + " must be positive");
  };
  positive(p.J, "inertia", "the shifted inertia J");
  positive(p.V, "volume", "the oil volume V");
  positive(p.beta_e, "bulk_modulus", "the bulk modulus β_e");
  positive(p.tau_p, "tau_p", "the pump time constant τ_p");
  positive(p.K_q, "kq", "K_q");
  positive(p.K_s, "ks", "K_s");
  problems.throw_if_any();

  if (R.K_p) {
    p.K_p = *R.K_p;
  } else {
    p.K_p = tune_K_p(p, *R.target_damping);
    s.K_p_tuned = true;
    s.target_damping = *R.target_damping;
  }
  if (R.relief_clip == "per_step") s.clip = clip_method::per_step;
  operating_point_and_currents(c, d, t, s);  // §5.2
  if (s.K_p_tuned && tuner) {
    const kp_tuning k = tuner(s);
    p.K_p = k.K_p;
    s.K_p_source = k.source;
    operating_point_and_currents(c, d, t, s);  // U_0c and U_m at the new K_p
  }
  parameter_table(c, d, s);  // Table 5.1
  const bool bent = d.pump.construction == pump_construction::bent_axis;
  s.reach = reach(p, s.U_max, bent ? std::sin(s.phi_max) : std::tan(s.phi_max), d.Omega_m);  // eq. B.5/B.7
  s.ratings = ratings_of(d);
  return s;
}

}  // namespace hstcad::dynamics
