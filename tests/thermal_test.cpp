// The heat balance (issue 23, item 4) against numbers the program does not compute: the steady
// oil temperature and the cooler from a heat balance written out here from the case's inputs (the
// reservoir, the lines' lengths and the selected pipes' outer diameters, the losses' energies),
// Walther's line against a hand evaluation of ISO VG 46's (ASTM D341), the temperature units, the
// case file's rules, and the results of a case without [thermal] left as they were.
#include "dynamics/thermal.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "app/commands.hpp"
#include "app/results.hpp"
#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "drive.hpp"
#include "dynamics/cycles.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "support.hpp"
#include "units/units.hpp"

using namespace hstcad;

namespace {

constexpr double pi = 3.14159265358979323846;

/// ISO VG 46 at 40 and 100 °C, as the winch example gives it.
const std::string vg46 = R"(viscosity_points = [
  { temperature = "40 degC", viscosity = "46 cSt" },
  { temperature = "100 degC", viscosity = "6.8 cSt" },
]
)";

/// [thermal] of a 40 L reservoir of 0.9 m² at a 40 °C ambient, the oil allowed 60 °C.
std::string thermal(const std::string& more = "") {
  return "\n[thermal]\nambient_temperature = \"40 degC\"\nmax_oil_temperature = \"60 degC\"\n"
         "reservoir_volume = \"40 L\"\nreservoir_surface = \"0.9 m2\"\n" +
         more;
}

/// Design 2 of Table 5.1 with `extra` appended and, when `points`, ISO VG 46's viscosity points.
case_file design2(const std::string& extra, bool points = false) {
  std::string text = test::read_text(test::example("hst-design2.toml"));
  if (points) text = test::edit(text, "density = \"858.2 kg/m3\"\n", "density = \"858.2 kg/m3\"\n" + vg46);
  return parse_case(text + extra, "hst-design2.toml");
}

/// A completed duty cycle run of `t` seconds with the given energies [J].
dynamics::cycle_run run_of(double t, double pump, double motor, double relief, double charge,
                           double lines = 0) {
  dynamics::cycle_run r;
  r.name = "made up";
  r.duration = t;
  r.energy.pump = pump;
  r.energy.motor = motor;
  r.energy.relief = relief;
  r.energy.charge = charge;
  r.energy.lines_estimate = lines;
  // Friction and viscous losses heat the gearbox and the load, not the oil: not counted.
  r.energy.friction = 7e3;
  r.energy.viscous = 9e3;
  return r;
}

/// The lines' outer surface of design 2 by hand: π·d_o·L of the suction, delivery and return
/// lines, their lengths from the case file (1, 2.5, 2.5 m) and d_o from the selected pipes [m2].
double design2_lines_surface(const design::design& d) {
  return pi * (d.suction.OD * 1.0 + d.delivery.OD * 2.5 + d.ret.OD * 2.5);
}

std::string case_error(const std::string& text) {
  return test::case_problems(text, "heat.toml");
}

}  // namespace

TEST_CASE("an absolute temperature reads in degC, °C, degF and K, and none below absolute zero", "[units]") {
  namespace u = hstcad::units;
  CHECK(u::parse_quantity("40 degC", u::dim::temperature).si == Approx(313.15).epsilon(1e-14));
  CHECK(u::parse_quantity("40 \u00b0C", u::dim::temperature).si == Approx(313.15).epsilon(1e-14));
  CHECK(u::parse_quantity("313.15 K", u::dim::temperature).si == 313.15);
  CHECK(u::parse_quantity("-40 degF", u::dim::temperature).si == Approx(233.15).epsilon(1e-14));  // −40 °C
  CHECK(u::parse_quantity("212 \u00b0F", u::dim::temperature).si == Approx(373.15).epsilon(1e-14));
  CHECK(u::parse_quantity("-273.15 degC", u::dim::temperature).si == Approx(0).margin(1e-12));
  CHECK(u::from_si(313.15, "degC", u::dim::temperature) == Approx(40).epsilon(1e-14));
  // Inside a compound unit a degree is a difference: W/(m2*degC) is W/(m2*K).
  CHECK(u::parse_quantity("12 W/(m2*degC)", u::dim::heat_transfer_coefficient).si == 12);
  CHECK(u::parse_quantity("1.88 kJ/(kg*K)", u::dim::specific_heat).si == Approx(1880));
  CHECK_THROWS_WITH(u::parse_quantity("-300 degC", u::dim::temperature),
                    Catch::Contains("below absolute zero"));
  CHECK_THROWS_WITH(u::parse_quantity("-1 K", u::dim::temperature), Catch::Contains("below absolute zero"));
  CHECK_THROWS_WITH(u::parse_quantity("40", u::dim::temperature), Catch::Contains("\"40 degC\""));
  CHECK_THROWS_WITH(u::parse_quantity("40 bar", u::dim::temperature),
                    Catch::Contains("expected a temperature"));
}

