#include "granflow/app/CsvTable.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "granflow/app/InputError.hpp"

namespace granflow::app {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::string CsvTable::where(std::size_t row) const {
  return file.string() + ":" + std::to_string(lines.at(row));
}

CsvTable readCsv(const std::filesystem::path& file, const std::vector<std::string>& required,
                 const std::vector<std::string>& optional, const std::vector<std::string>& unknownAllowed) {
  requireRegularFile(file, "table");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open");
  CsvTable t;
  t.file = file;
  std::string line;
  int lineNo = 0;
  bool haveHeader = false;
  while (std::getline(in, line)) {
    ++lineNo;
    const std::string s = trim(line);
    if (!s.empty() && s[0] == '#') t.comments.push_back(trim(s.substr(1)));
    if (s.empty() || s[0] == '#') continue;
    const std::string here = file.string() + ":" + std::to_string(lineNo);
    auto cells = split(s);
    if (!haveHeader) {
      t.columns = cells;
      for (const auto& c : t.columns) {
        if (std::find(required.begin(), required.end(), c) == required.end() &&
            std::find(optional.begin(), optional.end(), c) == optional.end()) {
          std::string allowed;
          for (const auto& r : required) allowed += (allowed.empty() ? "" : ",") + r;
          for (const auto& o : optional) allowed += "," + o;
          throw InputError(here + ": unknown column '" + printable(c) + "' (allowed: " + allowed + ")");
        }
        if (std::count(t.columns.begin(), t.columns.end(), c) > 1)
          throw InputError(here + ": column '" + printable(c) + "' appears twice");
      }
      for (const auto& r : required)
        if (t.column(r) < 0) throw InputError(here + ": missing column '" + r + "'");
      haveHeader = true;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(here + ": " + std::to_string(cells.size()) + " fields, header has " +
                       std::to_string(t.columns.size()));
    std::vector<double> row;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      double v = 0.0;
      const char* b = cells[i].data();
      const char* e = b + cells[i].size();
      const auto res = std::from_chars(b, e, v);
      if (cells[i].empty() || res.ec != std::errc() || res.ptr != e)
        throw InputError(here + ": column '" + t.columns[i] + "': '" + printable(cells[i]) + "' is not a number");
      if (!std::isfinite(v) &&
          std::find(unknownAllowed.begin(), unknownAllowed.end(), t.columns[i]) == unknownAllowed.end())
        throw InputError(here + ": column '" + t.columns[i] + "' is " + cells[i] + " (must be finite)");
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
    t.lines.push_back(lineNo);
  }
  if (!haveHeader) throw InputError(file.string() + ": empty file (no header line)");
  if (t.rows.empty()) throw InputError(file.string() + ": header but no data rows");
  return t;
}

CsvWriter::CsvWriter(std::vector<std::string> columns) : columns_(std::move(columns)) {}

void CsvWriter::comment(const std::string& line) {
  std::istringstream in(line);
  std::string l;
  while (std::getline(in, l)) comments_.push_back(l);
}

void CsvWriter::row(const std::vector<double>& values) { rows_.push_back(values); }

std::string CsvWriter::str() const {
  std::ostringstream out;
  for (const auto& c : comments_) out << "# " << c << "\n";
  for (std::size_t i = 0; i < columns_.size(); ++i) out << (i ? "," : "") << columns_[i];
  out << "\n" << std::setprecision(10);
  for (const auto& r : rows_) {
    for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "," : "") << r[i];
    out << "\n";
  }
  return out.str();
}

}  // namespace granflow::app
