// Writing results without ever leaving a half-written file: every file of a run is first written
// beside its target under a temporary name, and only when all are complete are they renamed into
// place. A failure removes the temporaries and leaves the previous results as they were.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace hstcad::app {

struct output_file {
  std::string name;     ///< file name inside the case folder, e.g. "results.json"
  std::string content;  ///< the bytes to write
};

/// Writes `files` into `dir` (created if missing). Throws output_error naming the path and the
/// system's reason; on failure nothing in `dir` has changed.
void write_atomically(const std::string& dir, const std::vector<output_file>& files);

/// Replaces the directory `dir` as a whole by one holding exactly `files` (names may contain one
/// level of subdirectory, "figures/x.svg"): everything is written into a staging directory beside
/// `dir`, which is then exchanged with `dir` in one step (renameat2 RENAME_EXCHANGE) and the old
/// contents removed. A failure at any point leaves `dir` as it was and no staging directory.
void replace_directory(const std::string& dir, const std::vector<output_file>& files);

/// Removes every staging directory and temporary file a write in progress has made. Called by
/// the signal-handling thread of main() on SIGINT or SIGTERM, before the process exits: what was
/// there before the interrupted run stays as it was, and no temporary is left behind. From then
/// on every write_atomically and replace_directory blocks before it renames or starts anything,
/// for good: call it only right before the process exits.
void remove_staging();

}  // namespace hstcad::app
