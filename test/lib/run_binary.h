// Test helper: runs a built program with arguments, capturing its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.h"

namespace fullcycle::lib::testing {

// `text` in single quotes for /bin/sh.
inline std::string Quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `binary` with `args` (each quoted); its output goes through files in `dir`.
inline RunResult RunBinary(const std::string& binary, const TempDir& dir,
                           const std::vector<std::string>& args) {
  std::string command = Quote(binary);
  for (const auto& arg : args) command.append(" ").append(Quote(arg));
  command.append(" >").append(Quote(dir.File("stdout.txt")));
  command.append(" 2>").append(Quote(dir.File("stderr.txt")));
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadText(dir.File("stdout.txt"));
  result.err = ReadText(dir.File("stderr.txt"));
  return result;
}

}  // namespace fullcycle::lib::testing
