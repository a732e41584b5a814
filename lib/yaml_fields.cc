// Scalar conversions, messages and JSON <-> YAML helpers of the typed YAML field reader.
#include "lib/yaml_fields.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace fullcycle::lib {
namespace {

// A scalar written without quotes (only those can be numbers or booleans).
bool IsPlainScalar(const YAML::Node& node) {
  return node.IsScalar() && (node.Tag() == "?" || node.Tag().empty());
}

[[noreturn]] void FailType(const YAML::Node& node, const YamlPath& path,
                           std::string_view expected) {
  path.Fail("expected " + std::string(expected) + ", got " + DescribeYaml(node));
}

// Parses the whole of `text` as an integer of type T (an optional leading '+' allowed).
template <typename T>
std::optional<T> ParseInteger(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) {
    return std::nullopt;
  }
  return value;
}

// [-+]?[0-9]+
bool IsIntegerText(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) != 0;
  });
}

template <typename T>
T ReadInteger(const YAML::Node& node, const YamlPath& path, std::string_view expected) {
  if (!IsPlainScalar(node)) FailType(node, path, expected);
  const std::string& text = node.Scalar();
  if (const auto value = ParseInteger<T>(text)) return *value;
  // A well-formed integer of the wrong size is a range problem, not a type problem.
  if (IsIntegerText(text)) {
    path.Fail("must be " + std::string(expected) + " in [" +
              std::to_string(std::numeric_limits<T>::min()) + ", " +
              std::to_string(std::numeric_limits<T>::max()) + "], got " + text);
  }
  FailType(node, path, expected);
}

// YAML 1.2 special floats.
std::optional<double> ParseSpecialFloat(std::string_view text) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const std::string_view inf : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"}) {
    if (text == inf) return kInf;
  }
  for (const std::string_view inf : {"-.inf", "-.Inf", "-.INF"}) {
    if (text == inf) return -kInf;
  }
  for (const std::string_view nan : {".nan", ".NaN", ".NAN"}) {
    if (text == nan) return std::numeric_limits<double>::quiet_NaN();
  }
  return std::nullopt;
}

// YAML text of a double: the exact shortest digits, or a YAML special float.
std::string YamlNumberText(double number) {
  if (std::isnan(number)) return ".nan";
  if (std::isinf(number)) return number > 0 ? ".inf" : "-.inf";
  return FormatDouble(number);
}

std::optional<double> ParseDouble(std::string_view text) {
  if (const auto special = ParseSpecialFloat(text)) return special;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  // Only decimal numbers: no "nan", "inf" or hexadecimal spellings.
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text.front())) ||
                        text.front() == '-' || text.front() == '.')) {
    return std::nullopt;
  }
  if (text.find_first_of("xXpP") != std::string_view::npos) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// The length of the UTF-8 sequence that starts at text[i], or 0 if none does.
std::size_t Utf8Length(std::string_view text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  const std::size_t length = lead < 0x80           ? 1
                             : (lead >> 5) == 0x6  ? 2
                             : (lead >> 4) == 0xe  ? 3
                             : (lead >> 3) == 0x1e ? 4
                                                   : 0;
  if (length == 0 || i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xc0) != 0x80) return 0;
  }
  return length;
}

// The longest scalar DescribeYaml quotes whole [bytes].
constexpr std::size_t kMaxDescribedBytes = 60;

// `text` cut after kMaxDescribedBytes (at a character boundary), marked with "...".
std::string Shortened(const std::string& text) {
  if (text.size() <= kMaxDescribedBytes) return text;
  std::size_t end = 0;
  while (end < text.size()) {
    const std::size_t length = std::max<std::size_t>(Utf8Length(text, end), 1);
    if (end + length > kMaxDescribedBytes) break;
    end += length;
  }
  return text.substr(0, end) + "...";
}

void EmitJson(YAML::Emitter& out, const Json& value) {
  switch (value.type()) {
    case Json::value_t::object:
      out << YAML::BeginMap;
      for (const auto& [key, item] : value.items()) {
        out << YAML::Key << key << YAML::Value;
        EmitJson(out, item);
      }
      out << YAML::EndMap;
      return;
    case Json::value_t::array: {
      const bool scalars = std::none_of(value.begin(), value.end(),
                                        [](const Json& item) { return item.is_structured(); });
      out << (scalars ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
      for (const auto& item : value) EmitJson(out, item);
      out << YAML::EndSeq;
      return;
    }
    case Json::value_t::string:
      out << YAML::DoubleQuoted << value.get_ref<const std::string&>();
      return;
    case Json::value_t::null:
      out << YAML::Null;
      return;
    case Json::value_t::boolean:
      out << (value.get<bool>() ? "true" : "false");
      return;
    case Json::value_t::number_float:
      out << YamlNumberText(value.get<double>());
      return;
    default:
      out << value.dump();
      return;
  }
}

}  // namespace

