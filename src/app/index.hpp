// `hstcad index OUT`: the step after the shards of a run (`batch --shard K/N`, `explore --shard
// K/N`, docs/cluster.md). It reads the shards' records under OUT/.hstcad-shards/, checks that every
// shard of one run is there, writes the batch's OUT/index.csv and OUT/index.pdf and each
// exploration's OUT/<case>-explore/ — the same bytes as one run without --shard — and then removes
// the records it used. Without records it indexes the case folders under OUT as they are.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace hstcad::app {

struct index_options {
  std::string out;    ///< the output root the shards wrote into
  unsigned jobs = 0;  ///< threads for an exploration's dossier; 0: every core
};

struct index_result {
  bool batch = false;                     ///< index.csv and index.pdf written
  bool from_records = false;              ///< the batch's rows from its shards' records
  std::size_t cases = 0, failed = 0;      ///< rows of the index, failed ones
  int worst = 0;                          ///< the largest exit code of a case
  std::vector<std::string> explorations;  ///< folders assembled
};

/// Runs the index step; throws input_error naming the record or the folder and the rule when the
/// shards of a run are incomplete or from different runs (nothing is written then).
index_result run_index(const index_options& o);

}  // namespace hstcad::app
