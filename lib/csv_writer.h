// A CSV file written row by row and flushed, so an interrupted run keeps what it wrote.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace fullcycle::lib {

class CsvWriter {
 public:
  // Creates (truncates) `path` and writes the header. Throws std::runtime_error on failure.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);

  CsvWriter& Add(double value);  // shortest text that parses back to the same double
  CsvWriter& Add(std::int64_t value);
  CsvWriter& Add(bool value);                // 0 / 1
  CsvWriter& Add(const std::string& value);  // written as is (no commas or quotes expected)
  CsvWriter& AddEmpty();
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
