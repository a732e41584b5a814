// Config keys holding an enum, spelled by a name table of agents::EnumName rows.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agents/agent_config.h"
#include "lib/yaml_fields.h"

namespace fullcycle::lib {

// The spellings of a name table, in table order.
template <typename E, std::size_t N>
std::vector<std::string> EnumSpellings(const std::array<agents::EnumName<E>, N>& names) {
  std::vector<std::string> spellings;
  for (const auto& row : names) spellings.emplace_back(row.name);
  return spellings;
}

// Adds the key `key` of `member`, read and written by its spelling in `names` (which must
// outlive the table: a constexpr table). `meaning` documents it; its allowed values are the
// spellings.
template <typename T, typename E, std::size_t N>
void AddEnum(FieldTable<T>& table, std::string key, E T::*member,
             const std::array<agents::EnumName<E>, N>& names, const std::string& meaning) {
  table.AddCustom(
      std::move(key), "string", {meaning, OneOf(EnumSpellings(names))},
      [member, &names](const YAML::Node& node, const YamlPath& path, T& out) {
        const std::string name = YamlCodec<std::string>::Read(node, path);
        const std::optional<E> value = agents::EnumFromName(names, name);
        if (!value) {
          path.Fail("unknown value \"" + name + "\"; allowed: " + agents::AllowedNames(names));
        }
        out.*member = *value;
      },
      [member, &names](const T& value) {
        return Json(std::string(agents::EnumToName(names, value.*member)));
      });
}

}  // namespace fullcycle::lib
