// Selection rules of §3.2 steps 1–8 on small catalogues written in the tests, so that each
// rule's boundary can be put exactly where the hand calculation says.
#include <catch2/catch.hpp>
#include <numbers>

#include "core/error.hpp"
#include "design/select.hpp"
#include "units/display.hpp"

using namespace hstcad;
using std::numbers::pi;

namespace {

using namespace units::display;

const char* cylinders =
    "id,type,piston_diameter_mm,rod_diameter_mm,max_stroke_mm,max_pressure_bar,source\n"
    "C63,AB,63,45,800,250,test\n"
    "C80,AB,80,56,1500,250,test\n"
    "C100,AB,100,70,1500,250,test\n"
    "C80E,E,80,56,1500,250,test\n";
const char* motors =
    "id,type,displacement_cm3_rev,max_speed_rpm,max_pressure_bar,inertia_kg_m2,mechanical_efficiency,"
    "volumetric_efficiency,source\n"
    "M10,axial_piston,10,6000,350,0.001,0.9,0.9,test\n"
    "M20,axial_piston,20,3000,350,0.002,0.9,0.9,test\n"
    "M40,axial_piston,40,4000,350,0.004,0.9,0.9,test\n";
const char* pumps =
    "id,type,control,construction,displacement_cm3_rev,max_speed_rpm,max_pressure_bar,volumetric_efficiency,"
    "mechanical_efficiency,max_swivel_angle_deg,control_current_min_a,control_current_max_a,min_swivel_time_"
    "s,"
    "source\n"
    "G10,gear,fixed,none,10,3000,250,0.9,0.9,,,,,test\n"
    "G20,gear,fixed,none,20,3000,250,0.9,0.9,,,,,test\n"
    "G40,gear,fixed,none,40,1200,250,0.9,0.9,,,,,test\n"
    "G50,gear,fixed,none,50,3000,250,0.9,0.9,,,,,test\n"
    "V20,axial_piston,variable,swash_plate,20,3000,350,0.9,0.9,15,0.2,0.6,1.2,test\n"
    "V30,axial_piston,variable,swash_plate,30,3000,350,0.9,0.9,15,0.2,0.6,1.2,test\n";
const char* pipes =
    "id,dn_mm,outer_diameter_mm,inner_diameter_mm,max_pressure_bar,elastic_modulus_gpa,source\n"
    "P10,10,17.1,12.5,300,200,test\n"
    "P15,15,21.3,15.8,300,200,test\n"
    "P20,20,26.7,20.9,260,200,test\n"
    "P25,25,33.4,26.6,100,200,test\n"
    "P32,32,42.2,35.1,200,200,test\n"
    "P40,40,48.3,40.9,180,200,test\n";
const char* dvalves =
    "id,ng,max_pressure_bar,max_flow_l_min,pa_c1_bar_per_l_min,pa_c2_bar_per_l_min2,pa_c3_bar_per_l_min3,"
    "bt_c1_bar_per_l_min,bt_c2_bar_per_l_min2,bt_c3_bar_per_l_min3,source\n"
    "D6,6,315,60,0,0.001,0,0,0.001,0,test\n"
    "D10,10,315,120,0,0.001,0,0,0.001,0,test\n"
    "D16,16,315,300,0,0.001,0,0,0.001,0,test\n";
const char* rvalves =
    "id,ng,max_pressure_bar,max_flow_l_min,source\n"
    "R6,6,630,60,test\n"
    "R10,10,630,120,test\n";
const char* filters =
    "id,max_flow_l_min,filtration_um,loss_coefficient_bar_s2_m6,max_pressure_bar,source\n"
    "F30,30,10,100000,20,test\n"
    "F60c,60,25,50000,20,test\n"
    "F60,60,10,60000,20,test\n"
    "F150,150,10,70000,20,test\n";

catalogue::library test_library() {
  catalogue::library lib;
  catalogue::load_family("cylinders", cylinders, "cylinders.csv", lib);
  catalogue::load_family("motors", motors, "motors.csv", lib);
  catalogue::load_family("pumps", pumps, "pumps.csv", lib);
  catalogue::load_family("pipes", pipes, "pipes.csv", lib);
  catalogue::load_family("directional_valves", dvalves, "directional_valves.csv", lib);
  catalogue::load_family("relief_valves", rvalves, "relief_valves.csv", lib);
  catalogue::load_family("filters", filters, "filters.csv", lib);
  return lib;
}

/// A cylinder case: F·k / p_s sets the piston area needed.
case_file cylinder_case(double F, double v, double stroke) {
  case_file c;
  c.circuit = circuit_kind::open;
  c.actuator = actuator_kind::cylinder;
  c.p_s = 100 * bar;
  c.cyl = cylinder_load{F, 1.0, v, stroke, cylinder_type::ab};
  c.pump = {pump_type::gear, pump_control::fixed, pump_construction::none, 1500 * rpm};
  c.oil = {4e-5, 870};
  return c;
}

const design::family_candidates& family(const design::design& d, const std::string& role) {
  for (const auto& f : d.candidates)
    if (f.role == role) return f;
  FAIL("no role " << role);
  throw;
}

}  // namespace

