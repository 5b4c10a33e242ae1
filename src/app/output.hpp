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

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hstcad::app {

/// Receives a streamed file's bytes, one chunk after another.
using byte_sink = std::function<void(std::string_view)>;

struct output_file {
  output_file() = default;
  output_file(std::string n, std::string bytes) : name(std::move(n)), content(std::move(bytes)) {}
  output_file(std::string n, std::function<void(const byte_sink&)> producer)
      : name(std::move(n)), stream(std::move(producer)) {}

  std::string name;     ///< file name inside the case folder, e.g. "results.json"
  std::string content;  ///< the bytes to write, unless `stream` is set
  /// When set, it produces the bytes chunk by chunk while the file is written, so they are never
  /// held whole: a long case's transients.csv (1.5 GB for two runs of 3333 s at 1 ms). Called
  /// once, on the writing thread; what it reads must live until the file is written.
  std::function<void(const byte_sink&)> stream;
};

/// The bytes of `f`: its content, or everything its stream produces (tests, benchmarks).
std::string bytes_of(const output_file& f);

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

/// A folder `root`/`name` that is written file by file into a new staging folder beside it and
/// then replaces what is at `root`/`name` as a whole (publish): an exploration writes each
/// alternative's dossier as soon as it is rendered, and holds none of them (issue 25). Whatever
/// was at `root`/`name` (a folder, a symbolic link) is replaced, never followed; a regular file
/// there is refused when the staging folder is made. Dropped without publish (an error on the
/// way), the staging folder is removed and `root`/`name` stays as it was.
class staged_directory {
 public:
  /// Makes the staging folder. Throws output_error naming the path and the system's reason.
  staged_directory(const std::string& root, const std::string& name);
  ~staged_directory();
  staged_directory(const staged_directory&) = delete;
  staged_directory& operator=(const staged_directory&) = delete;

  /// Writes `files` into the staging folder; names may contain subdirectories ("figures/x.svg",
  /// "a01/figures/x.svg"). A name written twice keeps the later bytes.
  void add(const std::vector<output_file>& files);

  /// Exchanges the staging folder with what is at `root`/`name` in one step (renameat2
  /// RENAME_EXCHANGE) and removes the old contents. When another run creates the folder at the
  /// same time, the later rename wins. Returns a warning ("" when none) when the old contents
  /// could not be removed: the new folder is in place, and the warning names the folder left.
  std::string publish();

 private:
  void discard();  ///< unpublished: removes the staging folder
  std::string root_, name_, staging_;
  fd_holder rootfd_, stagefd_;            ///< the output root and the staging folder
  long id_ = -1;                          ///< its entry among the writes in progress (remove_staging)
  unsigned long long ino_ = 0, dev_ = 0;  ///< the staging folder's identity, checked before publishing
  std::map<std::string, int> subdirs_;    ///< descriptors of the subfolders made in it
  bool done_ = false;                     ///< published, or no longer ours
};

/// Replaces the folder `root`/`name` as a whole by one holding exactly `files`: a
/// staged_directory with `files` added, then published. A failure before the exchange leaves
/// `root`/`name` as it was and no staging folder. Returns publish's warning.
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
