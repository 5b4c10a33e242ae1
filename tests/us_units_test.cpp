// US customary units in the dossier (issue 14): the conversion factors against hand numbers, the
// template key [units] system, and a dossier of Table 5.1's design 2 rendered with
// templates/us-customary.toml, read back with pdftotext: the pressures in psi computed here by
// hand with the bar beside them, no bar or L/min left in the loss tables, and results.json and
// the CSV files byte for byte those of the SI dossier.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "report/template.hpp"
#include "support.hpp"
#include "units/display.hpp"
#include "units/units.hpp"

using namespace hstcad::test;
namespace du = hstcad::units::display;

namespace {

constexpr double pi = 3.14159265358979323846;

/// "%.6g" of a number: how the requirements table prints a converted value.
std::string g6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The page of a pdftotext text (pages are separated by form feeds) that holds `needle`.
/// The text of a US dossier or comparison without the requirements section (which shows the
/// user's values as written and the SI value beside each) and the appendix (the case files as
/// written): what is left is hstcad's own, and is to be in US units only.
std::string own_text(const std::string& text, const std::string& requirements, const std::string& next) {
  const auto r = text.find("\n" + requirements + "\n"), n = text.find("\n" + next + "\n", r);
  const auto app = text.find("\nAppendix\n", n);
  if (r == std::string::npos || n == std::string::npos || app == std::string::npos) return "";
  return text.substr(0, r) + text.substr(n, app - n);
}

/// Every SI display unit of pressure, flow, power, displacement and torque in `text`, as words.
std::vector<std::string> si_units_in(const std::string& text) {
  std::vector<std::string> out;
  for (const char* u : {" bar", "L/min", " kW", "cm³/rev", "N·m "})
    for (auto at = text.find(u); at != std::string::npos; at = text.find(u, at + 1)) {
      // " bar" as a word: not "barrel", "bar/…" in a plain SI unit column is still SI.
      const auto end = at + std::string(u).size();
      if (std::string(u) == " bar" && end < text.size() &&
          std::isalpha(static_cast<unsigned char>(text[end])))
        continue;
      out.push_back(text.substr(at >= 40 ? at - 40 : 0, 60));
    }
  return out;
}

std::string page_with(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) return "";
  const auto from = text.rfind('\f', at);
  const auto to = text.find('\f', at);
  return text.substr(
      from == std::string::npos ? 0 : from + 1,
      to == std::string::npos ? std::string::npos : to - (from == std::string::npos ? 0 : from + 1));
}

}  // namespace

TEST_CASE("the US display units are the NIST SP 811 factors", "[units]") {
  // NIST SP 811 (2008), Appendix B.8, to its seven digits (so within half a unit of the seventh).
  CHECK(du::psi.scale == Approx(6.894757e3).epsilon(1e-7));                // Pa per psi
  CHECK(du::gpm.scale * 60 == Approx(3.785412e-3).epsilon(1e-7));          // m3 per US gallon
  CHECK(du::inch.scale == 0.0254);                                         // exact
  CHECK(du::foot.scale == 0.3048);                                         // exact
  CHECK(du::ft_s.scale == 0.3048);                                         // m/s per ft/s
  CHECK(du::hp.scale == Approx(7.456999e2).epsilon(1e-7));                 // W per hp (550 ft·lbf/s)
  CHECK(du::lbf_ft.scale == Approx(1.355818).epsilon(1e-7));               // N·m per lbf·ft
  CHECK(du::lbf.scale == Approx(4.448222).epsilon(1e-7));                  // N per lbf
  CHECK(du::lb_ft2.scale == Approx(4.214011e-2).epsilon(1e-7));            // kg·m² per lb·ft²
  CHECK(du::lb_ft3.scale == Approx(1.601846e1).epsilon(5e-7));             // kg/m³ per lb/ft³
  CHECK(du::in3.scale == Approx(1.638706e-5).epsilon(5e-7));               // m³ per in³
  CHECK(du::in3_rev.scale * 2 * pi == Approx(1.638706e-5).epsilon(5e-7));  // m³/rev per in³/rev
  CHECK(du::ft_s2.scale == 0.3048);

  // Hand numbers an engineer knows: 1 bar = 14.5037738 psi, 1 gpm = 3.785411784 L/min,
  // 1 hp = 0.74569987 kW, 1 in³/rev = 16.387064 cm³/rev, 1 lbf·ft = 1.3558179 N·m.
  CHECK(1e5 / du::psi == Approx(14.5037738).epsilon(1e-8));
  CHECK(du::gpm.scale / du::lpm.scale == Approx(3.785411784).epsilon(1e-12));
  CHECK(du::hp.scale / du::kW.scale == Approx(0.74569987).epsilon(1e-8));
  CHECK(du::in3_rev.scale / du::cm3_rev.scale == Approx(16.387064).epsilon(1e-12));
  CHECK(100 * du::lbf_ft / du::N_m == Approx(135.58179483).epsilon(1e-10));
  // ΔP [psi] = K·Q² with Q in gpm: 1 psi/gpm² = 6894.757 Pa / (6.3090196e-5 m³/s)².
  CHECK(du::coef_psi.scale == Approx(6894.757293 / (6.30901964e-5 * 6.30901964e-5)).epsilon(1e-8));
  CHECK(du::rad_psi.scale == Approx(1 / 6894.757293).epsilon(1e-9));
}

