// Faults from outside hstcad, as a user meets them: a full disk, an output folder that cannot be
// written or is a file, a signal in the middle of a run, case files that are too big, empty or
// binary, a step size at the stability limit; and the reproducibility of batch and of the dossier's
// date. Each test starts the binary in a child process set up for the fault (a file-size limit,
// another user, a FIFO that holds a write) and checks the exit code, the message, that the earlier
// outputs keep their bytes and that no temporary file or staging folder is left (docs/reliability.md).
#include <fcntl.h>
#include <fmt/format.h>
#include <grp.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/results.hpp"
#include "binary.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

std::string example(const std::string& name) {
  return std::string(HSTCAD_EXAMPLES) + "/" + name;
}

/// The text of an example case with `from` (which must be in it) replaced by `to`.
std::string example_with(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = slurp(example(name));
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// The line of ex1-cylinder.toml that dates it.
constexpr const char* ex1_date = "date = \"2026-12-14\"\n";

/// A fresh directory under `base`, removed at scope end (write permission given back first, so
/// that a test's read-only folders do not stop the removal).
struct temp_dir {
  fs::path path;
  explicit temp_dir(const fs::path& base = fs::temp_directory_path()) {
    static int n = 0;
    path = base / ("hstcad-faults-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~temp_dir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
    for (auto it = fs::recursive_directory_iterator(path, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_directory(ec)) fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
};

/// Every file below `dir`, hidden ones too, with its bytes, by relative path. A FIFO, which a test
/// may leave where the binary writes a file, is recorded as "(fifo)" without being opened.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      m[fs::relative(e.path(), dir).string()] = slurp(e.path());
    else if (!e.is_directory())
      m[fs::relative(e.path(), dir).string()] = "(fifo)";
  return m;
}

/// The temporaries (".<file>.tmp-<pid>-<random>") and staging folders (".<case>.staging-<pid>-<random>")
/// below `dir`.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.find(".staging-") != std::string::npos)
      found.push_back(fs::relative(e.path(), dir).string());
  }
  return found;
}

// --- The binary in a child process -----------------------------------------------------------

/// How to start the binary.
struct launch {
  launch(std::vector<std::string> a, std::vector<std::string> e = {})
      : args(std::move(a)), env(std::move(e)) {}
  std::vector<std::string> args;  ///< after the program name
  std::vector<std::string> env;   ///< NAME=VALUE to add; SOURCE_DATE_EPOCH is dropped unless given here
  rlim_t file_size_limit =
      RLIM_INFINITY;               ///< RLIMIT_FSIZE with SIGXFSZ ignored: a write past it fails with EFBIG
  bool as_nobody = false;          ///< when root: drop to uid and gid 65534 before exec
  std::string must_be_unwritable;  ///< a folder the child checks it cannot write, before exec
  std::string binary = HSTCAD_BINARY;
};

/// The child's exit code when it could not set up the fault; its output then starts with "fault setup: ".
constexpr int setup_failed = 125;

struct outcome {
  int code = -1;       ///< exit status; -1 if a signal ended the process
  int signal = 0;      ///< that signal
  std::string output;  ///< stdout and stderr
  long max_rss_kb = 0;
  bool could_not_set_up() const { return code == setup_failed && output.rfind("fault setup: ", 0) == 0; }
};

/// A child process that runs the binary. It waits at a gate until start(), so that the test can
/// prepare what depends on its pid (a FIFO named after it) or watch a folder before it runs.
class process {
 public:
  explicit process(const launch& l) {
    std::vector<std::string> argv{l.binary};
    argv.insert(argv.end(), l.args.begin(), l.args.end());
    std::vector<std::string> envv;
    const auto given = [&](const std::string& kv) {
      const std::string name = kv.substr(0, kv.find('=') + 1);
      return name == "SOURCE_DATE_EPOCH=" ||
             std::any_of(l.env.begin(), l.env.end(),
                         [&](const std::string& e) { return e.rfind(name, 0) == 0; });
    };
    for (char** e = environ; *e; ++e)
      if (!given(*e)) envv.emplace_back(*e);
    envv.insert(envv.end(), l.env.begin(), l.env.end());
    std::vector<char*> av, ev;
    for (auto& a : argv) av.push_back(a.data());
    av.push_back(nullptr);
    for (auto& e : envv) ev.push_back(e.data());
    ev.push_back(nullptr);

    int gate[2], out[2];
    REQUIRE(::pipe2(gate, O_CLOEXEC) == 0);
    REQUIRE(::pipe2(out, O_CLOEXEC) == 0);
    ::fcntl(out[0], F_SETPIPE_SZ, 1 << 20);  // room for the child's output while the test waits
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) child(l, gate[0], out[1], av.data(), ev.data());
    ::close(gate[0]);
    ::close(out[1]);
    gate_ = gate[1];
    out_ = out[0];
    ::fcntl(out_, F_SETFL, O_NONBLOCK);
  }
  ~process() {
    if (gate_ >= 0) ::close(gate_);
    if (!reaped_) {
      ::kill(pid_, SIGKILL);
      reap(0);
    }
    ::close(out_);
  }
  process(const process&) = delete;
  process& operator=(const process&) = delete;

  pid_t pid() const { return pid_; }
  void start() {
    REQUIRE(::write(gate_, "x", 1) == 1);
    ::close(gate_);
    gate_ = -1;
  }
  void send(int sig) const { ::kill(pid_, sig); }
  /// False once the child has ended.
  bool running() {
    drain();
    return !reaped_ && !reap(WNOHANG);
  }
  outcome wait() {
    if (!reaped_) reap(0);
    drain();
    outcome o;
    o.code = WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
    o.signal = WIFSIGNALED(status_) ? WTERMSIG(status_) : 0;
    o.output = output_;
    o.max_rss_kb = usage_.ru_maxrss;
    return o;
  }

 private:
  pid_t pid_ = -1;
  int gate_ = -1, out_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  rusage usage_{};
  std::string output_;

  [[noreturn]] static void child(const launch& l, int gate, int out, char** av, char** ev) {
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    const auto fail = [](const char* what) {
      const std::string m = std::string("fault setup: ") + what + ": " + std::strerror(errno) + "\n";
      (void)!::write(STDERR_FILENO, m.data(), m.size());
      ::_exit(setup_failed);
    };
    char go = 0;
    if (::read(gate, &go, 1) != 1) ::_exit(setup_failed);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ}) ::signal(s, SIG_DFL);
    if (l.file_size_limit != RLIM_INFINITY) {
      const rlimit r{l.file_size_limit, l.file_size_limit};
      if (::setrlimit(RLIMIT_FSIZE, &r) != 0) fail("setrlimit(RLIMIT_FSIZE)");
      ::signal(SIGXFSZ, SIG_IGN);
    }
    if (l.as_nobody && ::geteuid() == 0) {
      if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)
        fail("cannot become uid 65534");
    }
    if (!l.must_be_unwritable.empty() && ::access(l.must_be_unwritable.c_str(), W_OK) == 0) {
      errno = 0;
      fail("the folder is still writable for this user");
    }
    ::execve(av[0], av, ev);
    fail("cannot execute the binary");
    ::_exit(setup_failed);
  }
  bool reap(int flags) {
    const pid_t r = ::wait4(pid_, &status_, flags, &usage_);
    if (r == pid_) reaped_ = true;
    return reaped_;
  }
  void drain() {
    std::array<char, 4096> buf{};
    for (ssize_t n; (n = ::read(out_, buf.data(), buf.size())) > 0;)
      output_.append(buf.data(), static_cast<std::size_t>(n));
  }
};

outcome run(const launch& l) {
  process p(l);
  p.start();
  return p.wait();
}
outcome run(std::vector<std::string> args, std::vector<std::string> env = {}) {
  return run(launch{std::move(args), std::move(env)});
}

/// Polls `ready` every millisecond until it holds (true), the child ends or 20 s pass (false).
bool wait_until(process& p, const std::function<bool()>& ready) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    if (!p.running()) return ready();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

