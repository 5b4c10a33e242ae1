// Tests of the unit parser against independently known conversion constants.
#include "units/units.hpp"

#include <catch2/catch.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "units/display.hpp"

using namespace hstcad::units;
using Catch::Matchers::Contains;
using Catch::Matchers::Equals;

namespace {

/// SI value of a quantity string, asserting nothing else.
double si(const std::string& text, const dimension& expected) {
  return parse_quantity(text, expected).si;
}

/// Splits "a, b, c" as examples_for writes it.
std::vector<std::string> split_examples(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty() && item.front() == ' ') item.erase(0, 1);
    out.push_back(item);
  }
  return out;
}

const dimension named_dimensions[] = {
    dim::length,
    dim::area,
    dim::volume,
    dim::mass,
    dim::time,
    dim::current,
    dim::angle,
    dim::velocity,
    dim::rotational_speed,
    dim::force,
    dim::torque,
    dim::power,
    dim::pressure,
    dim::volume_flow,
    dim::displacement,
    dim::kinematic_viscosity,
    dim::density,
    dim::inertia,
    dim::viscous_friction,
    dim::flow_gain,
    dim::angle_per_current,
    dim::angle_per_pressure,
    dim::loss_coefficient,
};

}  // namespace

TEST_CASE("Pressure units convert to pascal", "[units]") {
  CHECK(si("1 Pa", dim::pressure) == Approx(1.0));
  CHECK(si("2.5 kPa", dim::pressure) == Approx(2500.0));
  CHECK(si("35 MPa", dim::pressure) == Approx(35e6));
  CHECK(si("0.2 GPa", dim::pressure) == Approx(2e8));
  CHECK(si("0.5 bar", dim::pressure) == Approx(5e4));
  CHECK(si("250 mbar", dim::pressure) == Approx(2.5e4));
  CHECK(si("1 psi", dim::pressure) == Approx(6894.757).epsilon(1e-6));
  CHECK(si("3000 psi", dim::pressure) == Approx(206.8427e5).epsilon(1e-6));
  CHECK(si("1e5 N/m2", dim::pressure) == Approx(1e5));
}

TEST_CASE("Flow units convert to cubic metres per second", "[units]") {
  CHECK(si("1 m3/s", dim::volume_flow) == Approx(1.0));
  CHECK(si("60 L/min", dim::volume_flow) == Approx(1e-3).epsilon(1e-12));
  CHECK(si("60 l/min", dim::volume_flow) == Approx(1e-3).epsilon(1e-12));
  CHECK(si("60 lpm", dim::volume_flow) == Approx(1e-3).epsilon(1e-12));
  CHECK(si("2 L/s", dim::volume_flow) == Approx(2e-3).epsilon(1e-12));
  CHECK(si("5 cm3/s", dim::volume_flow) == Approx(5e-6).epsilon(1e-12));
  CHECK(si("1 gpm", dim::volume_flow) == Approx(6.309020e-5).epsilon(1e-6));
}

TEST_CASE("Rotational speed units convert to radians per second", "[units]") {
  CHECK(si("1 rad/s", dim::rotational_speed) == Approx(1.0));
  CHECK(si("1450 rpm", dim::rotational_speed) == Approx(151.8436).epsilon(1e-6));
  CHECK(si("1450 rev/min", dim::rotational_speed) == Approx(151.8436).epsilon(1e-6));
  CHECK(si("1 rev/s", dim::rotational_speed) == Approx(6.283185).epsilon(1e-6));
}

TEST_CASE("Hertz is an inverse second and not a rotational speed", "[units]") {
  CHECK(parse_unit("Hz").dims == dimension{{0, 0, -1, 0, 0}});
  CHECK(parse_unit("Hz").dims == parse_unit("1/s").dims);
  REQUIRE_THROWS_AS(parse_quantity("50 Hz", dim::rotational_speed), parse_error);
}

TEST_CASE("Force units convert to newton", "[units]") {
  CHECK(si("3 N", dim::force) == Approx(3.0));
  CHECK(si("1.5 kN", dim::force) == Approx(1500.0));
  CHECK(si("2 MN", dim::force) == Approx(2e6));
  CHECK(si("1 lbf", dim::force) == Approx(4.448222).epsilon(1e-6));
}

