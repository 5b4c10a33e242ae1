#include "explore/explore.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <tuple>

#include "core/error.hpp"
#include "core/strings.hpp"
#include "design/select.hpp"
#include "dynamics/frequency.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "units/display.hpp"

namespace hstcad::explore {

using units::display::bar;
using units::display::cm3_rev;
using units::display::kW;

const std::vector<criterion_def>& explore_criteria() {
  // decimals < 0: general notation with four significant digits (values of very different sizes).
  // The large-signal rows (ls_…) are the same current steps on the large-signal model
  // (docs/dynamics.md §9): the drive at its limits, where the linear figures can promise what the
  // pump cannot deliver.
  using C = explore_criterion;
  static const std::vector<criterion_def> c = [] {
    std::vector<criterion_def> rows = {
        {C::shaft_power, "", "shaft_power_w", "shaft power ΔP_p·Q_p/η_t (eq. 2.17, 2.18)", "W",
         better::smaller, "kW", kW.scale, 3, "shaft power"},
        {C::overall_efficiency, "", "overall_efficiency", "overall efficiency, load power over shaft power",
         "-", better::larger, "%", 0.01, 1, "η overall"},
        {C::installed_displacement, "", "installed_displacement_m3_per_rad", "installed size D_p + D_m",
         "m3/rad", better::smaller, "cm³/rev", cm3_rev.scale, 1, "D_p + D_m"},
        {C::rule_margin, "", "tightest_rule_margin", "margin to the tightest rule of actuator and pump", "-",
         better::larger, "%", 0.01, 1, "rule margin"},
        {C::damping_uncompensated, "", "damping_ratio_uncompensated",
         "damping ratio ζ, uncompensated (eq. 4.22)", "-", better::larger, "", 1, 3, "ζ unc."},
        {C::damping_compensated, "", "damping_ratio_compensated", "damping ratio ζ, compensated (eq. 4.27)",
         "-", better::larger, "", 1, 3, "ζ comp."},
        {C::overshoot_uncompensated, "", "worst_overshoot_uncompensated_pct",
         "worst speed overshoot of the current steps, uncompensated", "%", better::smaller, "%", 1, 1,
         "overshoot unc."},
        {C::overshoot_compensated, "", "worst_overshoot_compensated_pct",
         "worst speed overshoot of the current steps, compensated", "%", better::smaller, "%", 1, 1,
         "overshoot comp."},
        {C::relief_energy_uncompensated, "", "relief_energy_uncompensated_j",
         "largest relief energy of a current step, uncompensated (eq. 4.40)", "J", better::smaller, "J", 1, 1,
         "relief E unc."},
        {C::relief_energy_compensated, "", "relief_energy_compensated_j",
         "largest relief energy of a current step, compensated (eq. 4.40)", "J", better::smaller, "J", 1, 1,
         "relief E comp."},
        {C::speed_droop_compensated, "", "speed_droop_compensated_rad_per_s_per_n_m",
         "speed droop under load, compensated, |Δω_ss/Δm|", "rad/(s*N*m)", better::smaller, "rad/(s·N·m)", 1,
         -1, "droop comp."},
        {C::ls_overshoot_uncompensated, "", "ls_worst_overshoot_uncompensated_pct",
         "worst speed overshoot of the current steps on the large-signal model, uncompensated", "%",
         better::smaller, "%", 1, 1, "LS overshoot unc."},
        {C::ls_overshoot_compensated, "", "ls_worst_overshoot_compensated_pct",
         "worst speed overshoot of the current steps on the large-signal model, compensated", "%",
         better::smaller, "%", 1, 1, "LS overshoot comp."},
        {C::ls_relief_energy_uncompensated, "", "ls_relief_energy_uncompensated_j",
         "largest relief energy ∫Δp·Q_relief dt of a current step on the large-signal model, uncompensated",
         "J", better::smaller, "J", 1, 1, "LS relief E unc."},
        {C::ls_relief_energy_compensated, "", "ls_relief_energy_compensated_j",
         "largest relief energy ∫Δp·Q_relief dt of a current step on the large-signal model, compensated",
         "J", better::smaller, "J", 1, 1, "LS relief E comp."},
    };
    // Row k is criterion k, and its key the case file's.
    for (std::size_t k = 0; k < rows.size(); ++k) {
      HSTCAD_CHECK(criterion_index(rows[k].id) == k,
                   "explore_criteria() out of the order of explore_criterion");
      rows[k].key = explore_criterion_key(rows[k].id);
    }
    HSTCAD_CHECK(rows.size() == explore_criterion_count, "explore_criteria() lacks a criterion");
    return rows;
  }();
  return c;
}

std::size_t criterion_index(const std::string& key) {
  const auto& c = explore_criteria();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].key == key) return i;
  HSTCAD_CHECK(false, "unknown exploration criterion " + key);
  return 0;
}

