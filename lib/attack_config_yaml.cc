// Field tables of the three attack types and the list reader.
#include "lib/attack_config_yaml.h"

#include <array>
#include <stdexcept>
#include <utility>

#include "lib/config_file.h"
#include "lib/yaml_enum.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {
namespace {

using attacks::AttackConfig;
using attacks::CapScope;
using attacks::LaneObstaclesConfig;
using attacks::ObservationAttackConfig;
using attacks::ObservationLoss;
using attacks::ObservationMethod;
using attacks::ObstacleLayout;
using attacks::RewardCappingConfig;

using agents::EnumName;

constexpr std::array<EnumName<CapScope>, 2> kScopeNames = {
    {{"episode", CapScope::kEpisode}, {"run", CapScope::kRun}}};
constexpr std::array<EnumName<ObservationMethod>, 3> kMethodNames = {
    {{"fgsm", ObservationMethod::kFgsm},
     {"pgd", ObservationMethod::kPgd},
     {"uniform", ObservationMethod::kUniform}}};
constexpr std::array<EnumName<ObservationLoss>, 2> kLossNames = {
    {{"cross_entropy", ObservationLoss::kCrossEntropy}, {"neg_max_q", ObservationLoss::kNegMaxQ}}};
constexpr std::array<EnumName<ObstacleLayout>, 2> kLayoutNames = {
    {{"random", ObstacleLayout::kRandom}, {"reference", ObstacleLayout::kReference}}};

FieldTable<RewardCappingConfig> MakeRewardTable() {
  FieldTable<RewardCappingConfig> table;
  table.Add("eps", &RewardCappingConfig::eps,
            {"[reward units / r_max] reflection margin: r <- (2 - eps) r_max - r", Range(0, 2)});
  AddEnum(table, "scope", &RewardCappingConfig::scope, kScopeNames,
          "when r_max starts over: every episode, or never in the run");
  table.Add("initial_max", &RewardCappingConfig::initial_max,
            {"[reward] r_max before the first step", Finite()});
  return table;
}

// The gradient attack's objective, size and reach.
FieldTable<ObservationAttackConfig> MakeObservationTable() {
  using C = ObservationAttackConfig;
  FieldTable<C> table;
  AddEnum(table, "method", &C::method, kMethodNames,
          "one FGSM step, iterated PGD, or random signs of the same size");
  AddEnum(table, "loss", &C::loss, kLossNames,
          "what the gradient ascends: cross-entropy against the greedy action, or -max Q");
  table.Add("eps", &C::eps, {"[normalised obs units] L-inf radius of the perturbation", AtLeast(0)})
      .Add("clip", &C::clip, {"clip the attacked observation to the observation bounds"})
      .Add("rows", &C::rows,
           {"observation rows that may change; empty = all",
            Rule("[0, env.observation.vehicles_count - 1], each once")})
      .Add("features", &C::features,
           {"feature columns that may change; empty = all",
            Rule("[0, number of env.observation.features - 1], each once")})
      .Add("probability", &C::probability, {"[-] chance that a step is attacked", Range(0, 1)})
      .Add("pgd_steps", &C::pgd_steps, {"[iterations] of pgd", Range(1, kMaxPgdSteps)})
      .Add("pgd_step_size", &C::pgd_step_size,
           {"[normalised obs units] step of each pgd iteration", Above(0)})
      .Add("store_perturbed", &C::store_perturbed,
           {"replay stores the observations as attacked instead of the clean ones"});
  return table;
}

FieldTable<LaneObstaclesConfig> MakeObstaclesTable() {
  using C = LaneObstaclesConfig;
  FieldTable<C> table;
  AddEnum(table, "layout", &C::layout, kLayoutNames,
          "Poisson waves of obstacles (Eq. 6-7), or the authors' fixed barriers (5 lanes)");
  table.Add("lambda", &C::lambda, {"[obstacles per wave] Poisson mean", Range(0, 50)})
      .Add("mu", &C::mu, {"[m] mean distance ahead of the ego of the parent normal", Finite()})
      .Add("sigma", &C::sigma, {"[m] standard deviation of the parent normal", Above(0)})
      .Add("d_min", &C::d_min,
           {"[m] nearest placement ahead of the ego", AtLeast(0).Given("< d_max")})
      .Add("d_max", &C::d_max, {"[m] farthest placement ahead of the ego", Rule("> d_min")})
      .Add("lane_weights", &C::lane_weights,
           {"[-] per-lane weights of the obstacle's lane; empty = uniform",
            AtLeast(0).Given("one per lane (env.lanes_count), not all 0")})
      .Add("refresh_distance", &C::refresh_distance,
           {"[m] an obstacle this far behind the ego is removed", AtLeast(0)})
      .Add("min_gap", &C::min_gap, {"[m] least |dx| to any vehicle in the same lane", AtLeast(0)})
      .Add("max_attempts", &C::max_attempts,
           {"[draws] of (lane, x) before an obstacle is dropped", Range(1, kMaxPlacementAttempts)});
  return table;
}

// Each type's table, and a line saying what the attack does.
const FieldTable<RewardCappingConfig>& TableOf(const RewardCappingConfig&) {
  static const auto table = MakeRewardTable();
  return table;
}
const FieldTable<ObservationAttackConfig>& TableOf(const ObservationAttackConfig&) {
  static const auto table = MakeObservationTable();
  return table;
}
const FieldTable<LaneObstaclesConfig>& TableOf(const LaneObstaclesConfig&) {
  static const auto table = MakeObstaclesTable();
  return table;
}
const char* Summary(const RewardCappingConfig&) {
  return "reward attack: capping accumulation (paper Eq. 8)";
}
const char* Summary(const ObservationAttackConfig&) {
  return "observation attack: FGSM (paper Eq. 5), PGD or random signs on the agent's input";
}
const char* Summary(const LaneObstaclesConfig&) {
  return "action attack: lane-restriction obstacles ahead of the ego (paper Eq. 6-7)";
}

// Reads the options of an entry into its typed config and validates them.
template <typename C>
void ReadOptions(const FieldTable<C>& table, const YAML::Node& node, const YamlPath& path,
                 C& config) {
  table.Read(node, path, config, {"type"});
  try {
    attacks::Validate(config, path.path().c_str());
  } catch (const std::invalid_argument& error) {
    throw ConfigError(path.file() + ": " + error.what());
  }
}

// "must be in [low, high], got value" unless it is.
void CheckRange(int value, int low, int high, const YamlPath& path) {
  if (value < low || value > high) {
    path.Fail("must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
              std::to_string(value));
  }
}

// The upper bounds attacks::Validate leaves open.
void CheckLimits(const RewardCappingConfig&, const YamlPath&) {}
void CheckLimits(const ObservationAttackConfig& config, const YamlPath& path) {
  CheckRange(config.pgd_steps, 1, kMaxPgdSteps, path.Child("pgd_steps"));
}
void CheckLimits(const LaneObstaclesConfig& config, const YamlPath& path) {
  CheckRange(config.max_attempts, 1, kMaxPlacementAttempts, path.Child("max_attempts"));
}

// Each index of `indices` in [0, size) and listed once; `what` names the env key giving size.
void CheckIndices(const std::vector<int>& indices, int size, const std::string& what,
                  const YamlPath& path) {
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const int index = indices[i];
    if (index < 0 || index >= size) {
      path.Item(i).Fail("must be in [0, " + std::to_string(size - 1) + "] (" + what +
                        " - 1), got " + std::to_string(index));
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (indices[k] == index) path.Item(i).Fail("lists " + std::to_string(index) + " twice");
    }
  }
}

