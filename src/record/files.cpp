#include "record/files.h"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace rc {

void writeFileAtomic(const std::string &path, const std::string &content) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", temporary));
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", temporary));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}'", temporary, path));
}

void writeJson(const std::string &path, const nlohmann::json &value) {
  writeFileAtomic(path, value.dump(2) + "\n");
}

CsvTable::CsvTable(std::vector<std::string> header) : header_(std::move(header)) {}

CsvTable &CsvTable::row() {
  rows_.emplace_back();
  return *this;
}

CsvTable &CsvTable::add(double value) {
  rows_.back().push_back(fmt::format("{:.17g}", value));
  return *this;
}

CsvTable &CsvTable::add(long long value) {
  rows_.back().push_back(fmt::format("{}", value));
  return *this;
}

CsvTable &CsvTable::add(const std::string &value) {
  rows_.back().push_back(value);
  return *this;
}

std::string csvCell(const std::string &text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string CsvTable::str() const {
  auto joinLine = [](const std::vector<std::string> &cells) {
    std::string line;
    for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
    return line + "\n";
  };
  std::string text = joinLine(header_);
  for (const auto &row : rows_) {
    if (row.size() != header_.size())
      throw std::logic_error("CSV row has a different number of cells than the header");
    text += joinLine(row);
  }
  return text;
}

} // namespace rc