TEST_CASE("the shifted load parameters follow eq. 2.3 to 2.8") {
  // Table 5.1 design 2 with J_m = 0.0015 (thesis-corrections.md#shifted-parameters-eq-2325): J = 8.2/36 +
  // 0.1015 = 0.329278, B = 20/36 + 0.01 = 0.565556, M = 36/6 + 0.5 = 6.5, Ω_m = 6·Ω_l, M_m = M + B·Ω_m.
  rotational_load L;
  L.M_l = 36;
  L.Omega_l = 22;
  L.J_l = 7.9;
  L.B_l = 20;
  L.red = reductor{6, 0.3, 0.1, 0.01, 0.5};
  const auto s = design::shift_load(L, 0.0015);
  CHECK(s.J == Approx(0.329278).epsilon(1e-6));
  CHECK(s.B == Approx(0.565556).epsilon(1e-6));
  CHECK(s.M == Approx(6.5));
  CHECK(s.Omega_m == Approx(132));
  CHECK(s.M_m == Approx(6.5 + 0.565556 * 132).epsilon(1e-6));
  // Without a reductor N = 1 and the load acts directly (§2.3.1.2).
  L.red.reset();
  const auto t = design::shift_load(L, 0.1);
  CHECK(t.J == Approx(8.0));
  CHECK(t.B == Approx(20));
  CHECK(t.M == Approx(36));
  CHECK(t.Omega_m == Approx(22));
}

TEST_CASE("the cylinder is the smallest whose piston carries the load at the rated pressure") {
  const auto lib = test_library();
  // F = 40 kN at 100 bar needs A >= 4e-3 m2, i.e. D >= 71.4 mm: 63 fails, 80 passes.
  const auto d = design::select(cylinder_case(40e3, 0.1, 500e-3), lib);
  CHECK(d.cyl->id == "C80");
  CHECK(d.p_load == Approx(40e3 / (pi / 4 * 0.08 * 0.08)));
  CHECK(d.Q_req == Approx(pi / 4 * 0.08 * 0.08 * 0.1));
  // Only type AB rows are candidates; the E row is not.
  CHECK(family(d, "cylinder").entries.size() == 3);
}

TEST_CASE("a cylinder whose stroke is too short is passed over for the next size") {
  const auto lib = test_library();
  // F = 20 kN fits the 63 mm bore (3.12e-3 m2 -> 64 bar), but its stroke is 800 mm.
  const auto d = design::select(cylinder_case(20e3, 0.1, 1000e-3), lib);
  CHECK(d.cyl->id == "C80");
  const auto& c63 = family(d, "cylinder").entries.front();
  CHECK(c63.id == "C63");
  CHECK_FALSE(c63.feasible());
}

