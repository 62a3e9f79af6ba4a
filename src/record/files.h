// Output files of a run. Every file is written to a temporary name and renamed,
// so a reader never sees half a file under its final name.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rc {

/// Writes content to path atomically (path.tmp, then rename). Throws
/// std::runtime_error naming path and the reason (e.g. "No space left on
/// device"); path.tmp is removed then, and path is as it was.
void writeFileAtomic(const std::string &path, const std::string &content);
void writeJson(const std::string &path, const nlohmann::json &value);

/// A CSV table with unit-suffixed headers (e.g. "force_N_per_m").
class CsvTable {
public:
  explicit CsvTable(std::vector<std::string> header);
  /// Starts a new row; add exactly one cell per header column.
  CsvTable &row();
  CsvTable &add(double value); ///< full precision (17 significant digits)
  CsvTable &add(long long value);
  CsvTable &add(int value) { return add((long long)value); }
  CsvTable &add(const std::string &value);
  std::string str() const;
  void write(const std::string &path) const { writeFileAtomic(path, str()); }

private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

} // namespace rc
