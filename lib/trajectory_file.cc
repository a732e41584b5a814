// Reading and atomically writing trajectory JSON-lines files.
#include "lib/trajectory_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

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

TrajectoryFile ReadTrajectoryFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrajectoryFileError(path + ": cannot open the file");
  TrajectoryFile file;
  bool have_header = false;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    Json object = ParseLine(text, Where(path, line));
    if (!have_header) {
      if (!IsHeader(object)) {
        throw TrajectoryFileError(Where(path, line) + ": expected the header record first");
      }
      if (!object.contains("replay")) {
        throw TrajectoryFileError(Where(path, line) + ": the header has no replay block");
      }
      try {
        file.replay = ReplaySpecFromJson(object["replay"], Where(path, line));
      } catch (const ConfigError& error) {
        throw TrajectoryFileError(error.what());
      }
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

Json MakeHeader(const ReplaySpec& spec) {
  Json action_names = Json::object();
  for (std::size_t i = 0; i < kActionNames.size(); ++i) {
    action_names[std::to_string(i)] = kActionNames[i];
  }
  return {{"type", "header"},
          {"env_id", spec.env.preset},
          {"seed", spec.seed},
          {"generator", "fullcycle-sim"},
          {"config", EnvConfigToJson(spec.env.config)},
          {"action_names", std::move(action_names)},
          {"frames_per_step", spec.env.config.FramesPerStep()},
          {"replay", ReplaySpecToJson(spec)}};
}

TrajectoryWriter::TrajectoryWriter(std::string path)
    : path_(std::move(path)), temp_path_(path_ + ".tmp-" + std::to_string(::getpid())) {
  out_.open(temp_path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    throw TrajectoryFileError(path_ + ": cannot create the output file (" + std::strerror(errno) +
                              ")");
  }
}

TrajectoryWriter::~TrajectoryWriter() {
  if (!committed_) {
    out_.close();
    std::remove(temp_path_.c_str());
  }
}

void TrajectoryWriter::WriteLine(const Json& line) {
  line_.clear();
  AppendJson(line_, line);
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void TrajectoryWriter::Commit() {
  out_.flush();
  out_.close();
  if (!out_) throw TrajectoryFileError(path_ + ": write error");
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw TrajectoryFileError(path_ + ": cannot write the output file (" + std::strerror(errno) +
                              ")");
  }
  committed_ = true;
}

}  // namespace fullcycle::lib