TEST_CASE("Length units convert to metre", "[units]") {
  CHECK(si("2 m", dim::length) == Approx(2.0));
  CHECK(si("12 mm", dim::length) == Approx(0.012));
  CHECK(si("3 cm", dim::length) == Approx(0.03));
  CHECK(si("1.2 km", dim::length) == Approx(1200.0));
  CHECK(si("5 um", dim::length) == Approx(5e-6));
  CHECK(si("5 \u00b5m", dim::length) == Approx(5e-6));
  CHECK(si("5 \u03bcm", dim::length) == Approx(5e-6));
  CHECK(si("1 in", dim::length) == Approx(0.0254));
  CHECK(si("1 ft", dim::length) == Approx(0.3048));
}

TEST_CASE("Torque units convert to newton metre in every spelling", "[units]") {
  CHECK(si("81.2 N*m", dim::torque) == Approx(81.2));
  CHECK(si("81.2 N.m", dim::torque) == Approx(81.2));
  CHECK(si("81.2 Nm", dim::torque) == Approx(81.2));
  CHECK(si("81.2 N\u00b7m", dim::torque) == Approx(81.2));
  CHECK(si("1.2 kN*m", dim::torque) == Approx(1200.0));
  CHECK(si("81.2 lbf*ft", dim::torque) == Approx(110.09).epsilon(1e-4));
  CHECK(si("12 lbf*in", dim::torque) == Approx(1.355818).epsilon(1e-6));
  CHECK(si("5 J", dim::energy) == Approx(5.0));
  CHECK(si("2 kJ", dim::energy) == Approx(2000.0));
  CHECK(si("1 Wh", dim::energy) == Approx(3600.0));
}

TEST_CASE("Displacement units convert to cubic metres per radian", "[units]") {
  CHECK(si("1 m3/rad", dim::displacement) == Approx(1.0));
  CHECK(si("22.7 cm3/rev", dim::displacement) == Approx(3.61285e-6).epsilon(1e-5));
  CHECK(si("22.7 cc/rev", dim::displacement) == Approx(3.61285e-6).epsilon(1e-5));
  CHECK(si("1 cm3/rad", dim::displacement) == Approx(1e-6));
  CHECK(si("1 L/rev", dim::displacement) == Approx(1.591549e-4).epsilon(1e-6));
  CHECK(si("1 in3/rev", dim::displacement) == Approx(2.608082e-6).epsilon(1e-6));
}

TEST_CASE("Kinematic viscosity units convert to square metres per second", "[units]") {
  CHECK(si("40 cSt", dim::kinematic_viscosity) == Approx(4e-5));
  CHECK(si("40 mm2/s", dim::kinematic_viscosity) == Approx(4e-5));
  CHECK(si("0.4 St", dim::kinematic_viscosity) == Approx(4e-5));
  CHECK(si("4e-5 m2/s", dim::kinematic_viscosity) == Approx(4e-5));
}

TEST_CASE("Density units convert to kilograms per cubic metre", "[units]") {
  CHECK(si("870 kg/m3", dim::density) == Approx(870.0));
  CHECK(si("0.87 g/cm3", dim::density) == Approx(870.0));
  CHECK(si("0.87 kg/L", dim::density) == Approx(870.0));
}

TEST_CASE("Inertia units convert to kilogram square metre", "[units]") {
  CHECK(si("0.01 kg*m2", dim::inertia) == Approx(0.01));
  CHECK(si("0.01 kg.m2", dim::inertia) == Approx(0.01));
  CHECK(si("100 kg*cm2", dim::inertia) == Approx(0.01));
}

TEST_CASE("Power units convert to watt", "[units]") {
  CHECK(si("500 W", dim::power) == Approx(500.0));
  CHECK(si("7.5 kW", dim::power) == Approx(7500.0));
  CHECK(si("1.2 MW", dim::power) == Approx(1.2e6));
  CHECK(si("1 hp", dim::power) == Approx(745.7).epsilon(1e-4));
}

