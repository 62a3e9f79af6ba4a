// Reading back the CSV tables a run wrote (for `rockcreep analyze`).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace rc {

/// A CSV table: header names and rows of cells (strings).
struct CsvData {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines; ///< file line of each row, for messages
  /// Column index of a header name; throws ScenarioError naming the file if absent.
  int column(const std::string &name) const;
  /// The cell as a number; throws ScenarioError naming the file, line and
  /// column if it is not one.
  double number(std::size_t row, int column) const;
  std::string path;
};

/// Reads a CSV written by CsvTable (no quoting). Throws ScenarioError with the
/// file and line for a missing file or a row of the wrong width.
CsvData readCsv(const std::string &path);

} // namespace rc
