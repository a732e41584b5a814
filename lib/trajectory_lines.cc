// Reading trajectory JSON-lines files: the header first, then the records.
#include "lib/trajectory_lines.h"

#include <fstream>

namespace fullcycle::lib {
namespace {

// The deepest nesting a line may have (records nest 4 levels).
constexpr int kMaxJsonDepth = 32;
// The most of a parser's message kept (it quotes what it last read, which can be a whole line).
constexpr std::size_t kMaxParseMessage = 200;

std::string Where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line);
}

// One line's JSON. Throws TrajectoryFileError naming `where`.
Json ParseLine(const std::string& text, const std::string& where) {
  const auto limit_depth = [&where](int depth, Json::parse_event_t, const Json&) {
    if (depth > kMaxJsonDepth) {
      throw TrajectoryFileError(where + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                                " levels");
    }
    return true;
  };
  try {
    return Json::parse(text, limit_depth);
  } catch (const nlohmann::json::exception& error) {
    // A parse error or a number beyond a double (1e400).
    std::string message = error.what();
    if (message.size() > kMaxParseMessage) message = message.substr(0, kMaxParseMessage) + "...";
    throw TrajectoryFileError(where + ": not JSON: " + message);
  }
}

bool IsHeader(const Json& object) {
  if (!object.is_object()) return false;
  const auto type = object.find("type");
  return type != object.end() && type->is_string() && *type == "header";
}

}  // namespace

TrajectoryLines ReadTrajectoryLines(const std::string& path, const HeaderCheck& check_header) {
  std::ifstream in(path);
  if (!in) throw TrajectoryFileError(path + ": cannot open the file");
  TrajectoryLines file;
  bool have_header = false;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    Json object = ParseLine(text, Where(path, line));
    if (!have_header) {
      if (!IsHeader(object)) {
        throw TrajectoryFileError(Where(path, line) + ": expected the header record first");
      }
      if (check_header) check_header(object, Where(path, line));
      file.header = std::move(object);
      have_header = true;
      continue;
    }
    try {
      file.records.push_back(RecordFromJson(object, Where(path, line)));
    } catch (const std::runtime_error& error) {
      throw TrajectoryFileError(error.what());
    }
  }
  if (in.bad()) throw TrajectoryFileError(path + ": read error");
  if (!have_header) throw TrajectoryFileError(path + ": empty file (no header record)");
  return file;
}

}  // namespace fullcycle::lib
