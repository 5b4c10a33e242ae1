// Archiving many cases: `hstcad batch` writes the dossier of every case into out/<case>/, in
// parallel, skips cases whose inputs did not change since the last run (a SHA-256 over the case,
// the catalogues, the template and the tool version, kept in out/<case>/inputs.sha256), and
// writes an archive index, out/index.csv and out/index.pdf, one row per case. A failing case is
// reported and does not stop the others.
//
// On a cluster the work is split into shards (--shard K/N, docs/cluster.md): shard K takes the
// cases whose position in the sorted list of case names is K modulo N, writes their folders and a
// record of their outcomes into OUT/.hstcad-shards/, and no index; `hstcad index OUT` (index.hpp)
// then writes the index from the records, the same bytes as one run without --shard.
#pragma once

#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/output.hpp"

namespace hstcad::app {

/// Shard K of N (--shard K/N): K counts from 0, as SLURM_ARRAY_TASK_ID does with --array=0-(N-1).
struct shard_spec {
  unsigned k = 0, n = 1;
};

/// The most shards: 10 000 (a Slurm array's default MaxArraySize is 1001).
inline constexpr unsigned max_shards = 10000;

/// Reads "K/N" (decimal, 1 <= N <= max_shards, 0 <= K < N); throws input_error naming --shard,
/// the value and the rule.
shard_spec parse_shard(const std::string& text);

/// Whether the item at `sorted_position` (its place in the sorted order of the items: case names,
/// alternative indices) belongs to shard `s`: sorted_position mod N == K.
inline bool in_shard(std::size_t sorted_position, const shard_spec& s) {
  return sorted_position % s.n == s.k;
}

struct batch_options {
  std::vector<std::string> inputs;  ///< case files and directories (their *.toml, sorted)
  dossier_options dossier;          ///< catalogues, template, out, png dpi
  unsigned jobs = 0;                ///< cases in parallel; 0: every core
  bool force = false;               ///< re-render unchanged cases too
  std::optional<shard_spec> shard;  ///< --shard K/N: only this shard's cases, a record, no index
};

/// One case's outcome.
struct batch_entry {
  std::string case_path;
  std::string name;
  std::string status;   ///< "written", "unchanged", or "failed"
  std::string message;  ///< the error for a failed case; for a written one, a warning or
  int code = 0;         ///< its exit code
};

/// The case files named by `inputs`: files as given, directories' *.toml in name order. Throws
/// input_error for a path that does not exist, a directory without cases, or a name twice.
std::vector<std::string> collect_cases(const std::vector<std::string>& inputs);

/// The hash of everything a case's dossier depends on.
std::string inputs_hash(const std::string& case_path, const dossier_options& o);

/// Runs the batch; progress goes to `progress` (a bar on a terminal, plain lines otherwise).
/// Returns every case's outcome in input order, after writing out/index.csv and out/index.pdf.
/// With a shard: only the shard's cases, in input order, after writing its record
/// OUT/.hstcad-shards/batch.K-of-N.json instead of the index.
std::vector<batch_entry> run_batch(const batch_options& o, std::ostream& progress, bool terminal);

/// The archive index of `entries` (in index order): OUT/index.csv and OUT/index.pdf, the numbers
/// read from each case's results.json under `out`.
void write_batch_index(const std::string& out, const std::vector<batch_entry>& entries);

/// A batch shard's record, as read back by `hstcad index`.
struct batch_record {
  shard_spec shard;
  std::size_t cases = 0;     ///< cases of the whole batch
  std::string cases_sha256;  ///< of the whole batch's case list, in input order
  std::vector<std::pair<std::size_t, batch_entry>> entries;  ///< (position in input order, outcome)
};

/// Reads a record written by a batch shard; throws input_error naming `path` when it is not one.
/// Records are untrusted input (issue 25: anyone who may write OUT can plant one): every field is
/// checked against its range and the others (docs/cluster.md, "The records"), and a record that
/// breaks a rule is an input error naming the record, the field, the value and the rule.
batch_record read_batch_record(const std::string& path, const std::string& text);

/// The most cases a batch record may count: 10⁶ (a bound, so that a forged count cannot make
/// `index` allocate for 10¹¹ rows).
inline constexpr std::uint64_t max_record_cases = 1'000'000;

/// A whole number of a record in [lo, hi]: a JSON integer, not a float such as 1e11, nor a string.
/// Throws input_error naming `path`, the field `field` (as "entries[3].code"), its value and the rule.
std::uint64_t record_count(const nlohmann::json& j, const std::string& field, std::uint64_t lo,
                           std::uint64_t hi, const std::string& path);
/// 64 lowercase hexadecimal digits, as sha256_hex writes them.
inline bool is_sha256_hex(const std::string& s) {
  return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

/// A record's `tool` (this hstcad's, else refused: another version may write other fields) and its
/// `shards` and `shard`, checked as record_count does.
shard_spec record_shard(const nlohmann::json& j, const std::string& path);

/// A SHA-256 field of a record: 64 lowercase hexadecimal digits, else refused.
std::string record_sha256(const nlohmann::json& j, const std::string& field, const std::string& path);

/// A string field of a record: throws input_error naming the field where it is missing or not a string.
std::string record_text(const nlohmann::json& j, const std::string& field, const std::string& path);

}  // namespace hstcad::app