/// A line of /proc/<pid>/status ("SigBlk", "Threads", "Name"), without its key.
std::string proc_status(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

/// True once the child runs hstcad and has blocked SIGINT and SIGTERM for its sigwait thread.
bool handles_signals(pid_t pid) {
  const std::string blocked = proc_status(pid, "SigBlk");
  if (proc_status(pid, "Name") != "hstcad" || blocked.empty()) return false;
  const unsigned long long mask = std::stoull(blocked, nullptr, 16);
  return (mask >> (SIGINT - 1) & 1) && (mask >> (SIGTERM - 1) & 1);
}

/// True when every thread of the child is stopped (by SIGSTOP).
bool stopped(pid_t pid) {
  return proc_status(pid, "State").rfind("T", 0) == 0;
}

/// Events in one folder, watched with inotify from before the child starts.
class watch {
 public:
  watch(const fs::path& dir, uint32_t mask) {
    fd_ = ::inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
    REQUIRE(fd_ >= 0);
    REQUIRE(::inotify_add_watch(fd_, dir.c_str(), mask) >= 0);
  }
  ~watch() { ::close(fd_); }
  watch(const watch&) = delete;
  watch& operator=(const watch&) = delete;
  /// Waits for an event on a name `match` accepts; false if the child ends or 20 s pass first.
  bool wait_for(process& p, const std::function<bool(const std::string&)>& match) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    alignas(inotify_event) std::array<char, 4096> buf{};
    while (std::chrono::steady_clock::now() < end) {
      pollfd pfd{fd_, POLLIN, 0};
      if (::poll(&pfd, 1, 5) > 0) {
        const ssize_t n = ::read(fd_, buf.data(), buf.size());
        for (ssize_t i = 0; i < n;) {
          const auto* ev = reinterpret_cast<const inotify_event*>(buf.data() + i);
          if (ev->len > 0 && match(ev->name)) return true;
          i += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
        }
      } else if (!p.running()) {
        return false;
      }
    }
    return false;
  }

 private:
  int fd_ = -1;
};

/// A FIFO the child will open as one of its output files, held open for reading with a pipe of one
/// page: the child's write of that file blocks after 4 KiB until the test reads the rest.
class held_write {
 public:
  explicit held_write(const fs::path& p) {
    made_ = ::mkfifo(p.c_str(), 0644) == 0;
    if (!made_) return;
    fd_ = ::open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    REQUIRE(fd_ >= 0);
    ::fcntl(fd_, F_SETPIPE_SZ, 4096);
  }
  ~held_write() {
    if (fd_ >= 0) ::close(fd_);
  }
  held_write(const held_write&) = delete;
  held_write& operator=(const held_write&) = delete;
  /// False when the file existed already: the child had written it before the FIFO could be made.
  bool made() const { return made_; }
  /// Waits until the child has started to write into the FIFO; false if it ends or 20 s pass first.
  bool wait_for_writer(process& p) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end) {
      pollfd pfd{fd_, POLLIN, 0};
      if (::poll(&pfd, 1, 5) > 0 && (pfd.revents & POLLIN)) return true;
      if (!p.running()) return false;
    }
    return false;
  }
  /// Reads whatever the child writes until it closes the file or ends.
  void let_through(process& p) const {
    std::array<char, 65536> buf{};
    while (true) {
      pollfd pfd{fd_, POLLIN, 0};
      if (::poll(&pfd, 1, 5) > 0) {
        const ssize_t n = ::read(fd_, buf.data(), buf.size());
        if (n == 0) return;  // the child closed the file
      } else if (!p.running()) {
        return;
      }
    }
  }

 private:
  bool made_ = false;
  int fd_ = -1;
};

std::string shell(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  ::pclose(p);
  return out;
}

std::string pdf_text(const fs::path& pdf) {
  return shell("pdftotext -layout '" + pdf.string() + "' -");
}

/// The words "nan", "inf" and "infinity" (any case, any sign) standing alone in a text: a run of
/// ASCII letters with no letter on either side, with the sign before it when a non-letter (or the
/// start) comes before the sign. A scan, not std::regex, which took 10 s over design 1's
/// transients.csv at the tests' -O0.
std::vector<std::string> non_finite_words(const std::string& text) {
  const auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  std::vector<std::string> found;
  for (std::size_t k = 0; k < text.size();) {
    if (!letter(text[k])) {
      ++k;
      continue;
    }
    std::size_t e = k;
    std::string word;
    for (; e < text.size() && letter(text[e]); ++e)
      word += static_cast<char>(text[e] | 0x20);  // ASCII lower case
    if (word == "nan" || word == "inf" || word == "infinity") {
      const bool sign =
          k > 0 && (text[k - 1] == '-' || text[k - 1] == '+') && (k == 1 || !letter(text[k - 2]));
      const std::size_t from = sign ? k - 1 : k;
      found.push_back(text.substr(from, e - from));
    }
    k = e;
  }
  return found;
}

/// The message of a failed write, as output.cpp words it.
std::string cannot_write(const fs::path& p, int error) {
  return "cannot write " + p.string() + ": " + std::strerror(error);
}

/// What a run that cannot write `file` must leave: exit 3, a message naming the file and the
/// system's reason (`error`), `dir` as `before`, and no temporary.
void check_write_failed(const outcome& r, const fs::path& file, int error, const fs::path& dir,
                        const std::map<std::string, std::string>& before) {
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Matchers::Contains(cannot_write(file, error)));
  CHECK(snapshot(dir) == before);
  CHECK(leftovers(dir).empty());
}

/// Simulates design 1 into `out` (results.json, losses.csv, transients.csv in out/hst-design1/) and
/// returns what `out` holds then.
std::map<std::string, std::string> simulated_design1(const fs::path& out) {
  REQUIRE(run({"simulate", example("hst-design1.toml"), "--out", out.string()}).code == 0);
  return snapshot(out);
}

}  // namespace

// --- A full disk --------------------------------------------------------------------------------

TEST_CASE(
    "a full disk during design or simulate exits 3 naming the file, keeps the previous results, leaves no "
    "temporary") {
  temp_dir t;
  const auto dir = t.path / "hst-design1";
  const auto before = simulated_design1(t.path);
  REQUIRE(slurp(dir / "results.json").size() > (64 << 10));

  // design: results.json (97 kB) is the first file; the limit cuts it after 64 KiB.
  launch l{{"design", example("hst-design1.toml"), "--out", t.path.string()}};
  l.file_size_limit = 64 << 10;
  check_write_failed(run(l), dir / "results.json", EFBIG, t.path, before);

  // simulate: results.json and losses.csv fit under 256 KiB, transients.csv (3 MB) does not; the two
  // whole temporaries are removed with the cut one.
  l.args[0] = "simulate";
  l.file_size_limit = 256 << 10;
  check_write_failed(run(l), dir / "transients.csv", EFBIG, t.path, before);
}

TEST_CASE(
    "a full disk during dossier exits 3 naming the file and keeps the previous dossier whole, with no "
    "staging folder") {
  temp_dir t;
  const std::vector<std::string> args{
      "dossier", example("hst-design1.toml"), "--out", t.path.string(), "--png-dpi", "30"};
  REQUIRE(run(args).code == 0);
  const auto before = snapshot(t.path);
  // results.json (120 kB) and losses.csv are written to the staging folder; transients.csv (3 MB) is cut.
  launch l{args};
  l.file_size_limit = 512 << 10;
  check_write_failed(run(l), t.path / "hst-design1" / "transients.csv", EFBIG, t.path, before);
}

