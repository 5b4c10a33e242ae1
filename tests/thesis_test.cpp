// The thesis's printed figures, typed in from Appendix E and Table 5.1 as repaired in
// docs/thesis-corrections.md, against what hstcad computes for the bundled examples.
//
// A printed figure matches when it agrees to 1e-4 relative, or to half a unit of its last
// printed digit where the print carries fewer digits than that (".165 m/s").
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "app/commands.hpp"
#include "units/display.hpp"

using namespace hstcad;
using std::numbers::pi;

namespace {

using namespace units::display;

/// |actual − printed| within 1e-4 relative or half a unit of the print's last digit.
bool matches_print(double actual, double printed, int decimals) {
  const double tol = std::max(1e-4 * std::abs(printed), 0.5 * std::pow(10.0, -decimals));
  return std::abs(actual - printed) <= tol;
}

#define CHECK_PRINT(actual, printed, decimals)                    \
  do {                                                            \
    INFO(#actual " = " << (actual) << ", printed " << (printed)); \
    CHECK(matches_print((actual), (printed), (decimals)));        \
  } while (false)

app::design_run run(const std::string& example) {
  app::design_options o;
  o.case_path = std::string(HSTCAD_EXAMPLES) + "/" + example;
  o.catalogues = HSTCAD_CATALOGUES;
  return app::compute_design(o);
}

const losses::loss_item& item(const losses::loss_table& t, const std::string& id) {
  for (const auto& it : t.items)
    if (it.id == id) return it;
  FAIL("no loss item " << id);
  throw;  // unreachable
}

}  // namespace

TEST_CASE("EX1 selects the components of the thesis's printout") {
  const auto r = run("ex1-cylinder.toml");
  const auto& d = r.d;
  REQUIRE(d.cyl);
  CHECK(d.cyl->D_p == Approx(0.100));
  CHECK(d.cyl->D_r == Approx(0.070));
  CHECK(d.cyl->stroke_max == Approx(1.275));
  CHECK(d.pump.D_p / cm3_rev == Approx(63.0));
  CHECK(d.pump.eta_v == 0.85);
  CHECK(d.pump.eta_m == 0.92);
  CHECK(d.pump.n_max / rpm == Approx(1800));
  CHECK(d.pump.p_max / bar == Approx(175));
  CHECK(d.suction.dn == 32);
  CHECK(d.suction.ID == Approx(0.0351));
  CHECK(d.suction.OD == Approx(0.0422));
  CHECK(d.ret.dn == 32);
  CHECK(d.delivery.dn == 20);
  CHECK(d.delivery.ID == Approx(0.0209));
  CHECK(d.delivery.OD == Approx(0.0267));
  REQUIRE(d.dv);
  CHECK(d.dv->ng == 10);
  CHECK(d.dv->p_max / bar == Approx(315));
  CHECK(d.rv.ng == 10);
  CHECK(d.rv.p_max / bar == Approx(630));
  CHECK(d.filter.Q_max / lpm == Approx(150));
  CHECK(d.filter.filtration == Approx(10e-6));
  CHECK(d.filter.K_f / coef_bar == Approx(70000));
}

TEST_CASE("EX1 reproduces the printed flows, speeds and pressures") {
  const auto r = run("ex1-cylinder.toml");
  const auto& d = r.d;
  CHECK_PRINT(d.p_load / bar, 87.85, 2);
  CHECK_PRINT(d.Q_req / lpm, 70.686, 3);
  CHECK_PRINT(d.Q_th / lpm, 91.350, 3);
  CHECK_PRINT(d.Q_p / lpm, 77.648, 3);
  CHECK_PRINT(d.v_forward, 0.165, 3);
  CHECK_PRINT(d.v_backward, 0.323, 3);
  CHECK_PRINT(d.Q_ret / lpm, 39.600, 3);
}

TEST_CASE("EX1 reproduces every printed pressure loss and loss coefficient") {
  const auto r = run("ex1-cylinder.toml");
  const auto& t = r.losses;
  struct printed {
    const char* id;
    double dp_bar;
    double K_bar;
  };
  // Appendix E as repaired in thesis-corrections.md#job-ex1-the-printed-results (L4 ".57463" -> 0.67463, L5
  // ".07137" -> 0.07157, L5 coefficient "164306" -> 164300).
  for (const printed p : {printed{"suction", 0.08103, 48385}, printed{"delivery", 0.67712, 404308},
                          printed{"valve_p_a", 5.76551, 3442591}, printed{"line_a", 1.06758, 637452},
                          printed{"line_b", 0.67463, 1548723}, printed{"valve_b_t", 2.12301, 4873715},
                          printed{"return", 0.07157, 164300}, printed{"filter", 0.03049, 70000}}) {
    INFO(p.id);
    const auto& it = item(t, p.id);
    CHECK_PRINT(it.dp / bar, p.dp_bar, 5);
    CHECK_PRINT(it.coefficient / coef_bar, p.K_bar, 0);
  }
  // All EX1 lines are laminar, Re 598–1971 (thesis-corrections.md#job-ex1-the-typed-inputs).
  for (const char* id : {"suction", "delivery", "line_a", "line_b", "return"}) {
    INFO(id);
    CHECK(item(t, id).flow_regime == losses::regime::laminar);
  }
  CHECK_PRINT(item(t, "return").Re, 598.5, 1);
  CHECK_PRINT(item(t, "delivery").Re, 1971, 0);
}

TEST_CASE("EX1 reproduces the printed totals, pump pressure and relief setting") {
  const auto r = run("ex1-cylinder.toml");
  const auto& t = r.losses;
  CHECK_PRINT(t.inlet_pressure / bar, 1.08735, 5);
  CHECK_PRINT(t.total / bar, 10.40992, 5);
  CHECK_PRINT(t.total_coefficient / coef_bar, 6215769, 0);
  CHECK_PRINT(t.return_correction, 0.2601, 4);
  CHECK_PRINT(t.pump_pressure / bar, 96.84238, 5);
  CHECK_PRINT(t.relief_setting / bar, 106.52662, 5);
  // The printed 13.47593 kW is p·Q_p/0.93 (thesis-corrections.md#the-power-figure); hstcad reports p·Q_p and
  // p·Q_p/η_t.
  CHECK_PRINT(t.hydraulic_power / 0.93 / 1e3, 13.47593, 5);
  CHECK(t.shaft_power == Approx(t.hydraulic_power / (0.85 * 0.92)).epsilon(1e-12));
}

TEST_CASE("the total loss coefficient reproduces the total loss at the pump flow (eq. 3.1)") {
  for (const char* ex : {"ex1-cylinder.toml", "hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const auto r = run(ex);
    CHECK(r.losses.total_coefficient * r.d.Q_p * r.d.Q_p == Approx(r.losses.total).epsilon(1e-12));
  }
}

TEST_CASE("job 3 with the thesis's typed-in motor duty reproduces the printed motor figures") {
  // The thesis typed the motor duty directly: 81.212 N·m at 1260 rpm (Appendix E, job 3).
  auto r = run("hst-design2.toml");
  rotational_load typed;
  typed.type = motor_type::axial_piston;
  typed.M_l = 81.212;
  typed.Omega_l = 1260 * rpm;
  r.input.rot = typed;
  const auto d = design::select(r.input, r.lib);
  REQUIRE(d.mot);
  CHECK(d.mot->D_m / cm3_rev == Approx(22.70));
  CHECK(d.mot->n_max / rpm == Approx(5674));
  CHECK(d.mot->p_max / bar == Approx(350));
  CHECK(d.mot->eta_m == 0.94);
  CHECK(d.mot->J_m == Approx(0.00206));
  CHECK_PRINT(d.Q_req / lpm, 31.089, 3);
  CHECK_PRINT(d.p_load / bar, 239.137, 3);
  CHECK_PRINT(d.Q_ret / lpm, 28.602, 3);
  CHECK_PRINT(d.Omega_m / rpm, 1260.0, 1);
  // thesis-corrections.md#job-3-the-cad-run-of-design-no-2: required displacement 2π·M/(p·η_m) = 22.62
  // cm3/rev.
  CHECK_PRINT(d.candidates.front().entries.front().checks.front().limit / cm3_rev, 22.62, 2);
}

TEST_CASE("job 3 selects the thesis's pump, pipes and relief valve") {
  const auto r = run("hst-design2.toml");
  const auto& d = r.d;
  CHECK(d.pump.D_p / cm3_rev == Approx(28.1));
  CHECK(d.pump.D_p == Approx(0.447e-5).epsilon(1e-3));  // Table 5.1: 0.447e-5 m3/rad
  CHECK(d.pump.construction == pump_construction::bent_axis);
  CHECK(d.pump.p_max / bar == Approx(350));
  CHECK(d.pump.eta_v == 0.95);
  CHECK(d.pump.eta_m == 0.95);
  CHECK_PRINT(d.Q_p / lpm, 31.089, 3);  // a variable pump delivers the demand (§3.2 step 4)
  CHECK(d.suction.dn == 25);
  CHECK(d.suction.ID == Approx(0.0266));
  CHECK(d.ret.dn == 25);
  CHECK(d.delivery.dn == 15);
  CHECK(d.delivery.ID == Approx(0.0158));
  CHECK(d.delivery.OD == Approx(0.0213));
  CHECK_FALSE(d.dv);
  CHECK(d.rv.ng == 6);
  CHECK(d.rv.p_max / bar == Approx(630));
}

TEST_CASE("design 2's example differs from job 3 only by the thesis's rounding of the shifted load") {
  // The case gives the load and reductor of Table 5.1; eq. 2.4/2.5/2.7 give B = 20/36 + 0.01,
  // M = 36/6 + 0.5 and Ω = 6·210 rpm, so M_m = 81.1226 N·m where the thesis typed
  // 6.5 + 0.566·132 = 81.212 N·m. The load pressure scales with M_m exactly.
  const auto r = run("hst-design2.toml");
  const auto& s = *r.d.shifted;
  const double B = 20.0 / 36 + 0.01, Omega = 6 * 210 * rpm;
  CHECK(s.B == Approx(B).epsilon(1e-12));
  CHECK(s.M == Approx(6.5).epsilon(1e-12));
  CHECK(s.Omega_m == Approx(Omega).epsilon(1e-12));
  CHECK(s.M_m == Approx(6.5 + B * Omega).epsilon(1e-12));
  CHECK(r.d.p_load / bar == Approx(239.137 * s.M_m / 81.212).epsilon(2e-6));
  CHECK_PRINT(r.d.Q_req / lpm, 31.089, 3);  // the flow does not depend on the torque
}

TEST_CASE("design 1 reproduces the Table 5.1 CAD values") {
  const auto r = run("hst-design1.toml");
  const auto& d = r.d;
  REQUIRE(d.mot);
  // thesis-corrections.md#design-1s-motor: M + B·Ω = 36 + 20·21.99 = 475.8 N·m at 120 bar, η_m .93, needs
  // >= 4.26e-5 m3/rad; the radial piston motor is 4.743e-5 m3/rad (298 cm3/rev), J_m 0.1, η_m .93, η_v .90.
  CHECK_PRINT(d.shifted->M_m, 475.8, 1);
  CHECK_PRINT(d.candidates.front().entries.front().checks.front().limit * 1e5, 4.26, 2);
  CHECK(d.mot->type == motor_type::radial_piston);
  CHECK_PRINT(d.mot->D_m * 1e5, 4.743, 3);
  CHECK(d.mot->J_m == Approx(0.1));
  CHECK(d.mot->eta_m == 0.93);
  CHECK(d.mot->eta_v == 0.90);
  // Table 5.1 shifted parameters: J 8.0, B 20.0, M 36.0, Ω 22.0 rad/s.
  CHECK_PRINT(d.shifted->J, 8.0, 1);
  CHECK_PRINT(d.shifted->B, 20.0, 1);
  CHECK_PRINT(d.shifted->M, 36.0, 1);
  CHECK_PRINT(d.shifted->Omega_m, 22.0, 1);
  // Pump: 1.1·Q/n = 52.8 cm3/rev needed, 54.8 (0.872e-5 m3/rad) chosen, swash plate.
  CHECK(d.pump.construction == pump_construction::swash_plate);
  CHECK_PRINT(d.pump.D_p * 1e5, 0.872, 3);
  CHECK_PRINT(1.1 * d.Q_req / r.input.pump.n / cm3_rev, 52.75,
              2);  // thesis-corrections.md#hst-designs-the-10--pump-margin: 52.75
  // Table 5.1 pipe line: d = 0.0209 m.
  CHECK(d.delivery.ID == Approx(0.0209));
}

TEST_CASE("design 2 reproduces the Table 5.1 CAD values") {
  const auto r = run("hst-design2.toml");
  const auto& d = r.d;
  // Table 5.1: B 0.566, M 6.5, Ω 132.0; J 0.332 printed, 0.3293 by eq. 2.3 with J_m = 0.0015
  // (thesis-corrections.md#shifted-parameters-eq-2325). The CAD's motor has J_m = 0.00206 (job 3 printout),
  // giving 0.32984.
  CHECK_PRINT(d.shifted->B, 0.566, 3);
  CHECK_PRINT(d.shifted->M, 6.5, 1);
  CHECK_PRINT(d.shifted->Omega_m, 132.0, 0);
  CHECK(d.shifted->J == Approx((7.9 + 0.3) / 36 + 0.00206 + 0.1).epsilon(1e-12));
  CHECK(d.shifted->J == Approx(0.332).epsilon(0.01));
  // Pump: D_p >= 1.1·Q/n = 23.6 cm3/rev needed, 28.1 chosen.
  CHECK_PRINT(1.1 * d.Q_req / r.input.pump.n / cm3_rev, 23.6, 1);
}
