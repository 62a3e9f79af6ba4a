#include "record/csv_read.h"

#include "units/input_error.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace rc {

namespace {

std::vector<std::string> split(const std::string &line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

} // namespace

int CsvData::column(const std::string &name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  throw ScenarioError(fmt::format("{}: no column '{}'", path, name));
}

double CsvData::number(std::size_t row, int column) const {
  const std::string &text = rows[row][std::size_t(column)];
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception &) { // stod: not a number, or out of range
  }
  throw ScenarioError(fmt::format("{}:{}: column '{}': '{}' is not a number", path, lines[row],
                                  header[std::size_t(column)], text));
}

CsvData readCsv(const std::string &path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open", path));
  CsvData data;
  data.path = path;
  std::string line;
  int number = 1;
  for (; std::getline(in, line); ++number) {
    if (in.eof())
      throw ScenarioError(
          fmt::format("{}:{}: the last line has no line end: the file is cut short", path, number));
    if (number == 1) {
      data.header = split(line);
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> cells = split(line);
    if (cells.size() != data.header.size())
      throw ScenarioError(fmt::format("{}:{}: {} cells, the header has {}", path, number,
                                      cells.size(), data.header.size()));
    data.rows.push_back(std::move(cells));
    data.lines.push_back(number);
  }
  if (data.header.empty()) throw ScenarioError(fmt::format("{}: empty file", path));
  return data;
}

void expectRowCount(const CsvData &table, std::size_t expected, const std::string &source) {
  if (table.rows.size() != expected)
    throw ScenarioError(fmt::format("{}: {} rows, but {} says {}: the table is truncated or was "
                                    "changed since the run",
                                    table.path, table.rows.size(), source, expected));
}

} // namespace rc
