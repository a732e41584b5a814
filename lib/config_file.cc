// Reading config files: bounded reads, strict keys, includes without cycles or runaway fan-out.
#include "lib/config_file.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lib/yaml_fields.h"

namespace fullcycle::lib {
namespace {

namespace fs = std::filesystem;

// The text of `file`, or "" with `problem` set to what keeps it from being read.
std::string ReadText(const fs::path& file, std::string& problem) {
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (!fs::exists(status)) {
    problem = error && error != std::errc::no_such_file_or_directory
                  ? "cannot read: " + error.message()
                  : "no such file";
    return "";
  }
  if (fs::is_directory(status)) {
    problem = "cannot read: a directory, not a config file";
    return "";
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    problem = std::string("cannot read: ") + std::strerror(errno);
    return "";
  }
  std::string text;
  char chunk[1 << 16];
  while (in && text.size() <= kMaxConfigFileBytes) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    problem = "cannot read the file";
    return "";
  }
  if (text.size() > kMaxConfigFileBytes) {
    problem =
        "larger than " + std::to_string(kMaxConfigFileBytes >> 20) + " MiB (a config is a few kB)";
    return "";
  }
  return text;
}

// "line 3, column 5", as yaml-cpp counts them in its messages (from 1).
std::string Where(const YAML::Mark& mark) {
  return "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1);
}
std::string Where(const YAML::Node& node) { return Where(node.Mark()); }

// Checks that every mapping below `node` has plain keys, each given once. The walk is bounded
// in depth and in values visited, so that recursive or exponential aliases are reported
// instead of followed.
void CheckKeys(const YAML::Node& node, const YamlPath& path, int depth, std::size_t& visited) {
  const auto fail = [&](const std::string& problem) {
    if (path.path().empty()) throw ConfigError(path.file() + ": " + Where(node) + ": " + problem);
    path.Fail(problem);
  };
  if (++visited > kMaxConfigValues) {
    fail("more than " + std::to_string(kMaxConfigValues) + " values (aliases that multiply?)");
  }
  if (depth > kMaxConfigDepth) {
    fail("nested deeper than " + std::to_string(kMaxConfigDepth) + " levels (a recursive alias?)");
  }
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckKeys(node[i], path.Item(i), depth + 1, visited);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {
      if (path.path().empty()) {
        throw ConfigError(path.file() + ": " + Where(entry.first) +
                          ": keys must be plain names, got " + DescribeYaml(entry.first));
      }
      path.Fail("keys must be plain names, got " + DescribeYaml(entry.first));
    }
    const std::string key = entry.first.Scalar();
    const YamlPath child = path.Child(key);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) child.Fail("given twice");
    seen.push_back(key);
    CheckKeys(entry.second, child, depth + 1, visited);
  }
}

// Notes where a YAML document starts and whether it holds anything (not just a null).
class DocumentProbe : public YAML::EventHandler {
 public:
  bool content() const { return content_; }
  const YAML::Mark& start() const { return start_; }