std::string alternative::description() const {
  std::string pump = pump_type;
  if (!pump_construction.empty()) pump += "/" + pump_construction;
  std::string s = motor_type.empty() ? "" : motor_type + " motor, ";
  if (!motor_type.empty()) s += direct ? "direct, " : fmt::format("reductor N = {}, ", short_number(N));
  const double p_bar = p_s / bar;
  return s + pump + " pump, " + (std::isfinite(p_bar) ? fmt::format("{:.0f}", p_bar) : "-") + " bar";
}

std::vector<std::size_t> dominated_by(const std::vector<std::vector<double>>& v,
                                      const std::vector<better>& sense) {
  const std::size_t n = v.size(), k = sense.size();
  std::vector<std::size_t> count(n, 0);
  // a dominates b: no worse in every criterion, better in one (values turned so that smaller is better).
  std::vector<std::vector<double>> s(n, std::vector<double>(k));
  for (std::size_t i = 0; i < n; ++i) {
    HSTCAD_CHECK(v[i].size() == k, "a point of the wrong dimension");
    for (std::size_t c = 0; c < k; ++c) s[i][c] = sense[c] == better::smaller ? v[i][c] : -v[i][c];
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      bool no_worse = true, better_once = false;
      for (std::size_t c = 0; c < k && no_worse; ++c) {
        no_worse = s[a][c] <= s[b][c];
        better_once = better_once || s[a][c] < s[b][c];
      }
      count[b] += no_worse && better_once;
    }
  return count;
}

std::vector<std::size_t> rank_alternatives(std::vector<alternative>& alts,
                                           const std::vector<std::string>& criteria) {
  std::vector<std::size_t> ks;
  std::vector<better> sense;
  for (const auto& key : criteria) {
    ks.push_back(criterion_index(key));
    sense.push_back(explore_criteria()[ks.back()].sense);
  }
  std::vector<std::size_t> feasible, infeasible;
  std::vector<std::vector<double>> v;
  for (std::size_t i = 0; i < alts.size(); ++i) {
    if (!alts[i].feasible) {
      alts[i].dominated_by.reset();
      infeasible.push_back(i);
      continue;
    }
    feasible.push_back(i);
    std::vector<double> row;
    for (std::size_t c = 0; c < ks.size(); ++c) {
      const auto& x = alts[i].values.at(ks[c]);
      const double worst = sense[c] == better::smaller ? INFINITY : -INFINITY;
      row.push_back(x && std::isfinite(*x) ? *x : worst);
    }
    v.push_back(std::move(row));
  }
  const auto counts = dominated_by(v, sense);
  for (std::size_t j = 0; j < feasible.size(); ++j) alts[feasible[j]].dominated_by = counts[j];
  std::vector<std::size_t> pos(feasible.size());
  for (std::size_t j = 0; j < pos.size(); ++j) pos[j] = j;
  std::stable_sort(pos.begin(), pos.end(), [&](std::size_t a, std::size_t b) {
    if (counts[a] != counts[b]) return counts[a] < counts[b];
    if (!ks.empty() && v[a][0] != v[b][0])
      return sense[0] == better::smaller ? v[a][0] < v[b][0] : v[a][0] > v[b][0];
    return feasible[a] < feasible[b];
  });
  std::vector<std::size_t> order;
  order.reserve(pos.size() + infeasible.size());
  for (const std::size_t j : pos) order.push_back(feasible[j]);
  order.insert(order.end(), infeasible.begin(), infeasible.end());
  return order;
}