TEST_CASE(
    "a full disk during batch fails each case with exit 3 and keeps its dossier, and an index it cannot "
    "write stays as it was") {
  temp_dir t;
  const auto out = t.path / "out";
  const std::vector<std::string> args{"batch",
                                      example("ex1-cylinder.toml"),
                                      example("hst-design1.toml"),
                                      "--out",
                                      out.string(),
                                      "--png-dpi",
                                      "30",
                                      "-j",
                                      "2",
                                      "--force"};
  REQUIRE(run(args).code == 0);
  auto before = snapshot(out);

  // 64 KiB: every case's results.json is cut, so both cases fail; the index (23 kB) is written.
  launch l{args};
  l.file_size_limit = 64 << 10;
  const auto cases = run(l);
  INFO(cases.output);
  CHECK(cases.code == 3);
  for (const char* c : {"ex1-cylinder", "hst-design1"}) {
    CHECK_THAT(cases.output, Catch::Matchers::Contains(std::string(c) + ": failed — " +
                                                       cannot_write(out / c / "results.json", EFBIG)));
  }
  auto after = snapshot(out);
  CHECK_THAT(after["index.csv"], Catch::Matchers::Contains("\nhst-design1,failed,"));
  for (auto* m : {&before, &after}) {
    m->erase("index.csv");
    m->erase("index.pdf");
  }
  CHECK(after == before);
  CHECK(leftovers(out).empty());

  // 16 KiB: index.csv fits, index.pdf does not; neither replaces the index of the last run.
  before = snapshot(out);
  l.file_size_limit = 16 << 10;
  check_write_failed(run(l), out / "index.pdf", EFBIG, out, before);
}

// --- Output folders that cannot be written ---------------------------------------------------------

/// LSAN_OPTIONS for a child that runs as another user, with the suppressions file (tests/lsan.supp
/// under scripts/test --sanitize) copied into `dir`: a clone in a private temp folder is not
/// readable by that user, and the sanitizer would fail the run at exit. Empty when not sanitized.
std::vector<std::string> sanitizer_env_readable_in(const fs::path& dir) {
  const char* v = std::getenv("LSAN_OPTIONS");
  if (!v) return {};
  std::string options = v;
  const std::string key = "suppressions=";
  const auto at = options.find(key);
  if (at == std::string::npos) return {};
  const auto from = at + key.size();
  const auto to = std::min(options.find(':', from), options.size());
  const auto copy = dir / "lsan.supp";
  fs::copy_file(options.substr(from, to - from), copy, fs::copy_options::overwrite_existing);
  options.replace(from, to - from, copy.string());
  return {"LSAN_OPTIONS=" + options};
}

TEST_CASE(
    "an output folder the user may not write gives exit 3 and Permission denied for design, dossier and "
    "batch") {
  // Root writes through any mode bits, so as root the child becomes nobody (65534). Everything it
  // reads is copied into a folder under /tmp that nobody may read.
  temp_dir t{"/tmp"};
  fs::permissions(t.path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  const auto bin = t.path / "hstcad";
  fs::copy_file(HSTCAD_BINARY, bin);
  fs::copy(HSTCAD_CATALOGUES, t.path / "catalogues", fs::copy_options::recursive);
  fs::copy(HSTCAD_TEMPLATES, t.path / "templates", fs::copy_options::recursive);
  const auto case_file = t.path / "hst-design1.toml";
  fs::copy_file(example("hst-design1.toml"), case_file);
  const auto out = t.path / "out";
  const auto dir = out / "hst-design1";
  const auto as = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--catalogues", (t.path / "catalogues").string()});
    std::vector<std::string> env = sanitizer_env_readable_in(t.path);
    env.push_back("HSTCAD_TEMPLATES=" + (t.path / "templates").string());
    launch l{std::move(args), std::move(env)};
    l.binary = bin.string();
    return l;
  };
  const std::vector<std::string> batch{"batch", case_file.string(), "--out", out.string(), "--png-dpi",
                                       "30",    "--force"};
  REQUIRE(run(as(batch)).code == 0);
  const auto before = snapshot(out);
  const auto read_only = fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                         fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec;
  fs::permissions(out, read_only);
  fs::permissions(dir, read_only);
  const auto denied = [&](std::vector<std::string> args) {
    launch l = as(std::move(args));
    l.as_nobody = true;
    l.must_be_unwritable = dir.string();
    return run(l);
  };

  const auto d = denied({"design", case_file.string(), "--out", out.string()});
  if (d.could_not_set_up()) {
    WARN("not tested: the child cannot run as a user who may not write the folder: " << d.output);
    return;
  }
  INFO(d.output);
  CHECK(d.code == 3);
  CHECK_THAT(d.output, Catch::Matchers::Contains(cannot_write(dir / "results.json", EACCES)));

  const auto x = denied({"dossier", case_file.string(), "--out", out.string(), "--png-dpi", "30"});
  INFO(x.output);
  CHECK(x.code == 3);
  CHECK_THAT(x.output, Catch::Matchers::Contains("cannot write " + dir.string() + ": cannot create " +
                                                 (out / ".hst-design1.staging-").string()));
  CHECK_THAT(x.output, Catch::Matchers::Contains(std::strerror(EACCES)));

  const auto b = denied(batch);
  INFO(b.output);
  CHECK(b.code == 3);
  CHECK_THAT(b.output, Catch::Matchers::Contains("hst-design1: failed — cannot write " + dir.string()));
  CHECK_THAT(b.output, Catch::Matchers::Contains(cannot_write(out / "index.csv", EACCES)));

  CHECK(snapshot(out) == before);
  CHECK(leftovers(out).empty());
}

TEST_CASE("an output path that is a file exits 3 for dossier and batch, naming it, and the file stays") {
  temp_dir t;
  const auto file = t.path / "file";
  put(file, "x");
  const auto o = t.path / "o";
  fs::create_directories(o);
  put(o / "ex1-cylinder", "y");
  const auto cmd = [](const char* command, const fs::path& out) {
    return std::vector<std::string>{command, example("ex1-cylinder.toml"), "--out", out.string(), "--png-dpi",
                                    "30"};
  };

  // --out is a file.
  const auto d = run(cmd("dossier", file));
  CHECK(d.code == 3);
  CHECK_THAT(d.output, Catch::Matchers::Contains("cannot create the output directory " + file.string() +
                                                 ": " + std::strerror(ENOTDIR)));
  const auto b = run(cmd("batch", file));
  CHECK(b.code == 3);
  CHECK_THAT(b.output, Catch::Matchers::Contains(
                           "ex1-cylinder: failed — cannot create the output directory " + file.string()));
  CHECK_THAT(b.output, Catch::Matchers::Contains("cannot write into " + file.string() +
                                                 ": it exists and is not a directory"));

  // --out is a folder, and the case's folder in it is a file.
  const auto dc = run(cmd("dossier", o));
  CHECK(dc.code == 3);
  CHECK_THAT(dc.output, Catch::Matchers::Contains("cannot write into " + (o / "ex1-cylinder").string() +
                                                  ": it exists and is not a directory"));
  const auto bc = run(cmd("batch", o));
  CHECK(bc.code == 3);
  CHECK_THAT(bc.output,
             Catch::Matchers::Contains("ex1-cylinder: failed — cannot write into " +
                                       (o / "ex1-cylinder").string() + ": it exists and is not a directory"));
  CHECK_THAT(slurp(o / "index.csv"), Catch::Matchers::Contains("\nex1-cylinder,failed,"));

  CHECK(slurp(file) == "x");
  CHECK(slurp(o / "ex1-cylinder") == "y");
  CHECK(leftovers(t.path).empty());
}

TEST_CASE(
    "design and simulate replace their files one by one: a failed rename leaves the new results beside the "
    "old, and a file the run does not write stays") {
  temp_dir t;
  const auto dir = t.path / "hst-design1";
  REQUIRE(run({"simulate", example("hst-design1.toml"), "--out", t.path.string()}).code == 0);
  const std::string transients = slurp(dir / "transients.csv");

  // design writes results.json and losses.csv; the old transients.csv stays.
  REQUIRE(run({"design", example("hst-design1.toml"), "--out", t.path.string()}).code == 0);
  CHECK_FALSE(nlohmann::json::parse(slurp(dir / "results.json")).contains("dynamics"));
  CHECK(slurp(dir / "transients.csv") == transients);

  // losses.csv cannot be renamed into place (a folder has its name): results.json is already the new one.
  fs::remove(dir / "losses.csv");
  fs::create_directory(dir / "losses.csv");
  const auto r = run({"simulate", example("hst-design1.toml"), "--out", t.path.string()});
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Matchers::Contains(cannot_write(dir / "losses.csv", EISDIR)));
  CHECK(nlohmann::json::parse(slurp(dir / "results.json")).contains("dynamics"));
  CHECK(fs::is_directory(dir / "losses.csv"));
  CHECK(leftovers(t.path).empty());
}

