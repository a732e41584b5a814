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
      },
      attack.options);
  return attack;
}

}  // namespace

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