namespace {

std::string id_of(std::size_t index, std::size_t count) {
  const int width = std::max(2, static_cast<int>(std::to_string(count).size()));
  return fmt::format("a{:0{}d}", index + 1, width);
}

/// A current step (Δm = 0, Δu ≠ 0) on `model`: the runs an exploration's criteria measure.
template <class Run>
bool current_step_on(const Run& run, dynamics::model_kind model) {
  return run.model == model && run.dm == 0 && run.du != 0;
}

/// The largest relief energy (eq. 4.40) of the current steps on `model` within the linear model's
/// limits (dynamics::largest_relief_energy); none without such a run [J]. The steps left out are
/// added to `excluded`, "scenario (model)".
std::optional<double> relief_energy(const dynamics::dynamics_result& r, dynamics::model_kind model,
                                    std::string& excluded) {
  return dynamics::largest_relief_energy(
      dynamics::linear_relief_energies(
          r, [&](const dynamics::run_result& run) { return current_step_on(run, model); }),
      &excluded);
}

/// The worst speed overshoot and the largest relief energy (∫Δp·Q_relief dt, from the flow) of
/// the current steps on the large-signal model of `model`, over the runs that were made; the
/// overshoot only of runs that settled [%], [J]. None without such a run.
std::pair<std::optional<double>, std::optional<double>> large_signal_steps(const dynamics::dynamics_result& r,
                                                                           dynamics::model_kind model) {
  std::optional<double> overshoot;
  for (const auto& run : r.large_signal.runs) {
    if (!run.ran() || !current_step_on(run, model)) continue;
    if (run.speed.settled && run.speed.overshoot_pct)
      overshoot = std::max(overshoot.value_or(0.0), *run.speed.overshoot_pct);
  }
  const auto energy = dynamics::largest_relief_energy(dynamics::large_signal_relief_energies(
      r, [&](const dynamics::large_signal_run& run) { return current_step_on(run, model); }));
  return {overshoot, energy};
}

/// The power the load takes at full speed: (M_l + M_fl + B_l·Ω_l)·Ω_l (eq. 2.8 on the load's
/// side of a reductor), or for a cylinder the design force times the velocity, F·k·v [W].
double load_power(const case_file& c) {
  if (c.rot) return (c.rot->M_l + c.rot->M_fl + c.rot->B_l * c.rot->Omega_l) * c.rot->Omega_l;
  if (c.cyl) return c.cyl->F * c.cyl->friction_factor * c.cyl->v;
  return 0;
}

}  // namespace

std::vector<case_file> alternative_cases(const case_file& c) {
  const auto& X = c.explore;
  std::vector<std::optional<motor_type>> motors;
  for (auto m : X.motor_types) motors.push_back(m);
  if (motors.empty()) motors.push_back(c.rot ? std::optional(c.rot->type) : std::nullopt);
  std::vector<std::optional<reductor>> drives = X.drives;
  if (drives.empty()) drives.push_back(c.rot ? c.rot->red : std::nullopt);
  std::vector<pump_option> pumps = X.pumps;
  if (pumps.empty()) pumps.push_back({c.pump.type, c.pump.construction});
  std::vector<double> pressures = X.system_pressures;
  if (pressures.empty()) pressures.push_back(c.p_s);
  const std::size_t count = motors.size() * drives.size() * pumps.size() * pressures.size();
  std::vector<case_file> out;
  out.reserve(count);
  for (const auto& m : motors)
    for (const auto& red : drives)
      for (const auto& pu : pumps)
        for (const double p_s : pressures) {
          // Each alternative is a case file of its own (issue 22, item 8): the exploration's text
          // with the choices written in, read as any case is, so that `hstcad dossier` of that
          // file (written beside the alternative's dossier) gives the same dossier.
          const std::string id = id_of(out.size(), count);
          std::string what;
          if (c.rot)
            what = fmt::format(
                "{} motor, {}, ", to_string(*m),
                red ? fmt::format("reductor N = {}", short_number(red->N)) : std::string("straight drive"));
          what += fmt::format(
              "{} pump{}, {} bar", to_string(pu.type),
              pu.construction == pump_construction::none ? "" : " (" + to_string(pu.construction) + ")",
              short_number(p_s / 1e5));
          alternative_choice ch;
          if (c.rot) {
            ch.motor = *m;
            ch.drive = red;
          }
          ch.pump = pu;
          ch.p_s = p_s;
          ch.title = fmt::format("{}: alternative {} ({})", c.title.empty() ? c.name : c.title, id, what);
          const std::string file = c.name + "-" + id + ".toml";
          const std::string text = alternative_text(
              c, ch,
              fmt::format("Alternative {} of the exploration {}: {}.\nWritten by hstcad explore; `hstcad "
                          "dossier {}` gives the dossier beside it.",
                          id, std::filesystem::path(c.path).filename().string(), what, file));
          case_file a = parse_case(text, file);
          out.push_back(std::move(a));
        }
  return out;
}

