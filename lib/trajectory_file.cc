// Reading and atomically writing trajectory JSON-lines files.
#include "lib/trajectory_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "lib/yaml_fields.h"

namespace fullcycle::lib {
namespace {

// For an agent's recording (it has no fixed action list to replay), a hint at what it is for.
std::string NoReplayHint(const Json& header) {
  const auto generator = header.find("generator");
  for (const char* recorder : {"fullcycle-eval", "fullcycle-train"}) {
    if (generator != header.end() && *generator == recorder) {
      return std::string(" (a recording of ") + recorder + "; fullcycle-view shows it)";
    }
  }
  return "";
}

}  // namespace

TrajectoryFile ReadTrajectoryFile(const std::string& path) {
  TrajectoryFile file;
  TrajectoryLines lines = ReadTrajectoryLines(path, [&file](const Json& header,
                                                            const std::string& where) {
    if (!header.contains("replay")) {
      throw TrajectoryFileError(where + ": the header has no replay block" + NoReplayHint(header));
    }
    try {
      file.replay = ReplaySpecFromJson(header["replay"], where);
    } catch (const ConfigError& error) {
      throw TrajectoryFileError(error.what());
    }
  });
  file.header = std::move(lines.header);
  file.records = std::move(lines.records);
  return file;
}

Json MakeBaseHeader(const EnvSection& env, std::uint64_t seed, const std::string& generator) {
  Json action_names = Json::object();
  for (std::size_t i = 0; i < kActionNames.size(); ++i) {
    action_names[std::to_string(i)] = kActionNames[i];
  }
  return {{"type", "header"},
          {"env_id", env.preset},
          {"seed", seed},
          {"generator", generator},
          {"config", EnvConfigToJson(env.config)},
          {"action_names", std::move(action_names)},
          {"frames_per_step", env.config.FramesPerStep()}};
}

Json MakeHeader(const ReplaySpec& spec) {
  Json header = MakeBaseHeader(spec.env, spec.seed, "fullcycle-sim");
  header["replay"] = ReplaySpecToJson(spec);
  return header;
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
