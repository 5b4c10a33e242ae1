// `hstcad explore CASE`: every combination of the case's [explore] lists designed with the
// normal selection rules, each feasible one simulated, the criteria of each and the ranking
// (explore/explore.hpp), and the outputs in OUT/<case>-explore/: alternatives.csv,
// explore.json, the exploration dossier and, with --dossiers N, the dossiers of the top N
// (docs/explore.md).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "app/batch.hpp"
#include "app/commands.hpp"
#include "explore/explore.hpp"
#include "report/explore.hpp"

namespace hstcad::app {

struct explore_options {
  dossier_options dossier;  ///< case path, catalogues, --out, template, PNG resolution, date
  unsigned jobs = 0;        ///< alternatives designed in parallel; 0: every core
  unsigned dossiers = 0;    ///< full dossiers of the top N
};

/// The most --dossiers: 20. Each is a dossier of 10–20 pages, rendered and written into the
/// exploration's staging folder before the next is computed (issue 25).
inline constexpr unsigned max_explore_dossiers = 20;

/// Where an exploration's files go as soon as each is done: a staged_directory of
/// OUT/<case>-explore, made when the first files come, and published (replacing that folder as a
/// whole) only when everything is written. Dropped unpublished, it leaves OUT as it was.
class exploration_writer {
 public:
  explicit exploration_writer(std::string out) : out_(std::move(out)) {}
  /// Writes `files` (names under the folder) into the staging folder of OUT/`folder`.
  void add(const std::string& folder, const std::vector<output_file>& files);
  /// Replaces OUT/<folder> by what was added; returns staged_directory::publish's warning.
  std::string publish();

 private:
  std::string out_, folder_;
  std::optional<staged_directory> stage_;
};

/// The exploration, ranked; its files are in the writer.
struct explore_files {
  std::string folder;  ///< "<case>-explore"
  explore::exploration x;
  std::size_t pages = 0;
};

/// Everything `hstcad explore` computes, its files written into `w`'s staging folder: the
/// dossiers of the top alternatives one after another as each is rendered, then the exploration's
/// own files. Nothing is published. The bytes do not depend on `jobs`.
explore_files compute_exploration(const explore_options& o, exploration_writer& w);

/// alternatives.csv: one row per alternative, in ranked order (docs/results.md).
std::string alternatives_csv(const explore::exploration& x);

/// What one shard of an exploration did.
struct explore_shard_result {
  std::string folder;  ///< "<case>-explore"
  std::string record;  ///< its record's name under OUT/.hstcad-shards/
  std::size_t count = 0, evaluated = 0, feasible = 0;
};

/// `hstcad explore --shard K/N`: evaluates the alternatives whose index i (from 0, enumeration
/// order) has i mod N == K, and writes them with the options of the run into
/// OUT/.hstcad-shards/<case>-explore.K-of-N.json; nothing else is written.
explore_shard_result run_explore_shard(const explore_options& o, const shard_spec& s);

/// An exploration shard's record, as read back by `hstcad index`.
struct explore_record {
  std::string folder;
  shard_spec shard;
  std::size_t count = 0;
  std::string case_sha256;
  std::string options;  ///< the options as recorded, for comparing the shards of one run
  explore_options o;    ///< the same, read back
  std::string working_directory;
  std::optional<std::string> source_date_epoch;
  /// SHA-256 over the catalogues' and the templates' own SHA-256 as the shard read them: index
  /// reads them again from the paths the record names and refuses other contents (issue 25: a
  /// forged record must not make index publish files of whoever runs it).
  std::string inputs_sha256;
  std::vector<explore::alternative> alts;
};

/// Reads a record written by run_explore_shard; throws input_error naming `path` when it is not one.
explore_record read_explore_record(const std::string& path, const std::string& text);

/// The outputs of an exploration from the records of all its shards (one run, every K of N):
/// the case and the catalogues read again as the shards named them, the ranking, the table, the
/// dossier and the --dossiers, the same bytes as one run without --shard.
explore_files assemble_explore_shards(const std::vector<explore_record>& records, const std::string& out,
                                      unsigned jobs, exploration_writer& w);

/// `hstcad explore`: computes, then replaces OUT/<case>-explore/ as a whole.
void run_explore(const explore_options& o, std::ostream& out);

}  // namespace hstcad::app