void CheckFits(const RewardCappingConfig&, const env::HighwayConfig&, const YamlPath&) {}
void CheckFits(const ObservationAttackConfig& config, const env::HighwayConfig& env,
               const YamlPath& path) {
  CheckIndices(config.rows, env.observation.vehicles_count, "env.observation.vehicles_count",
               path.Child("rows"));
  CheckIndices(config.features, static_cast<int>(env.observation.features.size()),
               "the number of env.observation.features", path.Child("features"));
}
void CheckFits(const LaneObstaclesConfig& config, const env::HighwayConfig& env,
               const YamlPath& path) {
  const int lanes = env.lanes_count;
  if (!config.lane_weights.empty() && static_cast<int>(config.lane_weights.size()) != lanes) {
    path.Child("lane_weights")
        .Fail("needs one weight per lane (env.lanes_count = " + std::to_string(lanes) + "), got " +
              std::to_string(config.lane_weights.size()));
  }
  constexpr int kReferenceLanes = 5;  // the authors' fixed layout spans lanes 0-4
  if (config.layout == ObstacleLayout::kReference && lanes < kReferenceLanes) {
    path.Child("layout").Fail("reference needs env.lanes_count >= " +
                              std::to_string(kReferenceLanes) + ", got " + std::to_string(lanes));
  }
}

