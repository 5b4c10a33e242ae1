// The charged loop (issue 20): a closed HST designed as it is built, with a charge pump, both loop
// lines as delivery lines, cross-port relief valves, a charge relief, make-up check valves and a
// charge filter; the closest entry of an infeasible family; the case-file key and its errors.
// Expected values are worked out by hand from the bundled catalogues' rows, cited in comments.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "app/commands.hpp"
#include "app/init_cmd.hpp"
#include "app/results.hpp"
#include "core/error.hpp"
#include "design/select.hpp"
#include "losses/losses.hpp"
#include "review/review.hpp"
#include "support.hpp"
#include "units/display.hpp"

using namespace hstcad;
using Catch::Matchers::Contains;
using std::numbers::pi;

namespace {

using namespace units::display;

/// The mean velocity Q/(π/4·d²) of a flow Q [m³/s] in a bore d [m], by hand.
double mean_velocity(double Q, double d) {
  return Q / (pi / 4 * d * d);
}

const catalogue::library& bundled() {
  static const catalogue::library lib = catalogue::load_library(HSTCAD_CATALOGUES);
  return lib;
}

/// A forestry winch: 12 kN·m at the drum, 25 rpm, through a 30:1 winch gear, driven by a variable
/// swash-plate pump on a diesel at 1800 rpm. `pressure` and `loop` are put in; `extra` is appended.
std::string winch(const std::string& pressure, const std::string& loop, const std::string& extra = "") {
  return "[case]\ncircuit = \"closed\"\n" + (loop.empty() ? std::string() : "loop = \"" + loop + "\"\n") +
         "system_pressure = \"" + pressure +
         "\"\n"
         "[actuator]\nkind = \"motor\"\ntype = \"axial_piston\"\n"
         "[load]\ntorque = \"12000 N*m\"\nspeed = \"25 rpm\"\ninertia = \"50 kg*m2\"\n"
         "viscous_friction = \"0 N*m*s/rad\"\ndry_friction = \"0 N*m\"\n"
         "[reductor]\nratio = 30\ninertia_load_side = \"0 kg*m2\"\ninertia_motor_side = \"0 kg*m2\"\n"
         "viscous_friction = \"0 N*m*s/rad\"\ndry_friction = \"0 N*m\"\n"
         "[pump]\ntype = \"axial_piston\"\ncontrol = \"variable\"\nconstruction = \"swash_plate\"\n"
         "speed = \"1800 rpm\"\n"
         "[oil]\nviscosity = \"40 cSt\"\ndensity = \"870 kg/m3\"\n"
         "[layout]\ntank_height = \"0.5 m\"\n"
         "[layout.suction]\nlength = \"1 m\"\nt_joints = 0\nl_joints = 1\n"
         "[layout.delivery]\nlength = \"6 m\"\nt_joints = 1\nl_joints = 3\n"
         "[layout.return]\nlength = \"6 m\"\nt_joints = 1\nl_joints = 3\n" +
         extra;
}

/// Every rule of every chosen entry is met, and each loop component is rated at or above the
/// pressure a loop line reaches when a cross-port relief opens: its setting over the charge pressure.
void check_loop_ratings(const design::design& d, const losses::loss_table& t) {
  for (const auto& f : d.candidates)
    for (const auto& e : f.entries)
      if (e.chosen) {
        INFO(f.role << " " << e.id);
        CHECK(e.feasible());
      }
  const double p_high = t.relief_setting + d.charge->pressure;
  CHECK(d.line_a->p_max >= p_high);
  CHECK(d.line_b->p_max >= p_high);
  CHECK(d.charge->check.p_max >= p_high);
  CHECK(d.rv.p_max >= t.relief_setting);
  CHECK(d.charge->relief.p_max >= d.charge->pressure);
  CHECK(d.charge->filter.p_max >= t.charge_outlet);
}

}  // namespace

