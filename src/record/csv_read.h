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
/// file and line for a missing file, a row of the wrong width, or a last line
/// without its line end (a file cut short).
CsvData readCsv(const std::string &path);

/// Throws ScenarioError naming the file unless the table has expected rows
/// (what `source`, e.g. "summary.json creep_rows", recorded when it was written).
void expectRowCount(const CsvData &table, std::size_t expected, const std::string &source);

} // namespace rc
