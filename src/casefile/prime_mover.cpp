// [prime_mover] of a case (issue 23, item 3): an electric motor or a diesel engine driving the pump.
// See docs/case-format.md, "[prime_mover]", and docs/dynamics.md §12.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <optional>
#include <string>

#include "casefile/readers.hpp"
#include "core/strings.hpp"
#include "units/display.hpp"
#include "units/units.hpp"

namespace hstcad::casefile_detail {

namespace {

using namespace toml_reading;
namespace dim = units::dim;
using units::display::rpm;

std::string rpm_text(double w) {
  return fmt::format("{} rpm", short_number(w / rpm.scale));
}

/// One cell of a torque-curve point, a quantity of `d` above zero; nullopt and a problem if not.
std::optional<double> curve_cell(const toml::node& n, const units::dimension& d, const location& at,
                                 const std::string& field, problem_list& p) {
  const auto q =
      quantity_cell(n, d, at, field, fmt::format("expected a {} as a string", units::name_of(d)), p);
  if (!q) return std::nullopt;
  if (!(std::isfinite(q->si) && q->si > 0)) {
    p.add(at, field, "\"" + q->text + "\"", "a point of a torque curve has a speed and a torque above zero");
    return std::nullopt;
  }
  return q->si;
}

/// `torque_curve = [["1000 rpm", "400 N*m"], …]`: the diesel's full-load torque, speeds rising.
void read_torque_curve(const toml::node& n, const reader& r, prime_mover_request& m, const case_file& c,
                       problem_list& p) {
  const std::string field = r.field("torque_curve");
  const toml::array* arr = n.as_array();
  if (!arr || arr->size() < 2 || arr->size() > 1000) {
    p.add(loc(c.path, n.source()), field, "",
          "expected 2 to 1000 points [speed, torque] of the full-load curve, e.g. [[\"1000 rpm\", \"400 "
          "N*m\"], [\"2200 rpm\", \"350 N*m\"]]");
    return;
  }
  for_each_row(
      *arr, 2, field, "expected a point [speed, torque] of two strings, e.g. [\"1500 rpm\", \"420 N*m\"]",
      c.path, p, [&](const toml::array& row, const std::string& f, const location& where) {
        const auto w = curve_cell(*row.get(0), dim::rotational_speed, where, f + "[0]", p);
        const auto T = curve_cell(*row.get(1), dim::torque, where, f + "[1]", p);
        if (!w || !T) return;
        if (!m.curve_speed.empty() && !(*w > m.curve_speed.back()))
          p.add(where, f + "[0]", rpm_text(*w),
                fmt::format("the speeds of a torque curve rise from point to point (the point before "
                            "is at {})",
                            rpm_text(m.curve_speed.back())));
        m.curve_speed.push_back(*w);
        m.curve_torque.push_back(*T);
      });
}

/// A key of the other kind of prime mover: refused, naming the kind it belongs to.
void refuse_key(reader& r, const prime_mover_request& m, const char* key, const char* owner,
                problem_list& p) {
  if (r.has(key))
    p.add(r.where(key), r.field(key), "",
          fmt::format("a key of the {} (kind = \"{}\"), not of kind = \"{}\"", owner,
                      std::string(owner) == "electric motor" ? "electric" : "diesel", m.kind));
}

void check_electric(reader& r, const prime_mover_request& m, problem_list& p) {
  for (const char* key : {"droop", "motoring_torque", "torque_curve"})
    refuse_key(r, m, key, "diesel engine", p);
  for (const auto& [key, v] :
       {std::pair{"synchronous_speed", m.synchronous_speed}, std::pair{"rated_speed", m.rated_speed},
        std::pair{"rated_torque", m.rated_torque}, std::pair{"breakdown_torque", m.breakdown_torque}})
    if (!v && !r.has(key))
      p.add(r.where(), r.field(key), "", "an electric motor (Kloss's equation) needs it");
  if (m.synchronous_speed && m.rated_speed && !(*m.rated_speed < *m.synchronous_speed))
    p.add(r.where("rated_speed"), r.field("rated_speed"), rpm_text(*m.rated_speed),
          fmt::format("an induction motor's rated speed lies below its synchronous speed ({}): its slip",
                      rpm_text(*m.synchronous_speed)));
  if (m.rated_torque && m.breakdown_torque && !(*m.breakdown_torque > *m.rated_torque)) {
    p.add(r.where("breakdown_torque"), r.field("breakdown_torque"),
          fmt::format("{} N*m", short_number(*m.breakdown_torque)),
          fmt::format("the breakdown torque lies above the rated torque ({} N·m)",
                      short_number(*m.rated_torque)));
  } else if (m.rated_torque && m.breakdown_torque && m.synchronous_speed && m.rated_speed &&
             *m.rated_speed < *m.synchronous_speed) {
    // Kloss's breakdown slip through the rated point (docs/dynamics.md §12.1) must lie below 1: the
    // pull-out speed above standstill.
    const double s_r = 1 - *m.rated_speed / *m.synchronous_speed, k = *m.breakdown_torque / *m.rated_torque;
    const double s_b = s_r * (k + std::sqrt(k * k - 1));
    if (!(s_b < 1))
      p.add(
          r.where("rated_speed"), r.field("rated_speed"), rpm_text(*m.rated_speed),
          fmt::format("with a slip of {} at the rated point and T_b/T_r = {}, Kloss's breakdown slip is {} "
                      "(the pull-out speed at or below standstill): an induction motor's rated slip is a few "
                      "per cent",
                      short_number(s_r), short_number(k), short_number(s_b)));
  }
}

void check_diesel(reader& r, const toml::table& t, prime_mover_request& m, const case_file& c,
                  problem_list& p) {
  for (const char* key : {"synchronous_speed", "breakdown_torque", "rated_torque"})
    refuse_key(r, m, key, "electric motor", p);
  for (const auto& [key, v] : {std::pair{"rated_speed", m.rated_speed}, std::pair{"droop", m.droop},
                               std::pair{"motoring_torque", m.motoring_torque}})
    if (!v && !r.has(key))
      p.add(r.where(), r.field(key), "", "a diesel engine with a droop governor needs it");
  if (r.has("torque_curve"))
    read_torque_curve(*t.get("torque_curve"), r, m, c, p);
  else
    p.add(r.where(), r.field("torque_curve"), "",
          "a diesel engine needs its full-load torque curve, [[speed, torque], …]");
  if (m.rated_speed && m.curve_speed.size() >= 2 &&
      (*m.rated_speed < m.curve_speed.front() || *m.rated_speed > m.curve_speed.back()))
    p.add(r.where("rated_speed"), r.field("rated_speed"), rpm_text(*m.rated_speed),
          fmt::format("the full-load governed speed lies on the torque curve, within [{}, {}]",
                      rpm_text(m.curve_speed.front()), rpm_text(m.curve_speed.back())));
}

}  // namespace

void read_prime_mover(reader& top, case_file& c, problem_list& p) {
  const toml::table* t = top.table("prime_mover", false);
  if (!t) return;
  auto& m = c.prime_mover;
  m.present = true;
  reader r(*t, "prime_mover", c, p);
  m.where = r.where();
  read_parameters(r, casefile::prime_mover_parameters(), m);
  if (m.kind == "electric") check_electric(r, m, p);
  if (m.kind == "diesel") check_diesel(r, *t, m, c, p);
  if (m.anti_stall_speed.has_value() != m.anti_stall_band.has_value())
    p.add(r.where(), r.field(m.anti_stall_speed ? "anti_stall_band" : "anti_stall_speed"), "",
          "the anti-stall limiter needs both its speed and its band");
  if (m.anti_stall_speed && m.anti_stall_band && !(*m.anti_stall_band < *m.anti_stall_speed))
    p.add(r.where("anti_stall_band"), r.field("anti_stall_band"), rpm_text(*m.anti_stall_band),
          fmt::format("the band lies below the limiter's speed ({}): the pump is fully de-stroked at their "
                      "difference",
                      rpm_text(*m.anti_stall_speed)));
  if (c.actuator == actuator_kind::cylinder)
    p.add(
        m.where, "prime_mover", "",
        "the prime mover is a part of the dynamic model of an HST with a motor (ch. IV); a cylinder case has "
        "none");
  r.finish();
}

}  // namespace hstcad::casefile_detail