TEST_CASE("the charged example designs Table 5.1 design 2's task with both loop lines as delivery lines") {
  const case_file c = read_case(std::string(HSTCAD_EXAMPLES) + "/hst-design2-charged.toml");
  REQUIRE(c.loop == loop_layout::charged);
  const auto d = design::select(c, bundled());
  const auto t = losses::tabulate(c, d, c.oil.nu);
  // The pump and the motor are those of the thesis layout (Table 5.1 design 2): PV-AX-BA-28.1
  // (η_v 0.95, η_m 0.95) at 1450 rpm, MA-22.7 (η_v 0.92); the variable pump delivers the demand
  // Q_p = 31.0891 L/min; its maximum flow is D_p·n = 28.1 cm³ · 1450 rpm = 40.745 L/min.
  REQUIRE(d.pump.id == "PV-AX-BA-28.1");
  REQUIRE(d.mot->id == "MA-22.7");
  const double Q_p = 31.0891 * lpm, Q_max = 40.745 * lpm;
  CHECK(d.Q_p == Approx(Q_p).epsilon(1e-5));
  // Lines A and B: v <= 4.5 m/s at Q_p = 5.1815e-4 m³/s needs a bore of 12.11 mm; the rating must
  // reach 1.1 · 240 + 20 = 284 bar. Tubes by bore: 7, 8, 10, 11, 12 mm are too narrow; T20x3
  // (14 mm, 470 bar) passes: v = 5.1815e-4 / (π/4 · 0.014²) = 3.366 m/s.
  CHECK(d.p_loop_max == Approx(284 * bar));
  CHECK(d.line_a->id == "T20x3");
  CHECK(d.line_b->id == "T20x3");
  for (const auto* line : {&*d.line_a, &*d.line_b}) {
    CHECK(mean_velocity(d.Q_p, line->ID) == Approx(3.366).epsilon(1e-3));
    CHECK(mean_velocity(d.Q_p, line->ID) <= c.rules.v_delivery_max);
  }
  // Cross-port relief: 264 bar and the full pump flow 40.745 · 0.95 = 38.71 L/min: LRV-NG6-420.
  CHECK(d.rv.id == "LRV-NG6-420");
  // The charge pump: 15 % of 40.745 = 6.112 L/min; the leakage is 0.05 · 40.745 + 0.08 · 31.089 =
  // 4.524 L/min. Gear pumps at 1450 rpm, η_v 0.92: 3.57 -> 4.762, 4.5 -> 6.003 (short), 6.51 ->
  // 8.684 L/min: PF-GR-6.51.
  REQUIRE(d.charge);
  const auto& ch = *d.charge;
  CHECK(ch.Q_max == Approx(Q_max).epsilon(1e-6));
  CHECK(ch.Q_leak == Approx(0.05 * 40.745 * lpm + 0.08 * 31.0891 * lpm).epsilon(1e-5));
  CHECK(ch.pump.id == "PF-GR-6.51");
  CHECK(ch.flow == Approx(8.6844 * lpm).epsilon(1e-4));
  CHECK(ch.flow >= 0.15 * Q_max);
  CHECK(ch.pressure == Approx(20 * bar));
  // Charge suction at 8.684 L/min and 1.5 m/s needs 11.08 mm: SCH40-DN15 (15.8 mm). The charge
  // filter CF-15-10, the charge relief CRV-NG6-40, the check valves CV-NG6-420 (30 L/min, 420 bar).
  CHECK(ch.suction.id == "SCH40-DN15");
  CHECK(ch.filter.id == "CF-15-10");
  CHECK(ch.relief.id == "CRV-NG6-40");
  CHECK(ch.check.id == "CV-NG6-420");
  CHECK_FALSE(ch.drain);
  // Power: the filter loses 4.8e6 bar/(m³/s)² · (1.44740e-4 m³/s)² = 0.10056 bar; 20.10056e5 Pa ·
  // 1.44740e-4 m³/s = 290.94 W of oil power, / (0.92 · 0.88) = 359.35 W at the shaft.
  CHECK(ch.power == Approx(359.35).epsilon(1e-4));
  CHECK(t.charge_power == Approx(ch.power));
  CHECK(t.shaft_power == Approx(t.hydraulic_power / (0.95 * 0.95) + ch.power));
  check_loop_ratings(d, t);
  // The table has both directions; their lines are the same length and bore, so the same pressure.
  CHECK(t.pump_pressure_a == Approx(t.pump_pressure_b));
  CHECK(t.pump_pressure == Approx(std::max(t.pump_pressure_a, t.pump_pressure_b)));
  std::vector<std::string> ids;
  for (const auto& it : t.items) ids.push_back(it.id);
  CHECK(ids == std::vector<std::string>{"line_a", "line_b", "line_b_high", "line_a_low", "charge_suction",
                                        "charge_filter"});
  // Line A high, by hand (eq. 2.23–2.26): v = 3.36598 m/s, Re = v·d/ν = 3.36598 · 0.014 / 4e-5 =
  // 1178.1 (laminar), f = 64/Re = 0.054325; K = (f·2.5/0.014 + 0.1·1 + 1.3·2)·ρ/(2A²) with
  // A = π/4·0.014² and ρ = 858.2: (9.7009 + 2.7) · 1.81079e10 = 2.24553e11 Pa·s²/m⁶, Δp = K·Q_p² =
  // 0.60289 bar. Line B carries η_v·Q_p = 28.602 L/min back; the pump pressure is the load pressure
  // 238.8756 bar plus both lines' losses.
  const double v = d.Q_p / (pi / 4 * 0.014 * 0.014), Re = v * 0.014 / 4e-5, f = 64 / Re;
  const double K = (f * 2.5 / 0.014 + 0.1 * 1 + 1.3 * 2) * 858.2 / (2 * std::pow(pi / 4 * 0.014 * 0.014, 2));
  CHECK(t.items[0].dp == Approx(K * d.Q_p * d.Q_p).epsilon(1e-9));
  CHECK(t.items[0].dp == Approx(0.60289 * bar).epsilon(1e-4));
  CHECK(t.items[1].Q == Approx(0.92 * d.Q_p));
  CHECK(t.pump_pressure_a == Approx(d.p_load + t.items[0].dp + t.items[1].dp));
  // No finding says a loop component is rated below its relief setting.
  for (const auto& x : review::review(c, d, t)) CHECK(x.code != "loop-rating-below-relief");
}

