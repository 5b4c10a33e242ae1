// The machine-readable results: results.json (schema in docs/results.md; SI units, the unit in
// each key name), losses.csv and transients.csv.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/output.hpp"

namespace hstcad::app {

using json = nlohmann::ordered_json;

/// The value of results.json's top-level "schema_version". Version 1 is the unnumbered file of
/// hstcad 0.1.0; docs/results.md lists what each version changed.
inline constexpr int results_schema_version = 4;

/// The /schema_version, /tool, /case, /design and /losses parts of results.json.
json results_json(const design_run& r);

/// The /dynamics part of results.json.
json dynamics_json(const dynamics::dynamics_result& r);

/// The /thermal part of results.json (issue 23, item 4); `charged`: the loss table's charged-loop keys.
json thermal_json(const dynamics::thermal_result& h, bool charged);

/// The whole results.json: the design's parts, /dynamics when `dyn` is not null, and /thermal
/// when the case has [thermal].
json results_json(const design_run& r, const dynamics::dynamics_result* dyn);

/// A number for JSON, or null when it is absent or not finite (JSON has no NaN).
json number_or_null(const std::optional<double>& v);

/// transients.csv in long form: one row per run and sample time, with the scenario and model, the
/// three states as absolute values (operating point + deviation) and as deviations, SI, and
/// whether the relief valve was open.
std::string transients_csv(const dynamics::dynamics_result& r);

/// The same bytes, chunk by chunk of about 1 MiB, into `sink`: what a long case writes without
/// holding the file (a 2·3333 s case's is 1.5 GB).
void transients_csv(const dynamics::dynamics_result& r, const byte_sink& sink);

/// The size of transients.csv, estimated at 200 bytes a row (a large-signal row has 16 numbers;
/// a linear row is about 120 bytes), a row a sample of every linear and completed large-signal
/// run [B].
std::size_t transients_bytes_estimate(const dynamics::dynamics_result& r);

/// cycles.csv: every duty cycle's samples on the large-signal model, long form (docs/results.md);
/// written only for a case with [[dynamics.cycle]].
std::string cycles_csv(const dynamics::dynamics_result& r);
/// prime_mover.csv (issue 23): the prime mover's speed, torque and anti-stall factor of every run,
/// for a case with [prime_mover] only (docs/results.md).
std::string prime_mover_csv(const dynamics::dynamics_result& r);

/// thermal.csv: the oil's temperature over time (docs/results.md); written only for a case with
/// [thermal] whose heat balance was made.
std::string thermal_csv(const dynamics::dynamics_result& r);

/// frequency_response.csv: the Bode responses of both models, long form (docs/results.md).
std::string frequency_response_csv(const dynamics::dynamics_result& r);

/// losses.csv: one row per loss item, SI units in the header, ASCII labels.
std::string losses_csv(const design_run& r);

}  // namespace hstcad::app