alternative evaluate(const case_file& c, const catalogue::library& lib, std::size_t index,
                     std::size_t count) {
  alternative a;
  a.index = index;
  a.id = id_of(index, count);
  if (c.rot) {
    a.motor_type = to_string(c.rot->type);
    a.direct = !c.rot->red;
    a.N = c.rot->red ? c.rot->red->N : 1.0;
  }
  a.pump_type = to_string(c.pump.type);
  if (c.pump.construction != pump_construction::none) a.pump_construction = to_string(c.pump.construction);
  a.p_s = c.p_s;
  const auto& defs = explore_criteria();
  a.values.assign(defs.size(), std::nullopt);
  using C = explore_criterion;
  const auto set = [&](C criterion, std::optional<double> v) { a.values[criterion_index(criterion)] = v; };
  const alternative base = a;
  try {
    const design::design d = design::select(c, lib);
    const losses::loss_table t = losses::tabulate(c, d, c.oil.nu);
    a.feasible = true;
    a.pump_id = d.pump.id;
    a.D_p = d.pump.D_p;
    if (d.mot) {
      a.motor_id = d.mot->id;
      a.D_m = d.mot->D_m;
    } else if (d.cyl) {
      a.motor_id = d.cyl->id;
    }
    set(C::shaft_power, t.shaft_power);
    if (t.shaft_power > 0) set(C::overall_efficiency, load_power(c) / t.shaft_power);
    set(C::installed_displacement, a.D_p + a.D_m);
    // The tightest rule of the actuator and the pump, the components an exploration varies: the
    // pipes, valves and filter come in discrete sizes whose rules are often met exactly (NG6 for
    // DN15/2.5, eq. 2.21), which would make the margin 0 for every alternative.
    std::optional<double> margin;
    for (const auto& fam : d.candidates)
      for (const auto& e : fam.entries)
        if (e.chosen && (fam.role == "motor" || fam.role == "cylinder" || fam.role == "pump"))
          for (const auto& r : e.checks)
            if (!margin || r.margin() < *margin) {
              margin = r.margin();
              a.tightest_rule = fam.role + " " + e.id + ": " + r.rule;
            }
    set(C::rule_margin, margin);
    if (c.dynamics.present && c.actuator == actuator_kind::motor && c.circuit == circuit_kind::closed) {
      const auto r = dynamics::run_dynamics(c, d, t);
      // A model without a complex pair is not oscillatory: ζ ≥ 1, counted as 1 (pair_damping).
      set(C::damping_uncompensated, r.uncompensated.zeta.value_or(1.0));
      set(C::damping_compensated, r.compensated.zeta.value_or(1.0));
      set(C::overshoot_uncompensated, r.worst_overshoot_uncompensated);
      set(C::overshoot_compensated, r.worst_overshoot_compensated);
      set(C::relief_energy_uncompensated,
          relief_energy(r, dynamics::model_kind::uncompensated, a.relief_energy_excluded_runs));
      set(C::relief_energy_compensated,
          relief_energy(r, dynamics::model_kind::compensated, a.relief_energy_excluded_runs));
      a.K_p = r.setup.p.K_p;
      set(C::speed_droop_compensated, std::abs(dynamics::kp_droop(r.linear, r.setup.p.K_p)));
      for (const auto& [model, overshoot_c, energy_c] :
           {std::tuple{dynamics::model_kind::uncompensated, C::ls_overshoot_uncompensated,
                       C::ls_relief_energy_uncompensated},
            std::tuple{dynamics::model_kind::compensated, C::ls_overshoot_compensated,
                       C::ls_relief_energy_compensated}}) {
        const auto [overshoot, energy] = large_signal_steps(r, model);
        set(overshoot_c, overshoot);
        set(energy_c, energy);
      }
    }
  } catch (const infeasible_error& e) {
    a = base;
    // The reason names the catalogue file by its name alone ("motors.csv"): the folder is the
    // machine's (--catalogues, or the default's absolute path), and the table is read elsewhere.
    a.reason = e.what();
    for (const auto& file : lib.files) {
      const std::string name = std::filesystem::path(file).filename().string();
      if (name == file) continue;
      for (std::size_t at; (at = a.reason.find(file)) != std::string::npos;)
        a.reason.replace(at, file.size(), name);
    }
  } catch (const input_error& e) {
    // The case's [dynamics] settings do not fit this design (a step size not below its fastest
    // time constant): the design is kept out of the ranking, with the reason.
    a = base;
    a.reason = std::string("dynamic model: ") + e.what();
  }
  return a;
}

}  // namespace hstcad::explore