TEST_CASE("a forestry winch at 280 bar finds its tubes, hoses, valves and charge pump in the charged loop") {
  const case_file c = parse_case(winch("280 bar", "charged"), "winch.toml");
  const auto d = design::select(c, bundled());
  const auto t = losses::tabulate(c, d, c.oil.nu);
  // M = 12000/30 = 400 N·m: D_m >= 400/(280e5 · 0.94) = 95.49 cm³/rev -> MA-107 at 750 rpm;
  // Q_req = 107 cm³ · 750 rpm / 0.92 = 87.228 L/min; the pump needs 1.1 · 87.228 = 95.95 L/min at
  // 1800 rpm -> PV-AX-SW-54.8 (98.64 L/min).
  REQUIRE(d.mot->id == "MA-107");
  REQUIRE(d.pump.id == "PV-AX-SW-54.8");
  CHECK(d.Q_p == Approx(87.228 * lpm).epsilon(1e-4));
  // Lines: v <= 4.5 m/s at 1.4538e-3 m³/s needs 20.28 mm, the rating 1.1 · 280 + 20 = 328 bar.
  // 20 mm bores are too narrow, T30x3 (24 mm) is rated 313 bar; T35x5 (25 mm, 447 bar) passes at
  // v = 1.4538e-3 / (π/4 · 0.025²) = 2.962 m/s.
  CHECK(d.line_a->id == "T35x5");
  CHECK(d.line_b->id == "T35x5");
  CHECK(mean_velocity(d.Q_p, d.line_a->ID) == Approx(2.962).epsilon(1e-3));
  // Relief: 308 bar and 98.64 · 0.95 = 93.71 L/min -> LRV-NG10-420 (120 L/min).
  CHECK(d.rv.id == "LRV-NG10-420");
  // Charge: 15 % of 98.64 = 14.796 L/min > the leakage 0.05 · 98.64 + 0.08 · 87.228 = 11.910 L/min.
  // PF-GR-8.67 gives 8.67 · 1.8 · 0.92 = 14.357 L/min (short); PF-GR-12.11 gives 20.054 L/min.
  const auto& ch = *d.charge;
  CHECK(ch.Q_required == Approx(0.15 * 98.64 * lpm).epsilon(1e-5));
  CHECK(ch.pump.id == "PF-GR-12.11");
  CHECK(ch.flow == Approx(20.0542 * lpm).epsilon(1e-4));
  CHECK(ch.flow >= 0.15 * ch.Q_max);
  // Suction at 20.054 L/min needs 16.84 mm: SCH40-DN20. The filter: CF-30-25 is too coarse, CF-30-10.
  CHECK(ch.suction.id == "SCH40-DN20");
  CHECK(ch.filter.id == "CF-30-10");
  CHECK(ch.check.id == "CV-NG6-420");
  check_loop_ratings(d, t);

  // The same loop in hoses: 2SN DN25 (25.4 mm) is rated 165 bar, 4SH DN25 380 bar.
  const case_file h =
      parse_case(winch("280 bar", "charged", "[rules]\nloop_lines = \"hoses\"\n"), "winch.toml");
  const auto dh = design::select(h, bundled());
  CHECK(dh.line_a->id == "H4SH-DN25");
  check_loop_ratings(dh, losses::tabulate(h, dh, h.oil.nu));
}

