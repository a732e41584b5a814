// Row-wise CSV output with exact, locale-independent numbers, and RFC 4180 records read back.
#include "lib/csv.h"

#include <stdexcept>

#include "lib/json_text.h"

namespace fullcycle::lib {

std::string QuoteCsvCell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

bool ReadCsvRecord(std::istream& in, std::vector<std::string>& cells) {
  cells.clear();
  std::string line;
  if (!std::getline(in, line)) return false;
  std::string cell;
  bool quoted = false;  // inside a quoted cell
  for (;;) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c != '"') {
          cell += c;
        } else if (i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        cells.push_back(cell);
        cell.clear();
      } else if (!(c == '\r' && i + 1 == line.size())) {
        cell += c;
      }
    }
    if (!quoted) break;
    // A line break inside a quoted cell: the record goes on on the next line.
    if (!std::getline(in, line)) throw std::runtime_error("CSV: a quoted cell is not closed");
    cell += '\n';
  }
  cells.push_back(cell);
  return true;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, Mode mode)
    : path_(path),
      out_(path, mode == Mode::kAppend ? std::ios::app : std::ios::trunc),
      columns_(columns.size()) {
  if (!out_) throw std::runtime_error(path + ": cannot write");
  if (mode == Mode::kAppend) return;
  for (const std::string& column : columns) Cell(QuoteCsvCell(column));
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
  Cell(QuoteCsvCell(value));
  return *this;
}

CsvWriter& CsvWriter::Add(const std::optional<double>& value) {
  return value ? Add(*value) : AddEmpty();
}

CsvWriter& CsvWriter::Add(const std::optional<std::int64_t>& value) {
  return value ? Add(*value) : AddEmpty();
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
