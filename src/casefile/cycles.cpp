// The duty cycles of a case (issue 23): [[dynamics.cycle]], each a piecewise-linear profile of the
// control current and the load torque, given inline as `points` or in a CSV file. See
// docs/case-format.md, "[[dynamics.cycle]]".
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "casefile/readers.hpp"
#include "catalogue/csv.hpp"
#include "core/files.hpp"
#include "core/strings.hpp"
#include "units/display.hpp"
#include "units/units.hpp"

namespace hstcad::casefile_detail {

namespace {

using namespace toml_reading;
namespace dim = units::dim;

/// The most bytes a cycle's CSV file may have: 8 MB, about 100 000 rows of three numbers.
constexpr std::uintmax_t max_cycle_file_bytes = 8u << 20;

std::string amount_text(const step_amount& a, const char* unit) {
  return a.percent ? fmt::format("{} %", short_number(a.value))
                   : fmt::format("{} {}", short_number(a.value), unit);
}

/// The checks every cycle's points pass, wherever they came from: a first point at 0 s, times
/// that never go back, at most one jump at a time, a reactive torque at least zero, and a length
/// within max_cycle_duration.
void check_points(const cycle_request& cy, const std::vector<location>& at, const std::string& field,
                  problem_list& p) {
  const auto& pts = cy.points;
  if (pts.size() < 2) {
    p.add(cy.where, field, fmt::format("{} points", pts.size()),
          "a duty cycle needs at least two points: its start at 0 s and its end");
    return;
  }
  if (pts.size() > max_cycle_points) {
    p.add(cy.where, field, fmt::format("{} points", pts.size()),
          fmt::format("a duty cycle has at most {} points", max_cycle_points));
    return;
  }
  if (pts.front().t != 0)
    p.add(at.front(), field + "[0]", fmt::format("{} s", short_number(pts.front().t)),
          "a duty cycle starts at 0 s, at the operating point");
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].t < pts[i - 1].t)
      p.add(at[i], fmt::format("{}[{}]", field, i), fmt::format("{} s", short_number(pts[i].t)),
            fmt::format("the times of a duty cycle never go back (the point before is at {} s)",
                        short_number(pts[i - 1].t)));
    if (i >= 2 && pts[i].t == pts[i - 1].t && pts[i - 1].t == pts[i - 2].t)
      p.add(at[i], fmt::format("{}[{}]", field, i), fmt::format("{} s", short_number(pts[i].t)),
            "at most two points share a time (a jump from one value to the next)");
  }
  if (pts.back().t <= 0 || pts.back().t > max_cycle_duration)
    p.add(at.back(), fmt::format("{}[{}]", field, pts.size() - 1),
          fmt::format("{} s", short_number(pts.back().t)),
          fmt::format("a duty cycle's last point, its end, lies in (0, {} s]",
                      short_number(max_cycle_duration)));
  if (cy.reactive)
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (pts[i].torque.value < 0)
        p.add(at[i], fmt::format("{}[{}]", field, i), amount_text(pts[i].torque, "N*m"),
              "a reactive torque opposes the motion and is given as its size: it must be at least zero (an "
              "overrunning load is active: load = \"active\")");
}

/// One cell of an inline point: a time, or a step amount.
std::optional<double> point_time(const toml::node& n, const location& at, const std::string& field,
                                 problem_list& p) {
  const auto q = quantity_cell(n, dim::time, at, field, "expected a time as a string such as \"2.5 s\"", p);
  if (!q) return std::nullopt;
  if (!std::isfinite(q->si) || q->si < 0) {
    p.add(at, field, "\"" + q->text + "\"", "a time of a duty cycle is at least 0 s");
    return std::nullopt;
  }
  return q->si;
}

std::optional<step_amount> point_amount(const toml::node& n, const units::dimension& d, const location& at,
                                        const std::string& field, problem_list& p) {
  const auto text = n.value<std::string>();
  if (!text) {
    p.add(at, field, "",
          fmt::format("expected a share such as \"20 %\" or a {} as a string", units::name_of(d)));
    return std::nullopt;
  }
  std::string why;
  auto a = parse_step_text(*text, d, why);
  if (!a) p.add(at, field, "\"" + std::string(trim(*text)) + "\"", why);
  return a;
}

