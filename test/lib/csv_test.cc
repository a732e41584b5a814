// CSV cells with commas, quotes and line breaks survive writing and reading back.
#include "lib/csv.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "test/lib/temp_dir.h"

namespace fullcycle::lib {
namespace {

TEST_CASE("plain cells are written as they are, others quoted", "[csv]") {
  CHECK(QuoteCsvCell("runs/dqn_seed0") == "runs/dqn_seed0");
  CHECK(QuoteCsvCell("") == "");
  CHECK(QuoteCsvCell("a,b") == "\"a,b\"");
  CHECK(QuoteCsvCell("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(QuoteCsvCell("two\nlines") == "\"two\nlines\"");
}

TEST_CASE("written rows read back cell for cell", "[csv]") {
  testing::TempDir dir;
  const std::string path = dir.File("t.csv");
  const std::vector<std::string> header = {"dir", "name", "value"};
  const std::vector<std::vector<std::string>> rows = {
      {"runs/a,b", "plain", ""},
      {"\"quoted\"", "x,\"y\",z", "line\nbreak"},
      {"", "", "last,"},
  };
  {
    CsvWriter csv(path, header);
    for (const auto& row : rows) {
      for (const std::string& cell : row) csv.Add(cell);
      csv.EndRow();
    }
  }
  std::ifstream in(path);
  std::vector<std::string> cells;
  REQUIRE(ReadCsvRecord(in, cells));
  CHECK(cells == header);
  for (const auto& row : rows) {
    REQUIRE(ReadCsvRecord(in, cells));
    CHECK(cells == row);
  }
  CHECK_FALSE(ReadCsvRecord(in, cells));
}

TEST_CASE("records: empty cells, CRLF line ends, an unclosed quote", "[csv]") {
  std::istringstream in("a,,b,\r\n\"c\r\nd\",e\r\n");
  std::vector<std::string> cells;
  REQUIRE(ReadCsvRecord(in, cells));
  CHECK(cells == std::vector<std::string>{"a", "", "b", ""});
  REQUIRE(ReadCsvRecord(in, cells));
  CHECK(cells == std::vector<std::string>{"c\r\nd", "e"});
  std::istringstream open_quote("a,\"b\nc\n");
  CHECK_THROWS_AS(ReadCsvRecord(open_quote, cells), std::runtime_error);
}

}  // namespace
}  // namespace fullcycle::lib
