// The trajectory reader under fuzzing: 600 files derived from the recordings in
// test/data/highway by a seeded generator: truncated, dropped and repeated lines, flipped bytes,
// deleted keys, wrong types, huge numbers, NaN and infinities, deep nesting, odd replay blocks,
// empty files and binary garbage. Each loads or throws TrajectoryFileError in one line naming
// the file and the line (the file alone for a problem of the whole file), within a time bound;
// a sample replays through `fullcycle-sim --replay` with exit code 0 or 2 and one line.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "golden_files.h"
#include "lib/json_text.h"
#include "lib/trajectory_file.h"
#include "run_binary.h"
#include "temp_dir.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFuzzSeed = 0x4a534f4e;  // "JSON"
constexpr int kCases = 600;
constexpr double kCaseSeconds = 2.0;
constexpr int kBinaryFailures = 14;  // failing cases replayed through fullcycle-sim
constexpr int kBinaryPasses = 6;     // loading ones
constexpr const char* kDeepMarker = "deep nesting here";

// A derived file and how it was made.
struct FuzzCase {
  std::string kind;
  std::string file;
  std::size_t lines = 0;  // its line count, for the line number an error names
};

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// A place in a JSON value: the parent container and the key or index of a child.
struct Slot {
  Json* parent = nullptr;
  std::string key;
  std::size_t index = 0;
  std::string path;
};

void CollectSlots(Json& value, const std::string& path, std::vector<Slot>& out) {
  if (value.is_object()) {
    for (auto& [key, item] : value.items()) {
      out.push_back({&value, key, 0, path + "." + key});
      CollectSlots(item, path + "." + key, out);
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      out.push_back({&value, "", i, path + "[" + std::to_string(i) + "]"});
      CollectSlots(value[i], path + "[" + std::to_string(i) + "]", out);
    }
  }
}

Json& At(const Slot& slot) {
  return slot.parent->is_object() ? (*slot.parent)[slot.key] : (*slot.parent)[slot.index];
}

// JSON values of every type and the edges of the number readers.
std::vector<Json> OddValues() {
  return {nullptr,
          true,
          false,
          0,
          -1,
          1,
          7,
          2147483647,
          2147483648LL,
          -2147483649LL,
          std::numeric_limits<std::int64_t>::max(),
          std::numeric_limits<std::int64_t>::min(),
          std::numeric_limits<std::uint64_t>::max(),
          0.5,
          -0.0,
          1e308,
          -1e308,
          5e-324,
          "",
          "0",
          "1.5",
          "NaN",
          "é日本🚗",
          "a\nb",
          Json::array(),
          Json::array({1, 2, 3}),
          Json::object(),
          Json::object({{"a", 1}})};
}

// Number spellings JSON values cannot hold: put into the text in place of a number.
const std::vector<std::string>& OddNumberTexts() {
  static const std::vector<std::string> texts = {
      "NaN",    "Infinity", "-Infinity", "1e400", "-1e400", "123456789012345678901234567890",
      "1e-400", "01",       "1.",        ".5",    "+1",     "0x10",
      "1e",     "-",        "nan",       "true1"};
  return texts;
}

class TrajectoryFuzzer {
 public:
  TrajectoryFuzzer(const fs::path& dir, std::uint64_t seed) : dir_(dir), random_(seed) {
    fs::create_directories(dir_);
    for (const std::string& file : testing::GoldenFiles()) {
      seeds_.push_back(SplitLines(testing::ReadText(file)));
    }
  }

  FuzzCase Next() {
    std::vector<std::string> lines = Start();
    std::string kind;
    const std::size_t roll = random_.Below(100);
    if (roll < 20) {
      LineMutation(lines, kind);
    } else if (roll < 50) {
      JsonMutation(lines, kind, /*header=*/false);
    } else if (roll < 70) {
      JsonMutation(lines, kind, /*header=*/true);
    } else if (roll < 82) {
      NumberText(lines, kind);
    } else {
      return Write(kind + WholeFile(lines), lines);
    }
    return Write(kind, lines);
  }

 private:
  // A recording cut to its header and a few records (now and then whole).
  std::vector<std::string> Start() {
    std::vector<std::string> lines = random_.Pick(seeds_);
    if (!random_.Percent(10)) lines.resize(std::min(lines.size(), 1 + random_.Below(6)));
    return lines;
  }

  FuzzCase Write(const std::string& kind, const std::vector<std::string>& lines,
                 const std::string* raw = nullptr) {
    const fs::path path = dir_ / ("case" + std::to_string(counter_++) + ".jsonl");
    const std::string text = raw != nullptr ? *raw : JoinLines(lines);
    std::ofstream(path, std::ios::binary) << text;
    std::size_t count = 0;
    for (const char c : text) count += c == '\n' ? 1 : 0;
    return {kind, path.string(), count + 1};
  }