/// `points = [["0 s", "0 %", "0 %"], …]`: time, current, torque.
void read_inline_points(const toml::node& n, reader& r, cycle_request& cy, std::vector<location>& at,
                        const case_file& c, problem_list& p) {
  const std::string field = r.field("points");
  const toml::array* arr = n.as_array();
  if (!arr || arr->empty()) {
    p.add(loc(c.path, n.source()), field, "",
          "expected an array of points [time, current, torque], e.g. [[\"0 s\", \"0 %\", \"0 %\"], [\"2 s\", "
          "\"50 %\", \"0 %\"]]");
    return;
  }
  if (arr->size() > max_cycle_points) {
    p.add(loc(c.path, n.source()), field, fmt::format("{} points", arr->size()),
          fmt::format("a duty cycle has at most {} points", max_cycle_points));
    return;
  }
  for_each_row(*arr, 3, field,
               "expected a point [time, current, torque] of three strings, e.g. [\"2 s\", \"50 %\", \"0 %\"]",
               c.path, p, [&](const toml::array& row, const std::string& f, const location& where) {
                 const auto t = point_time(*row.get(0), loc(c.path, row.get(0)->source()), f + "[0]", p);
                 const auto u = point_amount(*row.get(1), cy.speed ? dim::rotational_speed : dim::current,
                                             loc(c.path, row.get(1)->source()), f + "[1]", p);
                 const auto m =
                     point_amount(*row.get(2), dim::torque, loc(c.path, row.get(2)->source()), f + "[2]", p);
                 if (t && u && m) {
                   cy.points.push_back({*t, *u, *m});
                   at.push_back(where);
                 }
               });
}

/// The unit of a CSV column from its header cell "name [unit]": a share ("%") or a unit of `d`;
/// its scale to SI, or nullopt (and a problem).
std::optional<std::pair<bool, double>> column_unit(const std::string& cell, const std::string& name,
                                                   const units::dimension& d, const location& at,
                                                   const std::string& field, problem_list& p) {
  const std::string t(trim(cell));
  const auto open = t.find('['), close = t.rfind(']');
  const std::string head(open == std::string::npos ? t : trim(t.substr(0, open)));
  if (head != name || open == std::string::npos || close == std::string::npos || close < open ||
      close + 1 != t.size()) {
    p.add(at, field, "\"" + t + "\"",
          fmt::format("expected the header \"{} [unit]\", e.g. \"{} [{}]\"", name, name,
                      d == dim::time ? "s" : "%"));
    return std::nullopt;
  }
  const std::string unit(trim(t.substr(open + 1, close - open - 1)));
  if (unit == "%" && d != dim::time) return std::pair{true, 1.0};
  try {
    return std::pair{false, units::parse_quantity("1 " + unit, d).si};
  } catch (const units::parse_error& e) {
    p.add(at, field, "\"" + t + "\"", std::string(e.what()) + (d == dim::time ? "" : "; or [%]"));
    return std::nullopt;
  }
}

/// A CSV file of the cycle: a header "time [s], current [%], torque [N*m]" (units of the
/// columns' dimensions, or % of U_m and M) and one row of three numbers per point; blank lines
/// and rows whose first cell starts with # are skipped.
void read_csv_points(const std::string& file, reader& r, cycle_request& cy, std::vector<location>& at,
                     const case_file& c, problem_list& p) {
  namespace fs = std::filesystem;
  const std::string field = r.field("file");
  const fs::path path = fs::path(file).is_absolute() ? fs::path(file) : fs::path(c.path).parent_path() / file;
  std::string text;
  try {
    text = read_input_file(path.string(), "duty cycle file", max_cycle_file_bytes);
  } catch (const input_error& e) {
    for (const auto& q : e.problems()) p.add(r.where("file"), field, "\"" + file + "\"", q.message());
    return;
  }
  // The catalogues' strict CSV reader (RFC 4180, CRLF, a byte-order mark, UTF-8 checked, blank
  // lines skipped); a row whose first cell starts with # is a comment.
  catalogue::csv_table table;
  try {
    table = catalogue::parse_csv(text, path.string());
  } catch (const input_error& e) {
    for (const auto& q : e.problems()) p.add(q.where, "duty cycle file", q.value, q.rule);
    return;
  }
  std::vector<const catalogue::csv_row*> rows{&table.header};
  for (const auto& row : table.rows) rows.push_back(&row);
  std::optional<std::pair<bool, double>> units_of[3];
  bool header = true;
  for (const auto* row : rows) {
    const auto& cells = row->cells;
    if (cells.empty() || (cells.size() == 1 && cells[0].empty()) || cells[0].rfind('#', 0) == 0) continue;
    const location where{path.string(), row->line, 1};
    if (cells.size() != 3) {
      std::string joined;
      for (const auto& cell : cells) joined += (joined.empty() ? "" : ", ") + cell;
      p.add(where, "duty cycle file", joined, fmt::format("expected 3 cells, found {}", cells.size()));
      if (header) return;  // without its header the rows cannot be read
      continue;
    }
    if (header) {
      header = false;
      units_of[0] = column_unit(cells[0], "time", dim::time, where, "duty cycle file", p);
      units_of[1] = cy.speed
                        ? column_unit(cells[1], "speed", dim::rotational_speed, where, "duty cycle file", p)
                        : column_unit(cells[1], "current", dim::current, where, "duty cycle file", p);
      units_of[2] = column_unit(cells[2], "torque", dim::torque, where, "duty cycle file", p);
      if (!units_of[0] || !units_of[1] || !units_of[2]) return;
      continue;
    }
    double v[3] = {0, 0, 0};
    bool ok = true;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto num = catalogue::parse_number(cells[k]);
      if (!num) {
        p.add(where, fmt::format("duty cycle file, column {}", k + 1), cells[k], "expected a number");
        ok = false;
      } else {
        v[k] = *num;
      }
    }
    if (ok && units_of[1]->first && std::abs(v[1]) > 1000) {
      p.add(where, "duty cycle file, column 2", short_number(v[1]), "a percentage lies in [-1000, 1000]");
      ok = false;
    }
    if (ok && units_of[2]->first && std::abs(v[2]) > 1000) {
      p.add(where, "duty cycle file, column 3", short_number(v[2]), "a percentage lies in [-1000, 1000]");
      ok = false;
    }
    if (ok && v[0] < 0) {
      p.add(where, "duty cycle file, column 1", short_number(v[0]), "a time of a duty cycle is at least 0 s");
      ok = false;
    }
    if (!ok) continue;
    if (cy.points.size() >= max_cycle_points) {
      p.add(where, "duty cycle file", fmt::format("row {}", row->line),
            fmt::format("a duty cycle has at most {} points", max_cycle_points));
      return;
    }
    const auto amount = [](const std::pair<bool, double>& u, double x) {
      return step_amount{u.first, u.first ? x : x * u.second};
    };
    cy.points.push_back({v[0] * units_of[0]->second, amount(*units_of[1], v[1]), amount(*units_of[2], v[2])});
    at.push_back(where);
  }
  if (header)
    p.add(r.where("file"), field, "\"" + file + "\"", "the duty cycle file has no header and no rows");
}

}  // namespace

