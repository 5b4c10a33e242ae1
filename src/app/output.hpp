// Writing results without ever leaving a half-written file, and never outside the output root:
// every file of a run is first written beside its target under a temporary name, and only when
// all are complete are they renamed into place. A failure removes the temporaries and leaves the
// previous results as they were.
//
// The output root is the folder the user names (--out); it is created if missing and may itself
// be a symbolic link. Inside it nothing is followed: the case folder is opened with O_NOFOLLOW
// (a symbolic link there is refused, or replaced as a whole by a dossier), temporaries are
// created with O_CREAT|O_EXCL|O_NOFOLLOW under an unpredictable name, a staging folder with
// mkdir (which fails if anything is there), and every file is opened relative to a descriptor of
// its folder (openat). A planted symbolic link can make a run fail, never write elsewhere.
#pragma once

#include <unistd.h>

#include <string>
#include <utility>
#include <vector>

namespace hstcad::app {

struct output_file {
  std::string name;     ///< file name inside the case folder, e.g. "results.json"
  std::string content;  ///< the bytes to write
};

/// The (name, bytes) pairs of a computed dossier as output files, moved, not copied: a dossier's
/// transients.csv alone is tens of MB, and a copy of it costs a page fault per 4 KiB.
inline std::vector<output_file> output_files(std::vector<std::pair<std::string, std::string>>&& files) {
  std::vector<output_file> out;
  out.reserve(files.size());
  for (auto& [name, bytes] : files) out.push_back({std::move(name), std::move(bytes)});
  files.clear();
  return out;
}

/// Writes `files` into `root`/`name` (both created if missing; `name` empty: into `root` itself).
/// `name` must be a plain name (why_not_plain_name). A symbolic link at `root`/`name` is refused.
/// Throws output_error naming the path and the system's reason; on failure nothing in the
/// folder has changed.
void write_atomically(const std::string& root, const std::string& name,
                      const std::vector<output_file>& files);

/// A file descriptor closed at scope end.
struct fd_holder {
  int fd = -1;
  explicit fd_holder(int f = -1) : fd(f) {}
  fd_holder(const fd_holder&) = delete;
  fd_holder& operator=(const fd_holder&) = delete;
  ~fd_holder() {
    if (fd >= 0) ::close(fd);
  }
};

/// The folder under the output root that holds the shards' records until `hstcad index` has
/// used them.
inline constexpr const char* shard_records_dir = ".hstcad-shards";

/// Writes one shard's record `file` (a plain name) into OUT/.hstcad-shards/ (created if missing)
/// as write_atomically does. A symbolic link at the records' folder is refused (output_error):
/// records are never written, nor later removed by `hstcad index`, through a link.
void write_shard_record(const std::string& out, const std::string& file, const std::string& text);

/// Replaces the folder `root`/`name` as a whole by one holding exactly `files` (names may contain
/// subdirectories, "figures/x.svg", "a01/figures/x.svg"): everything is written into a new staging folder
/// beside it, which is then exchanged with it in one step (renameat2 RENAME_EXCHANGE) and the old
/// contents removed. Whatever was at `root`/`name` (a folder, a symbolic link) is replaced, never
/// followed; a regular file there is refused. When another run creates the folder at the same
/// time, the later rename wins. A failure before the exchange leaves `root`/`name` as it was and
/// no staging folder. Returns a warning ("" when none) when the old contents could not be removed
/// after the exchange: the new folder is in place, and the warning names the folder left behind.
std::string replace_directory(const std::string& root, const std::string& name,
                              const std::vector<output_file>& files);

/// Removes every staging directory and temporary file a write in progress has made. Called by
/// the signal-handling thread of main() on SIGINT or SIGTERM, before the process exits: what was
/// there before the interrupted run stays as it was, and no temporary is left behind. From then
/// on every write_atomically and replace_directory blocks before it renames or starts anything,
/// for good: call it only right before the process exits. Returns true when the command's output
/// is already in place: it publishes one output as its last step (publish_is_last_step) and has
/// published it; what was removed then is the previous contents' remainder, and the process is
/// to exit 0, not 128+N (issue 25: 128+N promises the previous outputs).
bool remove_staging();

/// Says that the running command publishes its output (one folder, or one set of files renamed
/// under one lock) as its last step: dossier, design, simulate, explore, compare, init, a shard's
/// record. Not batch or index, which publish one case or exploration after another.
void publish_is_last_step();

/// Test hook: when the environment variable HSTCAD_TEST_PAUSE_BEFORE_PUBLISH is set to a number
/// of milliseconds, every write sleeps that long after it has created its temporaries or staging
/// folder and before it renames them into place, so that a test can plant a symbolic link in the
/// window deterministically. Unset, nothing changes.
void test_pause_before_publish();

}  // namespace hstcad::app
