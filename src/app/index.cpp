#include "app/index.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/batch.hpp"
#include "app/explore.hpp"
#include "app/output.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/strings.hpp"

namespace hstcad::app {

namespace fs = std::filesystem;

namespace {

/// The largest record `hstcad index` reads: 64 MiB. A shard's record holds a row of a few hundred
/// bytes a case (its path, name, status and message) or a few kilobytes an alternative; the
/// largest a batch of 10⁵ cases or an exploration of 10⁴ alternatives writes is well below it.
constexpr std::size_t max_record_bytes = std::size_t{64} << 20;

/// The records folder OUT/.hstcad-shards, opened without following a link (issue 25: a planted
/// link made index read, and then remove, files outside the output root); -1 when there is none.
int open_records(int rootfd, const fs::path& records) {
  const int fd = ::openat(rootfd, shard_records_dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) return fd;
  const int e = errno;
  struct stat st {};
  if (e == ENOENT) return -1;
  if (::fstatat(rootfd, shard_records_dir, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
    throw_input({records.string(), 0, 0}, "", "",
                "the records folder is a symbolic link: hstcad index reads, and removes, records only in a "
                "folder of its own under the output root");
  if (e == ENOTDIR) return -1;  // a file of that name is no records folder
  throw output_error(fmt::format("cannot open {}: {}", records.string(), std::strerror(e)));
}

/// The names of the records in the folder: everything but a folder named *.json, not hidden,
/// sorted (read_record refuses what is not a regular file: a link, a FIFO, a device).
std::vector<std::string> record_names(int dirfd) {
  std::vector<std::string> names;
  const int dup = ::dup(dirfd);
  DIR* d = dup >= 0 ? ::fdopendir(dup) : nullptr;
  if (!d) {
    if (dup >= 0) ::close(dup);
    return names;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.empty() || n[0] == '.' || n.size() < 6 || n.compare(n.size() - 5, 5, ".json") != 0) continue;
    struct stat st {};
    if (::fstatat(dirfd, n.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode))
      names.push_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

/// One record's text, read through the folder's descriptor: a regular file of at most
/// max_record_bytes, never a link, never a FIFO or device that would block.
std::string read_record(int dirfd, const std::string& name, const fs::path& shown) {
  auto r = read_regular_file(dirfd, name, max_record_bytes, false);
  switch (r.refused) {
    case read_refusal::none:
      return std::move(r.text);
    case read_refusal::link:
      throw_input({shown.string(), 0, 0}, "", "",
                  "the record is a symbolic link: a record is a file of its own");
    case read_refusal::not_regular:
      throw_input({shown.string(), 0, 0}, "", "", "the record is not a regular file");
    case read_refusal::too_large:
      throw_input({shown.string(), 0, 0}, "", fmt::format("{} bytes", r.size),
                  fmt::format("a record has at most {} MiB", max_record_bytes >> 20));
    case read_refusal::cannot_open:
    case read_refusal::read_error:
      break;
  }
  throw output_error(fmt::format("cannot read {}: {}", shown.string(), std::strerror(r.error)));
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
  // OUT is the user's own (named on the command line), and may be a link; below it nothing is followed.
  const fd_holder rootfd(::open(o.out.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (rootfd.fd < 0) throw output_error(fmt::format("cannot open {}: {}", o.out, std::strerror(errno)));
  const fd_holder dirfd(open_records(rootfd.fd, records));

  // Every record, sorted by file name, by kind.
  std::vector<std::string> files;
  if (dirfd.fd >= 0) files = record_names(dirfd.fd);
  std::vector<std::pair<std::string, batch_record>> batch;
  std::map<std::string, std::vector<std::pair<std::string, explore_record>>> explorations;
  for (const auto& name : files) {
    const fs::path f = records / name;
    const std::string text = read_record(dirfd.fd, name, f);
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
      throw_input({f.string(), 0, 0}, "kind", printable(kind),
                  "not a shard's record: expected batch or explore");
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
  // Each in a staging folder of its own; none is published until all are assembled.
  std::vector<std::pair<std::string, std::unique_ptr<exploration_writer>>> assembled;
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
    auto w = std::make_unique<exploration_writer>(o.out);
    assemble_explore_shards(rs, o.out, o.jobs, *w);
    assembled.emplace_back(folder, std::move(w));
  }
  for (auto& [folder, w] : assembled) {
    w->publish();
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
  // The records are used: the output root is now what one run without --shard leaves. Removed
  // through the folder's descriptor, so a link swapped in since cannot redirect the removal.
  for (const auto& f : files) ::unlinkat(dirfd.fd, f.c_str(), 0);
  if (!files.empty()) ::unlinkat(rootfd.fd, shard_records_dir, AT_REMOVEDIR);  // only when empty
  return res;
}

}  // namespace hstcad::app
