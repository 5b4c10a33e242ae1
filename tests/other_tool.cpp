// The reading of read_outputs.py's JSON into csv_table (other_tool.hpp), compiled with
// optimisation for every test (tests/CMakeLists.txt, hstcad_test_support).
#include "other_tool.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace hstcad::test {

std::string_view csv_table::row::operator[](std::string_view column) const {
  const auto& h = table_->header_;
  for (std::size_t c = 0; c < h.size(); ++c) {
    if (h[c] != column) continue;
    const std::size_t k = index_ * h.size() + c;
    const std::size_t begin = k == 0 ? 0 : table_->cell_ends_[k - 1];
    return std::string_view(table_->cells_).substr(begin, table_->cell_ends_[k] - begin);
  }
  FAIL("the CSV file has no column " << column);
  return {};
}

double csv_table::row::number(std::string_view column) const {
  const std::string cell((*this)[column]);
  char* end = nullptr;
  const double x = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size())
    FAIL("column " << column << ": \"" << cell << "\" is not a number");
  return x;
}

std::string csv_table::row::dump() const {
  std::string out;
  for (const auto& c : table_->header_) {
    if (!out.empty()) out += ", ";
    out += c + "=" + std::string((*this)[c]);
  }
  return out;
}

csv_table::row csv_table::operator[](std::size_t i) const {
  if (i >= rows_) FAIL("row " << i << " of a CSV file of " << rows_ << " rows");
  return {this, i};
}

std::map<std::string, csv_table> other_tool_tables(const std::string& json) {
  std::map<std::string, csv_table> tables;
  const auto j = nlohmann::json::parse(json);
  for (const auto& [path, file] : j.items()) {
    csv_table t;
    t.header_ = file.at("header").get<std::vector<std::string>>();
    const auto& rows = file.at("rows");
    t.rows_ = rows.size();
    t.cell_ends_.reserve(t.rows_ * t.header_.size());
    for (const auto& r : rows) {
      if (r.size() != t.header_.size())
        FAIL(path << ": a row of " << r.size() << " cells under a header of " << t.header_.size());
      for (const auto& cell : r) {
        t.cells_ += cell.get_ref<const std::string&>();
        t.cell_ends_.push_back(t.cells_.size());
      }
    }
    tables.emplace(path, std::move(t));
  }
  return tables;
}

}  // namespace hstcad::test