// --- Signals ------------------------------------------------------------------------------------

namespace {

/// What a run interrupted by `sig` must leave: exit 128 + sig, `dir` as `before`, no temporary.
void check_interrupted(process& p, int sig, const fs::path& dir,
                       const std::map<std::string, std::string>& before) {
  const auto r = p.wait();
  INFO(r.output);
  CHECK(r.code == 128 + sig);
  CHECK_THAT(r.output, !Catch::Matchers::Contains("wrote"));
  CHECK(snapshot(dir) == before);
  CHECK(leftovers(dir).empty());
}

}  // namespace

/// The temporaries of `pid` in `dir` (".<file>.tmp-<pid>-<random>"), by the file they are for.
std::vector<std::string> temporaries_of(const fs::path& dir, pid_t pid) {
  std::vector<std::string> found;
  std::error_code ec;
  const std::string tag = ".tmp-" + std::to_string(pid) + "-";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (const auto at = n.find(tag); at != std::string::npos && n.front() == '.')
      found.push_back(n.substr(1, at - 1));
  }
  std::sort(found.begin(), found.end());
  return found;
}

/// HSTCAD_TEST_PAUSE_BEFORE_PUBLISH for a child: it holds its complete temporaries or staging
/// folder for 20 s before renaming them into place (src/app/output.hpp).
const std::string hold_before_publish = "HSTCAD_TEST_PAUSE_BEFORE_PUBLISH=20000";

TEST_CASE(
    "SIGINT while design or simulate writes its files exits 130 and leaves the previous results and no "
    "temporary") {
  temp_dir t;
  const auto dir = t.path / "hst-design1";
  const auto before = simulated_design1(t.path);
  // The child is held with every temporary written, before the first rename.
  for (const auto& [command, files] :
       {std::pair<std::string, std::vector<std::string>>{"design", {"losses.csv", "results.json"}},
        {"simulate", {"frequency_response.csv", "losses.csv", "results.json", "transients.csv"}}}) {
    INFO(command);
    process p(
        launch{{command, example("hst-design1.toml"), "--out", t.path.string()}, {hold_before_publish}});
    p.start();
    // A named copy: clang 14 cannot capture a structured binding in a lambda.
    const std::vector<std::string>& expected = files;
    REQUIRE(wait_until(p, [&] { return temporaries_of(dir, p.pid()) == expected; }));
    p.send(SIGINT);
    check_interrupted(p, SIGINT, t.path, before);
  }
}

TEST_CASE(
    "SIGTERM while a dossier renders exits 143 and leaves the previous dossier's bytes and no staging "
    "folder") {
  temp_dir t;
  REQUIRE(run({"dossier", example("hst-design2.toml"), "--out", t.path.string(), "--png-dpi", "30"}).code ==
          0);
  const auto before = snapshot(t.path);
  // At 600 dpi the pages take seconds to render; the signal comes once the render threads run.
  process p({{"dossier", example("hst-design2.toml"), "--out", t.path.string(), "--png-dpi", "600"}});
  p.start();
  REQUIRE(wait_until(p, [&] { return handles_signals(p.pid()); }));
  const auto since = std::chrono::steady_clock::now();
  wait_until(p, [&] {
    const std::string threads = proc_status(p.pid(), "Threads");
    return (!threads.empty() && std::stoi(threads) > 2) ||
           std::chrono::steady_clock::now() - since > std::chrono::seconds(1);
  });
  p.send(SIGTERM);
  check_interrupted(p, SIGTERM, t.path, before);
}

namespace {

/// A dossier of design 2 in a temp folder, and a second run of it held at its last figure, when
/// every other file is in the staging folder: the staging folder is watched for, the run stopped
/// (SIGSTOP) as soon as it appears, the last figure made a FIFO, and the run let go. `fifo` is null
/// (with a warning) if the run had written that figure before it could be stopped.
struct held_dossier {
  temp_dir t;
  std::vector<std::string> args{"dossier", example("hst-design2.toml"), "--out", t.path.string(), "--png-dpi",
                                "30"};
  std::map<std::string, std::string> before;
  std::unique_ptr<process> p;
  fs::path staging;
  std::unique_ptr<held_write> fifo;

  held_dossier() {
    REQUIRE(run(args).code == 0);
    before = snapshot(t.path);
    p = std::make_unique<process>(launch{args});
    // The staging folder is ".hst-design2.staging-<pid>-<random>".
    const std::string prefix = ".hst-design2.staging-" + std::to_string(p->pid()) + "-";
    // The figures go last, in the order of the document: scenario 5's swivel angle (the
    // large-signal model's) is the last of them.
    REQUIRE(fs::exists(t.path / "hst-design2" / "figures" / "scenario-5-swivel.svg"));
    {
      watch w(t.path, IN_CREATE);
      p->start();
      REQUIRE(w.wait_for(*p, [&](const std::string& n) {
        if (n.rfind(prefix, 0) != 0) return false;
        staging = t.path / n;
        return true;
      }));
      p->send(SIGSTOP);
    }
    const fs::path last = staging / "figures" / "scenario-5-swivel.svg";
    REQUIRE(wait_until(*p, [&] { return stopped(p->pid()); }));
    std::error_code ec;
    fs::create_directories(last.parent_path(), ec);
    if (!ec) fifo = std::make_unique<held_write>(last);
    p->send(SIGCONT);
    if (!fifo || !fifo->made()) {
      WARN("not tested: the dossier wrote its figures before it could be stopped");
      fifo.reset();
      return;
    }
    REQUIRE(fifo->wait_for_writer(*p));
  }
};

}  // namespace

TEST_CASE(
    "SIGTERM while a dossier's files are written exits 143 and leaves the previous dossier's bytes and no "
    "staging folder") {
  held_dossier h;
  if (!h.fifo) return;
  // Every file of the dossier is in the staging folder, the last figure half written.
  for (const auto& [name, bytes] : h.before) {
    INFO(name);
    CHECK(fs::exists(h.staging / fs::path(name).lexically_relative("hst-design2")));
  }
  h.p->send(SIGTERM);
  check_interrupted(*h.p, SIGTERM, h.t.path, h.before);
}

TEST_CASE(
    "a dossier whose last write completes while SIGTERM's clean-up runs is not published: the previous "
    "dossier stays") {
  // The clean-up empties the staging folder while the writer goes on; a rename of that folder into
  // place in the meantime would publish a part of the new dossier (and the clean-up would then
  // delete the old one). 3000 extra files keep the clean-up busy long enough for the writer to
  // finish and reach its rename.
  held_dossier h;
  if (!h.fifo) return;
  fs::create_directory(h.staging / "padding");
  for (int k = 0; k < 3000; ++k) put(h.staging / "padding" / std::to_string(k), "");
  {
    watch w(h.staging / "padding", IN_DELETE);
    h.p->send(SIGTERM);
    REQUIRE(w.wait_for(*h.p, [](const std::string&) { return true; }));
  }
  h.fifo->let_through(*h.p);
  check_interrupted(*h.p, SIGTERM, h.t.path, h.before);
}

TEST_CASE(
    "SIGKILL while simulate writes ends it at once: the previous results stay, the temporaries are left, and "
    "a later run does not remove them") {
  temp_dir t;
  const auto dir = t.path / "hst-design1";
  const auto before = simulated_design1(t.path);
  const std::vector<std::string> args{"simulate", example("hst-design1.toml"), "--out", t.path.string()};
  process p(launch{args, {hold_before_publish}});
  p.start();
  const std::vector<std::string> files{"losses.csv", "results.json", "transients.csv"};
  REQUIRE(wait_until(p, [&] { return temporaries_of(dir, p.pid()) == files; }));
  p.send(SIGKILL);
  CHECK(p.wait().signal == SIGKILL);
  auto after = snapshot(t.path);
  CHECK(leftovers(t.path).size() == 3);
  for (const auto& l : leftovers(t.path)) after.erase(l);
  CHECK(after == before);
  REQUIRE(run(args).code == 0);
  CHECK(leftovers(t.path).size() == 3);
}

