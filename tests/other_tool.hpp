// The CSV files tests/read_outputs.py parsed (another tool's reading of hstcad's outputs), held as
// that tool read them: a header and rows of text cells. The parse is compiled with optimisation
// (other_tool.cpp, target hstcad_test_support): a duty cycle's cycles.csv and prime_mover.csv are
// 120 000 rows, which nlohmann's parser at the tests' -O0 read in 9 s.
#pragma once

#include <cstddef>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hstcad::test {

/// One CSV file: its header and its cells, every row as long as the header (read_outputs.py
/// refuses a ragged row before it prints anything).
class csv_table {
 public:
  /// One row; valid while its table lives.
  class row {
   public:
    row() = default;
    row(const csv_table* table, std::size_t index) : table_(table), index_(index) {}
    /// The cell under `column`; a column the header does not have fails the test.
    [[nodiscard]] std::string_view operator[](std::string_view column) const;
    /// The cell under `column` as std::string.
    [[nodiscard]] std::string text(std::string_view column) const { return std::string((*this)[column]); }
    /// The cell under `column` as a double (std::stod's reading); an empty or non-numeric cell
    /// fails the test.
    [[nodiscard]] double number(std::string_view column) const;
    /// The row as "column=cell, …", for a failure message.
    [[nodiscard]] std::string dump() const;
    [[nodiscard]] bool valid() const { return table_ != nullptr; }

   private:
    const csv_table* table_ = nullptr;
    std::size_t index_ = 0;
  };

  /// A forward iterator over the rows, each dereferenced to a row by value.
  class iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = row;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = row;
    iterator() = default;
    iterator(const csv_table* t, std::size_t i) : t_(t), i_(i) {}
    row operator*() const { return {t_, i_}; }
    iterator& operator++() {
      ++i_;
      return *this;
    }
    iterator operator++(int) {
      iterator before = *this;
      ++i_;
      return before;
    }
    bool operator==(const iterator& o) const { return i_ == o.i_; }
    bool operator!=(const iterator& o) const { return i_ != o.i_; }

   private:
    const csv_table* t_ = nullptr;
    std::size_t i_ = 0;
  };

  [[nodiscard]] std::size_t size() const { return rows_; }
  [[nodiscard]] row operator[](std::size_t i) const;
  [[nodiscard]] iterator begin() const { return {this, 0}; }
  [[nodiscard]] iterator end() const { return {this, rows_}; }
  [[nodiscard]] const std::vector<std::string>& header() const { return header_; }

 private:
  friend std::map<std::string, csv_table> other_tool_tables(const std::string& json);
  std::vector<std::string> header_;
  std::size_t rows_ = 0;
  std::string cells_;                   ///< every cell's text, one after another
  std::vector<std::size_t> cell_ends_;  ///< where cell k ends in cells_ (row-major)
};

/// read_outputs.py's stdout, {file: {"header": [...], "rows": [[cell, ...], ...]}}: each CSV
/// file's table by its path. Output that is not of that shape fails the test.
std::map<std::string, csv_table> other_tool_tables(const std::string& json);

}  // namespace hstcad::test