TEST_CASE("Walther's line through ISO VG 46's two points against a hand evaluation (ASTM D341)") {
  const auto w = dynamics::fit_walther({313.15, 46e-6}, {373.15, 6.8e-6});
  // By hand: Z = log10(log10(ν + 0.7)), B = (Z(46) − Z(6.8))/(log10 373.15 − log10 313.15),
  // A = Z(46) + B·log10 313.15; ν(T) = 10^(10^(A − B·log10 T)) − 0.7, evaluated on a calculator.
  CHECK(w.A == Approx(9.4179926).epsilon(1e-7));
  CHECK(w.B == Approx(3.6844415).epsilon(1e-7));
  CHECK(w.nu(313.15) == Approx(46e-6).epsilon(1e-12));
  CHECK(w.nu(373.15) == Approx(6.8e-6).epsilon(1e-12));
  CHECK(w.nu(333.15) == Approx(20.622748e-6).epsilon(1e-6));  // 60 °C
  CHECK(w.nu(353.15) == Approx(11.102611e-6).epsilon(1e-6));  // 80 °C
  CHECK(w.nu(273.15) == Approx(577.32136e-6).epsilon(1e-6));  // 0 °C, a cold start
  // The inverse: the case's 40 cSt holds at 43.11 °C.
  CHECK(w.temperature(40e-6) == Approx(273.15 + 43.111830).epsilon(1e-8));
  CHECK(w.temperature(w.nu(300)) == Approx(300).epsilon(1e-12));
}

TEST_CASE("the steady oil temperature and the cooler against the hand heat balance") {
  const auto c = design2(thermal("reservoir_mass = \"25 kg\"\n"));
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  // 20 s of 10 kJ pump, 20 kJ motor, 2 kJ relief and 4 kJ charge losses: P̄ = 36 kJ/20 s.
  const auto h = dynamics::balance_of(c, d, {run_of(20, 10e3, 20e3, 2e3, 4e3)}, false);
  REQUIRE(h.made());
  const double P = 1800;                                   // [W]
  const double G = 12 * (0.9 + design2_lines_surface(d));  // h·(A_res + A_lines) [W/K]
  const double V_lines = pi / 4 *
                         (d.suction.ID * d.suction.ID * 1.0 + d.delivery.ID * d.delivery.ID * 2.5 +
                          d.ret.ID * d.ret.ID * 2.5);            // [m3]
  const double C = 858.2 * (40e-3 + V_lines) * 1880 + 25 * 460;  // [J/K]
  CHECK(h.P == Approx(P).epsilon(1e-12));
  CHECK(h.G == Approx(G).epsilon(1e-12));
  CHECK(h.C == Approx(C).epsilon(1e-12));
  const double T_ss = 313.15 + P / G;
  CHECK(h.T_steady == Approx(T_ss).epsilon(1e-12));
  REQUIRE(T_ss > 333.15);  // above the 60 °C allowed: a cooler for the rest
  CHECK(h.cooler_needed);
  CHECK(h.ETD == Approx(20).epsilon(1e-12));
  CHECK(h.Q_cooler == Approx(P - G * 20).epsilon(1e-12));
  CHECK(h.G_cooler == Approx((P - G * 20) / 20).epsilon(1e-12));
  CHECK(h.T_work == Approx(333.15).epsilon(1e-14));
  // With the cooler the oil settles at T_max: G·ETD + G_c·ETD = P̄.
  CHECK((h.G + h.G_cooler) * h.ETD == Approx(P).epsilon(1e-12));
  CHECK(h.tau == Approx(C / (G + h.G_cooler)).epsilon(1e-12));
  CHECK(h.warm_up == Approx(h.tau * std::log(20.0)).epsilon(1e-12));  // from 40 °C to within 1 K of 60 °C
  CHECK(h.curve.T.front() == Approx(313.15));
  CHECK(h.curve.T.back() == Approx(333.15 - 20 * std::exp(-5.0)).epsilon(1e-12));
  CHECK(h.sources.front().ripple_bound == Approx(36e3 / C).epsilon(1e-12));
  CHECK(!h.walther);
  CHECK(h.nu_work == c.oil.nu);

  SECTION("a smaller heat needs no cooler, and its margin is T_max − T_ss") {
    const auto cool = dynamics::balance_of(c, d, {run_of(20, 1e3, 2e3, 0, 1e3)}, false);
    const double T = 313.15 + 200 / G;
    CHECK(cool.T_steady == Approx(T).epsilon(1e-12));
    CHECK(!cool.cooler_needed);
    CHECK(cool.G_cooler == 0);
    CHECK(cool.margin == Approx(333.15 - T).epsilon(1e-12));
    CHECK(cool.T_work == cool.T_steady);
  }
  SECTION("the hottest of several runs sizes the cooler") {
    const auto two =
        dynamics::balance_of(c, d, {run_of(10, 1e3, 1e3, 0, 0), run_of(20, 10e3, 20e3, 2e3, 4e3)}, false);
    CHECK(two.hottest == 1);
    CHECK(two.P == Approx(P));
  }
}

