// The typed YAML field reader on a small struct: conversions, nesting, valid-key lists, writing.
#include "lib/yaml_fields.h"

#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace fullcycle::lib {
namespace {

struct Inner {
  double rate = 0.5;  // [1/s]
};

struct Demo {
  int count = 1;
  std::uint64_t seed = 7;
  bool enabled = false;
  std::string name = "demo";
  std::optional<int> limit;
  std::vector<double> weights = {1.0};
  std::array<int, 2> range = {0, 1};
  Inner inner;
};

FieldTable<Demo> DemoTable() {
  FieldTable<Inner> inner;
  inner.Add("rate", &Inner::rate, {"[1/s] a rate", Above(0)});
  FieldTable<Demo> table;
  table.Add("count", &Demo::count, {"a count", Range(-10, 10)})
      .Add("seed", &Demo::seed, {"a seed"})
      .Add("enabled", &Demo::enabled, {"on or off"})
      .Add("name", &Demo::name, {"a name"})
      .Add("limit", &Demo::limit, {"a limit", AtLeast(0).Given("below count")})
      .Add("weights", &Demo::weights, {"weights", Finite()})
      .Add("range", &Demo::range, {"a range", Rule("low < high")})
      .AddSection("inner", &Demo::inner, inner);
  return table;
}

Demo ReadDemo(const std::string& yaml) {
  Demo demo;
  DemoTable().Read(YAML::Load(yaml), YamlPath("demo.yaml", "demo"), demo);
  return demo;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    ReadDemo(yaml);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("fields read typed values and keep defaults for absent keys", "[config]") {
  const Demo demo = ReadDemo(
      "count: -3\nseed: 18446744073709551615\nenabled: true\nname: \"12\"\nlimit: 4\n"
      "weights: [0.25, 2, -1e-3]\nrange: [2, 5]\ninner: {rate: 3}\n");
  CHECK(demo.count == -3);
  CHECK(demo.seed == std::numeric_limits<std::uint64_t>::max());
  CHECK(demo.enabled);
  CHECK(demo.name == "12");
  CHECK(demo.limit == 4);
  CHECK(demo.weights == std::vector<double>{0.25, 2.0, -1e-3});
  CHECK(demo.range == std::array<int, 2>{2, 5});
  CHECK(demo.inner.rate == 3.0);
  const Demo defaults = ReadDemo("{}");
  CHECK(defaults.count == 1);
  CHECK(defaults.inner.rate == 0.5);
  CHECK(ReadDemo("limit: ~").limit == std::nullopt);
}

TEST_CASE("the table's keys are the valid keys, and errors carry the path", "[config]") {
  CHECK(DemoTable().Keys() == std::vector<std::string>{"count", "seed", "enabled", "name", "limit",
                                                       "weights", "range", "inner"});
  CHECK(ErrorOf("cuont: 2") ==
        "demo.yaml: demo.cuont: unknown key; valid keys: count, seed, enabled, name, limit, "
        "weights, range, inner");
  CHECK(ErrorOf("inner: {rat: 2}") == "demo.yaml: demo.inner.rat: unknown key; valid keys: rate");
  CHECK(ErrorOf("seed: -1") ==
        "demo.yaml: demo.seed: must be a non-negative integer in [0, 18446744073709551615], "
        "got -1");
  CHECK(ErrorOf("count: 1.0") == "demo.yaml: demo.count: expected an integer, got 1.0");
  CHECK(ErrorOf("count: true") == "demo.yaml: demo.count: expected an integer, got true");
  CHECK(ErrorOf("enabled: yes") ==
        "demo.yaml: demo.enabled: expected a boolean (true or false), got yes");
  CHECK(ErrorOf("name: [a]") == "demo.yaml: demo.name: expected a string, got a list");
  CHECK(ErrorOf("weights: [1, nan]") == "demo.yaml: demo.weights[1]: expected a number, got nan");
  CHECK(ErrorOf("weights: [1, 0x10]") == "demo.yaml: demo.weights[1]: expected a number, got 0x10");
  CHECK(ErrorOf("range: [1, 2, 3]") == "demo.yaml: demo.range: expected a list of 2 values, got 3");
}

TEST_CASE("the table documents each key: type, default, allowed values, meaning", "[config]") {
  Demo defaults;
  defaults.name = "";
  const std::vector<KeyRow> rows = DemoTable().Rows(defaults);
  std::vector<std::string> lines;
  for (const KeyRow& row : rows) {
    lines.push_back(row.key + " | " + row.type + " | " + row.default_text + " | " +
                    AllowedText(row) + " | " + row.meaning);
  }
  CHECK(lines == std::vector<std::string>{
                     "count | integer | 1 | [-10, 10] | a count",
                     "seed | integer | 7 |  | a seed",
                     "enabled | boolean | false |  | on or off",
                     "name | string | \"\" |  | a name",
                     "limit | integer or null | null | >= 0; below count | a limit",
                     "weights | list of numbers | [1] | finite | weights",
                     "range | list of 2 integers | [0, 1] | low < high | a range",
                     "inner.rate | number | 0.5 | > 0 | [1/s] a rate",
                 });
  CHECK(rows[4].allowed.conditional);
  CHECK_FALSE(rows[0].allowed.conditional);
}

TEST_CASE("written values read back to the same struct", "[config]") {
  Demo demo;
  demo.count = 42;
  demo.limit = 3;
  demo.weights = {0.1, 1.0 / 3.0, 5e-324};
  demo.inner.rate = 1e300;
  const FieldTable<Demo> table = DemoTable();
  const Json written = table.Write(demo);
  CHECK(written.dump() ==
        "{\"count\":42,\"seed\":7,\"enabled\":false,\"name\":\"demo\",\"limit\":3,"
        "\"weights\":[0.1,0.3333333333333333,5e-324],\"range\":[0,1],\"inner\":{\"rate\":1e+300}}");
  Demo back;
  back.count = 0;
  back.weights.clear();
  table.Read(JsonToYaml(written), YamlPath("demo.json", "demo"), back);
  CHECK(table.Write(back) == written);
  table.Read(YAML::Load(JsonToYamlText(written)), YamlPath("demo.yaml", "demo"), back);
  CHECK(table.Write(back) == written);
}

}  // namespace
}  // namespace fullcycle::lib
