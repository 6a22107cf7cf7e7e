#pragma once
// The inverse of TableLayout: one table row (cells named by TableLayout's column names, e.g.
// "heel_position_m", "raw.spring_pot_adc", "latched_trips[3].value", "adaptive_estimates.length")
// back into the message as JSON, the shape cdr::decode gives with enums as numbers. Cells are
// read as cell_text() writes them; enums may also be their enumerator name, booleans true/false.
// Columns the header does not name keep their zero value (0, false, first enumerator, "").
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "talus/mcap/idl.hpp"

namespace talus::mcap {

class TableError : public std::runtime_error {
 public:
  // `column`: 0-based index of the offending column in the header.
  TableError(std::size_t column, const std::string& what) : std::runtime_error(what), column_(column) {}
  std::size_t column() const { return column_; }

 private:
  std::size_t column_;
};

class TableReader {
 public:
  // `header`: the column names in file order. Names starting with `skip_prefix` are ignored
  // (talus-export's "mcap." columns); any other name must be a column of TableLayout(root).
  // Throws TableError on an unknown or repeated name.
  TableReader(const idl::Type& root, const std::vector<std::string>& header, const std::string& skip_prefix = "mcap.");

  bool has_column(const std::string& name) const;
  // Throws TableError naming the cell's column and what is wrong with its text.
  nlohmann::json row(const std::vector<std::string>& cells) const;
  std::size_t width() const { return columns_.size(); }

 private:
  struct Step {
    enum Kind { Member, Index, Length } kind;
    std::string member;
    std::size_t index = 0;
    const idl::Type* element = nullptr;  // Index, Length: the element type of the array/sequence
  };
  struct Column {
    std::string name;
    bool skipped = false;
    std::vector<Step> path;
    const idl::Type* type = nullptr;  // the leaf's type (the sequence for a Length step)
    bool in_sequence = false;         // an element of a sequence: an empty cell means "absent"
  };
  Column resolve(const std::string& name, std::size_t index) const;

  const idl::Type& root_;
  std::vector<Column> columns_;
  std::map<std::string, std::size_t> by_name_;
  nlohmann::json zero_;
};

// The message of type `t` with every member at its zero value, as JSON.
nlohmann::json zero_json(const idl::Type& t);

// A line of CSV split into cells: commas separate, a cell in double quotes may hold commas and
// "" for a quote (RFC 4180, one line), blanks around cells are dropped.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace talus::mcap
