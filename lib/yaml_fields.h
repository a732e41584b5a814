// A small typed reader of YAML config sections: one table of fields per config struct reads,
// type-checks and writes back the struct and documents each key; its keys are the section's
// valid keys.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "env/config.h"
#include "lib/json_text.h"
#include "lib/key_doc.h"

namespace fullcycle::lib {

// `text` on one line: control characters and bytes that are not UTF-8 become escapes (\n, \t,
// \x01), so that a message quoting a value (a key with a newline, binary garbage) stays one line.
std::string OneLine(std::string_view text);

// Bad configuration input. The message reads `<file>: <key.path>: <problem>`, on one line.
class ConfigError : public env::ConfigError {
 public:
  explicit ConfigError(const std::string& message) : env::ConfigError(OneLine(message)) {}
};

// Where a YAML value sits: the file and its dotted key path, for error messages.
class YamlPath {
 public:
  YamlPath(std::string file, std::string path) : file_(std::move(file)), path_(std::move(path)) {}

  YamlPath Child(std::string_view key) const;  // "env" -> "env.observation"
  YamlPath Item(std::size_t index) const;      // "env.features" -> "env.features[2]"
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  // Throws ConfigError("<file>: <path>: <problem>").
  [[noreturn]] void Fail(std::string_view problem) const;

 private:
  std::string file_;
  std::string path_;
};

// "a, b, c".
std::string JoinNames(const std::vector<std::string>& names);
// A short description of a YAML value for messages: `2.5`, `the string "5"`, `a list`, `null`
// (a long scalar cut to its first 60 bytes).
std::string DescribeYaml(const YAML::Node& node);

// Conversion of one C++ type from YAML (type-checked) and to JSON, and the type's name in the
// key list ("integer"). Specialise for new types.
template <typename T>
struct YamlCodec;

template <>
struct YamlCodec<bool> {
  static bool Read(const YAML::Node& node, const YamlPath& path);
  static std::string Type() { return "boolean"; }
  static Json Write(bool value) { return value; }
};

template <>
struct YamlCodec<int> {
  static int Read(const YAML::Node& node, const YamlPath& path);
  static std::string Type() { return "integer"; }
  static Json Write(int value) { return value; }
};

template <>
struct YamlCodec<std::int64_t> {
  static std::int64_t Read(const YAML::Node& node, const YamlPath& path);
  static std::string Type() { return "integer"; }
  static Json Write(std::int64_t value) { return value; }
};

template <>
struct YamlCodec<std::uint64_t> {
  static std::uint64_t Read(const YAML::Node& node, const YamlPath& path);
  static std::string Type() { return "integer"; }
  static Json Write(std::uint64_t value) { return value; }
};

template <>
struct YamlCodec<double> {
  static double Read(const YAML::Node& node, const YamlPath& path);
  static std::string Type() { return "number"; }
  static Json Write(double value) { return value; }
};

template <>
struct YamlCodec<std::string> {
  static std::string Read(const YAML::Node& node, const YamlPath& path);
  static std::string Type() { return "string"; }
  static Json Write(const std::string& value) { return value; }
};

// null (or `~`) <-> empty.
template <typename T>
struct YamlCodec<std::optional<T>> {
  static std::optional<T> Read(const YAML::Node& node, const YamlPath& path) {
    if (node.IsNull()) return std::nullopt;
    return YamlCodec<T>::Read(node, path);
  }
  static std::string Type() { return YamlCodec<T>::Type() + " or null"; }
  static Json Write(const std::optional<T>& value) {
    return value ? YamlCodec<T>::Write(*value) : Json(nullptr);
  }
};

// Throws unless `node` is a sequence (of exactly `size` items when given).
void RequireSequence(const YAML::Node& node, const YamlPath& path,
                     std::optional<std::size_t> size = std::nullopt);

template <typename T>
struct YamlCodec<std::vector<T>> {
  static std::vector<T> Read(const YAML::Node& node, const YamlPath& path) {
    RequireSequence(node, path);
    std::vector<T> values;
    for (std::size_t i = 0; i < node.size(); ++i) {
      values.push_back(YamlCodec<T>::Read(node[i], path.Item(i)));
    }
    return values;
  }
  static std::string Type() { return "list of " + YamlCodec<T>::Type() + "s"; }
  static Json Write(const std::vector<T>& values) {
    Json list = Json::array();
    for (const auto& value : values) list.push_back(YamlCodec<T>::Write(value));
    return list;
  }
};

template <typename T, std::size_t N>
struct YamlCodec<std::array<T, N>> {
  static std::array<T, N> Read(const YAML::Node& node, const YamlPath& path) {
    RequireSequence(node, path, N);
    std::array<T, N> values{};
    for (std::size_t i = 0; i < N; ++i) values[i] = YamlCodec<T>::Read(node[i], path.Item(i));
    return values;
  }
  static std::string Type() {
    return "list of " + std::to_string(N) + " " + YamlCodec<T>::Type() + "s";
  }
  static Json Write(const std::array<T, N>& values) {
    Json list = Json::array();
    for (const auto& value : values) list.push_back(YamlCodec<T>::Write(value));
    return list;
  }
};

// The fields of a config struct T: each key reads into and writes from T, and says what it is
// (KeyDoc). The table is the one list of the section's keys: what the loader accepts, what
// config.yaml records and what `fullcycle-train --list-keys` prints.
template <typename T>
class FieldTable {
 public:
  using Reader = std::function<void(const YAML::Node&, const YamlPath&, T&)>;
  using Writer = std::function<Json(const T&)>;