  void LineMutation(std::vector<std::string>& lines, std::string& kind) {
    const std::size_t i = random_.Below(lines.size());
    switch (random_.Below(7)) {
      case 0:
        lines[i].resize(random_.Below(lines[i].size() + 1));
        kind = "line " + std::to_string(i + 1) + " truncated";
        break;
      case 1:
        lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
        kind = "line " + std::to_string(i + 1) + " dropped";
        break;
      case 2:
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
        kind = "line " + std::to_string(i + 1) + " repeated";
        break;
      case 3:
        std::swap(lines[i], lines[random_.Below(lines.size())]);
        kind = "lines swapped";
        break;
      case 4:
        lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i),
                     random_.Pick(std::vector<std::string>{"", "   ", "\t", "\r", "{}", "[]",
                                                           "null", "0", "\"header\""}));
        kind = "line inserted";
        break;
      case 5:
        for (std::size_t k = 0, n = 1 + random_.Below(8); k < n; ++k) {
          std::string& line = lines[random_.Below(lines.size())];
          if (!line.empty())
            line[random_.Below(line.size())] ^= static_cast<char>(1 + random_.Below(255));
        }
        kind = "bytes flipped";
        break;
      default:
        lines.push_back(lines.front());
        kind = "a second header";
        break;
    }
  }

  // Deletes, retypes or resizes one value of a record (or of the header's replay block).
  void JsonMutation(std::vector<std::string>& lines, std::string& kind, bool header) {
    const std::size_t i = header || lines.size() < 2 ? 0 : 1 + random_.Below(lines.size() - 1);
    Json line = Json::parse(lines[i]);
    Json* root = &line;
    std::string where = "line " + std::to_string(i + 1);
    if (header && line.contains("replay")) {
      root = &line["replay"];
      where += " replay";
    }
    std::vector<Slot> slots;
    CollectSlots(*root, "", slots);
    if (slots.empty()) return;
    const Slot slot = random_.Pick(slots);
    switch (random_.Below(4)) {
      case 0:
        if (slot.parent->is_object()) {
          slot.parent->erase(slot.key);
        } else {
          slot.parent->erase(slot.index);
        }
        kind = where + ": deleted " + slot.path;
        break;
      case 1:
      case 2:
        At(slot) = random_.Pick(OddValues());
        kind = where + ": odd value at " + slot.path;
        break;
      default: {
        Json& value = At(slot);
        if (value.is_array() && !value.empty()) {
          if (random_.Percent(50)) {
            value.erase(value.size() - 1);
          } else {
            value.push_back(value.back());
          }
        } else {
          value = kDeepMarker;  // replaced by deep nesting in the text
        }
        kind = where + ": resized " + slot.path;
        break;
      }
    }
    lines[i] = DumpJson(line);
    const std::string marker = std::string("\"") + kDeepMarker + "\"";
    if (const auto at = lines[i].find(marker); at != std::string::npos) {
      lines[i].replace(at, marker.size(),
                       std::string(100000, '[') + "1" + std::string(100000, ']'));
    }
  }

  // Puts a spelling JSON cannot hold in place of one number of a line.
  void NumberText(std::vector<std::string>& lines, std::string& kind) {
    const std::size_t i = random_.Below(lines.size());
    std::string& line = lines[i];
    static const std::regex number("-?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?");
    std::vector<std::pair<std::size_t, std::size_t>> spans;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number);
         it != std::sregex_iterator() && spans.size() < 2000; ++it) {
      spans.emplace_back(static_cast<std::size_t>(it->position()),
                         static_cast<std::size_t>(it->length()));
    }
    if (spans.empty()) return;
    const auto [at, length] = random_.Pick(spans);
    const std::string& text = random_.Pick(OddNumberTexts());
    line.replace(at, length, text);
    kind = "line " + std::to_string(i + 1) + ": number spelled " + text;
  }

  // Files that are broken as a whole; returns the kind.
  std::string WholeFile(std::vector<std::string>& lines) {
    switch (random_.Below(9)) {
      case 0:
        lines.clear();
        return "empty file";
      case 1:
        lines = {"", "  ", "\t"};
        return "blank lines only";
      case 2: {
        std::string garbage(random_.Below(4000), '\0');
        for (char& c : garbage) c = static_cast<char>(random_.Bits() & 0xff);
        lines = SplitLines(garbage);
        return "binary garbage";
      }
      case 3:
        lines.front() = "\xef\xbb\xbf" + lines.front();
        return "byte-order mark";
      case 4:
        for (auto& line : lines) line += "\r";
        return "CRLF line ends";
      case 5:
        lines.insert(lines.begin() + 1, std::string("{\"type\": \"step\"\0}", 17));
        return "a NUL byte";
      case 6:
        lines.push_back(std::string(200000, '['));
        return "a long unclosed line";
      case 7: {
        const std::string text = JoinLines(lines);
        lines = SplitLines(text.substr(0, random_.Below(text.size() + 1)));
        return "cut at a random byte";
      }
      default:
        lines = {lines.front().substr(0, lines.front().size() / 2)};
        return "half a header";
    }
  }

  fs::path dir_;
  testing::FuzzRandom random_;
  std::vector<std::vector<std::string>> seeds_;
  int counter_ = 0;
};

