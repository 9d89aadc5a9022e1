// A small strict CSV reader for point files: a header row, then numbers. Errors name the file,
// the line and the column.
#pragma once

#include <string>
#include <vector>

namespace swarmform {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> line_of_row;               // 1-based line in the file
  int column(const std::string& name) const;  // -1 if absent
};

// Throws InputError(file, field, ...) on unreadable files or non-numeric cells; `field` is the
// scenario field that named the file.
CsvTable read_csv(const std::string& path, const std::string& field);

}  // namespace swarmform