TEST_CASE("SIGTERM after the new dossier is in place, while the previous one is removed, exits 0, not 143") {
  // Issue 25: 128+N promises the previous outputs; once the new folder is exchanged into place
  // the run is done, and a stop while the old contents are removed finishes that removal.
  temp_dir t;
  const auto dir = t.path / "ex1-cylinder";
  const std::vector<std::string> args{
      "dossier", example("ex1-cylinder.toml"), "--png-dpi", "30", "--out", t.path.string()};
  REQUIRE(run(args).code == 0);
  put(dir / "marker.txt", "the previous dossier\n");
  process p(launch{args, {"HSTCAD_TEST_PAUSE_AFTER_PUBLISH=20000"}});
  p.start();
  // Exchanged: the marker left the case's folder, with the previous contents at a staging name.
  REQUIRE(wait_until(p, [&] { return !fs::exists(dir / "marker.txt") && !leftovers(t.path).empty(); }));
  p.send(SIGTERM);
  const auto o = p.wait();
  INFO(o.output);
  CHECK(o.signal == 0);
  CHECK(o.code == 0);
  CHECK(fs::exists(dir / "dossier.pdf"));
  CHECK_FALSE(fs::exists(dir / "marker.txt"));
  CHECK(leftovers(t.path).empty());
}

TEST_CASE("SIGTERM during batch, after a case is in place, still exits 143: batch publishes case by case") {
  temp_dir t;
  const auto cases = t.path / "cases";
  fs::create_directories(cases);
  fs::copy_file(example("ex1-cylinder.toml"), cases / "ex1-cylinder.toml");
  const std::vector<std::string> args{"batch", cases.string(), "--png-dpi",
                                      "30",    "--out",        (t.path / "out").string()};
  REQUIRE(run(args).code == 0);
  put(t.path / "out" / "ex1-cylinder" / "marker.txt", "old\n");
  process p(
      launch{{"batch", cases.string(), "--png-dpi", "30", "--force", "--out", (t.path / "out").string()},
             {"HSTCAD_TEST_PAUSE_AFTER_PUBLISH=20000"}});
  p.start();
  REQUIRE(wait_until(p, [&] {
    return !fs::exists(t.path / "out" / "ex1-cylinder" / "marker.txt") && !leftovers(t.path / "out").empty();
  }));
  p.send(SIGTERM);
  const auto o = p.wait();
  CHECK(o.code == 143);
  CHECK(leftovers(t.path / "out").empty());
}

namespace {

/// `command` (hstcad's arguments) under an address-space limit of `kb` kB, through /bin/sh.
launch limited(long kb, const std::string& command) {
  launch l{{"-c", fmt::format("ulimit -v {} && exec {} {}", kb, HSTCAD_BINARY, command)}};
  l.binary = "/bin/sh";
  return l;
}

/// Whether hstcad starts at all under `kb` kB: not a sanitizer build, which reserves terabytes
/// of shadow memory.
bool starts_under(long kb) {
  return run(limited(kb, "--version")).code == 0;
}

/// Design 1 with two current steps of 3333 s at 1 ms: 2·2·3 333 001 linear samples, 1.33e7 of
/// the 2e7 a case may have, and a transients.csv of 1.5 GB (issue 25's long case).
fs::path long_case(const fs::path& dir) {
  std::string text = slurp(example("hst-design1.toml"));
  for (const char* name : {"long a", "long b"})
    text += fmt::format("\n[[dynamics.scenario]]\nname = \"{}\"\ncurrent = \"10 %\"\nduration = \"3333 s\"\n",
                        name);
  put(dir / "long.toml", text);
  return dir / "long.toml";
}

}  // namespace

