// The error types hstcad throws for problems a user can fix, each mapped to one exit code.
//
// Bad input (a malformed case file, a wrong unit, a catalogue row that breaks a rule) is an
// `input_error` (exit 1) and carries every problem found in the file, each with its location,
// field, value and the rule it broke, so a user fixes them in one go. A design task that no
// catalogue entry can satisfy is an `infeasible_error` (exit 2). A result that cannot be
// written is an `output_error` (exit 3). Programmer errors are not these: they are checked
// with HSTCAD_CHECK, which throws an internal_error (exit 4).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hstcad {

/// Where in a file a value stands; line and column are 1-based, 0 when unknown.
struct location {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One violated rule of one value: "file:line:column: field: value: rule".
struct problem {
  location where;
  std::string field;  ///< e.g. "load.velocity" or, in a catalogue, the column name
  std::string value;  ///< the offending value as written (may be empty for a missing key)
  std::string rule;   ///< the rule it broke, as a sentence fragment

  /// The one-line message, e.g. `case.toml:12:9: load.velocity: "0.15": a bare number ...`.
  std::string message() const;
};

/// Bad user input: one or more problems, exit code 1.
class input_error : public std::runtime_error {
 public:
  explicit input_error(std::vector<problem> problems);
  const std::vector<problem>& problems() const { return problems_; }

 private:
  std::vector<problem> problems_;
};

/// Collects problems while a file is read and throws them together.
class problem_list {
 public:
  void add(location where, std::string field, std::string value, std::string rule);
  bool empty() const { return problems_.empty(); }
  std::size_t size() const { return problems_.size(); }
  /// Throws input_error if any problem was added, the problems ordered by file, line and column.
  void throw_if_any() const;

 private:
  std::vector<problem> problems_;
};

/// No catalogue entry satisfies a design rule: exit code 2.
class infeasible_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file or directory cannot be written: exit code 3.
class output_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A programmer's assumption that did not hold (HSTCAD_CHECK): exit code 4.
class internal_error : public std::logic_error {
 public:
  using std::logic_error::logic_error;
  /// `what` is the whole report (source file, line, the check); `reason` only the check's
  /// message, for a caller that turns the failure into an input error a user reads.
  internal_error(const std::string& what, std::string reason)
      : std::logic_error(what), reason_(std::move(reason)) {}
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string reason_;
};

/// Exit codes of the hstcad executable.
enum class exit_code : int { ok = 0, bad_input = 1, infeasible = 2, output = 3, internal = 4 };

/// Throws an input_error with one problem.
[[noreturn]] void throw_input(location where, std::string field, std::string value, std::string rule);

[[noreturn]] void check_failed(const char* expr, const char* file, int line, const std::string& msg);

}  // namespace hstcad

/// An always-on check of a programmer's assumption (a wrong matrix size, an impossible state).
#define HSTCAD_CHECK(cond, msg)                                            \
  do {                                                                     \
    if (!(cond)) ::hstcad::check_failed(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
