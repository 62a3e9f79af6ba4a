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
  /// Column index of a header name; throws ScenarioError naming the file if absent.
  int column(const std::string &name) const;
  std::string path;
};

/// Reads a CSV written by CsvTable (no quoting). Throws ScenarioError with the
/// file and line for a missing file or a row of the wrong width.
CsvData readCsv(const std::string &path);

} // namespace rc
