// CSV (RFC 4180) files: written row by row and flushed, so an interrupted run keeps what it
// wrote; read record by record.
#pragma once

#include <cstdint>
#include <fstream>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace fullcycle::lib {

// `text` as a CSV cell: as is, or in double quotes (inner quotes doubled) when it holds a comma,
// a double quote or a line break.
std::string QuoteCsvCell(const std::string& text);

// Reads the next record of `in` into `cells` (quoted cells may hold commas, doubled quotes and
// line breaks; a trailing '\r' is dropped). False at the end of the input. Throws
// std::runtime_error on a quote left open at the end of the input.
bool ReadCsvRecord(std::istream& in, std::vector<std::string>& cells);

class CsvWriter {
 public:
  enum class Mode { kCreate, kAppend };
  // kCreate: creates (truncates) `path` and writes the header; kAppend: adds rows to a file
  // that has it. Throws std::runtime_error on failure.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns,
            Mode mode = Mode::kCreate);

  CsvWriter& Add(double value);  // shortest text that parses back to the same double
  CsvWriter& Add(std::int64_t value);
  CsvWriter& Add(bool value);                // 0 / 1
  CsvWriter& Add(const std::string& value);  // quoted where needed (QuoteCsvCell)
  CsvWriter& AddEmpty();
  // The value, or an empty cell (e.g. FSE of a run without a success).
  CsvWriter& Add(const std::optional<double>& value);
  CsvWriter& Add(const std::optional<std::int64_t>& value);
  // Ends the row (throws if it has the wrong number of cells) and flushes.
  void EndRow();

 private:
  void Cell(const std::string& text);

  std::string path_;
  std::ofstream out_;
  std::size_t columns_;
  std::size_t cells_ = 0;
  std::string row_;
};

}  // namespace fullcycle::lib