TEST_CASE("Time, current and angle units convert to SI", "[units]") {
  CHECK(si("2 s", dim::time) == Approx(2.0));
  CHECK(si("20 ms", dim::time) == Approx(0.02));
  CHECK(si("20 us", dim::time) == Approx(2e-5));
  CHECK(si("2 min", dim::time) == Approx(120.0));
  CHECK(si("1.5 h", dim::time) == Approx(5400.0));
  CHECK(si("2 A", dim::current) == Approx(2.0));
  CHECK(si("200 mA", dim::current) == Approx(0.2));
  CHECK(si("1 rad", dim::angle) == Approx(1.0));
  CHECK(si("180 deg", dim::angle) == Approx(3.141593).epsilon(1e-6));
  CHECK(si("90 \u00b0", dim::angle) == Approx(1.570796).epsilon(1e-6));
  CHECK(si("1 rev", dim::angle) == Approx(6.283185).epsilon(1e-6));
}

TEST_CASE("Volume and velocity units convert to SI", "[units]") {
  CHECK(si("2 m3", dim::volume) == Approx(2.0));
  CHECK(si("4 L", dim::volume) == Approx(4e-3));
  CHECK(si("4 l", dim::volume) == Approx(4e-3));
  CHECK(si("250 cm3", dim::volume) == Approx(2.5e-4));
  CHECK(si("250 mL", dim::volume) == Approx(2.5e-4));
  CHECK(si("0.15 m/s", dim::velocity) == Approx(0.15));
  CHECK(si("150 mm/s", dim::velocity) == Approx(0.15));
  CHECK(si("9 m/min", dim::velocity) == Approx(0.15));
}

TEST_CASE("Viscous friction accepts a per-radian and a per-speed spelling", "[units]") {
  CHECK(si("0.02 N*m*s/rad", dim::viscous_friction) == Approx(0.02));
  CHECK(si("0.02 N*m/(rad/s)", dim::viscous_friction) == Approx(0.02));
  // 1 N*m per rpm is 60/(2*pi) N*m*s/rad.
  CHECK(si("1 N*m/rpm", dim::viscous_friction) == Approx(9.549297).epsilon(1e-6));
}

TEST_CASE("Valve and actuator gains convert to SI", "[units]") {
  CHECK(si("2 m3/(rad*s)", dim::flow_gain) == Approx(2.0));
  CHECK(si("60 L/min/rad", dim::flow_gain) == Approx(1e-3));
  CHECK(si("0.1 rad/A", dim::angle_per_current) == Approx(0.1));
  CHECK(si("1 deg/mA", dim::angle_per_current) == Approx(17.45329).epsilon(1e-6));
  CHECK(si("1e-7 rad/Pa", dim::angle_per_pressure) == Approx(1e-7));
  CHECK(si("0.01 rad/bar", dim::angle_per_pressure) == Approx(1e-7));
}

TEST_CASE("Loss coefficients accept a power on a parenthesised group", "[units]") {
  CHECK(si("1 Pa*s2/m6", dim::loss_coefficient) == Approx(1.0));
  CHECK(si("1 bar/(m3/s)2", dim::loss_coefficient) == Approx(1e5));
  CHECK(si("1 bar/(m3/s)^2", dim::loss_coefficient) == Approx(1e5));
  // (1 L/min)^2 = (1/60000 m3/s)^2, so 1 bar per that is 1e5 * 3.6e9 Pa*s2/m6.
  CHECK(si("1 bar/(L/min)2", dim::loss_coefficient) == Approx(3.6e14));
}

TEST_CASE("Everything after a top-level slash divides", "[units]") {
  const unit u = parse_unit("kg/m/s2");
  CHECK(u.dims == dimension{{-1, 1, -2, 0, 0}});
  CHECK(u.dims == dim::pressure);
  CHECK(parse_unit("N*m/rad*s").dims == parse_unit("N*m/(rad*s)").dims);
  CHECK(parse_unit("m3/rad*s").dims == dim::flow_gain);
}

TEST_CASE("Negative powers and a leading one invert a unit", "[units]") {
  CHECK(parse_unit("s^-1").dims == parse_unit("1/s").dims);
  CHECK(parse_unit("m*s^-1").dims == dim::velocity);
  CHECK(parse_unit("1/min").scale == Approx(1.0 / 60.0));
  CHECK(parse_unit("m^3").dims == dim::volume);
  CHECK(parse_unit("m\u00b3/s").dims == dim::volume_flow);
  CHECK(parse_unit("m\u00b2/s").dims == dim::kinematic_viscosity);
}

TEST_CASE("Metre and minute are told apart by maximal symbol runs", "[units]") {
  CHECK(parse_unit("min").dims == dim::time);
  CHECK(parse_unit("min").scale == Approx(60.0));
  CHECK(parse_unit("m").dims == dim::length);
  CHECK(parse_unit("mm").scale == Approx(1e-3));
  CHECK(parse_unit("m/min").dims == dim::velocity);
}