// "<file>:<line>: <problem>" with 1 <= line <= the file's lines, or "<file>: <problem>".
std::string CheckMessage(const FuzzCase& c, const std::string& message) {
  if (message.find('\n') != std::string::npos) return "the message has more than one line";
  if (message.rfind(c.file + ":", 0) != 0) return "the message does not name the file";
  const std::string rest = message.substr(c.file.size() + 1);
  static const std::regex numbered("^([0-9]+): .+");
  std::smatch match;
  if (std::regex_search(rest, match, numbered)) {
    const std::size_t line = std::stoul(match[1].str());
    if (line < 1 || line > c.lines) return "the line number is outside the file";
    return "";
  }
  if (rest.rfind(" ", 0) != 0 || rest.size() < 2) return "the message names no line";
  // File-level problems only.
  if (rest.find("empty file") == std::string::npos &&
      rest.find("read error") == std::string::npos) {
    return "a problem without a line number";
  }
  return "";
}

testing::FuzzOutcome RunCase(const FuzzCase& c) {
  return testing::RunFuzzCase<TrajectoryFileError>(
      [&c]() -> std::string {
        ReadTrajectoryFile(c.file);
        return "";
      },
      [&c](const std::string& message) { return CheckMessage(c, message); }, kCaseSeconds);
}

using FuzzRun = testing::FuzzRun<FuzzCase>;

FuzzRun& Run() {
  return testing::DeriveOnce<TrajectoryFuzzer>("cases", kFuzzSeed, kCases, RunCase);
}

TEST_CASE("every derived trajectory file loads or fails in one line naming file and line",
          "[fuzz]") {
  FuzzRun& run = Run();
  const testing::OutcomeSummary summary = testing::SummariseOutcomes(run);
  for (const std::string& failure : summary.failures) FAIL_CHECK(failure);
  const std::size_t loaded = summary.loaded;
  WARN(run.cases.size() << " cases: " << loaded << " loaded, " << run.cases.size() - loaded
                        << " rejected; slowest " << summary.slowest << " s");
  CHECK(run.cases.size() >= 500);
  CHECK(loaded >= 30);
  CHECK(run.cases.size() - loaded >= 300);
}

// The indices of `items` at `count` evenly spaced places.
std::vector<std::size_t> Spread(const std::vector<std::size_t>& items, int count) {
  std::vector<std::size_t> picked;
  for (int k = 0; k < count && !items.empty(); ++k) {
    picked.push_back(items[items.size() * static_cast<std::size_t>(k) / count]);
  }
  return picked;
}

TEST_CASE("a sample through fullcycle-sim --replay exits 0 or 2, in one line", "[fuzz][cli]") {
  FuzzRun& run = Run();
  std::vector<std::size_t> failing;
  std::vector<std::size_t> passing;
  for (std::size_t i = 0; i < run.cases.size(); ++i) {
    if (run.outcomes[i].failure.empty()) (run.outcomes[i].loaded ? passing : failing).push_back(i);
  }
  std::vector<std::size_t> sample = Spread(failing, kBinaryFailures);
  for (const std::size_t i : Spread(passing, kBinaryPasses)) sample.push_back(i);
  REQUIRE(sample.size() == static_cast<std::size_t>(kBinaryFailures + kBinaryPasses));
  for (const std::size_t i : sample) {
    const FuzzCase& c = run.cases[i];
    testing::TempDir dir;
    const std::string out = dir.File("out.jsonl");
    const testing::RunResult r =
        testing::RunBounded(FULLCYCLE_SIM_BINARY, dir, {"--replay", c.file, "--out", out}, 60);
    INFO("case " << i << ": " << c.kind << "\n  file: " << c.file << "\n  stderr: " << r.err);
    REQUIRE((r.exit_code == 0 || r.exit_code == 2));
    if (r.exit_code == 2) {
      CHECK(testing::NewlineCount(r.err) == 1);
      CHECK_FALSE(fs::exists(out));
      // A file that does not load fails with the reader's message; one that loads can still
      // ask for more actions than it lists.
      if (!run.outcomes[i].loaded) CHECK(r.err == "fullcycle-sim: " + run.outcomes[i].error + "\n");
    } else {
      CHECK(run.outcomes[i].loaded);
      CHECK(fs::exists(out));
    }
  }
}

}  // namespace
}  // namespace fullcycle::lib