TEST_CASE("every display unit's symbol reads back as its size and dimension", "[units]") {
  for (const auto* set : {&du::si_units, &du::us_units})
    for (const auto slot : du::unit_slots) {
      const du::display_unit& u = set->*slot;
      INFO(u.symbol);
      const auto parsed = hstcad::units::parse_unit(u.symbol);
      CHECK(parsed.dims == u.dims);
      CHECK(parsed.scale == Approx(u.scale).epsilon(1e-12));
    }
}

TEST_CASE("each SI display unit has its US counterpart, and back", "[units]") {
  CHECK(du::counterpart(du::bar, du::us_units).scale == du::psi.scale);
  CHECK(du::counterpart(du::lpm, du::us_units).scale == du::gpm.scale);
  CHECK(du::counterpart(du::mm, du::us_units).scale == du::inch.scale);
  CHECK(du::counterpart(du::m_s, du::us_units).scale == du::ft_s.scale);
  CHECK(du::counterpart(du::um, du::us_units).scale == du::um.scale);    // filtration stays µm
  CHECK(du::counterpart(du::rpm, du::us_units).scale == du::rpm.scale);  // speed stays rpm
  CHECK(du::counterpart(du::one, du::us_units).scale == 1);
  CHECK(du::counterpart(du::bar, du::si_units).scale == du::bar.scale);
  CHECK(du::si_counterpart(du::psi).scale == du::bar.scale);
  CHECK(du::si_counterpart(du::hp).scale == du::kW.scale);
  CHECK(du::si_counterpart(du::bar).scale == du::bar.scale);
}

TEST_CASE("the template's [units] system chooses the dossier's units", "[template]") {
  const std::string dir = HSTCAD_TEMPLATES;
  const auto si = hstcad::report::read_template(dir + "/default.toml");
  CHECK(si.units == du::unit_system::si);
  const auto us = hstcad::report::read_template(dir + "/default.toml", dir + "/us-customary.toml");
  CHECK(us.units == du::unit_system::us);
  hstcad::report::dossier_template t = si;
  CHECK_THROWS_WITH(hstcad::report::apply_template("[units]\nsystem = \"imperial\"\n", "x.toml", t),
                    Catch::Matchers::Contains("units.system") && Catch::Matchers::Contains("\"us\""));
  CHECK_THROWS_WITH(hstcad::report::apply_template("[units]\nsystm = \"us\"\n", "x.toml", t),
                    Catch::Matchers::Contains("did you mean \"system\""));
}