TEST_CASE("Symbols are case-sensitive", "[units]") {
  REQUIRE_THROWS_WITH(parse_unit("Mm"), Equals("unknown unit \"Mm\"; did you mean \"mm\"?"));
  REQUIRE_THROWS_WITH(parse_unit("kpa"), Equals("unknown unit \"kpa\"; did you mean \"kPa\"?"));
  CHECK(parse_unit("MPa").scale == Approx(1e6));
}

TEST_CASE("The number may touch the unit and carry a sign or an exponent", "[units]") {
  CHECK(si("100bar", dim::pressure) == Approx(1e7));
  CHECK(si("-3 bar", dim::pressure) == Approx(-3e5));
  CHECK(si("+3 bar", dim::pressure) == Approx(3e5));
  CHECK(si("1e-5 m3/s", dim::volume_flow) == Approx(1e-5));
  CHECK(si("  .5 bar  ", dim::pressure) == Approx(5e4));
  CHECK(si("5 1/s", dimension{{0, 0, -1, 0, 0}}) == Approx(5.0));
}

TEST_CASE("A parsed quantity keeps the number and unit as written", "[units]") {
  const quantity q = parse_quantity(" 0.5 bar ", dim::pressure);
  CHECK(q.value == Approx(0.5));
  CHECK(q.si == Approx(5e4));
  CHECK(q.unit_text == "bar");
  CHECK(q.dims == dim::pressure);
}

TEST_CASE("A bare number is accepted only for a dimensionless field", "[units]") {
  const quantity q = parse_quantity("0.92", dim::none);
  CHECK(q.si == Approx(0.92));
  CHECK(q.dims == dim::none);
  CHECK(q.unit_text.empty());
}

TEST_CASE("A bare number for a dimensioned field names the unit it needs", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("100", dim::pressure),
                      Equals("a bare number needs a unit of pressure, e.g. \"100 bar\" "
                             "(accepted: bar, MPa, Pa, psi)"));
  REQUIRE_THROWS_WITH(parse_quantity("1450", dim::rotational_speed),
                      Contains("unit of rotational speed, e.g. \"1450 rpm\""));
}

TEST_CASE("A unit of the wrong dimension names both dimensions", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("5 N", dim::pressure),
                      Equals("unit \"N\" is a force, expected a pressure "
                             "(accepted: bar, MPa, Pa, psi)"));
  REQUIRE_THROWS_WITH(parse_quantity("5 rad", dim::inertia),
                      Equals("unit \"rad\" is an angle, expected an inertia "
                             "(accepted: kg*m2, kg*cm2, g*cm2)"));
  REQUIRE_THROWS_WITH(parse_quantity("5 kg/m", dim::pressure),
                      Contains("unit \"kg/m\" is in kg/m, expected a pressure"));
  REQUIRE_THROWS_WITH(parse_quantity("5 bar", dim::none), Contains("expected a dimensionless number"));
  // A volume is not a displacement: the radian is a dimension of its own.
  REQUIRE_THROWS_WITH(parse_quantity("22.7 cm3", dim::displacement),
                      Contains("is a volume, expected a displacement"));
}

TEST_CASE("An unknown unit suggests the closest known symbol", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("100 barr", dim::pressure),
                      Equals("unknown unit \"barr\"; did you mean \"bar\"?"));
  REQUIRE_THROWS_WITH(parse_unit("rmp"), Equals("unknown unit \"rmp\"; did you mean \"rpm\"?"));
  REQUIRE_THROWS_WITH(parse_unit("L/mni"), Contains("did you mean \"min\"?"));
  REQUIRE_THROWS_WITH(parse_unit("inch"), Contains("did you mean \"in\"?"));
}

TEST_CASE("An unknown unit far from every symbol gets no suggestion", "[units]") {
  REQUIRE_THROWS_WITH(parse_unit("furlong"), Equals("unknown unit \"furlong\""));
  REQUIRE_THROWS_WITH(parse_unit("q"), Equals("unknown unit \"q\""));
}

