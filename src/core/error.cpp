#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <tuple>

namespace hstcad {

std::string problem::message() const {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    out += fmt::format(":{}", where.line);
    if (where.column > 0) out += fmt::format(":{}", where.column);
  }
  out += ": ";
  if (!field.empty()) out += field + ": ";
  if (!value.empty()) out += value + ": ";
  out += rule;
  return out;
}

namespace {
std::string join_messages(const std::vector<problem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';
    out += p.message();
  }
  return out;
}
}  // namespace

input_error::input_error(std::vector<problem> problems)
    : std::runtime_error(join_messages(problems)), problems_(std::move(problems)) {}

void problem_list::add(location where, std::string field, std::string value, std::string rule) {
  problems_.push_back({std::move(where), std::move(field), std::move(value), std::move(rule)});
}

void problem_list::throw_if_any() const {
  if (problems_.empty()) return;
  auto sorted = problems_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const problem& a, const problem& b) {
    return std::tie(a.where.file, a.where.line, a.where.column) <
           std::tie(b.where.file, b.where.line, b.where.column);
  });
  throw input_error(std::move(sorted));
}

void throw_input(location where, std::string field, std::string value, std::string rule) {
  problem_list p;
  p.add(std::move(where), std::move(field), std::move(value), std::move(rule));
  p.throw_if_any();
  std::abort();  // unreachable: throw_if_any threw
}

void check_failed(const char* expr, const char* file, int line, const std::string& msg) {
  throw internal_error(fmt::format("{}:{}: check '{}' failed: {}", file, line, expr, msg), msg);
}

}  // namespace hstcad
