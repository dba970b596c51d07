#include "imubench/app/csv.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "imubench/app/format.hpp"

namespace imubench::app {
namespace {

/// [decision] Rows are written into a buffer of this size, numbers straight into it (no string
/// growth a number), and the buffer is written out whenever a cell might not fit.
constexpr std::size_t kBufferBytes = 1 << 20;

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
                     std::vector<int> significant_digits)
    : path_(path), file_(path, std::ios::binary | std::ios::trunc),
      buffer_(std::make_unique_for_overwrite<char[]>(kBufferBytes)), columns_(columns.size()),
      digits_(std::move(significant_digits)) {
  digits_.resize(columns_, 0);
  if (!file_) throw std::runtime_error("cannot create " + path.string());
  for (const auto& name : columns) *this << std::string_view(name);
  endRow();
}

CsvWriter::~CsvWriter() {
  // the destructor must not throw; callers that care call close() themselves
  if (file_.is_open()) {
    flushBuffer();
    file_.close();
  }
}

char* CsvWriter::cell(std::size_t room) {
  if (used_ + 1 + room > kBufferBytes) flushBuffer();
  char* at = buffer_.get() + used_;
  if (cells_ > 0) *at++ = ',';
  ++cells_;
  return at;
}

CsvWriter& CsvWriter::operator<<(double x) {
  const int digits = cells_ < columns_ ? digits_[cells_] : 0;
  char* at = cell(kNumberRoom);
  char* end = digits > 0 ? writeSignificant(at, x, digits) : writeExact(at, x);
  used_ = static_cast<std::size_t>(end - buffer_.get());
  return *this;
}

CsvWriter& CsvWriter::operator<<(std::string_view text) {
  used_ = static_cast<std::size_t>(cell(0) - buffer_.get());
  while (!text.empty()) {  // in pieces if it does not fit
    if (used_ == kBufferBytes) flushBuffer();
    const std::size_t n = std::min(text.size(), kBufferBytes - used_);
    std::copy_n(text.data(), n, buffer_.get() + used_);
    used_ += n;
    text.remove_prefix(n);
  }
  return *this;
}

void CsvWriter::endRow() {
  if (cells_ != columns_) {
    throw std::logic_error(path_.string() + ": row has " + std::to_string(cells_) + " cells, header " +
                           std::to_string(columns_));
  }
  if (used_ + 1 > kBufferBytes) flushBuffer();
  buffer_[used_++] = '\n';
  cells_ = 0;
}

void CsvWriter::flushBuffer() {
  file_.write(buffer_.get(), static_cast<std::streamsize>(used_));
  used_ = 0;
}

void CsvWriter::close() {
  flushBuffer();
  file_.close();
  if (file_.fail()) throw std::runtime_error("failed writing " + path_.string());
}

std::size_t CsvTable::columnIndex(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::out_of_range("no column '" + std::string(name) + "'");
}

std::vector<double> CsvTable::numbers(std::string_view name) const {
  const std::size_t c = columnIndex(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& row : rows) {
    double x = 0.0;
    if (c >= row.size() || !parseDouble(row[c], x)) {
      throw std::runtime_error("column '" + std::string(name) + "': not a number");
    }
    out.push_back(x);
  }
  return out;
}

std::vector<std::string> CsvTable::texts(std::string_view name) const {
  const std::size_t c = columnIndex(name);
  std::vector<std::string> out;
  out.reserve(rows.size());
  for (const auto& row : rows) out.push_back(c < row.size() ? row[c] : std::string());
  return out;
}

CsvTable readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  CsvTable table;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + ": empty file");
  table.header = splitLine(line);
  while (std::getline(in, line)) {
    if (!line.empty()) table.rows.push_back(splitLine(line));
  }
  return table;
}

}  // namespace imubench::app