TEST_CASE("Text without a leading number is rejected with the expected form", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("abc", dim::pressure),
                      Equals("expected \"<number> <unit>\", got \"abc\""));
  REQUIRE_THROWS_WITH(parse_quantity("bar", dim::pressure),
                      Equals("expected \"<number> <unit>\", got \"bar\""));
  REQUIRE_THROWS_WITH(parse_quantity("--5 bar", dim::pressure),
                      Equals("expected \"<number> <unit>\", got \"--5 bar\""));
  REQUIRE_THROWS_WITH(parse_quantity("1,5 bar", dim::pressure),
                      Equals("expected \"<number> <unit>\", got \"1,5 bar\""));
}

TEST_CASE("A percentage is not a unit", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("5 %", dim::none), Equals("expected \"<number> <unit>\", got \"5 %\""));
}

TEST_CASE("A non-finite number is rejected", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("nan bar", dim::pressure), Equals("value is not a finite number"));
  REQUIRE_THROWS_WITH(parse_quantity("inf Pa", dim::pressure), Equals("value is not a finite number"));
  REQUIRE_THROWS_WITH(parse_quantity("-inf Pa", dim::pressure), Equals("value is not a finite number"));
  REQUIRE_THROWS_WITH(parse_quantity("1e999 Pa", dim::pressure), Contains("out of range"));
}

TEST_CASE("An empty value is rejected", "[units]") {
  REQUIRE_THROWS_WITH(parse_quantity("", dim::pressure), Equals("empty value; expected \"<number> <unit>\""));
  REQUIRE_THROWS_WITH(parse_quantity("   ", dim::pressure),
                      Equals("empty value; expected \"<number> <unit>\""));
}

TEST_CASE("Malformed unit expressions are rejected", "[units]") {
  REQUIRE_THROWS_WITH(parse_unit(""), Equals("empty unit"));
  REQUIRE_THROWS_WITH(parse_unit("N**m"), Equals("cannot read unit \"N**m\": unexpected \"*\""));
  REQUIRE_THROWS_WITH(parse_unit("N*"), Contains("ends too early"));
  REQUIRE_THROWS_WITH(parse_unit("(m3/s"), Contains("missing \")\""));
  REQUIRE_THROWS_WITH(parse_unit("m3)"), Contains("unexpected \")\""));
  REQUIRE_THROWS_WITH(parse_unit("s^"), Contains("expected a number after \"^\""));
  REQUIRE_THROWS_WITH(parse_unit("m999"), Contains("power is too large"));
  REQUIRE_THROWS_WITH(parse_unit("m0"), Contains("power of zero"));
  REQUIRE_THROWS_WITH(parse_unit("N m"), Contains("unexpected \"m\""));
  REQUIRE_THROWS_WITH(parse_unit(std::string(40, '(') + "m" + std::string(40, ')')),
                      Contains("too many nested parentheses"));
}

TEST_CASE("Named dimensions have readable names", "[units]") {
  CHECK(name_of(dim::pressure) == "pressure");
  CHECK(name_of(dim::volume_flow) == "flow");
  CHECK(name_of(dim::rotational_speed) == "rotational speed");
  CHECK(name_of(dim::torque) == "torque or energy");
  CHECK(name_of(dim::energy) == "torque or energy");
  CHECK(name_of(dim::displacement) == "displacement");
  CHECK(name_of(dim::kinematic_viscosity) == "kinematic viscosity");
  CHECK(name_of(dim::viscous_friction) == "viscous friction");
  CHECK(name_of(dim::flow_gain) == "flow gain");
  CHECK(name_of(dim::angle_per_current) == "angle per current");
  CHECK(name_of(dim::angle_per_pressure) == "angle per pressure");
  CHECK(name_of(dim::loss_coefficient) == "loss coefficient");
  CHECK(name_of(dim::none) == "dimensionless");
}

TEST_CASE("An unnamed dimension is named by its SI expression", "[units]") {
  const dimension odd{{-1, 1, 0, 0, 0}};
  CHECK(name_of(odd) == "kg/m");
  CHECK(si_unit_of(odd) == "kg/m");
  CHECK(si_unit_of(dimension{{-1, 1, -2, 1, 0}}) == "kg*A/(m*s2)");
}

