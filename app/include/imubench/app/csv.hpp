#pragma once
// CSV files of a run (design.md "File formats"): a header row, then one sample a line, every
// number in its shortest round-trip form or, in the columns given a precision, with that many
// significant digits (format.hpp). Writing buffers whole chunks; any I/O failure throws.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace imubench::app {

class CsvWriter {
 public:
  /// Creates (truncates) path and writes the header row. Throws std::runtime_error on failure.
  /// significant_digits[i] > 0 writes the numbers of column i with that many significant digits;
  /// 0, or a column past its end, the shortest round-trip text.
  CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
            std::vector<int> significant_digits = {});
  ~CsvWriter();

  CsvWriter& operator<<(double x);
  CsvWriter& operator<<(std::string_view text);
  /// Ends the current row; checks that it had one cell per column.
  void endRow();
  /// Flushes and closes; throws if anything failed. Called by the destructor if not done before.
  void close();

 private:
  /// Where the next cell's text goes, after its separator, with `room` bytes free there.
  char* cell(std::size_t room);
  void flushBuffer();

  std::filesystem::path path_;
  std::ofstream file_;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0;  ///< bytes of buffer_ not yet written out
  std::size_t columns_;
  std::vector<int> digits_;  ///< per column, 0: shortest round-trip
  std::size_t cells_ = 0;
};

/// A CSV file read back: header names and every cell as text (for tests and replays).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Index of a column by name; throws std::out_of_range if there is none.
  std::size_t columnIndex(std::string_view name) const;
  /// One column parsed as doubles ("nan" allowed).
  std::vector<double> numbers(std::string_view name) const;
  /// One column as text.
  std::vector<std::string> texts(std::string_view name) const;
};

/// Reads a comma-separated file with a header row (no quoting). Throws std::runtime_error.
CsvTable readCsv(const std::filesystem::path& path);

}  // namespace imubench::app
