// The machine-readable results: results.json (schema in docs/results.md; SI units, the unit in
// each key name) and losses.csv.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"

namespace hstcad::app {

using json = nlohmann::ordered_json;

/// The /case, /design and /losses parts of results.json.
json results_json(const design_run& r);

/// losses.csv: one row per loss item, SI units in the header.
std::string losses_csv(const design_run& r);

/// The SI unit of a display unit used in rule checks ("bar" -> "Pa", "L/min" -> "m3/s").
std::string si_unit_of_display(const std::string& display);

}  // namespace hstcad::app