TEST_CASE("the charge pump covers the flushing flow and the case drain line is sized by the drain flow") {
  // The winch at 280 bar with a flushing valve of 10 L/min: leakage 11.910 + 10 = 21.910 L/min is
  // more than 15 % (14.796): PF-GR-12.11 (20.054) is short, PF-GR-16.2 gives 16.2 · 1.8 · 0.92 =
  // 26.827 L/min. The drain carries 21.910 L/min: at 1.5 m/s 17.59 mm, SCH40-DN20 (20.9 mm).
  const case_file c = parse_case(winch("280 bar", "charged",
                                       "[layout.drain]\nlength = \"4 m\"\nt_joints = 0\nl_joints = 2\n"
                                       "[rules]\nflushing_flow = \"10 L/min\"\n"),
                                 "winch.toml");
  const auto d = design::select(c, bundled());
  const auto& ch = *d.charge;
  CHECK(ch.Q_flushing == Approx(10 * lpm));
  CHECK(ch.Q_required == Approx(21.910 * lpm).epsilon(1e-4));
  CHECK(ch.pump.id == "PF-GR-16.2");
  CHECK(ch.flow == Approx(26.827 * lpm).epsilon(1e-4));
  REQUIRE(ch.drain);
  CHECK(ch.Q_drain == Approx(21.910 * lpm).epsilon(1e-4));
  CHECK(ch.drain->id == "SCH40-DN20");
  const auto t = losses::tabulate(c, d, c.oil.nu);
  CHECK(t.items.back().id == "case_drain");
  CHECK(t.items.back().Q == Approx(ch.Q_drain));
}

TEST_CASE("with no feasible entry the closest is the one with the smallest shortfall on its failed rules") {
  // The winch at 230 bar in the thesis layout: M = 400 N·m needs 116.2 cm³/rev -> MA-125;
  // Q_p = 125 cm³ · 750 rpm / 0.92 = 101.90 L/min = 1.6984e-3 m³/s. The return line must keep
  // 1.5 m/s (37.97 mm) and be rated 230 bar (§2.3.4). Shortfalls, summed over the failed rules:
  // DN25 v 3.056 m/s: 1.037; DN32 v 1.755 m/s and 201 bar: 0.170 + 0.126 = 0.296; DN40 183 bar:
  // 0.204; DN50 155 bar: 0.326; ... DN300 76 bar: 0.670. Counting the failed rules named DN300.
  const case_file c = parse_case(winch("230 bar", ""), "winch.toml");
  try {
    design::select(c, bundled());
    FAIL("expected infeasible_error");
  } catch (const infeasible_error& e) {
    CHECK_THAT(e.what(), Contains("no return pipe in"));
    CHECK_THAT(e.what(),
               Contains("closest: SCH40-DN40, which fails pressure rating, a main line of the closed "
                        "circuit (§2.3.4): 183 bar (needs >= 230 bar)"));
  }
  // The same winch in the charged loop finds its lines: 1.1 · 230 + 20 = 273 bar, and 1.6984e-3 m³/s
  // at 4.5 m/s needs a bore of 21.92 mm: T30x3 (24 mm, 313 bar).
  const case_file k = parse_case(winch("230 bar", "charged"), "winch.toml");
  const auto d = design::select(k, bundled());
  CHECK(d.line_a->id == "T30x3");
  check_loop_ratings(d, losses::tabulate(k, d, k.oil.nu));
}