TEST_CASE("SI unit strings are written per named dimension", "[units]") {
  CHECK(si_unit_of(dim::pressure) == "Pa");
  CHECK(si_unit_of(dim::volume_flow) == "m3/s");
  CHECK(si_unit_of(dim::rotational_speed) == "rad/s");
  CHECK(si_unit_of(dim::torque) == "N*m");
  CHECK(si_unit_of(dim::displacement) == "m3/rad");
  CHECK(si_unit_of(dim::kinematic_viscosity) == "m2/s");
  CHECK(si_unit_of(dim::density) == "kg/m3");
  CHECK(si_unit_of(dim::inertia) == "kg*m2");
  CHECK(si_unit_of(dim::power) == "W");
  CHECK(si_unit_of(dim::viscous_friction) == "N*m*s/rad");
  CHECK(si_unit_of(dim::flow_gain) == "m3/(rad*s)");
  CHECK(si_unit_of(dim::angle_per_current) == "rad/A");
  CHECK(si_unit_of(dim::angle_per_pressure) == "rad/Pa");
  CHECK(si_unit_of(dim::loss_coefficient) == "Pa*s2/m6");
}

TEST_CASE("Every SI unit string parses back to scale one and its own dimension", "[units]") {
  for (const dimension& d : named_dimensions) {
    INFO(name_of(d));
    const unit u = parse_unit(si_unit_of(d));
    CHECK(u.dims == d);
    CHECK(u.scale == Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("Every example unit parses with its own dimension", "[units]") {
  for (const dimension& d : named_dimensions) {
    INFO(name_of(d));
    const auto examples = split_examples(examples_for(d));
    CHECK(examples.size() >= 2);
    CHECK(examples.size() <= 5);
    for (const auto& example : examples) {
      INFO(example);
      CHECK(parse_unit(example).dims == d);
    }
  }
  CHECK(examples_for(dim::pressure) == "bar, MPa, Pa, psi");
}

TEST_CASE("to_si and from_si convert both ways", "[units]") {
  CHECK(to_si(22.7, "cm3/rev", dim::displacement) == Approx(3.61285e-6).epsilon(1e-5));
  CHECK(from_si(3.61285e-6, "cm3/rev", dim::displacement) == Approx(22.7).epsilon(1e-5));
  CHECK(from_si(151.8436, "rpm", dim::rotational_speed) == Approx(1450.0).epsilon(1e-6));
  CHECK(from_si(to_si(81.2, "lbf*ft", dim::torque), "lbf*ft", dim::torque) == Approx(81.2).epsilon(1e-12));
}

TEST_CASE("to_si and from_si reject a unit of the wrong dimension", "[units]") {
  REQUIRE_THROWS_WITH(to_si(1.0, "bar", dim::displacement),
                      Contains("unit \"bar\" is a pressure, expected a displacement"));
  REQUIRE_THROWS_WITH(from_si(1.0, "cm3", dim::displacement),
                      Contains("unit \"cm3\" is a volume, expected a displacement"));
  REQUIRE_THROWS_AS(to_si(1.0, "barr", dim::pressure), parse_error);
}

TEST_CASE("Each display unit is the unit its symbol names, with the scale worked by hand", "[units]") {
  namespace du = hstcad::units::display;
  struct expected {
    du::display_unit u;
    double scale;  // SI per display unit, by hand
  };
  const double pi = 3.14159265358979323846;
  const expected all[] = {
      {du::bar, 1e5},  {du::lpm, 1e-3 / 60}, {du::rpm, 2 * pi / 60}, {du::cm3_rev, 1e-6 / (2 * pi)},
      {du::mm, 1e-3},  {du::um, 1e-6},       {du::rad_s, 1},         {du::m_s, 1},
      {du::cSt, 1e-6}, {du::kW, 1e3},        {du::coef_bar, 1e5}};
  for (const auto& x : all) {
    INFO(x.u.symbol);
    CHECK(x.u.scale == Approx(x.scale).epsilon(1e-15));
    const unit parsed = parse_unit(x.u.symbol);
    CHECK(parsed.dims == x.u.dims);
    CHECK(parsed.scale == Approx(x.u.scale).epsilon(1e-15));
  }
  CHECK(du::one.scale == 1);
  CHECK(du::one.dims == dim::none);
  CHECK(si_unit_of(du::lpm.dims) == "m3/s");
  CHECK(si_unit_of(du::cm3_rev.dims) == "m3/rad");
  CHECK(250e5 / du::bar == Approx(250));
  CHECK(1450 * du::rpm == Approx(151.84364).epsilon(1e-7));
}
