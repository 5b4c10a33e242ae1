#include "app/index.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/batch.hpp"
#include "app/explore.hpp"
#include "app/output.hpp"
#include "core/error.hpp"
#include "core/strings.hpp"

namespace hstcad::app {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Checks that the records of one run (`shards[i]`, their files `files[i]`) are every shard
/// 0/N … (N-1)/N once, all of the same run (`key`: what every shard of a run shares).
void check_complete(const std::string& what, const std::vector<shard_spec>& shards,
                    const std::vector<std::string>& keys, const std::vector<std::string>& files,
                    const std::string& records) {
  for (std::size_t i = 1; i < shards.size(); ++i)
    if (shards[i].n != shards[0].n || keys[i] != keys[0])
      throw_input({files[i], 0, 0}, "", "",
                  fmt::format("{}: this record is of another run than {} (other shard count, cases or "
                              "options): remove {} and run the shards again",
                              what, fs::path(files[0]).filename().string(), records));
  std::vector<int> seen(shards[0].n, 0);
  for (const auto& s : shards) ++seen[s.k];
  std::vector<std::string> missing;
  for (unsigned k = 0; k < seen.size(); ++k)
    if (!seen[k]) missing.push_back(fmt::format("{}/{}", k, shards[0].n));
  if (!missing.empty())
    throw_input(
        {records, 0, 0}, "", "",
        fmt::format("{}: no record of shard {} (of {} shards): wait for it to finish, or run it again", what,
                    fmt::join(missing, ", "), shards[0].n));
}

}  // namespace

index_result run_index(const index_options& o) {
  check_out_root(o.out);
  std::error_code ec;
  if (!fs::is_directory(o.out, ec))
    throw_input({"command line", 0, 0}, "OUT", fmt::format("\"{}\"", printable(o.out)),
                "no such folder: name the output root the shards wrote into");
  const fs::path records = fs::path(o.out) / shard_records_dir;

  // Every record, sorted by file name, by kind.
  std::vector<fs::path> files;
  if (fs::is_directory(records, ec))
    for (const auto& e : fs::directory_iterator(records, ec))
      if (e.is_regular_file() && e.path().extension() == ".json" && e.path().filename().string()[0] != '.')
        files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, batch_record>> batch;
  std::map<std::string, std::vector<std::pair<std::string, explore_record>>> explorations;
  for (const auto& f : files) {
    const std::string text = read_text(f);
    std::string kind;
    try {
      kind = nlohmann::json::parse(text).at("kind").get<std::string>();
    } catch (const std::exception& x) {
      throw_input({f.string(), 0, 0}, "", "", fmt::format("not a shard's record: {}", x.what()));
    }
    if (kind == "batch") {
      batch.emplace_back(f.string(), read_batch_record(f.string(), text));
    } else if (kind == "explore") {
      auto r = read_explore_record(f.string(), text);
      explorations[r.folder].emplace_back(f.string(), std::move(r));
    } else {
      throw_input({f.string(), 0, 0}, "kind", kind, "not a shard's record: expected batch or explore");
    }
  }

  index_result res;
  // The batch: its rows in input order, from the records of its shards.
  std::vector<batch_entry> entries;
  if (!batch.empty()) {
    std::vector<shard_spec> shards;
    std::vector<std::string> keys, names;
    for (const auto& [f, r] : batch) {
      shards.push_back(r.shard);
      keys.push_back(fmt::format("{} {}", r.cases, r.cases_sha256));
      names.push_back(f);
    }
    check_complete("batch", shards, keys, names, records.string());
    std::vector<std::optional<batch_entry>> rows(batch.front().second.cases);
    for (const auto& [f, r] : batch)
      for (const auto& [position, e] : r.entries) {
        if (position >= rows.size() || rows[position])
          throw_input({f, 0, 0}, "", "", fmt::format("case {} is out of place ({})", position, e.name));
        rows[position] = e;
      }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!rows[i])
        throw_input({records.string(), 0, 0}, "", "",
                    fmt::format("batch: no shard has case {} of {}", i + 1, rows.size()));
      entries.push_back(*rows[i]);
    }
    res.batch = res.from_records = true;
  } else if (explorations.empty()) {
    // No records: the case folders under OUT as they are (a folder a batch wrote holds
    // inputs.sha256), by name, each as unchanged.
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(o.out, ec))
      if (e.is_directory() && !e.is_symlink() && fs::is_regular_file(e.path() / "inputs.sha256", ec) &&
          why_not_plain_name(e.path().filename().string()).empty())
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    if (names.empty())
      throw_input({o.out, 0, 0}, "", "",
                  fmt::format("no shard records ({}/) and no case folders (<case>/inputs.sha256) to index",
                              shard_records_dir));
    for (const auto& n : names) entries.push_back({"", n, "unchanged", "", 0});
    res.batch = true;
  }

  // The explorations: each assembled from its shards' records, then replaced as a whole.
  std::vector<std::pair<std::string, explore_files>> assembled;
  for (const auto& [folder, group] : explorations) {
    std::vector<shard_spec> shards;
    std::vector<std::string> keys, names;
    std::vector<explore_record> rs;
    for (const auto& [f, r] : group) {
      shards.push_back(r.shard);
      keys.push_back(fmt::format("{} {} {}", r.count, r.case_sha256, r.options));
      names.push_back(f);
      rs.push_back(r);
    }
    check_complete(folder, shards, keys, names, records.string());
    assembled.emplace_back(folder, assemble_explore_shards(rs, o.out, o.jobs));
  }
  for (auto& [folder, f] : assembled) {
    replace_directory(o.out, folder, output_files(std::move(f.files)));
    res.explorations.push_back(folder);
  }
  if (res.batch) {
    write_batch_index(o.out, entries);
    res.cases = entries.size();
    for (const auto& e : entries) {
      res.failed += e.status == "failed";
      res.worst = std::max(res.worst, e.code);
    }
  }
  // The records are used: the output root is now what one run without --shard leaves.
  for (const auto& f : files) fs::remove(f, ec);
  if (!files.empty()) fs::remove(records, ec);  // only when empty
  return res;
}

}  // namespace hstcad::app
