#pragma once
// Small numeric CSV tables: a header line of column names, '#' comment lines, numbers.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace granflow::app {

struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;  ///< source line of each row (1-based)
  std::vector<std::string> comments;  ///< the '#' lines, without the '#' and surrounding blanks

  /// Column index, or -1.
  int column(std::string_view name) const;
  /// "file:line" of row i.
  std::string where(std::size_t row) const;
};

/// Reads a CSV whose header must contain `required` (any order; `optional` may appear; other
/// columns are an error). Every cell must be a finite number, except that the columns in
/// `unknownAllowed` may hold NaN or inf: estimates granflow writes as unknown or unbounded
/// (an error bar of too few samples, or of a parameter a fit could not constrain).
/// Throws InputError with file, line and reason.
CsvTable readCsv(const std::filesystem::path& file, const std::vector<std::string>& required,
                 const std::vector<std::string>& optional = {}, const std::vector<std::string>& unknownAllowed = {});

/// Builds CSV text: '# ' comment lines, a header, rows at full precision.
class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> columns);
  void comment(const std::string& line);
  void row(const std::vector<double>& values);
  std::string str() const;

 private:
  std::vector<std::string> comments_, columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace granflow::app