TEST_CASE("a case that needs more memory than the process may have exits 3, out of memory, not 4") {
  // The long case's samples alone are 333 MB (25 bytes a sample): simulate cannot hold them in
  // 300 MB of address space. Skipped where the binary cannot start in it at all.
  if (!starts_under(300'000)) {
    WARN("hstcad does not start under ulimit -v 300000 (a sanitizer build): skipped");
    return;
  }
  temp_dir t;
  const fs::path c = long_case(t.path);
  const auto o = run(limited(300'000, "simulate " + c.string() + " --out " + (t.path / "out").string()));
  INFO(o.output);
  CHECK(o.code == 3);
  CHECK_THAT(o.output, Catch::Matchers::Contains("out of memory"));
  CHECK_THAT(o.output, !Catch::Matchers::Contains("internal error"));
  CHECK_FALSE(fs::exists(t.path / "out" / "long"));
}

TEST_CASE("under an address-space limit a dossier runs out of memory as exit 3, never in the renderer") {
  // Pango starts threads through GLib, which aborts the process (SIGTRAP, 133) when one cannot be
  // made: before issue 25 the design-2 dossier did so under ulimit -v 300000 and 340000. The
  // renderer's address space is now kept free while the runs allocate (keep_for_rendering).
  if (!starts_under(200'000)) {
    WARN("hstcad does not start under ulimit -v 200000 (a sanitizer build): skipped");
    return;
  }
  temp_dir t;
  const std::string out = " --out " + (t.path / "out").string();
  for (const long kb : {200'000L, 300'000L, 340'000L}) {
    const auto o = run(limited(kb, "dossier " + example("hst-design2.toml") + out));
    INFO(kb << " kB: " << o.output);
    CHECK(o.code == 3);
    CHECK_THAT(o.output, Catch::Matchers::Contains(fmt::format("out of memory: the address-space limit "
                                                               "(ulimit -v {} kB) leaves less than",
                                                               kb)));
  }
  // The long case's samples (333 MB) and the renderer's share do not fit in 600 MB: the samples
  // run out, whatever the number of cores.
  const auto o = run(limited(600'000, "dossier " + long_case(t.path).string() + out));
  INFO(o.output);
  CHECK(o.code == 3);
  CHECK_THAT(o.output, Catch::Matchers::Contains("out of memory"));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("the long in-range case writes its dossier in a bounded memory, transients.csv streamed") {
  // Issue 25: before, the 1.5 GB transients.csv was formatted in memory (1.9 GB peak, and
  // std::bad_alloc under ulimit -v 4000000 with the large-signal runs' samples). Now the file is
  // written as it is formatted, and the case holds its samples only: 25 bytes each, 333 MB.
  if (!starts_under(1'500'000)) {
    WARN("hstcad does not start under ulimit -v 1500000 (a sanitizer build): skipped");
    return;
  }
  temp_dir t;
  const auto o = run(limited(1'500'000, "dossier " + long_case(t.path).string() + " --png-dpi 30 --out " +
                                            (t.path / "out").string()));
  INFO(o.output);
  REQUIRE(o.code == 0);
  // The samples and a 384 MiB render share fit, and the resident peak stays near the samples'
  // 333 MB (380 MB measured), far below the file's 1.5 GB.
  CHECK(o.max_rss_kb < 600 * 1024);
  const fs::path csv = t.path / "out" / "long" / "transients.csv";
  std::ifstream in(csv);
  std::size_t lines = 0;
  std::string first, last;
  for (std::string line; std::getline(in, line); ++lines) {
    if (lines == 0) first = line;
    last = line;
  }
  // Linear rows only (1.33e7 samples exceed the large-signal model's 2e6): two scenarios on two
  // models, 3 333 001 samples each, after the header.
  CHECK(lines == 1 + 4 * std::size_t{3'333'001});
  CHECK(first.rfind("scenario,model,simulation,t_s,", 0) == 0);
  CHECK(last.rfind("long b,compensated,linear,3333,", 0) == 0);
  fs::remove_all(t.path / "out");
}

TEST_CASE("explore --dossiers writes each dossier as it is done and holds none") {
  // Under the issue's 4 GB address space. Three alternatives of 2·2·1e6 samples each: each
  // dossier's transients.csv is 460 MB. Holding the dossiers (before issue 25: 1.14 GB with two)
  // would take more than 1.3 GB; one alternative's samples are 100 MB.
  temp_dir t;
  std::string text = slurp(example("hst-design1.toml"));
  for (const char* name : {"long a", "long b"})
    text += fmt::format("\n[[dynamics.scenario]]\nname = \"{}\"\ncurrent = \"10 %\"\nduration = \"1000 s\"\n",
                        name);
  text += "\n[explore]\nsystem_pressures = [\"120 bar\", \"140 bar\", \"160 bar\"]\n";
  put(t.path / "lx.toml", text);
  if (!starts_under(4'000'000)) {
    WARN("hstcad does not start under ulimit -v 4000000 (a sanitizer build): skipped");
    return;
  }
  const auto o =
      run(limited(4'000'000, "explore " + (t.path / "lx.toml").string() +
                                 " --dossiers 3 --jobs 1 --png-dpi 30 --out " + (t.path / "out").string()));
  INFO(o.output);
  REQUIRE(o.code == 0);
  std::size_t dossiers = 0;
  for (const auto& e : fs::directory_iterator(t.path / "out" / "lx-explore"))
    if (e.is_directory() && fs::exists(e.path() / "transients.csv")) {
      ++dossiers;
      CHECK(fs::file_size(e.path() / "transients.csv") > 400'000'000);
    }
  CHECK(dossiers == 3);
  CHECK(o.max_rss_kb < 400 * 1024);
  fs::remove_all(t.path / "out");
}

// --- Case file limits -----------------------------------------------------------------------------

TEST_CASE("a 100 MB case file is refused by its size, naming the 1 MiB rule, without being read") {
  temp_dir t;
  const auto big = t.path / "big.toml";
  { std::ofstream(big) << "[case]\n"; }
  fs::resize_file(big, 100'000'000);  // sparse: costs no disk
  put(t.path / "small.toml", "[case]\n");
  const auto baseline = run({"design", (t.path / "small.toml").string(), "--out", (t.path / "o").string()});
  const auto r = run({"design", big.string(), "--out", (t.path / "o").string()});
  CHECK(r.code == 1);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains(
                 big.string() + ": the file has 100000000 bytes; a case file is at most 1048576 bytes"));
  // The file was never loaded. (The peak includes the test process forked before the exec, the same
  // in both runs; a loaded file would add at least its 100 MB.)
  CHECK(r.max_rss_kb < baseline.max_rss_kb + 50 * 1024);
  CHECK_FALSE(fs::exists(t.path / "o"));
}

TEST_CASE("a case file of exactly 1 MiB, one long comment line, is accepted and one byte more is refused") {
  temp_dir t;
  const auto path = t.path / "hst-design1.toml";
  std::string text = slurp(example("hst-design1.toml")) + "\n#";
  text += std::string((1 << 20) - text.size() - 1, 'x') + "\n";
  REQUIRE(text.size() == 1048576);
  put(path, text);
  const auto ok = run({"design", path.string(), "--out", t.path.string()});
  INFO(ok.output);
  REQUIRE(ok.code == 0);
  const auto before = snapshot(t.path / "hst-design1");

  put(path, text + "#");
  const auto r = run({"design", path.string(), "--out", t.path.string()});
  CHECK(r.code == 1);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains(path.string() +
                                       ": the file has 1048577 bytes; a case file is at most 1048576 bytes"));
  CHECK(snapshot(t.path / "hst-design1") == before);
}

TEST_CASE("an empty, a blank and a binary case file exit 1 naming the file and write nothing") {
  temp_dir t;
  const auto out = t.path / "o";
  put(t.path / "empty.toml", "");
  put(t.path / "blank.toml", " \n\t\r\n");
  put(t.path / "binary.toml", slurp(HSTCAD_BINARY).substr(0, 4096));  // an ELF header: NUL bytes
  for (const auto& [name, rule] : std::map<std::string, std::string>{
           {"empty.toml", "the case file is empty"},
           {"blank.toml", "the case file is empty"},
           {"binary.toml", "the file contains NUL bytes; expected a TOML case file"}}) {
    for (const char* command : {"design", "dossier"}) {
      INFO(name << " " << command);
      const auto r = run({command, (t.path / name).string(), "--out", out.string()});
      CHECK(r.code == 1);
      CHECK_THAT(r.output, Catch::Matchers::Contains((t.path / name).string() + ": " + rule));
    }
  }
  CHECK_FALSE(fs::exists(out));
}

// --- Numerical faults ---------------------------------------------------------------------------

TEST_CASE(
    "a step just below design 1's stability limit writes null metrics to results.json and no nan or inf to "
    "the CSV files") {
  // The limit is 1/|λ|max = 66.3 ms (docs/reliability.md); 66 ms is the last whole millisecond below it.
  temp_dir t;
  const auto r = run({"simulate", example("hst-design1.toml"), "--out", t.path.string(), "--step", "66ms"});
  INFO(r.output);
  REQUIRE(r.code == 0);
  const auto dir = t.path / "hst-design1";
  const std::string text = slurp(dir / "results.json");
  CHECK(non_finite_words(text).empty());
  const auto j = nlohmann::json::parse(text);
  for (const auto& run : j["dynamics"]["runs"]) {
    CHECK(run["step_size_s"].get<double>() == Approx(0.066));
    for (const auto& [state, m] : run["metrics"].items()) {
      INFO(run["name"] << " " << run["model"] << " " << state);
      // A settling time exactly when settled, except for a state with no response at all.
      CHECK((m["settled"].get<bool>() && !m["negligible"].get<bool>()) != m["settling_time_s"].is_null());
    }
  }
  // The step is too coarse for the oscillation: 2π/(13.25 rad/s × 0.066 s) = 7.2 samples per
  // period of the uncompensated pair, fewer than 20.
  bool coarse = false;
  for (const auto& f : j["findings"]) coarse = coarse || f["code"] == "coarse-step-size";
  CHECK(coarse);
  for (const char* csv : {"losses.csv", "transients.csv"}) {
    INFO(csv);
    CHECK(non_finite_words(slurp(dir / csv)).empty());
  }
}

TEST_CASE("a step above design 1's stability limit exits 1 naming --step and the bound, and writes nothing") {
  temp_dir t;
  const auto r = run({"simulate", example("hst-design1.toml"), "--out", t.path.string(), "--step", "67ms"});
  CHECK(r.code == 1);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains("command line: --step: 0.067 s: the step size must be below the "
                                       "fastest time constant of the model, 0.0663"));
  CHECK_FALSE(fs::exists(t.path / "hst-design1"));
}

TEST_CASE("a dossier at a step just below the stability limit has no nan or inf in its text or files") {
  temp_dir t;
  put(t.path / "hst-design1.toml", example_with("hst-design1.toml", "step = \"1 ms\"", "step = \"66 ms\""));
  const auto r = run({"dossier", (t.path / "hst-design1.toml").string(), "--out", (t.path / "o").string(),
                      "--png-dpi", "30"});
  INFO(r.output);
  REQUIRE(r.code == 0);
  const auto dir = t.path / "o" / "hst-design1";
  const std::string pdf = pdf_text(dir / "dossier.pdf");
  CHECK_THAT(pdf, Catch::Matchers::Contains("0.066 s"));
  CHECK_THAT(pdf, Catch::Matchers::Contains("samples per"));
  CHECK(non_finite_words(pdf).empty());
  for (const char* f : {"results.json", "losses.csv", "transients.csv"}) {
    INFO(f);
    CHECK(non_finite_words(slurp(dir / f)).empty());
  }
}

TEST_CASE("losses.csv and transients.csv write an empty cell for a value that is not finite") {
  // The detector the other tests rely on finds fmt's spellings and passes over words.
  CHECK(non_finite_words("0,nan,-inf,+INF\ninformation dominant Infinity") ==
        std::vector<std::string>{"nan", "-inf", "+INF", "Infinity"});
  hstcad::app::simulate_options o;
  o.case_path = example("hst-design1.toml");
  o.catalogues = HSTCAD_CATALOGUES;
  auto r = hstcad::app::compute_simulation(o);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto& items = r.design.losses.items;
  REQUIRE(items.size() == 4);
  REQUIRE(items[0].pipe);
  REQUIRE_FALSE(items[3].pipe);  // the filter
  items[0].v = nan;
  items[0].dp = inf;
  items[3].coefficient = -inf;
  auto& first = r.dyn.runs.at(0);
  first.tr.w[1] = nan;
  first.tr.p[1] = -inf;

  const auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  const auto lines = [](const std::string& text) {
    std::vector<std::string> v;
    std::stringstream ss(text);
    for (std::string l; std::getline(ss, l);) v.push_back(l);
    return v;
  };
  const std::string losses = hstcad::app::losses_csv(r.design);
  CHECK(non_finite_words(losses).empty());
  const auto rows = lines(losses);
  REQUIRE(rows.size() == 5);
  const auto header = split(rows[0]);
  for (std::size_t i = 1; i < rows.size(); ++i) CHECK(split(rows[i]).size() == header.size());
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  CHECK(split(rows[1])[column("velocity_m_s")].empty());
  CHECK(split(rows[1])[column("dp_pa")].empty());
  CHECK_FALSE(split(rows[1])[column("reynolds")].empty());
  CHECK(split(rows[4])[column("coefficient_pa_s2_m6")].empty());
  CHECK_FALSE(split(rows[4])[column("dp_pa")].empty());

  const std::string transients = hstcad::app::transients_csv(r.dyn);
  CHECK(non_finite_words(transients).empty());
  const auto t = lines(transients);
  const auto row = split(t.at(2));  // the first run at t = T
  REQUIRE(row.size() == split(t[0]).size());
  const auto tcol = [h = split(t[0])](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  CHECK(row[tcol("simulation")] == "linear");
  CHECK(row[tcol("t_s")] == "0.001");
  CHECK(row[tcol("speed_rad_s")].empty());
  CHECK(row[tcol("load_pressure_pa")].empty());
  CHECK_FALSE(row[tcol("flow_m3_s")].empty());
  CHECK(row[tcol("speed_deviation_rad_s")].empty());
  CHECK(row[tcol("load_pressure_deviation_pa")].empty());
  CHECK_FALSE(row[tcol("flow_deviation_m3_s")].empty());
}

// --- The dossier's date ---------------------------------------------------------------------------

TEST_CASE(
    "the dossier's date is the case's, else the template's, else SOURCE_DATE_EPOCH's, else today's with "
    "--date-today, else undated") {
  temp_dir t;
  // ex1-cylinder with its date changed, and without one; a one-page template, with a date and without.
  put(t.path / "dated.toml", example_with("ex1-cylinder.toml", ex1_date, "date = \"2011-11-11\"\n"));
  put(t.path / "undated.toml", example_with("ex1-cylinder.toml", ex1_date, ""));
  put(t.path / "dated-template.toml",
      "[sections]\norder = [\"title\"]\n[title_block]\ndate = \"2001-02-03\"\n");
  put(t.path / "template.toml", "[sections]\norder = [\"title\"]\n");
  int n = 0;
  const auto date_of = [&](std::vector<std::string> cases, const std::string& tpl,
                           std::vector<std::string> env, bool today) {
    const auto out = t.path / ("o" + std::to_string(n++));
    std::vector<std::string> args{"dossier"};
    for (const auto& c : cases) args.push_back((t.path / (c + ".toml")).string());
    args.insert(args.end(),
                {"--template", (t.path / tpl).string(), "--out", out.string(), "--png-dpi", "30"});
    if (today) args.emplace_back("--date-today");
    const auto r = run(args, env);
    INFO(r.output);
    REQUIRE(r.code == 0);
    std::vector<std::string> dates;
    for (const auto& c : cases) {
      const std::string pdf = pdf_text(out / c / "dossier.pdf");
      const std::string footer = "hstcad design dossier · ";
      const auto at = pdf.find(footer);
      const auto from = at + footer.size();
      dates.push_back(at == std::string::npos ? "" : pdf.substr(from, pdf.find_first_of(" \n", from) - from));
    }
    return dates;
  };
  const std::vector<std::string> epoch{"SOURCE_DATE_EPOCH=86400"};  // 1970-01-02
  CHECK(date_of({"dated", "undated"}, "dated-template.toml", epoch, true) ==
        std::vector<std::string>{"2011-11-11", "2001-02-03"});
  CHECK(date_of({"undated"}, "template.toml", epoch, true) == std::vector<std::string>{"1970-01-02"});
  const auto utc_today = [] {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    char buf[16];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
    return std::string(buf);
  };
  const std::string day_before = utc_today();
  const auto today = date_of({"undated"}, "template.toml", {}, true);
  CHECK((today[0] == day_before || today[0] == utc_today()));
  CHECK(date_of({"undated"}, "template.toml", {}, false) == std::vector<std::string>{"undated"});

  const auto bad = run({"dossier", (t.path / "undated.toml").string(), "--out", (t.path / "bad").string()},
                       {"SOURCE_DATE_EPOCH=yesterday"});
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Catch::Matchers::Contains(
                             "SOURCE_DATE_EPOCH: yesterday: expected a whole number of seconds since 1970"));
  CHECK_FALSE(fs::exists(t.path / "bad"));
}

// --- Batch --------------------------------------------------------------------------------------

TEST_CASE(
    "batch renders an undated case again when SOURCE_DATE_EPOCH changes, because it is in the inputs' hash") {
  temp_dir t;
  put(t.path / "undated.toml", example_with("ex1-cylinder.toml", ex1_date, ""));
  put(t.path / "template.toml", "[sections]\norder = [\"title\"]\n");
  const auto out = t.path / "out";
  const std::vector<std::string> args{"batch",      (t.path / "undated.toml").string(),
                                      "--template", (t.path / "template.toml").string(),
                                      "--out",      out.string(),
                                      "--png-dpi",  "30"};
  REQUIRE(run(args).code == 0);
  CHECK_THAT(pdf_text(out / "undated" / "dossier.pdf"), Catch::Matchers::Contains("dossier · undated"));
  const auto again = run(args, {"SOURCE_DATE_EPOCH=86400"});
  CHECK_THAT(again.output, Catch::Matchers::Contains("undated: written"));
  CHECK_THAT(pdf_text(out / "undated" / "dossier.pdf"), Catch::Matchers::Contains("dossier · 1970-01-02"));
  CHECK_THAT(run(args, {"SOURCE_DATE_EPOCH=86400"}).output, Catch::Matchers::Contains("undated: unchanged"));
}

TEST_CASE("batch at -j 1 and -j 2 writes the same bytes, and the same as dossier with inputs.sha256 added") {
  temp_dir t;
  const std::vector<std::string> cases{example("ex1-cylinder.toml"), example("hst-design1.toml")};
  const auto with = [&](std::vector<std::string> args, const fs::path& out) {
    args.insert(args.end(), cases.begin(), cases.end());
    args.insert(args.end(), {"--out", out.string(), "--png-dpi", "30"});
    const auto r = run(args);
    INFO(r.output);
    REQUIRE(r.code == 0);
    return snapshot(out);
  };
  const auto j1 = with({"batch", "-j", "1"}, t.path / "j1");
  const auto j2 = with({"batch", "-j", "2"}, t.path / "j2");
  CHECK(j1 == j2);
  auto dossier = with({"dossier"}, t.path / "dossier");
  auto batch = j2;
  batch.erase("index.csv");
  batch.erase("index.pdf");
  for (const char* c : {"ex1-cylinder", "hst-design1"}) {
    INFO(c);
    const std::string hash = std::string(c) + "/inputs.sha256";
    REQUIRE(batch.count(hash) == 1);
    CHECK(batch[hash].size() == 65);  // 64 hex digits and a newline; no path in it
    batch.erase(hash);
  }
  CHECK(batch.size() == dossier.size());
  CHECK(batch == dossier);
}

// --- Outputs inside the output root (issue 13) ----------------------------------------------------

namespace {

/// A file outside the output root that a planted link points to, and its bytes.
struct bait {
  fs::path file;
  std::string bytes = "user settings, not hstcad's\n";
  explicit bait(const fs::path& p) : file(p) { put(file, bytes); }
  bool intact() const { return fs::is_regular_file(fs::symlink_status(file)) && slurp(file) == bytes; }
};

}  // namespace

TEST_CASE(
    "links planted at the names of design's and batch's temporaries are not followed: their targets keep "
    "their bytes") {
  temp_dir t;
  const bait settings(t.path / "settings.conf");
  const auto out = t.path / "out";
  const auto dir = out / "ex1-cylinder";
  fs::create_directories(dir);
  // Before issue 13 the temporaries were ".<file>.tmp-<pid>", opened with O_CREAT|O_TRUNC.
  process d(launch{{"design", example("ex1-cylinder.toml"), "--out", out.string()}});
  for (const char* f : {"results.json", "losses.csv"})
    fs::create_symlink(settings.file, dir / (std::string(".") + f + ".tmp-" + std::to_string(d.pid())));
  d.start();
  const auto r = d.wait();
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(settings.intact());
  CHECK(fs::is_regular_file(fs::symlink_status(dir / "results.json")));
  CHECK(fs::is_regular_file(fs::symlink_status(dir / "losses.csv")));

  process b(launch{{"batch", example("ex1-cylinder.toml"), "--out", out.string(), "--png-dpi", "30"}});
  for (const char* f : {"index.csv", "index.pdf"})
    fs::create_symlink(settings.file, out / (std::string(".") + f + ".tmp-" + std::to_string(b.pid())));
  b.start();
  const auto rb = b.wait();
  INFO(rb.output);
  CHECK(rb.code == 0);
  CHECK(settings.intact());
  CHECK(fs::is_regular_file(fs::symlink_status(out / "index.csv")));
}

TEST_CASE(
    "a staging folder swapped for a link while the dossier is written is neither written through nor "
    "published") {
  temp_dir t;
  const auto out = t.path / "out";
  const auto elsewhere = t.path / "elsewhere";
  fs::create_directories(out);
  fs::create_directories(elsewhere);
  // The hook holds the run 2 s before it publishes, so that the staging folder is still there
  // when the test stops it (without it a fast run could publish before SIGSTOP lands).
  process p(launch{{"dossier", example("ex1-cylinder.toml"), "--out", out.string(), "--png-dpi", "30"},
                   {"HSTCAD_TEST_PAUSE_BEFORE_PUBLISH=2000"}});
  fs::path staging;
  {
    watch w(out, IN_CREATE);
    p.start();
    REQUIRE(w.wait_for(p, [&](const std::string& n) {
      if (n.rfind(".ex1-cylinder.staging-", 0) != 0) return false;
      staging = out / n;
      return true;
    }));
    p.send(SIGSTOP);
  }
  REQUIRE(wait_until(p, [&] { return stopped(p.pid()); }));
  // The attacker's move: the folder the run made is moved away and a link to theirs put at its name.
  fs::rename(staging, out / "moved");
  fs::create_directory_symlink(elsewhere, staging);
  p.send(SIGCONT);
  const auto r = p.wait();
  INFO(r.output);
  CHECK(r.code == 3);
  // Found when the folder is opened (O_NOFOLLOW) or, if it was open already, before it is published.
  CHECK_THAT(r.output, Catch::Matchers::Contains("was replaced while the run wrote it") ||
                           Catch::Matchers::Contains("cannot open " + staging.string()));
  CHECK(fs::is_empty(elsewhere));
  CHECK_FALSE(fs::is_symlink(out / "ex1-cylinder"));
}

TEST_CASE(
    "design refuses to write through a link at out/<case>, and dossier replaces the link and leaves its "
    "target alone") {
  temp_dir t;
  const auto out = t.path / "out";
  const auto elsewhere = t.path / "elsewhere";
  fs::create_directories(out);
  fs::create_directories(elsewhere);
  put(elsewhere / "keep.txt", "kept\n");
  fs::create_directory_symlink(elsewhere, out / "ex1-cylinder");
  const auto d = run({"design", example("ex1-cylinder.toml"), "--out", out.string()});
  INFO(d.output);
  CHECK(d.code == 3);
  CHECK_THAT(d.output,
             Catch::Matchers::Contains((out / "ex1-cylinder").string() + ": it is a symbolic link"));
  CHECK(snapshot(elsewhere) == std::map<std::string, std::string>{{"keep.txt", "kept\n"}});

  const auto x = run({"dossier", example("ex1-cylinder.toml"), "--out", out.string(), "--png-dpi", "30"});
  INFO(x.output);
  CHECK(x.code == 0);
  CHECK(fs::is_directory(fs::symlink_status(out / "ex1-cylinder")));
  CHECK(fs::exists(out / "ex1-cylinder" / "dossier.pdf"));
  CHECK(snapshot(elsewhere) == std::map<std::string, std::string>{{"keep.txt", "kept\n"}});
  CHECK(leftovers(out).empty());
}

TEST_CASE(
    "two dossier runs that create the same new folder at once both succeed, the later one's files in place") {
  temp_dir t;
  const auto out = t.path / "out";
  // Both hold their staging folders for 1.5 s before publishing: both find no folder when they
  // wrote, and both publish after the other has started.
  const std::vector<std::string> args{
      "dossier", example("ex1-cylinder.toml"), "--out", out.string(), "--png-dpi", "30"};
  process a(launch{args, {"HSTCAD_TEST_PAUSE_BEFORE_PUBLISH=1500"}});
  process b(launch{args, {"HSTCAD_TEST_PAUSE_BEFORE_PUBLISH=1500"}});
  a.start();
  b.start();
  const auto ra = a.wait();
  const auto rb = b.wait();
  INFO(ra.output << rb.output);
  CHECK(ra.code == 0);
  CHECK(rb.code == 0);
  CHECK(fs::exists(out / "ex1-cylinder" / "dossier.pdf"));
  CHECK(leftovers(out).empty());
}

TEST_CASE("a dossier whose old folder cannot be emptied warns and names the folder left behind") {
  // As root the child becomes nobody: it may write the output root but not the old dossier folder.
  if (::geteuid() != 0) {
    WARN("not tested: needs root to make a folder nobody may empty");
    return;
  }
  temp_dir t{"/tmp"};
  fs::permissions(t.path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  const auto bin = t.path / "hstcad";
  fs::copy_file(HSTCAD_BINARY, bin);
  fs::copy(HSTCAD_CATALOGUES, t.path / "catalogues", fs::copy_options::recursive);
  fs::copy(HSTCAD_TEMPLATES, t.path / "templates", fs::copy_options::recursive);
  const auto case_file = t.path / "ex1-cylinder.toml";
  fs::copy_file(example("ex1-cylinder.toml"), case_file);
  const auto out = t.path / "out";
  std::vector<std::string> args{"dossier",      case_file.string(),
                                "--out",        out.string(),
                                "--png-dpi",    "30",
                                "--catalogues", (t.path / "catalogues").string()};
  std::vector<std::string> env = sanitizer_env_readable_in(t.path);
  env.push_back("HSTCAD_TEMPLATES=" + (t.path / "templates").string());
  launch first{args, env};
  first.binary = bin.string();
  REQUIRE(run(first).code == 0);
  fs::permissions(out, fs::perms::all);
  const auto old = out / "ex1-cylinder";
  fs::permissions(old, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                           fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  launch l{args, env};
  l.binary = bin.string();
  l.as_nobody = true;
  l.must_be_unwritable = old.string();
  const auto r = run(l);
  if (r.could_not_set_up()) {
    WARN("not tested: " << r.output);
    return;
  }
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains("warning: wrote " + old.string() +
                                       ", but the previous contents could not be removed and are left in " +
                                       (out / ".ex1-cylinder.staging-").string()));
  CHECK(leftovers(out).size() == 1);
}
