// Trajectory files: the golden recordings parse, re-serialise byte for byte, compare exactly,
// and the writer never leaves a partial file.
#include "lib/trajectory_file.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "golden_files.h"
#include "lib/trajectory_compare.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

using testing::GoldenFile;
using testing::GoldenFiles;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST_CASE("every golden record re-serialises to its exact line", "[trajectory]") {
  const auto files = GoldenFiles();
  REQUIRE(files.size() >= 20);
  for (const auto& path : files) {
    INFO(path);
    const TrajectoryFile file = ReadTrajectoryFile(path);
    const auto lines = Lines(path);
    REQUIRE(lines.size() == file.records.size() + 1);
    for (std::size_t i = 0; i < file.records.size(); ++i) {
      INFO("line " << i + 2);
      REQUIRE(DumpJson(RecordToJson(file.records[i])) == lines[i + 1]);
    }
  }
}

TEST_CASE("replay blocks of the golden files", "[trajectory]") {
  const TrajectoryFile multi = ReadTrajectoryFile(GoldenFile("paper_multi_s0.jsonl"));
  CHECK(multi.replay.env.preset == "highway-v0");
  CHECK(multi.replay.env.config.lanes_count == 5);
  CHECK(multi.replay.env.config.vehicles_count == 19);
  CHECK(multi.replay.env.config.simulation_frequency == 10);
  CHECK(multi.replay.env.config.reward_speed_range == std::array<double, 2>{20.0, 32.0});
  CHECK(multi.replay.seed == 0);
  CHECK(multi.replay.episodes == 3);
  CHECK(multi.replay.steps == 40);
  CHECK_FALSE(multi.replay.continue_after_done);
  CHECK(multi.replay.actions.size() == 54);
  CHECK(multi.records.size() == 3 + 54);
  const TrajectoryFile fast = ReadTrajectoryFile(GoldenFile("fast_s1.jsonl"));
  CHECK(fast.replay.env.preset == "highway-fast-v0");
  CHECK(fast.replay.seed == 1);
  CHECK_FALSE(fast.replay.env.config.traffic_collisions);
  CHECK(StepsToTruncation(fast.replay.env.config) == 30);
  const Json reset = Json::parse(Lines(GoldenFile("fast_s1.jsonl"))[1]);
  const Json& rng = reset["rng_state_after_reset"];
  CHECK(fast.records.front().rng_state.state ==
        env::Uint128FromString(rng["state"]["state"].get<std::string>()));
  CHECK(fast.records.front().rng_state.inc ==
        env::Uint128FromString(rng["state"]["inc"].get<std::string>()));
  CHECK(std::to_string(fast.records.front().rng_state.uinteger) == rng["uinteger"]);
}

TEST_CASE("each golden header's full highway-env config reads as its replay env", "[trajectory]") {
  for (const auto& path : GoldenFiles()) {
    INFO(path);
    const TrajectoryFile file = ReadTrajectoryFile(path);
    const EnvSection full =
        ReadEnvSection(JsonToYaml(file.header["config"]), path, file.replay.env.preset);
    CHECK(EnvSectionToJson(full) == EnvSectionToJson(file.replay.env));
  }
}

TEST_CASE("the comparator reports the first difference with its path", "[trajectory]") {
  const std::string path = GoldenFile("paper_s3.jsonl");
  const std::vector<TrajectoryRecord> golden = ReadTrajectoryFile(path).records;
  CHECK_FALSE(CompareRecords(golden, golden).has_value());

  std::vector<TrajectoryRecord> changed = golden;
  const double x = changed[5].others[3].x;
  changed[5].others[3].x = std::nextafter(x, 1e9);
  changed[7].reward = 0.0;  // a later difference is not the first
  auto mismatch = CompareRecords(golden, changed);
  REQUIRE(mismatch.has_value());
  CHECK(mismatch->record_index == 5);
  CHECK(mismatch->path == "others[3].x");
  char expected[40];
  std::snprintf(expected, sizeof(expected), "%.17g", x);
  CHECK(mismatch->expected == expected);
  CHECK(mismatch->actual != mismatch->expected);
  CHECK_THAT(FormatMismatch(*mismatch, path),
             StartsWith(path +
                        ": record 5 (line 7; step, episode 0, t 5): others[3].x: "
                        "expected " +
                        expected + ", actual "));

  changed = golden;
  changed[0].rng_state.has_uint32 = !changed[0].rng_state.has_uint32;
  mismatch = CompareRecords(golden, changed);
  REQUIRE(mismatch.has_value());
  CHECK(mismatch->path == "rng_state_after_reset.has_uint32");

  changed = golden;
  changed[2].obs[1][3] = -changed[2].obs[1][3];
  if (changed[2].obs[1][3] == 0.0) changed[2].obs[1][3] = -0.0;  // the sign bit counts
  mismatch = CompareRecords(golden, changed);
  REQUIRE(mismatch.has_value());
  CHECK(mismatch->path == "obs[1][3]");

  changed = golden;
  changed[4].others.pop_back();
  CHECK(CompareRecords(golden, changed)->path == "others");

  changed = golden;
  changed.pop_back();
  mismatch = CompareRecords(golden, changed);
  REQUIRE(mismatch.has_value());
  CHECK(mismatch->record_index == golden.size() - 1);
  CHECK_THAT(FormatMismatch(*mismatch, path),
             Contains("record count: expected 41 records, actual 40 records"));
}