TEST_CASE("a fixed pump's net flow must cover the demand and the speed rating the prime mover") {
  const auto lib = test_library();
  // C80 at 0.1 m/s needs 30.16 L/min. At 1500 rpm and η_v 0.9: G20 gives 27.0, G40 would give
  // 54 L/min but is rated 1200 rpm, G50 gives 67.5 L/min.
  const auto d = design::select(cylinder_case(40e3, 0.1, 500e-3), lib);
  CHECK(d.pump.id == "G50");
  CHECK(d.Q_p == Approx(50 * cm3_rev * 1500 * rpm * 0.9));
  const auto& g40 = family(d, "pump").entries[2];
  CHECK(g40.id == "G40");
  CHECK(g40.checks[0].ok());
  CHECK_FALSE(g40.checks[1].ok());
  CHECK(g40.checks[1].margin() == Approx(1200.0 / 1500 - 1));
  // The updated speeds follow the pump's net flow.
  CHECK(d.v_forward == Approx(d.Q_p / d.A_p));
  CHECK(d.v_backward == Approx(d.Q_p / d.A_ann));
  CHECK(d.Q_ret == Approx(d.Q_p * (1 - (56.0 * 56.0) / (80.0 * 80.0))));
}

TEST_CASE("a variable pump in an HST circuit needs 10 percent geometric capacity over the demand") {
  const auto lib = test_library();
  case_file c;
  c.circuit = circuit_kind::closed;
  c.actuator = actuator_kind::motor;
  c.p_s = 200 * bar;
  rotational_load L;
  L.type = motor_type::axial_piston;
  L.M_l = 40;  // needs D >= 40/(200e5·0.9) = 2.222e-6 m3/rad = 13.96 cm3/rev -> M20
  L.Omega_l = 1000 * rpm;
  c.rot = L;
  c.pump = {pump_type::axial_piston, pump_control::variable, pump_construction::swash_plate, 1500 * rpm};
  c.oil = {4e-5, 870};
  const auto d = design::select(c, lib);
  CHECK(d.mot->id == "M20");
  // Q = D·n/η_v = 20·1000/0.9 cm3/min = 22.22 L/min; 1.1·Q/n = 16.30 cm3/rev -> V20 (20 cm3/rev).
  CHECK(d.Q_req / lpm == Approx(20.0 * 1000 / 0.9 / 1000));
  CHECK(d.pump.id == "V20");
  CHECK(d.Q_p == Approx(d.Q_req));  // a variable pump delivers the demand (§3.2 step 4)
  CHECK(d.Omega_m == Approx(1000 * rpm));
  CHECK(d.Q_ret == Approx(0.9 * d.Q_req));
  // With a margin of 1.3, 1.3·22.22/1500 = 19.26 still fits V20; with 1.4 (20.74) it does not.
  c.rules.pump_margin_hst = 1.4;
  CHECK(design::select(c, lib).pump.id == "V30");
}

TEST_CASE("pipes are the smallest bores within the velocity limits of section 2.3.4") {
  const auto lib = test_library();
  const auto d = design::select(cylinder_case(40e3, 0.1, 500e-3), lib);
  // Q_p = 67.5 L/min = 1.125e-3 m3/s. Delivery <= 4.5 m/s needs A >= 2.5e-4 m2, d >= 17.84 mm
  // -> P20 (20.9 mm). Suction <= 1.5 m/s needs d >= 30.90 mm -> P32 (35.1 mm).
  CHECK(d.delivery.id == "P20");
  CHECK(d.suction.id == "P32");
  CHECK(d.ret.id == "P32");
}

