#include "csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "swarmform/error.hpp"

namespace swarmform {

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

static std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

static std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

CsvTable read_csv(const std::string& path, const std::string& field) {
  std::ifstream in(path);
  if (!in) throw InputError(path, field, "cannot open the file");
  CsvTable table;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    auto cells = split(line);
    if (table.header.empty()) {
      table.header = cells;
      continue;
    }
    if (cells.size() != table.header.size())
      throw InputError(path, field,
                       fmt::format("line {}: {} cells, but the header has {}", line_no,
                                   cells.size(), table.header.size()));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[c].size() || !std::isfinite(v))
        throw InputError(path, field,
                         fmt::format("line {}, column '{}': '{}' is not a finite number", line_no,
                                     table.header[c], cells[c]));
      row.push_back(v);
    }
    table.rows.push_back(std::move(row));
    table.line_of_row.push_back(line_no);
  }
  if (table.header.empty()) throw InputError(path, field, "the file is empty (no header row)");
  return table;
}

}  // namespace swarmform