std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const std::size_t length = Utf8Length(text, i);
    if (length > 1 || (length == 1 && byte >= 0x20 && byte != 0x7f)) {
      out.append(text.substr(i, length));
      i += length;
      continue;
    }
    if (byte == '\n') {
      out += "\\n";
    } else if (byte == '\r') {
      out += "\\r";
    } else if (byte == '\t') {
      out += "\\t";
    } else {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", byte);
      out += escape;
    }
    ++i;
  }
  return out;
}

YamlPath YamlPath::Child(std::string_view key) const {
  return YamlPath(file_, path_.empty() ? std::string(key) : path_ + "." + std::string(key));
}

YamlPath YamlPath::Item(std::size_t index) const {
  return YamlPath(file_, path_ + "[" + std::to_string(index) + "]");
}

void YamlPath::Fail(std::string_view problem) const {
  throw ConfigError(file_ + ": " + path_ + ": " + std::string(problem));
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

std::string DescribeYaml(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  if (node.IsNull()) return "null";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  if (IsPlainScalar(node)) return Shortened(node.Scalar());
  return "the string \"" + Shortened(node.Scalar()) + "\"";
}

void RequireSequence(const YAML::Node& node, const YamlPath& path,
                     std::optional<std::size_t> size) {
  if (!node.IsSequence()) {
    FailType(node, path,
             size ? "a list of " + std::to_string(*size) + " values" : std::string("a list"));
  }
  if (size && node.size() != *size) {
    path.Fail("expected a list of " + std::to_string(*size) + " values, got " +
              std::to_string(node.size()));
  }
}

bool YamlCodec<bool>::Read(const YAML::Node& node, const YamlPath& path) {
  if (IsPlainScalar(node)) {
    const std::string& text = node.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  FailType(node, path, "a boolean (true or false)");
}

int YamlCodec<int>::Read(const YAML::Node& node, const YamlPath& path) {
  return ReadInteger<int>(node, path, "an integer");
}

std::int64_t YamlCodec<std::int64_t>::Read(const YAML::Node& node, const YamlPath& path) {
  return ReadInteger<std::int64_t>(node, path, "an integer");
}

std::uint64_t YamlCodec<std::uint64_t>::Read(const YAML::Node& node, const YamlPath& path) {
  return ReadInteger<std::uint64_t>(node, path, "a non-negative integer");
}

double YamlCodec<double>::Read(const YAML::Node& node, const YamlPath& path) {
  if (IsPlainScalar(node)) {
    if (const auto value = ParseDouble(node.Scalar())) return *value;
  }
  FailType(node, path, "a number");
}

std::string YamlCodec<std::string>::Read(const YAML::Node& node, const YamlPath& path) {
  if (!node.IsScalar()) FailType(node, path, "a string");
  return node.Scalar();
}

YAML::Node JsonToYaml(const Json& value) {
  switch (value.type()) {
    case Json::value_t::object: {
      YAML::Node map(YAML::NodeType::Map);
      for (const auto& [key, item] : value.items()) map[key] = JsonToYaml(item);
      return map;
    }
    case Json::value_t::array: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const auto& item : value) list.push_back(JsonToYaml(item));
      return list;
    }
    case Json::value_t::string: {
      YAML::Node text(value.get<std::string>());
      text.SetTag("!");  // as if quoted: never read as a number
      return text;
    }
    case Json::value_t::null:
      return YAML::Node(YAML::NodeType::Null);
    case Json::value_t::number_float:
      return YAML::Node(YamlNumberText(value.get<double>()));
    default:  // booleans and integers
      return YAML::Node(value.dump());
  }
}

std::string JsonToYamlText(const Json& value) {
  YAML::Emitter out;
  EmitJson(out, value);
  return std::string(out.c_str()) + "\n";
}

}  // namespace fullcycle::lib
