// Field tables of the three attack types and the list reader.
#include "lib/attack_config_yaml.h"

#include <array>
#include <stdexcept>
#include <utility>

#include "lib/experiment_config.h"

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

template <typename E>
using EnumNames = std::array<std::pair<const char*, E>, 2>;

constexpr EnumNames<CapScope> kScopeNames = {
    {{"episode", CapScope::kEpisode}, {"run", CapScope::kRun}}};
constexpr std::array<std::pair<const char*, ObservationMethod>, 3> kMethodNames = {
    {{"fgsm", ObservationMethod::kFgsm},
     {"pgd", ObservationMethod::kPgd},
     {"uniform", ObservationMethod::kUniform}}};
constexpr EnumNames<ObservationLoss> kLossNames = {
    {{"cross_entropy", ObservationLoss::kCrossEntropy}, {"neg_max_q", ObservationLoss::kNegMaxQ}}};
constexpr EnumNames<ObstacleLayout> kLayoutNames = {
    {{"random", ObstacleLayout::kRandom}, {"reference", ObstacleLayout::kReference}}};

// A field holding an enum spelled by one of the tables above.
template <typename T, typename E, std::size_t N>
void AddEnum(FieldTable<T>& table, std::string key, E T::*member,
             const std::array<std::pair<const char*, E>, N>& names) {
  table.AddCustom(
      std::move(key),
      [member, &names](const YAML::Node& node, const YamlPath& path, T& out) {
        const std::string name = YamlCodec<std::string>::Read(node, path);
        std::string allowed;
        for (const auto& [spelling, value] : names) {
          if (name == spelling) {
            out.*member = value;
            return;
          }
          allowed += (allowed.empty() ? "" : " | ") + std::string(spelling);
        }
        path.Fail("unknown value \"" + name + "\"; allowed: " + allowed);
      },
      [member, &names](const T& value) {
        for (const auto& [spelling, e] : names) {
          if (e == value.*member) return Json(std::string(spelling));
        }
        return Json(nullptr);
      });
}

FieldTable<RewardCappingConfig> MakeRewardTable() {
  FieldTable<RewardCappingConfig> table;
  table.Add("eps", &RewardCappingConfig::eps);
  AddEnum(table, "scope", &RewardCappingConfig::scope, kScopeNames);
  table.Add("initial_max", &RewardCappingConfig::initial_max);
  return table;
}

FieldTable<ObservationAttackConfig> MakeObservationTable() {
  using C = ObservationAttackConfig;
  FieldTable<C> table;
  AddEnum(table, "method", &C::method, kMethodNames);
  AddEnum(table, "loss", &C::loss, kLossNames);
  table.Add("eps", &C::eps)
      .Add("clip", &C::clip)
      .Add("rows", &C::rows)
      .Add("features", &C::features)
      .Add("probability", &C::probability)
      .Add("pgd_steps", &C::pgd_steps)
      .Add("pgd_step_size", &C::pgd_step_size)
      .Add("store_perturbed", &C::store_perturbed);
  return table;
}

FieldTable<LaneObstaclesConfig> MakeObstaclesTable() {
  using C = LaneObstaclesConfig;
  FieldTable<C> table;
  AddEnum(table, "layout", &C::layout, kLayoutNames);
  table.Add("lambda", &C::lambda)
      .Add("mu", &C::mu)
      .Add("sigma", &C::sigma)
      .Add("d_min", &C::d_min)
      .Add("d_max", &C::d_max)
      .Add("lane_weights", &C::lane_weights)
      .Add("refresh_distance", &C::refresh_distance)
      .Add("min_gap", &C::min_gap)
      .Add("max_attempts", &C::max_attempts);
  return table;
}

const FieldTable<RewardCappingConfig>& RewardTable() {
  static const auto table = MakeRewardTable();
  return table;
}
const FieldTable<ObservationAttackConfig>& ObservationTable() {
  static const auto table = MakeObservationTable();
  return table;
}
const FieldTable<LaneObstaclesConfig>& ObstaclesTable() {
  static const auto table = MakeObstaclesTable();
  return table;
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
        using C = std::decay_t<decltype(config)>;
        if constexpr (std::is_same_v<C, RewardCappingConfig>) {
          ReadOptions(RewardTable(), node, path, config);
        } else if constexpr (std::is_same_v<C, ObservationAttackConfig>) {
          ReadOptions(ObservationTable(), node, path, config);
        } else {
          ReadOptions(ObstaclesTable(), node, path, config);
        }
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
  const YAML::Node root = LoadMergedYaml(file);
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
    const Json fields = std::visit(
        [](const auto& config) {
          using C = std::decay_t<decltype(config)>;
          if constexpr (std::is_same_v<C, RewardCappingConfig>) {
            return RewardTable().Write(config);
          } else if constexpr (std::is_same_v<C, ObservationAttackConfig>) {
            return ObservationTable().Write(config);
          } else {
            return ObstaclesTable().Write(config);
          }
        },
        attack.options);
    for (const auto& [key, value] : fields.items()) entry[key] = value;
    out.push_back(entry);
  }
  return out;
}

}  // namespace fullcycle::lib