  void OnDocumentStart(const YAML::Mark& mark) override { start_ = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { content_ = true; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {
    content_ = true;
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    content_ = true;
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    content_ = true;
  }
  void OnMapEnd() override {}

 private:
  YAML::Mark start_;
  bool content_ = false;
};

// The most documents read from a file: empty ones (a trailing `---`) are nothing, but yaml-cpp
// finds empty documents without end in some binary data.
constexpr int kMaxDocuments = 16;

// The config is the file's first YAML document: a later one with content is a mistake.
void CheckOneDocument(const std::string& text, const fs::path& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  YAML::Mark last;
  for (int index = 0; index < kMaxDocuments; ++index) {
    DocumentProbe probe;
    if (!parser.HandleNextDocument(probe)) return;
    if (index > 0 && probe.content()) {
      throw ConfigError(file.string() + ": " + Where(probe.start()) +
                        ": a second YAML document; a config is one");
    }
    last = probe.start();
  }
  throw ConfigError(file.string() + ": not valid YAML: more than " + std::to_string(kMaxDocuments) +
                    " documents, the last at " + Where(last) + " (binary data?)");
}

// One YAML document holding a mapping (an empty file is an empty mapping).
YAML::Node ParseConfig(const std::string& text, const fs::path& file) {
  YAML::Node root;
  try {
    CheckOneDocument(text, file);
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(file.string() + ": not valid YAML: " + error.what());
  }
  if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(file.string() + ": expected a mapping of sections, got " +
                      DescribeYaml(root));
  }
  std::size_t visited = 0;
  CheckKeys(root, YamlPath(file.string(), ""), 0, visited);
  return root;
}

// Merges `overlay` into `base`: mappings recursively, anything else replaced.
void MergeInto(YAML::Node base, const YAML::Node& overlay) {
  for (const auto& entry : overlay) {
    const std::string key = entry.first.Scalar();
    YAML::Node existing = base[key];
    if (existing.IsMap() && entry.second.IsMap()) {
      MergeInto(existing, entry.second);
    } else {
      base[key] = YAML::Clone(entry.second);  // nodes share data: copy
    }
  }
}

// The same file however it is named (for cycles): its canonical path where it exists.
fs::path Identity(const fs::path& file) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(file, error);
  return error ? fs::absolute(file, error).lexically_normal() : canonical;
}

// Loads a file and, depth first, the files it includes; counts the include steps of the whole
// config and keeps the chain of files being read to report a cycle.
class IncludeReader {
 public:
  YAML::Node Read(const fs::path& file) {
    std::string problem;
    const std::string text = ReadText(file, problem);
    if (!problem.empty()) throw ConfigError(file.string() + ": " + problem);
    return Expand(file, ParseConfig(text, file));
  }

 private:
  // The file names listed under an include key, each with its key path.
  static std::vector<std::pair<std::string, YamlPath>> Names(const YAML::Node& includes,
                                                             const YamlPath& path) {
    std::vector<std::pair<std::string, YamlPath>> names;
    if (includes.IsScalar()) {
      names.emplace_back(includes.Scalar(), path);
    } else if (includes.IsSequence()) {
      for (std::size_t i = 0; i < includes.size(); ++i) {
        names.emplace_back(YamlCodec<std::string>::Read(includes[i], path.Item(i)), path.Item(i));
      }
    } else {
      path.Fail("expected a file name or a list of file names, got " + DescribeYaml(includes));
    }
    return names;
  }

  // The tree of the file `name` included at `path` by `from`.
  YAML::Node Include(const fs::path& from, const std::string& name, const YamlPath& path) {
    const fs::path included = from.parent_path() / name;
    if (++includes_ > kMaxIncludes) {
      path.Fail("more than " + std::to_string(kMaxIncludes) +
                " includes in all (files including each other over and over?)");
    }
    const fs::path identity = Identity(included);
    if (std::find(chain_.begin(), chain_.end(), identity) != chain_.end()) {
      std::string cycle;
      for (const fs::path& file : chain_) cycle += file.filename().string() + " -> ";
      path.Fail("includes form a cycle: " + cycle + included.filename().string());
    }
    std::string problem;
    const std::string text = ReadText(included, problem);
    if (problem == "no such file") path.Fail("included file " + included.string() + " not found");
    if (!problem.empty()) path.Fail("included file " + included.string() + ": " + problem);
    return Expand(included, ParseConfig(text, included));
  }

  // `own` with the files it includes merged in first.
  YAML::Node Expand(const fs::path& file, YAML::Node own) {
    chain_.push_back(Identity(file));
    YAML::Node merged(YAML::NodeType::Map);
    for (const char* key : kIncludeKeys) {
      const YAML::Node includes = own[key];
      if (!includes) continue;
      for (const auto& [name, path] : Names(includes, YamlPath(file.string(), key))) {
        MergeInto(merged, Include(file, name, path));
      }
      own.remove(key);
    }
    MergeInto(merged, own);
    chain_.pop_back();
    return merged;
  }

  std::vector<fs::path> chain_;  // the files being read, outermost first
  int includes_ = 0;
};

}  // namespace

YAML::Node LoadConfigTree(const fs::path& file) { return IncludeReader().Read(file); }

}  // namespace fullcycle::lib
