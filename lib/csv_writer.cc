// Row-wise CSV output with exact, locale-independent numbers.
#include "lib/csv_writer.h"

#include <stdexcept>

#include "lib/json_text.h"

namespace fullcycle::lib {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), out_(path, std::ios::trunc), columns_(columns.size()) {
  if (!out_) throw std::runtime_error(path + ": cannot write");
  for (const std::string& column : columns) Cell(column);
  EndRow();
}

void CsvWriter::Cell(const std::string& text) {
  if (cells_ > 0) row_ += ',';
  row_ += text;
  ++cells_;
}

CsvWriter& CsvWriter::Add(double value) {
  Cell(FormatDouble(value));
  return *this;
}

CsvWriter& CsvWriter::Add(std::int64_t value) {
  Cell(std::to_string(value));
  return *this;
}

CsvWriter& CsvWriter::Add(bool value) {
  Cell(value ? "1" : "0");
  return *this;
}

CsvWriter& CsvWriter::Add(const std::string& value) {
  Cell(value);
  return *this;
}

CsvWriter& CsvWriter::AddEmpty() {
  Cell("");
  return *this;
}

void CsvWriter::EndRow() {
  if (cells_ != columns_) {
    throw std::logic_error(path_ + ": row with " + std::to_string(cells_) + " cells, expected " +
                           std::to_string(columns_));
  }
  out_ << row_ << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
  row_.clear();
  cells_ = 0;
}

}  // namespace fullcycle::lib