TEST_CASE("with the oil's viscosity points the working viscosity is fed back into the line loss") {
  const auto c = design2(thermal(), true);
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const double K_40 = losses::tabulate(c, d, 40e-6).total_coefficient;
  // A run whose lines' loss at the nominal 40 cSt is 600 J of its 20 s (30 W), and 300 W of the rest.
  const auto h = dynamics::balance_of(c, d, {run_of(20, 2e3, 3e3, 0, 1e3, 600)}, false);
  REQUIRE(h.made());
  REQUIRE(h.walther);
  const double G = 12 * (0.9 + design2_lines_surface(d));
  // The steady temperature is the fixed point T = T_a + (300 + 30·K_t(ν(T))/K_t(40 cSt))/G, to 0.01 K.
  const auto fixed = [&](double T) {
    const double nu = (std::pow(10.0, std::pow(10.0, 9.4179926 - 3.6844415 * std::log10(T))) - 0.7) * 1e-6;
    return 313.15 + (300 + 30 * losses::tabulate(c, d, nu).total_coefficient / K_40) / G;
  };
  CHECK(h.T_steady == Approx(fixed(h.T_steady)).margin(0.01));
  CHECK(h.iterations >= 2);
  CHECK(!h.cooler_needed);  // 330 W over about 20 W/K
  CHECK(h.nu_work == Approx(h.walther->nu(h.T_steady)).epsilon(1e-12));
  CHECK(h.table.nu == h.nu_work);
  CHECK(h.nu_start == Approx(46e-6).epsilon(1e-9));  // the start at the 40 °C ambient
  CHECK(*h.T_nominal == Approx(273.15 + 43.111830).epsilon(1e-8));
  // Hotter, thinner oil: the line loss falls below its nominal 30 W.
  CHECK(h.sources.front().lines < 30);
}

