#include "review/dynamics_review.hpp"

#include <fmt/format.h>

#include <numbers>

#include "core/strings.hpp"
#include "units/display.hpp"

namespace hstcad::review {

namespace {

std::string run_subject(const dynamics::run_result& run) {
  return fmt::format("scenario “{}” ({})", run.name, run.model);
}
}  // namespace

std::string describe(const dynamics::limit_crossing& x) {
  using dynamics::limit_kind;
  switch (x.limit) {
    case limit_kind::pump_flow_max:
      return fmt::format("the pump flow reaches {}, above its {} at full swivel",
                         q(quantity_kind::flow, x.extreme), q(quantity_kind::flow, x.bound));
    case limit_kind::pump_flow_reversed:
      return fmt::format("the pump flow falls to {}: the swivel angle would pass through zero",
                         q(quantity_kind::flow, x.extreme));
    case limit_kind::control_current_range:
      return x.bound > 0
                 ? fmt::format("the control current {} lies above the pump's range of {}",
                               q(quantity_kind::current, x.extreme, 3), q(quantity_kind::current, x.bound, 3))
                 : fmt::format("the control current {} lies below the pump's range, which starts at 0 A",
                               q(quantity_kind::current, x.extreme, 3));
    case limit_kind::inlet_pressure_below_zero:
      return fmt::format("the motor inlet pressure falls to {} gauge: the load drives the motor",
                         q(quantity_kind::pressure, x.extreme));
    case limit_kind::motor_speed_reversed:
      return fmt::format("the motor speed falls to {}: it turns backwards",
                         q(quantity_kind::speed, x.extreme));
  }
  return "";
}

std::string describe(const dynamics::rating_crossing& x) {
  const char* what = x.quantity == "line_a_pressure"   ? "the line A pressure"
                     : x.quantity == "line_b_pressure" ? "the line B pressure"
                     : x.quantity == "motor_speed"     ? "the motor speed |ω|"
                     : x.quantity == "relief_flow"     ? "the relief flow |Q_relief|"
                                                       : "the charge pressure";
  const quantity_kind k = x.quantity == "motor_speed"   ? quantity_kind::speed
                          : x.quantity == "relief_flow" ? quantity_kind::flow
                                                        : quantity_kind::pressure;
  if (x.quantity == "charge_pressure")
    return fmt::format(
        "{} falls to {}, below the {} at which the {} runs short (the loop takes its whole flow), "
        "from t = {}",
        what, q(k, x.value), q(k, x.limit), x.component, q(quantity_kind::time, x.first_time, 3));
  return fmt::format("{} reaches {}, above the {} of {}, from t = {}", what, q(k, x.value), q(k, x.limit),
                     x.component, q(quantity_kind::time, x.first_time, 3));
}

namespace {

std::string cause_of(const dynamics::large_signal_run& run, const dynamics::large_signal_result& ls,
                     double beta_e) {
  std::string acted;
  for (const auto& e : run.effects)
    acted += fmt::format("{}{} from t = {}", acted.empty() ? "" : ", ", dynamics::describe_effect(e.effect),
                         q(quantity_kind::time, e.first_time, 3));
  if (!acted.empty()) return acted;
  // No limit acted: the smooth nonlinearities. The air term makes β depend on the pressure, and
  // the linear model takes β_e at the rated (or given) pressure, not the operating one.
  const double b = run.bulk_modulus_at_operating;
  if (ls.effects.both_lines && std::abs(b - beta_e) > 0.05 * beta_e)
    return fmt::format(
        "no limit acted; the bulk modulus at the line's operating pressure is {} against the "
        "linear model's β_e = {} (eq. 4.8–4.9 at another pressure)",
        q(quantity_kind::pressure, b), q(quantity_kind::pressure, beta_e));
  return "no limit acted; the smooth nonlinearities (the pump's tan/sin flow, β at the line's pressure)";
}

/// The speed the drive reaches at full current with the chosen K_p against the design speed
/// (reachable_speed.hpp), with the largest K_p that reaches it and the damping ratio that K_p gives.
template <class Add>
void review_reachable_speed(const dynamics::dynamics_setup& st, Add& add) {
  const auto& R = st.reach;
  if (!R.known || R.reaches_design_speed()) return;
  std::string remedy;
  if (R.K_p_max)
    remedy = fmt::format(
        " The largest K_p that reaches it is {} rad/Pa, which gives ζ = {:.3f} (eq. B.9/B.10); {}",
        short_number(*R.K_p_max), R.zeta_at_K_p_max,
        st.K_p_tuned
            ? fmt::format(
                  "the K_p of {} rad/Pa tuned for ζ = {} is kept, as the thesis keeps its K_p (give kp "
                  "to choose another).",
                  short_number(st.p.K_p), short_number(st.target_damping))
            : fmt::format("the case gives K_p = {} rad/Pa.", short_number(st.p.K_p)));
  else
    remedy = " Even without compensation the pump's full swivel does not reach it: no K_p does.";
  add(severity::error, "design-speed-unreachable", "pump control",
      fmt::format("At full control current U_max = {} and the design load, the compensated drive reaches {}, "
                  "below the design speed Ω_m = {} (without compensation: {}; eq. 4.16–4.24 at rest).{}",
                  q(quantity_kind::current, R.U_max, 3), q(quantity_kind::speed, R.compensated),
                  q(quantity_kind::speed, R.design_speed), q(quantity_kind::speed, R.uncompensated), remedy));
}

/// The large-signal model's findings: not run, a run not completed, an energy balance off by
/// more than 0.5 %, and a linear run that departs from its large-signal partner by more than the
/// threshold in a peak or a final value.
template <class Add>
void review_large_signal(const dynamics::dynamics_result& r, const dynamics_review_options& o, Add& add) {
  const auto& ls = r.large_signal;
  if (!ls.not_run.empty()) {
    add(severity::note, "large-signal-not-run", "large-signal model",
        "The large-signal model was not run: " + ls.not_run + ".");
    return;
  }
  for (std::size_t i = 0; i < ls.runs.size() && i < r.runs.size(); ++i) {
    const auto& big = ls.runs[i];
    const auto& lin = r.runs[i];
    if (!big.ran()) {
      add(severity::warning, "large-signal-run-failed", run_subject(lin),
          fmt::format("In scenario “{}” ({} model) the large-signal run was not completed: {}.", lin.name,
                      lin.model, big.failure));
      continue;
    }
    if (std::abs(big.abs.energy_residual) > o.energy_residual_above)
      add(severity::warning, "large-signal-energy-balance", run_subject(lin),
          fmt::format("In scenario “{}” ({} model) the large-signal run's energy balance is off by {:.2g} % "
                      "(more than {:.2g} %): its integration is not to be trusted.",
                      lin.name, lin.model, 100 * big.abs.energy_residual, 100 * o.energy_residual_above));
    // The ratings first: where a run goes beyond what the components are built for, that is the
    // headline, and the linear model's departure from it is a note (docs/dynamics.md §9.6).
    const auto crossings = dynamics::check_ratings(big.abs, r.setup.ratings);
    if (!crossings.empty()) {
      std::string beyond;
      for (const auto& x : crossings) beyond += (beyond.empty() ? "" : "; ") + describe(x);
      add(severity::error, "large-signal-beyond-rating", run_subject(lin),
          fmt::format(
              "In scenario “{}” ({} model) the large-signal run goes beyond the ratings of the selected "
              "components: {}.",
              lin.name, lin.model, beyond));
    }
    std::string what;
    for (const dynamics::model_state state : dynamics::model_states) {
      const quantity_kind kind = state == dynamics::model_state::speed      ? quantity_kind::angular_velocity
                                 : state == dynamics::model_state::pressure ? quantity_kind::pressure
                                                                            : quantity_kind::flow;
      // The larger departure of the state, peak or final, when above the threshold.
      const dynamics::departure* worst = nullptr;
      for (const auto& d : big.departures)
        if (d.state == state && d.relative > ls.departure_threshold &&
            (!worst || d.relative > worst->relative))
          worst = &d;
      if (!worst) continue;
      what += fmt::format("{}{} {} {} against {} ({:.0f} %)", what.empty() ? "" : "; ",
                          dynamics::to_string(state), worst->what, q(kind, worst->linear),
                          q(kind, worst->large), 100 * worst->relative);
    }
    if (what.empty()) continue;
    add(severity::note, "large-signal-departs", run_subject(lin),
        fmt::format(
            "In scenario “{}” ({} model) the linear model departs from the large-signal model by more "
            "than {:.0f} %: {} (linear against large-signal deviations). Cause: {}.{}",
            lin.name, lin.model, 100 * ls.departure_threshold, what, cause_of(big, ls, r.setup.p.beta_e),
            crossings.empty() ? ""
                              : " The run goes beyond the components' ratings (large-signal-beyond-rating): "
                                "that, not the departure, is what to act on."));
  }
}

/// The duty cycles' findings (issue 23): a cycle not run, one beyond the components' ratings, the
/// time above its pressure limit and the relief valves' energy over it.
template <class Add>
void review_cycles(const dynamics::dynamics_result& r, Add& add) {
  for (const auto& c : r.cycles) {
    const std::string subject = fmt::format("cycle “{}” ({})", c.name, c.model);
    if (!c.ran()) {
      add(severity::warning, "cycle-not-run", subject,
          fmt::format("Duty cycle “{}” ({} model) was not run: {}.", c.name, c.model, c.failure));
      continue;
    }
    const auto crossings = dynamics::check_ratings(c.abs, r.setup.ratings);
    if (!crossings.empty()) {
      std::string beyond;
      for (const auto& x : crossings) beyond += (beyond.empty() ? "" : "; ") + describe(x);
      add(severity::error, "cycle-beyond-rating", subject,
          fmt::format("In duty cycle “{}” ({} model) the drive goes beyond the ratings of the selected "
                      "components: {}.",
                      c.name, c.model, beyond));
    }
    if (c.time_above > 0)
      add(severity::note, "cycle-above-pressure-limit", subject,
          fmt::format("In duty cycle “{}” ({} model) the higher line spends {} of the cycle's {} above {} "
                      "(its pressure_limit), peaking at {}: count it against the components' life.",
                      c.name, c.model, q(quantity_kind::time, c.time_above, 3),
                      q(quantity_kind::time, c.duration, 3), q(quantity_kind::pressure, c.pressure_limit),
                      q(quantity_kind::pressure, c.peak_pressure)));
    if (c.linear.ran() && !c.linear.limits.empty()) {
      std::string what;
      for (const auto& x : c.linear.limits)
        what += fmt::format("{}{} ({}) from t = {}", what.empty() ? "" : "; ", describe(x),
                            dynamics::to_string(x.limit), q(quantity_kind::time, x.first_time, 3));
      add(severity::note, "cycle-linear-limit-crossed", subject,
          fmt::format(
              "In duty cycle “{}” ({} model) the linear model leaves what the hardware can do: {}. Its "
              "run after t = {} is not physical; the large-signal run is the one to read (they part by "
              "up to {} in speed).",
              c.name, c.model, what, q(quantity_kind::time, c.linear.limits.front().first_time, 3),
              q(quantity_kind::angular_velocity, c.linear.peak_speed_difference)));
    }
    if (c.energy.relief > 0)
      add(severity::note, "cycle-relief-energy", subject,
          fmt::format(
              "In duty cycle “{}” ({} model) the relief valves dissipate {} of the {} the prime mover "
              "supplies: heat in the oil, where the cycle asks for more pressure than the relief setting.",
              c.name, c.model, q(quantity_kind::energy, c.energy.relief, 3),
              q(quantity_kind::energy, c.energy.supplied, 3)));
  }
}

/// The speed loops' findings (issue 23): a loop not tuned, an unstable one, a low robustness.
template <class Add>
void review_speed_control(const dynamics::dynamics_result& r, Add& add) {
  for (const auto& l : r.speed_control.loops) {
    const std::string subject = fmt::format("speed loop ({})", l.model);
    if (!l.tuned()) {
      add(severity::warning, "speed-loop-not-tuned", subject,
          fmt::format("The {} model's PI speed loop is not tuned: {}.", l.model, l.failure));
    } else if (!l.stable) {
      add(severity::error, "speed-loop-unstable", subject,
          fmt::format(
              "The {} model's sampled speed loop is unstable with K_P = {:.4g} A·s/rad and T_i = {:.4g} s, "
              "although its phase margin at the crossover {} is as asked: the response crosses |L| = 1 "
              "elsewhere. A lower crossover, or the compensated model, keeps it stable.",
              l.model, l.pi.K_P, l.pi.T_i, q(quantity_kind::plain, l.crossover_target, 4) + " rad/s"));
    } else if (l.sensitivity_peak > 2) {
      add(severity::note, "speed-loop-sensitivity", subject,
          fmt::format(
              "The {} model's speed loop has a sensitivity peak M_s = {:.3g} (above 2) at {:.4g} rad/s: a "
              "disturbance there is amplified, and the loop is close to instability.",
              l.model, l.sensitivity_peak, l.sensitivity_peak_frequency));
    }
  }
}

/// The prime mover's findings (issue 23, item 3): a run in which it stalled, one that overloads it
/// (a cycle's RMS torque, a step's final torque above its rating), and a droop beyond the case's
/// speed_droop_limit.
template <class Add>
void review_prime_mover(const dynamics::dynamics_result& r, Add& add) {
  const auto& m = r.large_signal.params.prime_mover;
  if (!m.active()) return;
  const bool electric = m.type == dynamics::large_signal::prime_mover::kind::electric;
  const auto one = [&](const std::string& what, const std::string& subject,
                       const std::optional<dynamics::prime_mover_summary>& e, bool cycle) {
    if (!e) return;
    if (e->first_stall >= 0)
      add(severity::error, "prime-mover-stall", subject,
          fmt::format(
              "In {} the prime mover stalls at t = {}: its speed falls below {} ({}), the pumps asking "
              "more torque than it gives. An anti-stall limiter ([prime_mover] anti_stall_speed), a "
              "larger prime mover or a lower relief setting prevents it.",
              what, q(quantity_kind::time, e->first_stall, 3),
              q(quantity_kind::speed, dynamics::large_signal::stall_speed(m)),
              electric ? "its pull-out speed" : "the lowest speed of its torque curve"));
    else if (e->overloaded)
      add(severity::warning, "prime-mover-overload", subject,
          fmt::format("In {} the prime mover is overloaded: {} {} lies above its rating of {}{}.", what,
                      cycle ? "the RMS torque" : "the final torque",
                      q(quantity_kind::torque, cycle ? e->torque_rms : e->torque_final),
                      q(quantity_kind::torque, m.rated_torque),
                      electric ? "" : " (its full-load curve at the governed speed)"));
    if (!electric && e->omega_max > m.high_idle)
      add(severity::warning, "prime-mover-overspeed", subject,
          fmt::format(
              "In {} the load drives the engine to {}, beyond its high idle of {}: with the fuel cut, "
              "its friction torque of {} cannot brake what the pumps give back. A brake valve or a "
              "retarder on the load side takes it.",
              what, q(quantity_kind::speed, e->omega_max), q(quantity_kind::speed, m.high_idle),
              q(quantity_kind::torque, m.motoring_torque)));
    if (e->droop_exceeded)
      add(severity::warning, "prime-mover-speed-droop", subject,
          fmt::format(
              "In {} the prime mover's speed droops {} below its operating {} (to {}), beyond the case's "
              "speed_droop_limit of {}.",
              what, q(quantity_kind::plain, 100 * e->droop, 3) + " %", q(quantity_kind::speed, e->omega_0),
              q(quantity_kind::speed, e->omega_min),
              q(quantity_kind::plain, 100 * r.large_signal.speed_droop_limit.value_or(0), 3) + " %"));
  };
  for (const auto& run : r.large_signal.runs)
    one(fmt::format("scenario “{}” ({} model, large-signal)", run.name, run.model),
        fmt::format("scenario “{}” ({})", run.name, run.model), run.engine, false);
  for (const auto& c : r.cycles)
    one(fmt::format("duty cycle “{}” ({} model)", c.name, c.model),
        fmt::format("cycle “{}” ({})", c.name, c.model), c.engine, true);
}

/// The heat balance's findings (issue 23, item 4; docs/dynamics.md §13.7): not made, the cooler the
/// drive needs, no viscosity line, the oil too thin at its working temperature or too thick at the
/// start.
template <class Add>
void review_thermal(const dynamics::thermal_result& h, const dynamics_review_options& o, Add& add) {
  if (!h.requested) return;
  if (!h.made()) {
    add(severity::warning, "thermal-not-made", "heat balance",
        fmt::format("The heat balance could not be made: {}.", h.failure));
    return;
  }
  const auto& src = h.sources[h.hottest];
  const std::string cycle =
      src.steady ? "the steady operating point" : fmt::format("duty cycle “{}”", src.name);
  if (h.cooler_needed)
    add(severity::warning, "cooler-required", "heat balance",
        fmt::format(
            "The drive needs an oil cooler: {} ({} model) puts {} into the oil, natural convection "
            "alone holds it at {}, above the {} allowed at an ambient of {}. A cooler rejecting {} at "
            "an entering temperature difference of {} (a rating of {}) holds it there.",
            cycle, src.model, q(quantity_kind::power, h.P, 3), q(quantity_kind::temperature, h.T_steady, 3),
            q(quantity_kind::temperature, h.in.T_max, 3), q(quantity_kind::temperature, h.in.T_ambient, 3),
            q(quantity_kind::power, h.Q_cooler, 3), q(quantity_kind::temperature_step, h.ETD, 3),
            q(quantity_kind::conductance, h.G_cooler, 3)));
  if (!h.walther)
    add(severity::note, "thermal-no-viscosity-points", "heat balance",
        "The case's [oil] gives no viscosity_points: the heat balance keeps the oil's viscosity at its "
        "nominal value, and the loss table is not recomputed at the working temperature.");
  if (h.nu_work < o.viscosity_min)
    add(severity::warning, "oil-viscosity-at-working-temperature", "oil",
        fmt::format("At its working temperature of {} the oil's viscosity is {}, below the {} that piston "
                    "pumps and motors need to keep their lubricating films: a heavier oil grade or a lower "
                    "temperature.",
                    q(quantity_kind::temperature, h.T_work, 3), q(quantity_kind::viscosity, h.nu_work, 3),
                    q(quantity_kind::viscosity, o.viscosity_min, 3)));
  if (h.walther && h.nu_start > o.cold_start_viscosity_max)
    add(severity::note, "oil-viscosity-at-cold-start", "oil",
        fmt::format("At the start temperature of {} the oil's viscosity is {}, above the {} piston units "
                    "accept for a cold start: run it in at low speed and pressure until it warms.",
                    q(quantity_kind::temperature, *h.in.T_start, 3),
                    q(quantity_kind::viscosity, h.nu_start, 3),
                    q(quantity_kind::viscosity, o.cold_start_viscosity_max, 4)));
}

}  // namespace

/// The operating point and the current basis against the pump's control range (eq. B.1).
template <class Add>
void review_control_range(const dynamics::dynamics_setup& st, const Add& add) {
  if (st.U_max > 0) {
    if (st.U_m > st.U_max)
      add(severity::error, "basis-current-out-of-range", "pump control",
          fmt::format(
              "The design control current U_m = {}, the basis of the current steps, exceeds the pump's "
              "control range of {} (I_max − I_0): a step of 100 % U_m cannot be commanded.",
              q(quantity_kind::current, st.U_m, 3), q(quantity_kind::current, st.U_max, 3)));
    for (const auto& [U, which] : {std::pair{st.op.U_0, dynamics::model_kind::uncompensated},
                                   std::pair{st.op.U_0c, dynamics::model_kind::compensated}})
      if (U < 0 || U > st.U_max)
        add(severity::error, "operating-current-out-of-range", "pump control",
            fmt::format("The {} model holds the operating point with {}, outside the pump's control range "
                        "[0, {}].",
                        which, q(quantity_kind::current, U, 3), q(quantity_kind::current, st.U_max, 3)));
  }
}

/// The findings of one linear run: the relief valve, the per-step clip, the limits it crossed,
/// whether it settled.
template <class Add>
void review_run(const dynamics::run_result& run, const dynamics::dynamics_result& r, const Add& add) {
  if (run.tr.relief_open_time > 0)
    add(severity::note, "relief-valve-opened", run_subject(run),
        fmt::format("In scenario “{}” ({} model) the relief valve opens for {} and dissipates {} "
                    "(eq. 4.39–4.40).",
                    run.name, run.model, q(quantity_kind::time, run.tr.relief_open_time, 3),
                    q(quantity_kind::energy, run.tr.relief_energy, 3)));
  if (run.exact_clip_final_speed) {
    const double w = run.tr.w.back(), we = *run.exact_clip_final_speed;
    add(severity::note, "per-step-relief-clip", run_subject(run),
        fmt::format("In scenario “{}” ({} model) the relief valve is applied once a step, as the thesis does "
                    "(relief_clip = \"per_step\"), so the run depends on the step size: it ends at a speed "
                    "deviation of {} and {} of relief energy, where the exact clip gives {} "
                    "({:+.2f} %) and {}.",
                    run.name, run.model, q(quantity_kind::angular_velocity, w),
                    q(quantity_kind::energy, run.tr.relief_energy, 3), q(quantity_kind::angular_velocity, we),
                    we != 0 ? 100 * (w - we) / std::abs(we) : 0.0,
                    q(quantity_kind::energy, *run.exact_clip_relief_energy, 3)));
  }
  if (!run.limits.empty()) {
    std::string what;
    for (const auto& x : run.limits)
      what += fmt::format("{}{} ({}) from t = {}", what.empty() ? "" : "; ", describe(x),
                          dynamics::to_string(x.limit), q(quantity_kind::time, x.first_time, 3));
    // Where the large-signal model runs, it stands in for the linear one beyond these limits.
    add(r.large_signal.not_run.empty() ? severity::note : severity::warning, "linear-limit-crossed",
        run_subject(run),
        fmt::format("In scenario “{}” ({} model) the linear model leaves what the hardware can do: {}. The "
                    "linear response after t = {} is not physical{}.",
                    run.name, run.model, what, q(quantity_kind::time, run.limits.front().first_time, 3),
                    r.large_signal.not_run.empty()
                        ? "; the large-signal run of the scenario is the one to read"
                        : ""));
  }
  if (!run.settled()) {
    std::string states;
    for (const auto x : dynamics::model_states)
      if (!dynamics::metrics_of(run, x).settled)
        states += (states.empty() ? "" : ", ") + dynamics::to_string(x);
    const std::string need = run.settles_within ? fmt::format("a duration of {} settles it",
                                                              q(quantity_kind::time, *run.settles_within, 3))
                                                : fmt::format("no duration up to the cap of {} settles it",
                                                              q(quantity_kind::time, r.duration_cap, 3));
    add(severity::warning, "run-not-settled", run_subject(run),
        fmt::format("In scenario “{}” ({} model) the {} {} not settled within the {} of {}; {}.", run.name,
                    run.model, states, states.find(',') == std::string::npos ? "has" : "have",
                    run.duration_given ? "given duration" : "duration",
                    q(quantity_kind::time, run.duration, 3), need));
  }
}

std::vector<finding> review_dynamics(const dynamics::dynamics_result& r, const dynamics_review_options& o) {
  std::vector<finding> out;
  const auto add = [&](severity s, std::string code, std::string subject, std::string msg) {
    out.push_back({s, std::move(code), std::move(subject), std::move(msg)});
  };
  const auto& st = r.setup;

  review_control_range(st, add);
  review_reachable_speed(st, add);

  const auto& u = r.uncompensated;
  if (u.zeta && *u.zeta < o.oscillatory_below)
    add(severity::note, "uncompensated-oscillatory", "uncompensated model",
        fmt::format("The uncompensated response is oscillatory: dominant pair ω_n = {:.2f} rad/s, ζ = {:.3f} "
                    "(thesis conclusion i); pressure compensation gives ζ = {}.",
                    *u.omega_n, *u.zeta,
                    r.compensated.zeta ? fmt::format("{:.3f}", *r.compensated.zeta) : "overdamped"));

  if (r.samples_per_period && *r.samples_per_period < o.min_samples_per_period)
    add(severity::warning, "coarse-step-size", "step size",
        fmt::format("The step size {} resolves the fastest oscillation (period {}) with {:.1f} samples per "
                    "period, fewer than {:.0f}: the plotted transients miss its peaks. A step of {} or less "
                    "resolves it.",
                    q(quantity_kind::time, st.T, 3), q(quantity_kind::time, st.T * *r.samples_per_period, 3),
                    *r.samples_per_period, o.min_samples_per_period,
                    q(quantity_kind::time, st.T * *r.samples_per_period / o.min_samples_per_period, 2)));

  for (const auto& run : r.runs) review_run(run, r, add);
  review_large_signal(r, o, add);
  review_cycles(r, add);
  review_speed_control(r, add);
  review_prime_mover(r, add);
  review_thermal(r.thermal, o, add);
  return out;
}

}  // namespace hstcad::review
