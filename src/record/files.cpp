#include "record/files.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace rc {

void writeFileAtomic(const std::string &path, const std::string &content) {
  const std::string temporary = path + ".tmp";
  // The failing call's reason (ENOSPC: "No space left on device"), and no
  // temporary file left behind: on a full disk it holds the space a failed
  // manifest needs.
  auto fail = [&](const char *what, int error) {
    std::remove(temporary.c_str());
    throw std::runtime_error(
        fmt::format("cannot write {}: {} {}: {}", path, what, temporary, std::strerror(error)));
  };
  std::FILE *out = std::fopen(temporary.c_str(), "wb");
  if (!out) fail("cannot create", errno);
  const bool written = std::fwrite(content.data(), 1, content.size(), out) == content.size();
  int error = written ? 0 : errno;
  if (std::fflush(out) != 0 && !error) error = errno;
  if (std::fclose(out) != 0 && !error) error = errno;
  if (error) fail("writing", error);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) fail("renaming", errno);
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
