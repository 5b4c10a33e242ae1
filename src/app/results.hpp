// The machine-readable results: results.json (schema in docs/results.md; SI units, the unit in
// each key name) and losses.csv.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"

namespace hstcad::app {

using json = nlohmann::ordered_json;

/// The /case, /design and /losses parts of results.json.
json results_json(const design_run& r);

/// The /dynamics part of results.json.
json dynamics_json(const dynamics::dynamics_result& r);

/// The whole results.json: the design's parts, and /dynamics when `dyn` is not null.
json results_json(const design_run& r, const dynamics::dynamics_result* dyn);

/// A number for JSON, or null when it is absent or not finite (JSON has no NaN).
json number_or_null(const std::optional<double>& v);

/// transients.csv: t and the three deviations of every run, SI, one column per run and state.
std::string transients_csv(const dynamics::dynamics_result& r);

/// losses.csv: one row per loss item, SI units in the header.
std::string losses_csv(const design_run& r);

/// The SI unit of a display unit used in rule checks ("bar" -> "Pa", "L/min" -> "m3/s").
std::string si_unit_of_display(const std::string& display);

}  // namespace hstcad::app