void read_cycles(const toml::node& n, case_file& c, problem_list& p) {
  const toml::array* arr = n.as_array();
  if (!arr || !arr->is_array_of_tables()) {
    p.add(loc(c.path, n.source()), "dynamics.cycle", "", "expected an array of tables [[dynamics.cycle]]");
    return;
  }
  if (arr->size() > max_cycles) {
    p.add(loc(c.path, n.source()), "dynamics.cycle", fmt::format("{} cycles", arr->size()),
          fmt::format("a case has at most {} duty cycles", max_cycles));
    return;
  }
  std::size_t i = 0;
  for (const auto& e : *arr) {
    const toml::table& t = *e.as_table();
    reader r(t, fmt::format("dynamics.cycle[{}]", i++), c, p);
    cycle_request cy;
    cy.where = r.where();
    cy.name = r.text("name").value_or("");
    cy.reactive = r.text("load", {"active", "reactive"}, false).value_or("active") == "reactive";
    const std::string command =
        r.text("command", {"deviation", "absolute", "speed"}, false).value_or("deviation");
    cy.absolute = command == "absolute";
    cy.speed = command == "speed";
    cy.from_rest = r.text("start", {"operating_point", "rest"}, false).value_or("operating_point") == "rest";
    cy.heat_balance = r.boolean("heat_balance", false).value_or(true);
    cy.pressure_limit = r.quantity("pressure_limit", dim::pressure,
                                   closed(1 * units::display::bar, 1000 * units::display::bar,
                                          units::display::bar.symbol, units::display::bar.scale),
                                   false);
    read_models(r, t, c, p, cy.uncompensated, cy.compensated);
    const bool inline_points = r.has("points"), in_file = r.has("file");
    std::vector<location> at;
    if (inline_points == in_file) {
      p.add(cy.where, r.field("points"), "",
            "a duty cycle gives its points either inline (points = [[time, current, torque], …]) or in a CSV "
            "file (file = \"cycle.csv\"), one of the two");
    } else if (inline_points) {
      read_inline_points(*t.get("points"), r, cy, at, c, p);
    } else if (const auto f = r.text("file")) {
      cy.file = *f;
      read_csv_points(*f, r, cy, at, c, p);
    }
    if (!cy.points.empty() && at.size() == cy.points.size())
      check_points(cy, at, inline_points ? r.field("points") : r.field("file"), p);
    r.finish();
    for (const auto& other : c.dynamics.cycles)
      if (other.name == cy.name && !cy.name.empty())
        p.add(cy.where, r.field("name"), "\"" + cy.name + "\"", "another duty cycle has this name");
    c.dynamics.cycles.push_back(std::move(cy));
  }
}

}  // namespace hstcad::casefile_detail