  // A member converted by YamlCodec<M>.
  template <typename M>
  FieldTable& Add(std::string key, M T::*member, KeyDoc doc) {
    return AddCustom(
        std::move(key), YamlCodec<M>::Type(), std::move(doc),
        [member](const YAML::Node& node, const YamlPath& path, T& out) {
          out.*member = YamlCodec<M>::Read(node, path);
        },
        [member](const T& value) { return YamlCodec<M>::Write(value.*member); });
  }

  // A nested section read by its own table (only the keys given override); its keys are
  // documented as "<key>.<nested key>".
  template <typename M>
  FieldTable& AddSection(const std::string& key, M T::*member, const FieldTable<M>& table) {
    Field field{key,
                [member, table](const YAML::Node& node, const YamlPath& path, T& out) {
                  table.Read(node, path, out.*member);
                },
                [member, table](const T& value) { return table.Write(value.*member); },
                [member, table, key](const T& defaults) {
                  return Prefixed(key, table.Rows(defaults.*member));
                }};
    fields_.push_back(std::move(field));
    return *this;
  }

  // A nested section that is read and checked but stored nowhere (its keys all read-only).
  template <typename M>
  FieldTable& AddCheckedSection(const std::string& key, const FieldTable<M>& table) {
    Field field{key,
                [table](const YAML::Node& node, const YamlPath& path, T&) {
                  M scratch{};
                  table.Read(node, path, scratch);
                },
                nullptr, [table, key](const T&) { return Prefixed(key, table.Rows(M{})); }};
    fields_.push_back(std::move(field));
    return *this;
  }

  // A key with its own conversion (an enum, a fixed tag, a value stored elsewhere, ...) and the
  // name of its type. An empty `write` makes a read-only key: accepted and checked, but not
  // written back; `default_text` then says its default in the key list, if it has one.
  FieldTable& AddCustom(std::string key, std::string type, KeyDoc doc, Reader read, Writer write,
                        const std::string& default_text = "") {
    auto rows = [key, type, doc, write, default_text](const T& defaults) {
      const std::string shown = write ? DefaultText(write(defaults)) : default_text;
      return std::vector<KeyRow>{{key, type, shown, doc.allowed, doc.meaning}};
    };
    fields_.push_back({std::move(key), std::move(read), std::move(write), std::move(rows)});
    return *this;
  }

  // The documented keys, nested ones included, in table order; defaults from `defaults`.
  std::vector<KeyRow> Rows(const T& defaults) const {
    std::vector<KeyRow> rows;
    for (const auto& field : fields_) {
      for (KeyRow& row : field.rows(defaults)) rows.push_back(std::move(row));
    }
    return rows;
  }

  // The valid keys, in table order.
  std::vector<std::string> Keys() const {
    std::vector<std::string> keys;
    for (const auto& field : fields_) keys.push_back(field.key);
    return keys;
  }

  // Reads the mapping `node` (null = empty) into `out`. Every key must be a field or one of
  // `handled_elsewhere` (read by the caller, listed among the valid keys in messages).
  void Read(const YAML::Node& node, const YamlPath& path, T& out,
            const std::vector<std::string>& handled_elsewhere = {}) const {
    if (node.IsNull() || !node.IsDefined()) return;
    if (!node.IsMap()) path.Fail("expected a mapping of keys, got " + DescribeYaml(node));
    std::vector<std::string> seen;
    for (const auto& entry : node) {
      const std::string key = KeyOf(entry.first, path);
      const YamlPath child = path.Child(key);
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) child.Fail("given twice");
      seen.push_back(key);
      if (std::find(handled_elsewhere.begin(), handled_elsewhere.end(), key) !=
          handled_elsewhere.end()) {
        continue;
      }
      const Field* field = Find(key);
      if (field == nullptr) {
        std::vector<std::string> valid = handled_elsewhere;
        for (const auto& name : Keys()) valid.push_back(name);
        child.Fail("unknown key; valid keys: " + JoinNames(valid));
      }
      field->read(entry.second, child, out);
    }
  }

  // Every field of `value` as a JSON object, in table order (read-only keys left out).
  Json Write(const T& value) const {
    Json object = Json::object();
    for (const auto& field : fields_) {
      if (field.write) object[field.key] = field.write(value);
    }
    return object;
  }

 private:
  struct Field {
    std::string key;
    Reader read;
    Writer write;
    std::function<std::vector<KeyRow>(const T&)> rows;
  };

  static std::string KeyOf(const YAML::Node& key, const YamlPath& path) {
    if (!key.IsScalar()) path.Fail("keys must be plain names, got " + DescribeYaml(key));
    return key.Scalar();
  }

  const Field* Find(std::string_view key) const {
    for (const auto& field : fields_) {
      if (field.key == key) return &field;
    }
    return nullptr;
  }

  std::vector<Field> fields_;
};

// JSON -> YAML (strings stay strings, numbers keep their shortest exact text).
YAML::Node JsonToYaml(const Json& value);
// Block-style YAML text of a JSON object (lists of scalars in flow style).
std::string JsonToYamlText(const Json& value);

}  // namespace fullcycle::lib
