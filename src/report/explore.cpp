#include "report/explore.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "core/error.hpp"
#include "core/strings.hpp"
#include "report/cells.hpp"
#include "report/compare.hpp"

namespace hstcad::report {

using namespace cells;

using namespace explore;

namespace {

/// The most alternatives the dossier's tables list: 150 feasible (about six pages) and 100
/// infeasible (about eight), so that an exploration of 10 000 stays far below max_dossier_pages.
/// alternatives.csv has them all.
constexpr std::size_t max_listed_feasible = 150, max_listed_infeasible = 100;

/// `reason` with each path ("/work/catalogues/motors.csv") cut to its file name, for the table's
/// narrow column; alternatives.csv keeps the reason whole.
std::string short_paths(const std::string& reason) {
  std::string out;
  std::size_t i = 0;
  while (i < reason.size()) {
    const std::size_t end = std::min(reason.find(' ', i), reason.size());
    const std::string word = reason.substr(i, end - i);
    const std::size_t slash = word.rfind('/');
    out += slash != std::string::npos && word.size() > 4 && word.ends_with(".csv") ? word.substr(slash + 1)
                                                                                   : word;
    if (end < reason.size()) out += ' ';
    i = end + 1;
  }
  return out;
}

std::string value_cell(const alternative& a, std::size_t k) {
  const auto& c = explore_criteria()[k];
  const auto& x = a.values.at(k);
  if (!x || !std::isfinite(*x)) return "-";
  const double shown = k == criterion_index(explore_criterion::speed_droop_compensated) ? std::abs(*x) : *x;
  return c.decimals < 0 ? g(shown / c.scale, 4) : f(shown / c.scale, c.decimals);
}

std::string header_of(const criterion_def& c) {
  // The column headers: short names, the full label is in the legend table.
  return c.short_name;
}

std::string criteria_list(const std::vector<std::string>& keys) {
  std::string s;
  for (const auto& k : keys) {
    const auto& c = explore_criteria()[criterion_index(k)];
    s += (s.empty() ? "" : "; ") + c.label +
         (c.sense == better::smaller ? " (smaller is better)" : " (larger is better)");
  }
  return s;
}

section title_section(const exploration& x, const dossier_template& t) {
  const case_file& c = *x.input;
  section s{"title", "Title page", {}};
  s.blocks.push_back(heading{0, "Design exploration"});
  s.blocks.push_back(heading{2, c.title.empty() ? c.name : c.title});
  std::size_t feasible = 0, front = 0;
  for (const auto& a : x.alts) {
    feasible += a.feasible;
    front += a.on_front();
  }
  kv_table kv;
  kv.title = "The exploration";
  kv.rows = {{"case", c.name},
             {"case file", std::filesystem::path(c.path).filename().string()},
             {"alternatives", std::to_string(x.alts.size())},
             {"feasible", std::to_string(feasible)},
             {"on the Pareto front", std::to_string(front)},
             {"project", t.title.project},
             {"designer", t.title.designer},
             {"date", x.date},
             {"tool", "hstcad " + x.tool_version},
             {"case file SHA-256", x.case_sha256}};
  s.blocks.push_back(kv);
  s.blocks.push_back(paragraph{
      "Every combination of the case's [explore] lists is designed with the normal selection rules "
      "(§3.2) and, where the case is an HST with a dynamic model, simulated on the linear models "
      "(eq. 4.22, 4.27) with the case's scenarios or the default ones. The ranking uses no weights: "
      "an alternative dominates another when it is no worse in every criterion below and better in "
      "one; the Pareto front is the set of feasible alternatives no other dominates. Alternatives are "
      "ordered by the number of alternatives that dominate them (0 on the front), then by the first "
      "criterion, then by their number. A missing value (no settled current step) counts as the worst. "
      "Criteria: " +
          criteria_list(x.criteria) + ".",
      false, false});
  s.blocks.push_back(contents{});
  return s;
}

std::string drive_text(const std::optional<reductor>& r) {
  return r ? fmt::format("reductor N = {}", short_number(r->N)) : "direct";
}

section task_section(const exploration& x) {
  const case_file& c = *x.input;
  section s{"task", "Task", {}};
  s.blocks.push_back(heading{1, "Task"});
  s.blocks.push_back(
      paragraph{"The case as written; the alternatives replace only what [explore] varies.", true, false});
  kv_table what;
  what.title = "What varies";
  const auto& X = c.explore;
  const auto list = [](const auto& v, const auto& text) {
    std::string out;
    for (const auto& e : v) out += (out.empty() ? "" : ", ") + text(e);
    return out.empty() ? std::string("as in the case") : out;
  };
  if (c.actuator == actuator_kind::motor) {
    what.rows.push_back({"motor types", list(X.motor_types, [](motor_type m) { return to_string(m); })});
    what.rows.push_back({"drives", list(X.drives, drive_text)});
  }
  what.rows.push_back({"pumps", list(X.pumps, [](const pump_option& p) {
                         return to_string(p.type) + (p.construction == pump_construction::none
                                                         ? ""
                                                         : "/" + to_string(p.construction));
                       })});
  what.rows.push_back(
      {"system pressures", list(X.system_pressures, [](double p) { return f(p / bar, 0) + " bar"; })});
  s.blocks.push_back(what);
  kv_table given;
  given.title = "The case's values";
  for (const auto& gv : c.given) given.rows.push_back({gv.field, gv.written});
  s.blocks.push_back(given);
  return s;
}

section alternatives_section(const exploration& x) {
  section s{"alternatives", "Ranked alternatives", {}};
  s.blocks.push_back(heading{1, "Ranked alternatives"});
  s.blocks.push_back(
      paragraph{"Feasible alternatives in ranked order; those on the Pareto front in bold. "
                "\"dominated by\" counts the feasible alternatives that dominate it.",
                true, false});
  data_table d;
  d.title = "Designs";
  d.columns = {{"#", "", align::right, 0.35},
               {"alt.", "", align::left, 0.5},
               {"motor", "", align::left, 1.5},
               {"drive", "", align::left, 1.0},
               {"pump", "", align::left, 1.7},
               {"p_s", "bar", align::decimal, 0.55},
               {"dominated by", "", align::decimal, 0.75}};
  data_table k1, k2, k3;
  k1.title = "Criteria at the design point";
  k2.title = "Dynamic criteria (linear models)";
  k3.title = "Dynamic criteria (large-signal model)";
  const auto& defs = explore_criteria();
  for (auto* t : {&k1, &k2, &k3})
    t->columns = {{"#", "", align::right, 0.35}, {"alt.", "", align::left, 0.5}};
  std::vector<std::size_t> c1, c2, c3;
  for (std::size_t k = 0; k < defs.size(); ++k) {
    // The first four are of the design point; the large-signal ones are named ls_….
    const bool ls = defs[k].key.rfind("ls_", 0) == 0;
    const auto [t, into] = k < 4 ? std::pair{&k1, &c1} : ls ? std::pair{&k3, &c3} : std::pair{&k2, &c2};
    into->push_back(k);
    t->columns.push_back({header_of(defs[k]), defs[k].unit, align::decimal, 0.8});
  }
  std::size_t pos = 0;
  data_table bad;
  bad.title = "Infeasible alternatives";
  bad.columns = {{"alt.", "", align::left, 0.5},
                 {"alternative", "", align::left, 2.2},
                 {"reason", "", align::left, 4.0}};
  std::size_t unlisted_feasible = 0, unlisted_infeasible = 0;
  for (const std::size_t i : x.order) {
    const auto& a = x.alts[i];
    if (!a.feasible) {
      if (bad.rows.size() < max_listed_infeasible)
        bad.rows.push_back({a.id, a.description(), short_paths(a.reason)});
      else
        ++unlisted_infeasible;
      continue;
    }
    if (pos >= max_listed_feasible) {
      ++unlisted_feasible;
      continue;
    }
    const std::string n = std::to_string(++pos);
    d.rows.push_back(
        {n, a.id, a.motor_type.empty() ? "-" : a.motor_type + ": " + a.motor_id,
         a.motor_type.empty() ? "-" : (a.direct ? "direct" : "N = " + short_number(a.N)),
         a.pump_type + (a.pump_construction.empty() ? "" : "/" + a.pump_construction) + ": " + a.pump_id,
         f(a.p_s / bar, 0), std::to_string(*a.dominated_by)});
    for (auto [t, cs] : {std::pair{&k1, &c1}, std::pair{&k2, &c2}, std::pair{&k3, &c3}}) {
      std::vector<std::string> row{n, a.id};
      for (const std::size_t k : *cs) row.push_back(value_cell(a, k));
      t->rows.push_back(row);
    }
    for (auto* t : {&d, &k1, &k2, &k3}) t->emphasised.push_back(a.on_front());
  }
  if (d.rows.empty())
    s.blocks.push_back(note{"No alternative is feasible.", true});
  else {
    s.blocks.push_back(d);
    s.blocks.push_back(k1);
    if (x.input->dynamics.present) {
      s.blocks.push_back(k2);
      // The current steps the relief energies leave out, named (issue 22).
      std::string excluded;
      std::size_t listed = 0;
      for (const std::size_t i : x.order) {
        const auto& a = x.alts[i];
        if (!a.feasible || a.relief_energy_excluded_runs.empty()) continue;
        if (++listed > max_listed_feasible) break;
        excluded +=
            fmt::format("{}{}: {}", excluded.empty() ? "" : "; ", a.id, a.relief_energy_excluded_runs);
      }
      if (!excluded.empty())
        s.blocks.push_back(
            paragraph{"The relief energies leave out the current steps beyond the linear "
                      "model's limits, where its response is not physical: " +
                          excluded + ".",
                      true, false});
    }
    if (x.input->dynamics.present && x.input->dynamics.large_signal.enabled) s.blocks.push_back(k3);
  }
  const auto unlisted = [&](const char* which, std::size_t listed, std::size_t more) {
    if (more)
      s.blocks.push_back(
          note{fmt::format("The first {} {} alternatives are listed; {} more are in alternatives.csv.",
                           listed, which, more),
               false});
  };
  unlisted("feasible", max_listed_feasible, unlisted_feasible);
  kv_table legend;
  legend.title = "The criteria";
  for (const auto& c : defs)
    legend.rows.push_back({header_of(c), c.label + (c.sense == better::smaller ? ", smaller is better"
                                                                               : ", larger is better")});
  s.blocks.push_back(legend);
  if (!bad.rows.empty()) {
    s.blocks.push_back(
        paragraph{"Infeasible alternatives, with the rule and the closest catalogue entry as "
                  "`hstcad design` reports them.",
                  true, false});
    s.blocks.push_back(bad);
    unlisted("infeasible", max_listed_infeasible, unlisted_infeasible);
  }
  return s;
}

section pareto_section(const exploration& x, const dossier_template& t) {
  section s{"pareto", "Pareto front", {}};
  s.blocks.push_back(heading{1, "Pareto front"});
  const auto& defs = explore_criteria();
  if (x.criteria.size() < 2) {
    s.blocks.push_back(note{"One criterion only: the ranking is the order of its values.", false});
    return s;
  }
  s.blocks.push_back(
      paragraph{fmt::format("The first criterion against each of the others. Alternatives on the "
                            "front (over all {} criteria) are drawn in vermillion and labelled, the "
                            "others in blue; the front of a projection need not look like a front "
                            "in two dimensions.",
                            x.criteria.size()),
                true, false});
  const std::size_t kx = criterion_index(x.criteria[0]);
  // A criterion with one value over every feasible alternative decides nothing: it cannot make one
  // alternative dominate another, so it does not shape the front, and a plot of it is a line.
  const auto constant = [&](std::size_t k) -> std::optional<double> {
    std::optional<double> first;
    for (const auto& a : x.alts) {
      if (!a.feasible) continue;
      const auto& v = a.values.at(k);
      if (!v || !std::isfinite(*v)) return std::nullopt;
      if (!first) first = *v;
      if (std::abs(*v - *first) > 1e-12 * std::max(std::abs(*first), 1e-300)) return std::nullopt;
    }
    return first;
  };
  for (std::size_t j = 1; j < x.criteria.size(); ++j) {
    const std::size_t ky = criterion_index(x.criteria[j]);
    if (const auto c = constant(ky)) {
      s.blocks.push_back(paragraph{
          fmt::format("{} is {} {} for every feasible alternative: it decides nothing between them, and is "
                      "not plotted.",
                      header_of(defs[ky]), g(*c / defs[ky].scale, 4), defs[ky].unit),
          true, false});
      continue;
    }
    figure fig;
    fig.height_mm = t.plot_height_mm * 0.8;
    fig.svg_name = fmt::format("pareto-{}-{}", defs[kx].key, defs[ky].key);
    fig.p.title = header_of(defs[ky]) + " against " + header_of(defs[kx]);
    fig.p.x = {header_of(defs[kx]), defs[kx].unit, std::nullopt, std::nullopt, false};
    fig.p.y = {header_of(defs[ky]), defs[ky].unit, std::nullopt, std::nullopt, false};
    std::size_t missing = 0;
    for (const std::size_t i : x.order) {
      const auto& a = x.alts[i];
      if (!a.feasible) continue;
      const auto& vx = a.values.at(kx);
      const auto& vy = a.values.at(ky);
      if (!vx || !vy || !std::isfinite(*vx) || !std::isfinite(*vy)) {
        ++missing;
        continue;
      }
      const auto shown = [&](std::size_t k, double v) {
        return (k == criterion_index(explore_criterion::speed_droop_compensated) ? std::abs(v) : v) /
               defs[k].scale;
      };
      fig.p.markers.push_back(
          {shown(kx, *vx), shown(ky, *vy), a.on_front() ? a.id : "", a.on_front() ? 1 : 0});
    }
    // The front drawn last, so that an alternative off the front at the same point cannot hide it.
    std::stable_partition(fig.p.markers.begin(), fig.p.markers.end(),
                          [](const marker& m) { return m.color == 0; });
    if (fig.p.markers.empty()) {
      s.blocks.push_back(paragraph{fmt::format("{} against {}: no alternative has both values.",
                                               header_of(defs[ky]), header_of(defs[kx])),
                                   true, false});
      continue;
    }
    fig.caption = fmt::format(
        "{} against {}; {} on the front.{}", defs[ky].label, defs[kx].label,
        std::count_if(x.alts.begin(), x.alts.end(), [](const alternative& a) { return a.on_front(); }),
        missing ? fmt::format(" {} alternatives without both values are not drawn.", missing) : "");
    s.blocks.push_back(fig);
  }
  return s;
}

section top_section(const exploration& x, const std::vector<dossier_input>& top) {
  section s{"top", "The top alternatives", {}};
  s.blocks.push_back(heading{1, fmt::format("The top {} side by side", top.size())});
  if (top.empty()) {
    s.blocks.push_back(note{"No alternative is feasible.", true});
    return s;
  }
  std::vector<const alternative*> alts;
  for (const std::size_t i : x.order)
    if (alts.size() < top.size()) alts.push_back(&x.alts[i]);
  data_table tab;
  tab.title = "Key figures (as `hstcad compare` lists them)";
  tab.columns = {{"figure", "", align::left, 2.6}, {"unit", "", align::left, 0.7}};
  for (const auto* a : alts) tab.columns.push_back({a->id, "", align::decimal, 0.9});
  // The criteria first, then compare's key figures of each design, in compare's order.
  for (const auto& key : x.criteria) {
    const std::size_t k = criterion_index(key);
    std::vector<std::string> row{explore_criteria()[k].label, explore_criteria()[k].unit};
    for (const auto* a : alts) row.push_back(value_cell(*a, k));
    tab.rows.push_back(row);
    tab.emphasised.push_back(true);
  }
  std::vector<std::string> keys;
  std::vector<std::map<std::string, key_figure>> figs(top.size());
  for (std::size_t i = 0; i < top.size(); ++i)
    for (auto& kf : key_figures(top[i], top[i])) {
      if (std::find(keys.begin(), keys.end(), kf.key) == keys.end()) keys.push_back(kf.key);
      figs[i][kf.key] = kf;
    }
  for (const auto& key : keys) {
    const key_figure* any = nullptr;
    for (const auto& m : figs)
      if (!any && m.count(key)) any = &m.at(key);
    std::vector<std::string> row{any->label, any->unit};
    for (const auto& m : figs)
      row.push_back(m.count(key) ? metric_cell(m.at(key).a, m.at(key).decimals) : "-");
    tab.rows.push_back(row);
    tab.emphasised.push_back(false);
  }
  for (const auto* a : alts) s.blocks.push_back(paragraph{a->id + ": " + a->description(), true, false});
  s.blocks.push_back(tab);
  return s;
}

}  // namespace

document assemble_exploration(const exploration& x, const std::vector<dossier_input>& top,
                              const dossier_template& t) {
  document doc;
  doc.meta.title = "Design exploration: " + x.input->name;
  doc.meta.author = t.title.designer;
  doc.meta.subject = fmt::format("hstcad {} exploration of {}", x.tool_version, x.input->name);
  doc.meta.keywords = "hydrostatic transmission, design exploration, Pareto front, " + x.input->name;
  doc.meta.case_name = x.input->name + " exploration";
  doc.meta.revision = t.title.revision;
  doc.meta.date = x.date;
  doc.meta.kind = "design exploration";
  doc.sections.push_back(title_section(x, t));
  doc.sections.push_back(task_section(x));
  doc.sections.push_back(alternatives_section(x));
  doc.sections.push_back(pareto_section(x, t));
  doc.sections.push_back(top_section(x, top));
  return doc;
}

}  // namespace hstcad::report
