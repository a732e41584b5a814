// Cross-section rules of experiment configs.
#include "lib/config_checks.h"

#include <string>

#include "lib/agent_config_yaml.h"
#include "lib/attack_config_yaml.h"

namespace fullcycle::lib {
namespace {

// A run name is one directory name: not empty, no '/', no control character, not "." or "..".
void CheckRunName(const std::string& name, const YamlPath& path) {
  const auto problem = [&]() -> std::string {
    if (name.empty()) return "must not be empty";
    if (name.size() > kMaxNameBytes)
      return "must be at most " + std::to_string(kMaxNameBytes) + " bytes long";
    if (name == "." || name == "..") return "must not be \"" + name + "\"";
    for (const char c : name) {
      if (c == '/') return "must not hold '/' (it names a directory, not a path)";
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        return "must not hold control characters";
    }
    return "";
  }();
  if (!problem.empty()) path.Fail(problem + ", got \"" + name + "\"");
}

}  // namespace

void CheckExperiment(const ExperimentConfig& config) {
  CheckRunName(config.name, YamlPath(config.file, "name"));
  CheckAttacksFitEnv(config.attacks, config.env.config, config.file);
  const env::ObservationConfig& observation = config.env.config.observation;
  CheckAgentFitsObservation(config.agent,
                            static_cast<std::int64_t>(observation.vehicles_count) *
                                static_cast<std::int64_t>(observation.features.size()),
                            config.file);
}

}  // namespace fullcycle::lib