TEST_CASE("in a closed circuit the return line is also held to the delivery line's pressure rating") {
  const auto lib = test_library();
  case_file c;
  c.circuit = circuit_kind::closed;
  c.actuator = actuator_kind::motor;
  c.p_s = 150 * bar;
  rotational_load L;
  L.type = motor_type::axial_piston;
  L.M_l = 30;              // needs D >= 30/(150e5·0.9) = 13.96 cm3/rev -> M20
  L.Omega_l = 2000 * rpm;  // Q = 20·2000/0.9 = 44.44 L/min = 7.41e-4 m3/s
  c.rot = L;
  c.pump = {pump_type::axial_piston, pump_control::variable, pump_construction::swash_plate, 3000 * rpm};
  c.oil = {4e-5, 870};
  const auto d = design::select(c, lib);
  // Suction at 1.5 m/s needs d >= 25.08 mm: P25 (26.6 mm). The return line would take P25 too,
  // but P25 is rated 100 bar < 150 bar, so the closed circuit's return line is P32.
  CHECK(d.suction.id == "P25");
  CHECK(d.ret.id == "P32");
  CHECK(d.delivery.id == "P15");
  CHECK(family(d, "return_pipe").entries.front().checks.size() == 3);
  CHECK_FALSE(d.dv);  // no directional valve in the closed circuit
}

TEST_CASE("valve sizes follow eq. 2.19 and 2.21 from the delivery line's nominal size") {
  const auto lib = test_library();
  const auto d = design::select(cylinder_case(40e3, 0.1, 500e-3), lib);
  // DN20: directional NG >= 10 -> D10; relief NG >= 8 -> R10.
  CHECK(d.dv->id == "D10");
  CHECK(d.rv.id == "R10");
}

TEST_CASE("the filter is the smallest rated for the pump flow at 10 um or finer") {
  const auto lib = test_library();
  auto c = cylinder_case(15e3, 0.1, 500e-3);  // C63, Q_req = 18.7 L/min -> G20, 27 L/min
  auto d = design::select(c, lib);
  CHECK(d.Q_p / lpm == Approx(27.0));
  CHECK(d.filter.id == "F30");
  c.cyl->v = 0.15;  // 28.05 L/min -> G50 (67.5 L/min): F60c is 25 um, F60 too small, so F150
  d = design::select(c, lib);
  CHECK(d.filter.id == "F150");
  c.rules.filtration_max = 30e-6;  // a 25 um filter is now allowed but still too small
  CHECK(design::select(c, lib).filter.id == "F150");
}

TEST_CASE("when no entry fits, the error names the family, the rule and the closest entry") {
  const auto lib = test_library();
  // 80 kN at 100 bar needs D >= 100.9 mm; the largest AB cylinder is 100 mm.
  try {
    design::select(cylinder_case(80e3, 0.1, 500e-3), lib);
    FAIL("expected infeasible_error");
  } catch (const infeasible_error& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Matchers::Contains("no cylinder of type AB"));
    CHECK_THAT(m, Catch::Matchers::Contains("closest: C100"));
    CHECK_THAT(m,
               Catch::Matchers::Contains("load pressure F/A_p (eq. 2.10): 101.859 bar (needs <= 100 bar)"));
  }
  // A pump kind the catalogue does not have.
  auto c = cylinder_case(40e3, 0.1, 500e-3);
  c.pump.type = pump_type::vane;
  REQUIRE_THROWS_WITH(design::select(c, lib), Catch::Matchers::Contains("no fixed vane pump in pumps.csv"));
  // Demand above every pump: C100 at 0.2 m/s needs 94.2 L/min; G50 gives 67.5 L/min.
  c = cylinder_case(70e3, 0.2, 500e-3);
  REQUIRE_THROWS_WITH(design::select(c, lib),
                      Catch::Matchers::Contains("closest: G50, which fails net flow D_p·n·η_v at 1500 rpm "
                                                "(eq. 2.16): 67.5 L/min (needs >= 94.2478 L/min)"));
}

TEST_CASE("a rule's margin is relative to its limit") {
  const design::rule_check ge{"x", 110, 100, true, units::display::one};
  const design::rule_check le{"x", 3.6, 4.5, false, units::display::one};
  CHECK(ge.margin() == Approx(0.10));
  CHECK(le.margin() == Approx(0.20));
  CHECK(ge.ok());
  CHECK(le.ok());
  CHECK_FALSE((design::rule_check{"x", 99, 100, true, units::display::one}.ok()));
}
