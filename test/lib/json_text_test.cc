// Python-repr doubles and json.dumps text: exact round trips and the recordings' own spelling.
#include "lib/json_text.h"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace fullcycle::lib {
namespace {

TEST_CASE("doubles print like Python's repr", "[json]") {
  CHECK(FormatDouble(0.0) == "0.0");
  CHECK(FormatDouble(-0.0) == "-0.0");
  CHECK(FormatDouble(25.0) == "25.0");
  CHECK(FormatDouble(-1.0) == "-1.0");
  CHECK(FormatDouble(0.1) == "0.1");
  CHECK(FormatDouble(0.1 + 0.2) == "0.30000000000000004");
  CHECK(FormatDouble(156.61366331329003) == "156.61366331329003");
  CHECK(FormatDouble(0.0001) == "0.0001");
  CHECK(FormatDouble(0.00012345) == "0.00012345");
  CHECK(FormatDouble(5.307652770755733e-05) == "5.307652770755733e-05");
  CHECK(FormatDouble(1e-05) == "1e-05");
  CHECK(FormatDouble(1e15) == "1000000000000000.0");
  CHECK(FormatDouble(1234567890123456.7) == "1234567890123456.8");
  CHECK(FormatDouble(1e16) == "1e+16");
  CHECK(FormatDouble(-1.5e300) == "-1.5e+300");
  CHECK(FormatDouble(5e-324) == "5e-324");
  CHECK(FormatDouble(0.800000011920929) == "0.800000011920929");
  CHECK(FormatDouble(std::numeric_limits<double>::infinity()) == "Infinity");
  CHECK(FormatDouble(-std::numeric_limits<double>::infinity()) == "-Infinity");
  CHECK(FormatDouble(std::numeric_limits<double>::quiet_NaN()) == "NaN");
}

TEST_CASE("printed doubles parse back to the identical bits", "[json]") {
  std::mt19937_64 bits(12345);  // fixed seed: raw 64-bit patterns, every exponent
  for (int i = 0; i < 20000; ++i) {
    const double value = std::bit_cast<double>(bits());
    if (!std::isfinite(value)) continue;
    const std::string text = FormatDouble(value);
    const Json parsed = Json::parse(text);
    INFO(text);
    REQUIRE(parsed.is_number_float());
    REQUIRE(std::bit_cast<std::uint64_t>(parsed.get<double>()) ==
            std::bit_cast<std::uint64_t>(value));
  }
  const Json negative_zero = Json::parse(DumpJson(Json(-0.0)));
  CHECK(std::signbit(negative_zero.get<double>()));
}

TEST_CASE("JSON text uses json.dumps separators and keeps integers and key order", "[json]") {
  const Json value = {
      {"type", "step"},  {"t", 3},      {"obs", {{1.0, -0.25}}},         {"ok", true},
      {"none", nullptr}, {"s", "a\"b"}, {"big", 18446744073709551615ULL}};
  CHECK(DumpJson(value) ==
        "{\"type\": \"step\", \"t\": 3, \"obs\": [[1.0, -0.25]], \"ok\": true, \"none\": null, "
        "\"s\": \"a\\\"b\", \"big\": 18446744073709551615}");
  CHECK(DumpJson(Json::object()) == "{}");
  CHECK(DumpJson(Json::array()) == "[]");
}

}  // namespace
}  // namespace fullcycle::lib