TEST_CASE("a US dossier of design 2 prints psi with the bar beside it and writes the SI files", "[dossier]") {
  temp_dir t;
  const auto us = run("dossier " + example("hst-design2.toml") + " --template " +
                      q(std::string(HSTCAD_TEMPLATES) + "/us-customary.toml") + " --out " + q(t.path / "us") +
                      " --png-dpi 30");
  REQUIRE(us.code == 0);
  const auto si =
      run("dossier " + example("hst-design2.toml") + " --out " + q(t.path / "si") + " --png-dpi 30");
  REQUIRE(si.code == 0);
  const fs::path a = t.path / "us" / "hst-design2", b = t.path / "si" / "hst-design2";

  const auto text = sh("pdftotext -layout " + q(a / "dossier.pdf") + " -");
  REQUIRE(text.code == 0);
  // The requirements table keeps a number and its unit together with a no-break space; read it as
  // a space, and every run of spaces and line breaks as one space.
  std::string x;
  for (std::size_t i = 0; i < text.out.size(); ++i) {
    if (text.out.compare(i, 2, "\u00a0") == 0) {
      ++i;
      if (x.empty() || x.back() != ' ') x += ' ';
    } else if (text.out[i] == ' ' || text.out[i] == '\n') {
      if (x.empty() || x.back() != ' ') x += ' ';
    } else {
      x += text.out[i];
    }
  }

  // The rated system pressure, 240 bar, and the relief setting, 270 bar, by hand: bar × 14.5037738.
  const std::string p_s = g6(240 * 14.5037738) + " psi (240 bar)";
  CHECK(p_s == "3480.91 psi (240 bar)");
  CHECK_THAT(x, Catch::Matchers::Contains("rated system pressure " + p_s));
  CHECK_THAT(x, Catch::Matchers::Contains(p_s));
  CHECK_THAT(x, Catch::Matchers::Contains(g6(270 * 14.5037738) + " psi (270 bar)"));
  // Other quantities of the requirements: 36 N·m in lbf·ft (÷ 1.3558179), 2.5 m in ft (÷ 0.3048),
  // 7.9 kg·m² in lb·ft² (÷ 0.04214011), 858.2 kg/m³ in lb/ft³ (÷ 16.018463).
  CHECK_THAT(x, Catch::Matchers::Contains(g6(36 / 1.3558179483) + " lbf·ft"));
  CHECK_THAT(x, Catch::Matchers::Contains(g6(2.5 / 0.3048) + " ft (2.5 m)"));
  CHECK_THAT(x, Catch::Matchers::Contains(g6(7.9 / 0.0421401101) + " lb·ft²"));
  CHECK_THAT(x, Catch::Matchers::Contains(g6(858.2 / 16.0184634) + " lb/ft³"));

  // The pressure-loss page speaks US units only: no bar, L/min or kW there.
  const std::string losses = page_with(x, "Totals");
  REQUIRE_FALSE(losses.empty());
  CHECK_THAT(losses, Catch::Matchers::Contains("psi"));
  CHECK_THAT(losses, Catch::Matchers::Contains("gpm"));
  CHECK_THAT(losses, Catch::Matchers::Contains(" hp"));
  CHECK_THAT(losses, !Catch::Matchers::Contains("bar"));
  CHECK_THAT(losses, !Catch::Matchers::Contains("L/min"));
  CHECK_THAT(losses, !Catch::Matchers::Contains("kW"));
  // The transients' pressure and flow axes.
  CHECK_THAT(x, Catch::Matchers::Contains("inlet pressure deviation [psi]"));
  CHECK_THAT(x, Catch::Matchers::Contains("pump flow deviation [gpm]"));

  // Outside the requirements table and the appendix, no SI pressure, flow, power, displacement or
  // torque unit (issue 22): the findings, the verdict, the tables and the plots speak psi, gpm, hp.
  const std::string own = own_text(text.out, "Requirements", "Selected components");
  REQUIRE_FALSE(own.empty());
  CHECK_THAT(own, Catch::Matchers::Contains("psi"));
  for (const auto& hit : si_units_in(own)) {
    INFO(hit);
    CHECK(hit.find("disturbance m (N·m)") != std::string::npos);  // the SI matrices say they are SI
  }

  // The results files are SI, the same bytes as the SI dossier's.
  for (const char* f : {"results.json", "losses.csv", "transients.csv", "frequency_response.csv"}) {
    INFO(f);
    REQUIRE(fs::exists(a / f));
    CHECK(read(a / f) == read(b / f));
  }
  CHECK_THAT(read(a / "results.json"), !Catch::Matchers::Contains("psi"));
}

TEST_CASE("a US comparison of designs 1 and 2 prints no SI pressure, flow or power unit of its own",
          "[compare]") {
  temp_dir t;
  const auto r =
      run("compare " + example("hst-design1.toml") + " " + example("hst-design2.toml") + " --template " +
          q(std::string(HSTCAD_TEMPLATES) + "/us-customary.toml") + " --out " + q(t.path) + " --png-dpi 30");
  REQUIRE(r.code == 0);
  const auto text =
      sh("pdftotext -layout " + q(t.path / "hst-design1-vs-hst-design2" / "dossier.pdf") + " -");
  REQUIRE(text.code == 0);
  const std::string own = own_text(text.out, "Task and requirements", "Components and key figures");
  REQUIRE_FALSE(own.empty());
  CHECK_THAT(own, Catch::Matchers::Contains("psi"));
  CHECK_THAT(own, Catch::Matchers::Contains("gpm"));
  CHECK_THAT(own, Catch::Matchers::Contains(" hp"));
  for (const auto& hit : si_units_in(own)) {
    INFO(hit);
    CHECK(false);
  }
  // The key figures with sensible precision: the pump pressure of design 2, 239.47 bar, in psi to
  // one decimal fewer than bar's three (bar × 14.5037738).
  CHECK_THAT(own, Catch::Matchers::Contains(fmt::format("{:.2f}", 239.47126 * 14.5037738)));
}
