#include "design/select.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "core/error.hpp"
#include "core/strings.hpp"
#include "design/geometry.hpp"

namespace hstcad::design {

namespace {

using namespace units::display;

rule_check at_least(std::string rule, double actual, double limit, const display_unit& unit) {
  return {std::move(rule), actual, limit, true, unit};
}
rule_check at_most(std::string rule, double actual, double limit, const display_unit& unit) {
  return {std::move(rule), actual, limit, false, unit};
}

std::string show(const rule_check& r) {
  return fmt::format("{}: {} {} (needs {} {} {})", r.rule, short_number(r.actual / r.unit), r.unit.symbol,
                     r.at_least ? ">=" : "<=", short_number(r.limit / r.unit), r.unit.symbol);
}

/// Picks the first entry of `rows` (already in size order) that passes every rule, records
/// all of them as candidates of `role`, and throws infeasible_error if none passes.
template <class T>
const T& choose(const std::string& role, const std::string& what, const std::string& file,
                const std::vector<const T*>& rows,
                const std::function<std::vector<rule_check>(const T&)>& rules, design& d) {
  if (rows.empty()) throw infeasible_error(fmt::format("no {} in {}", what, file));
  family_candidates fam{role, {}, std::filesystem::path(file).stem().string()};
  const T* chosen = nullptr;
  for (const T* row : rows) {
    candidate c{row->id, false, rules(*row)};
    if (!chosen && c.feasible()) {
      chosen = row;
      c.chosen = true;
    }
    fam.entries.push_back(std::move(c));
  }
  if (!chosen) {
    // The closest entry: the smallest shortfall, each failed rule's miss relative to its limit
    // (−margin) summed over the rules it fails; among equals, the largest. (Counting the failed
    // rules named the largest pipe, DN300 at 76 bar for a 230 bar winch, where DN50 at 155 bar
    // missed by far less: issue 20.)
    std::size_t best = 0;
    double best_shortfall = HUGE_VAL;
    for (std::size_t i = 0; i < fam.entries.size(); ++i) {
      double shortfall = 0;
      for (const auto& r : fam.entries[i].checks)
        if (!r.ok()) shortfall += std::isfinite(r.margin()) ? -r.margin() : HUGE_VAL;
      if (shortfall <= best_shortfall) {
        best_shortfall = shortfall;
        best = i;
      }
    }
    std::string why;
    for (const auto& r : fam.entries[best].checks)
      if (!r.ok()) why += (why.empty() ? "" : "; ") + show(r);
    throw infeasible_error(fmt::format("no {} in {} satisfies every rule; closest: {}, which fails {}", what,
                                       file, fam.entries[best].id, why));
  }
  d.candidates.push_back(std::move(fam));
  return *chosen;
}

template <class T, class Pred, class Key>
std::vector<const T*> sorted(const std::vector<T>& all, Pred keep, Key key) {
  std::vector<const T*> out;
  for (const auto& x : all)
    if (keep(x)) out.push_back(&x);
  std::stable_sort(out.begin(), out.end(), [&](const T* a, const T* b) { return key(*a) < key(*b); });
  return out;
}

/// Every row of `all`, in the order of `key`.
template <class T, class Key>
std::vector<const T*> all_by(const std::vector<T>& all, Key key) {
  return sorted(
      all, [](const T&) { return true; }, key);
}

std::string file_of(const catalogue::library& lib, const std::string& family) {
  const auto& names = catalogue::family_names();
  for (std::size_t i = 0; i < names.size() && i < lib.files.size(); ++i)
    if (names[i] == family) return lib.files[i];
  return family + ".csv";
}

std::string pump_words(const pump_request& p) {
  std::string s = to_string(p.control) + " " + to_string(p.type);
  if (p.construction != pump_construction::none) s += " (" + to_string(p.construction) + ")";
  std::replace(s.begin(), s.end(), '_', ' ');
  return s + " pump";
}

}  // namespace

shifted_load shift_load(const rotational_load& l, double J_m) {
  const reductor r = l.red.value_or(reductor{});
  shifted_load s;
  s.N = r.N;
  s.J = (l.J_l + r.J_r1) / (r.N * r.N) + (J_m + r.J_r2);  // eq. 2.3
  s.B = l.B_l / (r.N * r.N) + r.B_r;                      // eq. 2.4
  s.M = (l.M_l + l.M_fl) / r.N + r.M_fr;                  // eq. 2.5
  s.Omega_m = r.N * l.Omega_l;                            // eq. 2.7
  s.M_m = s.M + s.B * s.Omega_m;                          // eq. 2.8
  return s;
}

namespace {

/// §3.2 steps 1–3: the actuator (a cylinder by its load pressure, eq. 2.10, or a motor by the
/// torque at the rated pressure, eq. 2.13) and its flow demand Q_req (eq. 2.11, 4.11).
void select_actuator(const case_file& c, const catalogue::library& lib, design& d) {
  // Steps 1–3: the actuator, its flow demand and its return flow.
  if (c.actuator == actuator_kind::cylinder) {
    const auto& L = *c.cyl;
    const double F = L.F * L.friction_factor;  // §5.1: friction as a factor on the load
    const auto rows = sorted(
        lib.cylinders, [&](const catalogue::cylinder& x) { return x.type == L.type; },
        [](const catalogue::cylinder& x) { return std::pair(x.D_p, x.D_r); });
    d.cyl = choose<catalogue::cylinder>(
        "cylinder", "cylinder of type " + to_string(L.type), file_of(lib, "cylinders"), rows,
        [&](const catalogue::cylinder& x) {
          return std::vector<rule_check>{
              at_most("load pressure F/A_p (eq. 2.10)", F / circle_area(x.D_p), c.p_s, bar),
              at_least("maximum stroke", x.stroke_max, L.stroke, mm),
              at_least("pressure rating", x.p_max, c.p_s, bar)};
        },
        d);
    d.A_p = circle_area(d.cyl->D_p);
    d.A_ann = d.A_p - circle_area(d.cyl->D_r);
    d.p_load = F / d.A_p;   // eq. 2.10
    d.Q_req = d.A_p * L.v;  // eq. 2.11
  } else {
    const auto& L = *c.rot;
    const shifted_load s0 = shift_load(L, 0.0);
    const auto rows = sorted(
        lib.motors, [&](const catalogue::motor& x) { return x.type == L.type; },
        [](const catalogue::motor& x) { return x.D_m; });
    std::string what = to_string(L.type) + " motor";
    std::replace(what.begin(), what.end(), '_', ' ');
    d.mot = choose<catalogue::motor>(
        "motor", what, file_of(lib, "motors"), rows,
        [&](const catalogue::motor& x) {
          return std::vector<rule_check>{// eq. 2.13: M_m = Δp·D_m·η_m at the rated pressure
                                         at_least("displacement for M_m at the rated pressure (eq. 2.13)",
                                                  x.D_m, s0.M_m / (c.p_s * x.eta_m), cm3_rev),
                                         at_least("speed rating", x.n_max, s0.Omega_m, rpm),
                                         at_least("pressure rating", x.p_max, c.p_s, bar)};
        },
        d);
    d.shifted = shift_load(L, d.mot->J_m);
    d.p_load = d.shifted->M_m / (d.mot->D_m * d.mot->eta_m);   // eq. 2.13
    d.Q_req = d.mot->D_m * d.shifted->Omega_m / d.mot->eta_v;  // eq. 4.11 (CADHST: D·n/η_v)
  }
}

/// §3.2 step 4: the pump, by its flow (eq. 2.15, 2.16) against the demand (§2.3.3 margin in HST
/// circuits), its speed and its pressure rating.
void select_pump(const case_file& c, const catalogue::library& lib, design& d) {
  const bool closed = c.circuit == circuit_kind::closed;

  // Step 4: the pump. A fixed pump's net flow must cover the demand; a variable pump delivers
  // the demand, and its geometric capacity must cover it. §2.3.3: 10 % more in HST circuits.
  {
    const auto& P = c.pump;
    const double margin = closed ? c.rules.pump_margin_hst : 1.0;
    const auto rows = sorted(
        lib.pumps,
        [&](const catalogue::pump& x) {
          return x.type == P.type && x.control == P.control &&
                 (P.type != pump_type::axial_piston || x.construction == P.construction);
        },
        [](const catalogue::pump& x) { return x.D_p; });
    d.pump = choose<catalogue::pump>(
        "pump", pump_words(P), file_of(lib, "pumps"), rows,
        [&](const catalogue::pump& x) {
          const bool fixed = x.control == pump_control::fixed;
          const double q = fixed ? x.D_p * P.n * x.eta_v : x.D_p * P.n;  // eq. 2.16 / 2.15
          const std::string rule =
              fixed
                  ? fmt::format("net flow D_p·n·η_v at {} rpm (eq. 2.16){}", short_number(P.n / rpm),
                                margin > 1 ? fmt::format(", {}x demand (§2.3.3)", short_number(margin)) : "")
                  : fmt::format("geometric flow D_p·n at {} rpm (eq. 2.15){}", short_number(P.n / rpm),
                                margin > 1 ? fmt::format(", {}x demand (§2.3.3)", short_number(margin)) : "");
          return std::vector<rule_check>{at_least(rule, q, margin * d.Q_req, lpm),
                                         at_least("speed rating", x.n_max, P.n, rpm),
                                         at_least("pressure rating", x.p_max, c.p_s, bar)};
        },
        d);
    d.Q_th = d.pump.D_p * P.n;                                                        // eq. 2.15
    d.Q_p = d.pump.control == pump_control::fixed ? d.Q_th * d.pump.eta_v : d.Q_req;  // eq. 2.16
  }
}

/// After §3.2 step 4: the actuator's speeds and the return flow at the pump's flow Q_p, at which
/// steps 5–7 size the lines, valves and filter.
void update_speeds(design& d) {
  // Updated speeds and the return flow.
  if (d.cyl) {
    d.v_forward = d.Q_p / d.A_p;
    d.v_backward = d.Q_p / d.A_ann;
    d.Q_ret = d.Q_p * d.A_ann / d.A_p;
  } else {
    d.Omega_m = d.Q_p * d.mot->eta_v / d.mot->D_m;
    d.Q_ret = d.Q_p * d.mot->eta_v;
  }
}

/// §3.2 step 5: the delivery, suction and return pipes, by the velocity rules of §2.3.4.
void select_pipes(const case_file& c, const catalogue::library& lib, design& d) {
  const bool closed = c.circuit == circuit_kind::closed;

  // Step 5: pipes, by the velocity rules of §2.3.4 at the updated flow.
  const std::string pipes_file = file_of(lib, "pipes");
  const auto pipe_rows = sorted(
      lib.pipes, [](const catalogue::pipe&) { return true; }, [](const catalogue::pipe& x) { return x.ID; });
  const auto velocity = [&](const catalogue::pipe& x) { return bore_velocity(d.Q_p, x.ID); };
  d.delivery = choose<catalogue::pipe>(
      "delivery_pipe", "delivery pipe", pipes_file, pipe_rows,
      [&](const catalogue::pipe& x) {
        return std::vector<rule_check>{
            at_most("delivery velocity (§2.3.4 ii)", velocity(x), c.rules.v_delivery_max, m_s),
            at_least("pressure rating", x.p_max, c.p_s, bar)};
      },
      d);
  d.suction = choose<catalogue::pipe>(
      "suction_pipe", "suction pipe", pipes_file, pipe_rows,
      [&](const catalogue::pipe& x) {
        return std::vector<rule_check>{
            at_most("suction velocity (§2.3.4 i)", velocity(x), c.rules.v_suction_max, m_s)};
      },
      d);
  d.ret = choose<catalogue::pipe>(
      "return_pipe", "return pipe", pipes_file, pipe_rows,
      [&](const catalogue::pipe& x) {
        std::vector<rule_check> r{
            at_most("return velocity, sized as the suction line (CADHST)", velocity(x), c.rules.v_suction_max,
                    m_s),
            at_least("bore not below the delivery line (§2.3.4 iii)", x.ID, d.delivery.ID, mm)};
        // §2.3.4: in the closed circuit both main lines are delivery lines.
        if (closed)
          r.push_back(
              at_least("pressure rating, a main line of the closed circuit (§2.3.4)", x.p_max, c.p_s, bar));
        return r;
      },
      d);
}

/// §3.2 step 6: the directional valve (open circuit only) and the relief valve, by the delivery
/// line's nominal size (eq. 2.19, 2.21), their pressure rating and their rated flow.
void select_valves(const case_file& c, const catalogue::library& lib, design& d) {
  const bool closed = c.circuit == circuit_kind::closed;

  // Step 6: valves, by the delivery line's nominal size (eq. 2.19, 2.21).
  const double DN = d.delivery.dn;
  if (!closed) {
    const auto rows = sorted(
        lib.directional_valves, [](const catalogue::directional_valve&) { return true; },
        [](const catalogue::directional_valve& x) { return x.ng; });
    d.dv = choose<catalogue::directional_valve>(
        "directional_valve", "directional valve", file_of(lib, "directional_valves"), rows,
        [&](const catalogue::directional_valve& x) {
          return std::vector<rule_check>{
              at_least(fmt::format("nominal size NG >= {}·DN{} (eq. 2.19)",
                                   short_number(c.rules.dv_size_ratio), short_number(DN)),
                       x.ng, c.rules.dv_size_ratio * DN, one),
              at_least("pressure rating", x.p_max, c.p_s, bar), at_least("rated flow", x.Q_max, d.Q_p, lpm)};
        },
        d);
  }
  {
    const auto rows = sorted(
        lib.relief_valves, [](const catalogue::relief_valve&) { return true; },
        [](const catalogue::relief_valve& x) { return x.ng; });
    d.rv = choose<catalogue::relief_valve>(
        "relief_valve", "relief valve", file_of(lib, "relief_valves"), rows,
        [&](const catalogue::relief_valve& x) {
          return std::vector<rule_check>{
              at_least(fmt::format("nominal size NG >= DN{}/{} (eq. 2.21)", short_number(DN),
                                   short_number(1 / c.rules.rv_size_ratio)),
                       x.ng, c.rules.rv_size_ratio * DN, one),
              at_least("pressure rating", x.p_max, c.p_s, bar), at_least("rated flow", x.Q_max, d.Q_p, lpm)};
        },
        d);
  }
}

/// §3.2 step 7: the return filter, by the maximum flow and its filtration rating (§2.3.6).
void select_filter(const case_file& c, const catalogue::library& lib, design& d) {
  // Step 7: the return filter, by the maximum flow and its rating (§2.3.6).
  {
    const auto rows = sorted(
        lib.filters, [](const catalogue::filter&) { return true; },
        [](const catalogue::filter& x) { return std::pair(x.Q_max, -x.filtration); });
    d.filter = choose<catalogue::filter>(
        "filter", "return filter", file_of(lib, "filters"), rows,
        [&](const catalogue::filter& x) {
          return std::vector<rule_check>{
              at_least("rated flow at the maximum flow rate (§3.2 step 7)", x.Q_max, d.Q_p, lpm),
              at_most("filtration rating (§2.3.6)", x.filtration, c.rules.filtration_max, um)};
        },
        d);
  }
}

/// The charged loop (issue 20), instead of §3.2 steps 5–7 of the thesis's program. The loop lines A
/// and B are both delivery lines (§2.3.4: in a closed circuit the two main lines swap roles with
/// the direction of travel, so each is sized as a delivery line); the charge pump delivers a share
/// of the largest system flow (§2.2: ten or fifteen per cent) and at least the loop's leakage and
/// flushing flow (Danfoss Series 90 technical information, charge pump sizing); cross-port relief
/// valves, rated for the full pump flow, open into the low line, which the charge relief holds at
/// the charge pressure (Bosch Rexroth A4VG, data sheet RE 92003; ISO 4413: every component rated
/// for the highest pressure it can see).
void select_charged_loop(const case_file& c, const catalogue::library& lib, design& d) {
  const auto& R = c.rules;
  const double p_c = R.p_charge;
  const double p_relief = R.relief_factor * c.p_s;  // the highest relief setting p_s allows (CADHST factor)
  d.p_loop_max = p_relief + p_c;  // a cross-port relief opens at its setting over the low line

  // Lines A and B: each carries the pump flow in one direction of travel (§2.3.4 ii, §2.3.4).
  const bool hoses = R.loop_hoses;
  const std::string family = hoses ? "hoses" : "tubes";
  const auto rows = all_by(hoses ? lib.hoses : lib.tubes, [](const catalogue::pipe& x) { return x.ID; });
  const auto loop_line = [&](const char* role, const char* what) {
    return choose<catalogue::pipe>(
        role, what, file_of(lib, family), rows,
        [&](const catalogue::pipe& x) {
          return std::vector<rule_check>{
              at_most("delivery velocity at the pump flow, both loop lines (§2.3.4 ii)",
                      bore_velocity(d.Q_p, x.ID), R.v_delivery_max, m_s),
              at_least("pressure rating, relief setting over the charge pressure (ISO 4413)", x.p_max,
                       d.p_loop_max, bar)};
        },
        d);
  };
  d.line_a = loop_line("line_a", "loop line A");
  d.line_b = loop_line("line_b", "loop line B");
  d.delivery = *d.line_a;
  d.ret = *d.line_b;

  // Cross-port high-pressure relief valves: the setting, and the full pump flow D_p·n·η_v when the
  // motor stalls at full displacement (eq. 2.16).
  const double Q_full = d.Q_th * d.pump.eta_v;
  {
    const auto rv_rows =
        all_by(lib.loop_relief_valves, [](const catalogue::relief_valve& x) { return x.ng; });
    d.rv = choose<catalogue::relief_valve>(
        "loop_relief_valve", "cross-port relief valve", file_of(lib, "loop_relief_valves"), rv_rows,
        [&](const catalogue::relief_valve& x) {
          return std::vector<rule_check>{
              at_least(
                  fmt::format("pressure rating, the relief setting {}·p_s", short_number(R.relief_factor)),
                  x.p_max, p_relief, bar),
              at_least("rated flow, the full pump flow D_p·n·η_v (eq. 2.16)", x.Q_max, Q_full, lpm)};
        },
        d);
  }

  charge_design ch;
  ch.pressure = p_c;
  ch.fraction = R.charge_flow_fraction;
  ch.Q_max = d.Q_th;  // eq. 2.15: the main pump at full displacement
  ch.Q_leak = (1 - d.pump.eta_v) * d.Q_th + (1 - d.mot->eta_v) * d.Q_p;
  ch.Q_flushing = R.Q_flushing;
  ch.Q_required = std::max(ch.fraction * ch.Q_max, ch.Q_leak + ch.Q_flushing);
  {
    // The charge pump: a fixed gear pump on the main pump's shaft, so at its speed n.
    const double n = c.pump.n;
    const auto pump_rows = sorted(
        lib.pumps,
        [](const catalogue::pump& x) {
          return x.type == pump_type::gear && x.control == pump_control::fixed;
        },
        [](const catalogue::pump& x) { return x.D_p; });
    ch.pump = choose<catalogue::pump>(
        "charge_pump", "fixed gear pump", file_of(lib, "pumps"), pump_rows,
        [&](const catalogue::pump& x) {
          return std::vector<rule_check>{
              at_least(fmt::format("net flow D_c·n·η_v (eq. 2.16), {} % of the maximum flow (§2.2)",
                                   short_number(100 * ch.fraction)),
                       x.D_p * n * x.eta_v, ch.fraction * ch.Q_max, lpm),
              at_least("net flow, the loop's leakage and flushing flow (Series 90)", x.D_p * n * x.eta_v,
                       ch.Q_leak + ch.Q_flushing, lpm),
              at_least("speed rating, on the main pump's shaft", x.n_max, n, rpm),
              at_least("pressure rating, the charge pressure", x.p_max, p_c, bar)};
        },
        d);
    ch.flow = ch.pump.D_p * n * ch.pump.eta_v;  // eq. 2.16
  }
  const std::string pipes_file = file_of(lib, "pipes");
  const auto pipe_rows = all_by(lib.pipes, [](const catalogue::pipe& x) { return x.ID; });
  ch.suction = choose<catalogue::pipe>(
      "charge_suction_pipe", "charge suction pipe", pipes_file, pipe_rows,
      [&](const catalogue::pipe& x) {
        return std::vector<rule_check>{at_most("suction velocity at the charge flow (§2.3.4 i)",
                                               bore_velocity(ch.flow, x.ID), R.v_suction_max, m_s)};
      },
      d);
  d.suction = ch.suction;
  {
    const auto f_rows = all_by(lib.charge_filters,
                               [](const catalogue::filter& x) { return std::pair(x.Q_max, -x.filtration); });
    ch.filter = choose<catalogue::filter>(
        "charge_filter", "charge filter", file_of(lib, "charge_filters"), f_rows,
        [&](const catalogue::filter& x) {
          return std::vector<rule_check>{
              at_least("rated flow at the charge flow", x.Q_max, ch.flow, lpm),
              at_most("filtration rating (§2.3.6)", x.filtration, R.filtration_max, um),
              at_least("pressure rating, the charge pressure", x.p_max, p_c, bar)};
        },
        d);
    d.filter = ch.filter;
  }
  // The charge relief passes the whole charge flow when the loop takes none.
  const auto valve_rows = [](const std::vector<catalogue::relief_valve>& all) {
    return all_by(all, [](const catalogue::relief_valve& x) { return x.ng; });
  };
  ch.relief = choose<catalogue::relief_valve>(
      "charge_relief_valve", "charge relief valve", file_of(lib, "charge_relief_valves"),
      valve_rows(lib.charge_relief_valves),
      [&](const catalogue::relief_valve& x) {
        return std::vector<rule_check>{at_least("pressure rating, the charge pressure", x.p_max, p_c, bar),
                                       at_least("rated flow at the charge flow", x.Q_max, ch.flow, lpm)};
      },
      d);
  // A make-up check valve passes the charge flow into the low line and holds the high line shut.
  ch.check = choose<catalogue::relief_valve>(
      "check_valve", "make-up check valve", file_of(lib, "check_valves"), valve_rows(lib.check_valves),
      [&](const catalogue::relief_valve& x) {
        return std::vector<rule_check>{
            at_least("pressure rating, relief setting over the charge pressure (ISO 4413)", x.p_max,
                     d.p_loop_max, bar),
            at_least("rated flow at the charge flow", x.Q_max, ch.flow, lpm)};
      },
      d);
  // The case drain: the leakage of both units and the flushing flow, which leaves through the motor's
  // case, back to the tank at a low case pressure (sized by the suction limit, hstcad's choice).
  if (c.lines[static_cast<int>(line_id::drain)].present) {
    ch.Q_drain = R.Q_drain.value_or(ch.Q_leak + ch.Q_flushing);
    ch.drain = choose<catalogue::pipe>(
        "drain_pipe", "case drain pipe", pipes_file, pipe_rows,
        [&](const catalogue::pipe& x) {
          return std::vector<rule_check>{at_most("velocity at the drain flow, sized as a suction line",
                                                 bore_velocity(ch.Q_drain, x.ID), R.v_suction_max, m_s)};
        },
        d);
  }
  // eq. 2.17 with the filter's loss (eq. 2.22): the charge pump delivers Q_c at the charge pressure.
  ch.power = (p_c + ch.filter.K_f * ch.flow * ch.flow) * ch.flow / (ch.pump.eta_v * ch.pump.eta_m);
  d.charge = std::move(ch);
}

}  // namespace

design select(const case_file& c, const catalogue::library& lib) {
  design d;
  d.circuit = c.circuit;
  d.actuator = c.actuator;
  d.p_s = c.p_s;
  select_actuator(c, lib, d);  // steps 1–3
  select_pump(c, lib, d);      // step 4
  update_speeds(d);
  d.loop = c.circuit == circuit_kind::closed ? c.loop : loop_layout::thesis;
  if (d.loop == loop_layout::charged) {
    select_charged_loop(c, lib, d);  // both loop lines, the charge circuit, the loop's valves
    return d;
  }
  select_pipes(c, lib, d);   // step 5
  select_valves(c, lib, d);  // step 6
  select_filter(c, lib, d);  // step 7
  return d;
}

}  // namespace hstcad::design