TEST_CASE("the writer commits atomically", "[trajectory]") {
  const testing::TempDir dir;
  const TrajectoryFile golden = ReadTrajectoryFile(GoldenFile("fast_s0.jsonl"));
  const std::string out = dir.File("out.jsonl");
  {
    TrajectoryWriter writer(out);
    writer.WriteHeader(golden.replay);
    writer.Write(golden.records.front());
  }  // not committed: nothing is left behind
  CHECK(std::filesystem::is_empty(std::filesystem::path(out).parent_path()));
  {
    TrajectoryWriter writer(out);
    writer.WriteHeader(golden.replay);
    for (const auto& record : golden.records) writer.Write(record);
    writer.Commit();
  }
  const TrajectoryFile back = ReadTrajectoryFile(out);
  CHECK_FALSE(CompareRecords(golden.records, back.records).has_value());
  CHECK(EnvSectionToJson(back.replay.env) == EnvSectionToJson(golden.replay.env));
  CHECK(back.replay.actions == golden.replay.actions);
  CHECK(back.header["env_id"] == "highway-fast-v0");
  CHECK_THROWS_AS(TrajectoryWriter(dir.File("no/such/dir/out.jsonl")), TrajectoryFileError);
}

TEST_CASE("malformed trajectory files are rejected with file and line", "[trajectory]") {
  const testing::TempDir dir;
  CHECK_THROWS_WITH(ReadTrajectoryFile(dir.File("none.jsonl")),
                    dir.File("none.jsonl") + ": cannot open the file");
  const auto lines = Lines(GoldenFile("fast_s0.jsonl"));
  const auto write = [&](const std::string& name, const std::vector<std::string>& text) {
    std::ofstream out(dir.File(name));
    for (const auto& line : text) out << line << "\n";
    return dir.File(name);
  };
  const std::string no_header = write("a.jsonl", {lines[1]});
  CHECK_THROWS_WITH(ReadTrajectoryFile(no_header),
                    no_header + ":1: expected the header record first");
  const std::string truncated = write("b.jsonl", {lines[0], lines[1], lines[2].substr(0, 50)});
  CHECK_THROWS_WITH(ReadTrajectoryFile(truncated), StartsWith(truncated + ":3: not JSON: "));
  std::string no_speed = lines[2];
  no_speed.replace(no_speed.find("\"speed\""), 7, "\"sped\"");
  const std::string missing = write("c.jsonl", {lines[0], no_speed});
  CHECK_THROWS_WITH(ReadTrajectoryFile(missing), missing + ":2: info.speed: missing");
  std::string bad_lanes = lines[0];
  bad_lanes.replace(bad_lanes.rfind("\"lanes_count\": 3"), 16, "\"lanes_count\": 0");
  const std::string bad_config = write("d.jsonl", {bad_lanes});
  CHECK_THROWS_WITH(ReadTrajectoryFile(bad_config),
                    bad_config + ":1: env.lanes_count: must be >= 1, got 0");
}

// `text` with its first `from` replaced by `to`.
std::string Replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.substr(0, at) + to + text.substr(at + from.size());
}

TEST_CASE("odd values in trajectory files fail in one line with file and line", "[trajectory]") {
  const testing::TempDir dir;
  const auto lines = Lines(GoldenFile("fast_s0.jsonl"));
  // Replaces the first `from` of the third line (a step record) by `to`; the file's error.
  const auto error_of = [&](const std::string& from, const std::string& to) {
    const std::string record = Replaced(lines[2], from, to);
    const std::string file = dir.File("odd.jsonl");
    std::ofstream(file) << lines[0] << "\n" << lines[1] << "\n" << record << "\n";
    try {
      ReadTrajectoryFile(file);
    } catch (const TrajectoryFileError& error) {
      return std::string(error.what()).substr(file.size());
    }
    return std::string("loaded");
  };
  CHECK_THAT(error_of("\"reward\": ", "\"reward\": 1e400, \"x\": "),
             StartsWith(":3: not JSON: ") && Contains("number overflow"));
  CHECK_THAT(error_of("\"reward\": ", "\"reward\": NaN, \"x\": "), StartsWith(":3: not JSON: "));
  CHECK(error_of("\"episode\": 0", "\"episode\": 4294967296") ==
        ":3: episode: must be an integer in [-2147483648, 2147483647], got 4294967296");
  CHECK(error_of("\"sim_steps\": ", "\"sim_steps\": 18446744073709551615, \"x\": ") ==
        ":3: sim_steps: must be an integer in [-9223372036854775808, 9223372036854775807], got "
        "18446744073709551615");
  CHECK(error_of("\"t\": 1", "\"t\": [[[[1]]]]") == ":3: t: expected an integer, got a list");
  CHECK(error_of("\"t\": 1", "\"t\": " + std::string(5000, '[') + std::string(5000, ']')) ==
        ":3: nested deeper than 32 levels");
  CHECK(error_of("\"type\": \"step\"", "\"type\": \"st\\nep\"") ==
        ":3: type: expected \"reset\" or \"step\", got \"st\\nep\"");
  // A header whose type is no string is no header.
  const std::string file = dir.File("header.jsonl");
  std::ofstream(file) << Replaced(lines[0], "\"header\"", "7") << "\n";
  CHECK_THROWS_WITH(ReadTrajectoryFile(file), file + ":1: expected the header record first");
}

}  // namespace
}  // namespace fullcycle::lib