TEST_CASE("the winch example needs a cooler, sized on its hottest cycle, and writes /thermal") {
  const test::designed_drive dr("winch-cycle.toml");
  const auto& h = dr.r.thermal;
  REQUIRE(h.made());
  REQUIRE(h.cooler_needed);
  const double K_w = losses::tabulate(dr.c, dr.d, h.walther->nu(333.15)).total_coefficient;
  double hottest = 0;
  std::size_t counted = 0;
  for (const auto& run : dr.r.cycles) {
    if (!run.heat_balance) continue;  // the snag: an event, left out by the case
    ++counted;
    const auto& E = run.energy;
    // The lines' estimate scales with K_t from the case's viscosity to the working one (eq. 3.1).
    const double P =
        (E.pump + E.motor + E.relief + E.charge + E.lines_estimate * K_w / dr.r.setup.K_t) / run.duration;
    hottest = std::max(hottest, P);
  }
  CHECK(h.P == Approx(hottest).epsilon(1e-9));
  CHECK(counted == 4);
  CHECK(h.sources.size() == counted);
  CHECK(dr.r.cycles.size() == counted + 2);
  double A_lines = 0;
  for (const auto& [pipe, L] :
       {std::pair{*dr.d.line_a, 2.5}, std::pair{*dr.d.line_b, 2.5}, std::pair{dr.d.charge->suction, 1.0}})
    A_lines += pi * pipe.OD * L;
  const double G = 12 * (0.9 + A_lines);
  CHECK(h.G == Approx(G).epsilon(1e-12));
  CHECK(h.Q_cooler == Approx(hottest - G * 20).epsilon(1e-9));
  CHECK(h.G_cooler == Approx((hottest - G * 20) / 20).epsilon(1e-9));
  CHECK(h.nu_work == Approx(20.622748e-6).epsilon(1e-6));  // VG 46 at 60 °C

  auto run = app::design_case(dr.c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto j = app::results_json(run, &dr.r);
  REQUIRE(j.contains("thermal"));
  CHECK(j["thermal"]["cooler"]["rating_w_k"].get<double>() == Approx(h.G_cooler));
  CHECK(j["thermal"]["steady_temperature_k"].get<double>() == Approx(h.T_steady));
  CHECK(!app::thermal_csv(dr.r).empty());
}

TEST_CASE("a case without [thermal] has no /thermal and no heat balance") {
  const test::designed_drive dr("hst-design2.toml");
  CHECK(!dr.r.thermal.requested);
  auto run = app::design_case(dr.c, catalogue::load_library(HSTCAD_CATALOGUES));
  CHECK(!app::results_json(run, &dr.r).contains("thermal"));
}

TEST_CASE(
    "[thermal] and viscosity_points are refused where they break a rule, naming the file, line and value") {
  const std::string base = test::read_text(test::example("hst-design2.toml"));
  const auto with_points = [&](const std::string& points) {
    return test::edit(base, "density = \"858.2 kg/m3\"\n", "density = \"858.2 kg/m3\"\n" + points);
  };
  CHECK_THAT(case_error(with_points(
                 "viscosity_points = [ { temperature = \"40 degC\", viscosity = \"46 cSt\" } ]\n")),
             Catch::Contains("heat.toml:41:20: oil.viscosity_points: 1 points: expected exactly two points"));
  CHECK_THAT(
      case_error(with_points(
          "viscosity_points = [ { temperature = \"40 degC\", viscosity = \"46 cSt\" }, { temperature = "
          "\"313.15 K\", viscosity = \"6.8 cSt\" } ]\n")),
      Catch::Contains("oil.viscosity_points: 40 degC and 40 degC: the two points must be at different "
                      "temperatures"));
  CHECK_THAT(
      case_error(with_points(
          "viscosity_points = [ { temperature = \"40 degC\", viscosity = \"6.8 cSt\" }, { temperature = "
          "\"100 degC\", viscosity = \"46 cSt\" } ]\n")),
      Catch::Contains("6.8 cSt at 40 degC, 46 cSt at 100 degC: an oil's viscosity falls as its temperature "
                      "rises"));
  CHECK_THAT(
      case_error(with_points(
          "viscosity_points = [ { temperature = \"-300 degC\", viscosity = \"46 cSt\" }, { temperature = "
          "\"100 degC\", viscosity = \"6.8 cSt\" } ]\n")),
      Catch::Contains("oil.viscosity_points[0].temperature: \"-300 degC\": temperature -300 degC is below "
                      "absolute zero"));
  CHECK_THAT(
      case_error(with_points("viscosity_points = [ { temperature = \"40 degC\" }, { temperature = \"100 "
                             "degC\", viscosity = \"6.8 cSt\" } ]\n")),
      Catch::Contains(
          "heat.toml:41:22: oil.viscosity_points[0].viscosity: missing key; expected a kinematic viscosity"));

  const int at = test::line_of(base + thermal(), "[thermal]");
  CHECK_THAT(
      case_error(base + test::edit(thermal(), "\"60 degC\"", "\"30 degC\"")),
      Catch::Contains(fmt::format("heat.toml:{}:23: thermal.max_oil_temperature: 30 degC: must lie above "
                                  "the ambient temperature, 40 degC",
                                  at + 2)));
  CHECK_THAT(case_error(base + test::edit(thermal(), "ambient_temperature = \"40 degC\"\n", "")),
             Catch::Contains(
                 "thermal.ambient_temperature: missing key; expected a temperature such as \"40 degC\""));
  CHECK_THAT(case_error(base + test::edit(thermal(), "\"40 degC\"", "\"95 degC\"")),
             Catch::Contains("thermal.ambient_temperature: \"95 degC\": must lie in [-50 degC, 70 degC]"));
  CHECK_THAT(case_error(base + thermal("convection_coefficient = \"12 W/m2\"\n")),
             Catch::Contains("thermal.convection_coefficient: \"12 W/m2\": unit \"W/m2\""));
  CHECK_THAT(case_error(base + thermal("specific_heat = \"5000 J/(kg*K)\"\n")),
             Catch::Contains(
                 "thermal.specific_heat: \"5000 J/(kg*K)\": must lie in [1000 J/(kg*K), 3000 J/(kg*K)]"));
  CHECK_THAT(case_error(base + thermal("cooler = true\n")), Catch::Contains("thermal.cooler: unknown key"));
  // The heat comes from the dynamic model's large-signal runs.
  CHECK_THAT(
      case_error(test::read_text(test::example("ex1-cylinder.toml")) + thermal()),
      Catch::Contains("heat.toml:59:1: thermal: the heat balance takes its heat from the large-signal runs"));
  CHECK_THAT(case_error(base + "\n[dynamics.large_signal]\nenabled = false\n" + thermal()),
             Catch::Contains("[dynamics.large_signal] has enabled = false"));
}
