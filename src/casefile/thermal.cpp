// [thermal] and [oil] viscosity_points (issue 23, item 4): the inputs of the heat balance,
// docs/case-format.md "[thermal]" and docs/dynamics.md §13.
#include <fmt/format.h>
#include <toml++/toml.h>

#include "casefile/readers.hpp"
#include "core/strings.hpp"
#include "units/display.hpp"

namespace hstcad::casefile_detail {

namespace {

using namespace toml_reading;
namespace dim = units::dim;
using units::display::cSt;
using units::display::degC;

/// "40 degC" of a temperature [K], for messages.
std::string celsius_text(double T) {
  return fmt::format("{} degC", short_number(T / degC));
}

/// One point { temperature = "40 degC", viscosity = "46 cSt" }; nullopt (and problems) if bad.
std::optional<viscosity_point> read_point(const toml::node& e, const std::string& field, case_file& c,
                                          problem_list& p) {
  const toml::table* t = e.as_table();
  if (!t) {
    p.add(loc(c.path, e.source()), field, "",
          "expected a table { temperature = \"40 degC\", viscosity = \"46 cSt\" }");
    return std::nullopt;
  }
  reader r(*t, field, c, p);
  const auto T = r.quantity("temperature", dim::temperature, closed(-60 * degC, 250 * degC, "degC", 1));
  const auto nu =
      r.quantity("viscosity", dim::kinematic_viscosity, closed(1e-6, 1e-2, cSt.symbol, cSt.scale));
  r.finish();
  if (!T || !nu) return std::nullopt;
  return viscosity_point{*T, *nu};
}

}  // namespace

void read_viscosity_points(reader& oil, const toml::table& t, case_file& c, problem_list& p) {
  if (!oil.has("viscosity_points")) return;
  const toml::node* n = t.get("viscosity_points");
  const toml::array* arr = n->as_array();
  const location at = loc(c.path, n->source());
  const std::string field = "oil.viscosity_points";
  if (!arr || arr->size() != 2) {
    p.add(at, field, arr ? fmt::format("{} points", arr->size()) : "",
          "expected exactly two points, e.g. [ { temperature = \"40 degC\", viscosity = \"46 cSt\" }, "
          "{ temperature = \"100 degC\", viscosity = \"6.8 cSt\" } ] (Walther's line needs two)");
    return;
  }
  std::vector<viscosity_point> pts;
  for (std::size_t i = 0; i < 2; ++i)
    if (auto q = read_point((*arr)[i], fmt::format("{}[{}]", field, i), c, p)) pts.push_back(*q);
  if (pts.size() != 2) return;
  if (pts[0].T > pts[1].T) std::swap(pts[0], pts[1]);
  const std::string value = fmt::format("{} and {}", celsius_text(pts[0].T), celsius_text(pts[1].T));
  if (pts[0].T == pts[1].T) {
    p.add(at, field, value, "the two points must be at different temperatures");
    return;
  }
  if (!(pts[0].nu > pts[1].nu)) {
    p.add(
        at, field,
        fmt::format("{} cSt at {}, {} cSt at {}", short_number(pts[0].nu / cSt), celsius_text(pts[0].T),
                    short_number(pts[1].nu / cSt), celsius_text(pts[1].T)),
        "an oil's viscosity falls as its temperature rises: the hotter point must have the lower viscosity");
    return;
  }
  c.viscosity_points = pts;
}

void read_thermal(reader& top, case_file& c, problem_list& p) {
  const toml::table* t = top.table("thermal", false);
  if (!t) return;
  auto& H = c.thermal;
  H.present = true;
  reader r(*t, "thermal", c, p);
  H.where = r.where();
  read_parameters(r, casefile::thermal_parameters(), H);
  r.finish();
  // Both read and good (a missing or bad one leaves its 0 K and has its problem already).
  if (H.T_max > 0 && H.T_ambient > 0 && !(H.T_max > H.T_ambient))
    p.add(r.where("max_oil_temperature"), "thermal.max_oil_temperature", celsius_text(H.T_max),
          fmt::format("must lie above the ambient temperature, {}: a drive cannot be cooled below its "
                      "ambient by air",
                      celsius_text(H.T_ambient)));
  // The heat comes from the large-signal model's runs (docs/dynamics.md §13.2).
  if (!c.dynamics.present)
    p.add(H.where, "thermal", "",
          "the heat balance takes its heat from the large-signal runs of the dynamic model; this case has "
          "no [dynamics] (an HST with a motor, ch. IV)");
  else if (!c.dynamics.large_signal.enabled)
    p.add(H.where, "thermal", "",
          "the heat balance takes its heat from the large-signal runs, and [dynamics.large_signal] has "
          "enabled = false");
}

}  // namespace hstcad::casefile_detail
