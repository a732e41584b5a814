// What the benchmarks print about the machine they ran on, so that a figure names its CPU.
#pragma once

#include <fstream>
#include <string>

namespace fullcycle::apps {

// The first processor's "model name", "cpu family" and "model" from /proc/cpuinfo, e.g.
// "AMD EPYC (family 26, model 2)"; "unknown" where the file or the name is missing.
inline std::string CpuDescription() {
  std::ifstream in("/proc/cpuinfo");
  std::string name, family, model, line;
  auto value_of = [&line](const char* key, std::string& out) {
    if (!out.empty() || line.rfind(key, 0) != 0) return;
    const auto colon = line.find(':');
    if (colon == std::string::npos) return;
    const auto start = line.find_first_not_of(' ', colon + 1);
    if (start != std::string::npos) out = line.substr(start);
  };
  while (std::getline(in, line) && !line.empty()) {  // the first processor's block
    value_of("model name", name);
    value_of("cpu family", family);
    if (line.rfind("model\t", 0) == 0) value_of("model", model);
  }
  if (name.empty()) return "unknown";
  if (!family.empty() && !model.empty()) name += " (family " + family + ", model " + model + ")";
  return name;
}

}  // namespace fullcycle::apps