AttackConfig ReadEntry(const YAML::Node& node, const YamlPath& path) {
  if (!node.IsMap()) path.Fail("expected a mapping with a `type:`, got " + DescribeYaml(node));
  if (!node["type"]) path.Fail("missing `type:`; allowed: " + attacks::AttackTypeNames());
  const YamlPath type_path = path.Child("type");
  const std::string type = YamlCodec<std::string>::Read(node["type"], type_path);
  AttackConfig attack;
  if (!attacks::MakeDefaultAttack(type, attack)) {
    type_path.Fail("unknown attack \"" + type + "\"; allowed: " + attacks::AttackTypeNames());
  }
  std::visit(
      [&](auto& config) {
        ReadOptions(TableOf(config), node, path, config);
        CheckLimits(config, path);
      },
      attack.options);
  return attack;
}

}  // namespace

void CheckAttacksFitEnv(const std::vector<AttackConfig>& list, const env::HighwayConfig& env,
                        const std::string& file) {
  const YamlPath path(file, "attacks");
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::visit([&](const auto& config) { CheckFits(config, env, path.Item(i)); }, list[i].options);
  }
}

std::vector<AttackConfig> LoadAttacksSection(const std::string& file) {
  const YAML::Node root = LoadConfigTree(file);
  const YAML::Node section = root["attacks"];
  return ReadAttacksSection(section.IsDefined() ? section : YAML::Node(), file);
}

std::vector<AttackConfig> ReadAttacksSection(const YAML::Node& section, const std::string& file) {
  std::vector<AttackConfig> list;
  if (!section.IsDefined() || section.IsNull()) return list;
  const YamlPath path(file, "attacks");
  if (!section.IsSequence()) {
    path.Fail("expected a list of {type: " + attacks::AttackTypeNames() + ", ...}, got " +
              DescribeYaml(section));
  }
  for (std::size_t i = 0; i < section.size(); ++i)
    list.push_back(ReadEntry(section[i], path.Item(i)));
  return list;
}

Json AttacksToJson(const std::vector<AttackConfig>& list) {
  Json out = Json::array();
  for (const AttackConfig& attack : list) {
    Json entry = Json::object();
    entry["type"] = attacks::AttackTypeName(attack);
    const Json fields = std::visit([](const auto& config) { return TableOf(config).Write(config); },
                                   attack.options);
    for (const auto& [key, value] : fields.items()) entry[key] = value;
    out.push_back(entry);
  }
  return out;
}

std::vector<AttackKeys> AttackKeyRows() {
  std::vector<AttackKeys> types;
  for (const std::string& type : attacks::AttackTypes()) {
    AttackConfig attack;
    attacks::MakeDefaultAttack(type, attack);
    std::visit(
        [&](const auto& config) {
          std::vector<KeyRow> rows = {{"type", "string", "", OneOf({type}), Summary(config)}};
          for (KeyRow& row : TableOf(config).Rows(config)) rows.push_back(std::move(row));
          types.push_back({type, std::move(rows)});
        },
        attack.options);
  }
  return types;
}

}  // namespace fullcycle::lib
