#include "app/compare_cmd.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ostream>

#include "app/results.hpp"
#include "core/strings.hpp"
#include "core/version.hpp"
#include "report/compare.hpp"

namespace hstcad::app {

namespace {

json case_json(const dossier_case& k) {
  json j;
  j["case"] = k.r.input.name;
  j["file"] = k.r.input.path;
  j["sha256"] = k.case_sha256;
  j["results"] = results_json(k.r, k.dyn ? &*k.dyn : nullptr);
  return j;
}

/// Computes one case; a case with no feasible design names its file, as `dossier` does.
dossier_case compute_one(const compare_options& o, const std::string& path,
                         std::optional<double> duration = {}) {
  dossier_options d = o.common;
  d.case_path = path;
  d.default_duration = duration;
  try {
    return compute_case(d);
  } catch (const infeasible_error& e) {
    throw infeasible_error(fmt::format("{}: {}", path, e.what()));
  }
}

/// The later of two ISO dates; a date beats "undated".
std::string later_date(const std::string& a, const std::string& b) {
  if (a == "undated") return b;
  if (b == "undated") return a;
  return std::max(a, b);
}

}  // namespace

dossier_files compute_comparison(const compare_options& o) {
  dossier_case ka = compute_one(o, o.case_a);
  dossier_case kb = compute_one(o, o.case_b);
  // The overlaid transients need the same time span: runs whose scenario gives no duration take
  // the longest duration either design chose for such a run (each runs until it settles) in both.
  if (ka.dyn && kb.dyn) {
    const auto longest = [](const dynamics::dynamics_result& r) {
      double d = 0;
      for (const auto& run : r.runs)
        if (!run.duration_given) d = std::max(d, run.duration);
      return d;
    };
    const auto uniform = [](const dynamics::dynamics_result& r, double d) {
      for (const auto& run : r.runs)
        if (!run.duration_given && run.duration != d) return false;
      return true;
    };
    const double d = std::max(longest(*ka.dyn), longest(*kb.dyn));
    if (d > 0 && !uniform(*ka.dyn, d)) ka = compute_one(o, o.case_a, d);
    if (d > 0 && !uniform(*kb.dyn, d)) kb = compute_one(o, o.case_b, d);
  }
  report::dossier_input a = input_of(ka), b = input_of(kb);
  // One date for the comparison: the later of the two cases' dates (the comparison cannot be
  // older than either design).
  a.date = b.date = later_date(ka.date, kb.date);
  const report::document doc = report::assemble_comparison(a, b, ka.tpl);

  dossier_files out;
  out.case_name = o.name.empty() ? ka.r.input.name + "-vs-" + kb.r.input.name : o.name;
  json j;
  j["tool_version"] = version();
  j["date"] = a.date;
  j["a"] = case_json(ka);
  j["b"] = case_json(kb);
  const auto diff = report::task_differences(ka.r.input, kb.r.input);
  j["same_task"] = diff.empty();
  j["task_differences"] = diff;
  json figures = json::array();
  for (const auto& k : report::key_figures(a, b))
    figures.push_back({{"key", k.key},
                       {"label", k.label},
                       {"unit", k.unit},
                       {"a", number_or_null(k.a)},
                       {"b", number_or_null(k.b)}});
  j["key_figures"] = std::move(figures);
  json metrics = json::array();
  for (const auto& m : report::compared_metrics(a, b))
    metrics.push_back({{"scenario", m.scenario},
                       {"model", m.model},
                       {"state", m.state},
                       {"unit", m.unit},
                       {"peak_a", number_or_null(m.peak_a)},
                       {"peak_b", number_or_null(m.peak_b)},
                       {"overshoot_pct_a", number_or_null(m.overshoot_a)},
                       {"overshoot_pct_b", number_or_null(m.overshoot_b)},
                       {"settling_time_s_a", number_or_null(m.settling_a)},
                       {"settling_time_s_b", number_or_null(m.settling_b)}});
  j["transient_metrics"] = std::move(metrics);
  out.files.emplace_back("comparison.json", j.dump(2) + "\n");
  out.pages = render_document(doc, ka.tpl, o.common.case_threads, out.files);
  return out;
}

void run_compare(const compare_options& o, std::ostream& out) {
  // Checked up front, by the rule every folder under --out follows (it was found only after both
  // designs, as an output error).
  if (!o.name.empty())
    if (const std::string why = why_not_plain_name(o.name); !why.empty())
      throw_input({"command line", 0, 0}, "--name", fmt::format("\"{}\"", printable(o.name)),
                  "a folder name under --out: " + why);
  write_dossier(o.common.out, compute_comparison(o), out);
}

}  // namespace hstcad::app