TEST_CASE("the loop key belongs to a closed circuit and its words and rules are checked") {
  const auto problems = [](const std::string& text) {
    try {
      parse_case(text, "bad.toml");
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Without the key a closed circuit keeps the thesis layout.
  CHECK(parse_case(winch("280 bar", ""), "w.toml").loop == loop_layout::thesis);
  CHECK(parse_case(winch("280 bar", "thesis"), "w.toml").loop == loop_layout::thesis);
  CHECK_THAT(
      problems(winch("280 bar", "charge")),
      Contains("bad.toml:3:8: case.loop: \"charge\": unknown word; accepted: \"thesis\" or \"charged\" "
               "(did you mean \"charged\"?)"));
  std::string open = test::read_text(std::string(HSTCAD_EXAMPLES) + "/ex1-cylinder.toml");
  open.replace(open.find("circuit = \"open\""), 16, "circuit = \"open\"\nloop = \"charged\"");
  CHECK_THAT(problems(open), Contains("case.loop: \"charged\": a loop layout belongs to a closed circuit "
                                      "(circuit = \"closed\"); an open circuit has none"));
  CHECK_THAT(
      problems(winch("280 bar", "", "[rules]\ncharge_flow_fraction = 0.1\n")),
      Contains("rules.charge_flow_fraction: 0.1: belongs to the charged loop (case.loop = \"charged\" in "
               "a closed circuit)"));
  CHECK_THAT(problems(winch("280 bar", "charged", "[rules]\ncharge_flow_fraction = 0.01\n")),
             Contains("rules.charge_flow_fraction: 0.01: must lie in [0.05, 1]"));
  CHECK_THAT(problems(winch("280 bar", "charged", "[rules]\ncharge_pressure = \"2 bar\"\n")),
             Contains("rules.charge_pressure: \"2 bar\": must lie in [5 bar, 60 bar]"));
  CHECK_THAT(problems(winch("280 bar", "charged", "[rules]\nloop_lines = \"pipes\"\n")),
             Contains("rules.loop_lines: \"pipes\": unknown word; accepted: \"tubes\" or \"hoses\""));
  CHECK_THAT(
      problems(winch("280 bar", "", "[layout.drain]\nlength = \"4 m\"\nt_joints = 0\nl_joints = 2\n")),
      Contains(
          "layout.drain: a table: only the charged loop has a case drain line (case.loop = \"charged\")"));
}

TEST_CASE("results.json has the charge pump and the loop lines in the charged layout only") {
  const auto run = [](const std::string& example) {
    app::design_options o;
    o.catalogues = HSTCAD_CATALOGUES;
    o.case_path = std::string(HSTCAD_EXAMPLES) + "/" + example;
    return app::results_json(app::compute_design(o));
  };
  const auto j = run("hst-design2-charged.toml");
  const auto& cp = j["design"]["charge_pump"];
  CHECK(cp["id"] == "PF-GR-6.51");
  CHECK(cp["displacement_m3_rad"].get<double>() == Approx(6.51e-6 / (2 * pi)));
  CHECK(cp["flow_m3_s"].get<double>() == Approx(6.51e-6 * 1450 / 60 * 0.92));
  CHECK(cp["power_w"].get<double>() == Approx(359.35).epsilon(1e-4));
  CHECK(j["design"]["pipes"]["line_a"]["id"] == "T20x3");
  CHECK(j["design"]["pipes"]["line_b"]["id"] == "T20x3");
  CHECK(j["case"]["loop"] == "charged");
  CHECK(j["losses"]["items"][0]["direction"] == "a_high");
  const auto thesis = run("hst-design2.toml");
  CHECK_FALSE(thesis["design"].contains("charge_pump"));
  CHECK_FALSE(thesis["design"]["pipes"].contains("line_a"));
  CHECK_FALSE(thesis["case"].contains("loop"));
}

TEST_CASE("hstcad init hst writes a charged case that designs without a warning about its layout") {
  const case_file c = parse_case(app::starter_case("hst"), "my-drive.toml");
  REQUIRE(c.loop == loop_layout::charged);
  const auto d = design::select(c, bundled());
  const auto t = losses::tabulate(c, d, c.oil.nu);
  check_loop_ratings(d, t);
  // Table 5.1 design 1 at 120 bar: the rating 1.1 · 120 + 20 = 152 bar; the case drain line is sized.
  CHECK(d.p_loop_max == Approx(152 * bar));
  CHECK(d.charge->drain);
  CHECK(d.charge->flow >= 0.1 * d.charge->Q_max);
  for (const auto& f : review::review(c, d, t)) {
    INFO(f.text());
    CHECK(f.level != review::severity::warning);
  }
}

TEST_CASE("a loop component rated below the relief setting over the charge pressure is a warning") {
  const case_file c = read_case(std::string(HSTCAD_EXAMPLES) + "/hst-design2-charged.toml");
  auto d = design::select(c, bundled());
  const auto t = losses::tabulate(c, d, c.oil.nu);
  // As if line B were a hose rated 250 bar: the relief opens at 1.1 · ΔP_p over the 20 bar low line.
  d.line_b->p_max = 250 * bar;
  d.line_b->id = "H2SN-DN16";
  const double p_high = 1.1 * t.pump_pressure + 20 * bar;
  std::vector<std::string> messages;
  for (const auto& f : review::review(c, d, t))
    if (f.code == "loop-rating-below-relief") messages.push_back(f.text());
  REQUIRE(messages.size() == 1);
  CHECK_THAT(messages[0], Contains("The loop line B H2SN-DN16 is rated 250 bar, below the " +
                                   fmt::format("{:.4g}", p_high / bar) + " bar a loop line reaches"));
}

TEST_CASE("the charged loop's catalogues load, the tubes rated by Barlow and the lines reaching 420 bar") {
  const auto& lib = bundled();
  CHECK(lib.tubes.size() == 24);
  CHECK(lib.hoses.size() == 15);
  CHECK_FALSE(lib.loop_relief_valves.empty());
  CHECK_FALSE(lib.charge_relief_valves.empty());
  CHECK_FALSE(lib.check_valves.empty());
  CHECK_FALSE(lib.charge_filters.empty());
  // EN 10305-4, E235+N: p = 2·S·t/OD with S = 235 MPa / 1.5, rounded down to 1 bar (docs/catalogues.md);
  // e.g. 20 x 3 mm: 2 · 156.67 MPa · 3 / 20 = 47.0 MPa = 470 bar.
  double tube_max = 0, hose_max = 0;
  for (const auto& x : lib.tubes) {
    INFO(x.id);
    const double t = (x.OD - x.ID) / 2;
    CHECK(x.p_max == Approx(std::floor(2 * 235e6 / 1.5 * t / x.OD / 1e5) * 1e5));
    CHECK_FALSE(x.origin.source.empty());
    tube_max = std::max(tube_max, x.p_max);
  }
  for (const auto& x : lib.hoses) hose_max = std::max(hose_max, x.p_max);
  CHECK(tube_max >= 420 * bar);
  CHECK(hose_max >= 420 * bar);  // EN 856 4SP DN10: 445 bar
  for (const auto& v : lib.loop_relief_valves) CHECK(v.p_max >= 420 * bar);
  for (const auto& v : lib.check_valves) CHECK(v.p_max >= 420 * bar);
}

TEST_CASE("a loop line near the delivery limit is a warning naming the loop line") {
  // The winch at 280 bar with a 3.2 m/s limit: T35x5 still passes at 2.962 m/s, 92.6 % of the limit.
  const case_file c =
      parse_case(winch("280 bar", "charged", "[rules]\ndelivery_velocity_max = \"3.2 m/s\"\n"), "winch.toml");
  const auto d = design::select(c, bundled());
  REQUIRE(d.line_a->id == "T35x5");
  std::vector<std::string> messages;
  for (const auto& f : review::review(c, d, losses::tabulate(c, d, c.oil.nu)))
    if (f.code == "velocity-near-limit") messages.push_back(f.text());
  REQUIRE(messages.size() == 2);
  CHECK(messages[0] == "The loop A line runs at 2.96 m/s, 93 % of its 3.2 m/s limit (§2.3.4).");
  CHECK(messages[1] == "The loop B line runs at 2.96 m/s, 93 % of its 3.2 m/s limit (§2.3.4).");
}
