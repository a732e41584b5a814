// Allowed values and defaults of config keys as text.
#include "lib/key_doc.h"

#include <charconv>
#include <cmath>
#include <cstdint>

namespace fullcycle::lib {
namespace {

// Integers below this print as digits, even when held in a double [-].
constexpr double kLargestPlainInteger = 1e15;

// A bound as text: an integral value as digits ("86400", "1000000"), else the shortest digits
// that round-trip ("0.0125").
std::string BoundText(double value, bool integer) {
  if ((integer || value == std::trunc(value)) && std::fabs(value) < kLargestPlainInteger) {
    return std::to_string(static_cast<std::int64_t>(value));
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string IntervalText(const Allowed& allowed, bool integer) {
  const auto text = [&](double value) { return BoundText(value, integer); };
  std::string out;
  if (allowed.low && allowed.high) {
    out.append(allowed.low_open ? "(" : "[").append(text(*allowed.low)).append(", ");
    out.append(text(*allowed.high)).append(allowed.high_open ? ")" : "]");
  } else if (allowed.low) {
    out.append(allowed.low_open ? "> " : ">= ").append(text(*allowed.low));
  } else if (allowed.high) {
    out.append(allowed.high_open ? "< " : "<= ").append(text(*allowed.high));
  }
  return out;
}

}  // namespace

Allowed Allowed::And(const std::string& more) const {
  Allowed out = *this;
  out.note += (out.note.empty() ? "" : "; ") + more;
  return out;
}

Allowed Allowed::Given(const std::string& rule) const {
  Allowed out = And(rule);
  out.conditional = true;
  return out;
}

Allowed Any() { return {}; }

Allowed Range(double low, double high) {
  Allowed allowed;
  allowed.low = low;
  allowed.high = high;
  return allowed;
}

Allowed AtLeast(double low) {
  Allowed allowed;
  allowed.low = low;
  return allowed;
}

Allowed Above(double low) {
  Allowed allowed = AtLeast(low);
  allowed.low_open = true;
  return allowed;
}

Allowed AboveUpTo(double low, double high) {
  Allowed allowed = Range(low, high);
  allowed.low_open = true;
  return allowed;
}

Allowed Finite() {
  Allowed allowed = Any().And("finite");
  allowed.finite = true;
  return allowed;
}

Allowed OneOf(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "`" : ", `") + name + "`";
  return Any().And(list);
}

Allowed Rule(const std::string& text) { return Any().Given(text); }

bool IsIntegerType(const std::string& type) { return type.find("integer") != std::string::npos; }

std::string AllowedText(const KeyRow& row) {
  const std::string interval = IntervalText(row.allowed, IsIntegerType(row.type));
  if (interval.empty()) return row.allowed.note;
  return row.allowed.note.empty() ? interval : interval + "; " + row.allowed.note;
}

std::string DefaultText(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::string: {
      const auto& text = value.get_ref<const std::string&>();
      return text.empty() ? "\"\"" : text;
    }
    case Json::value_t::number_float:
      return BoundText(value.get<double>(), false);
    case Json::value_t::array: {
      std::string list;
      for (const auto& item : value) list += (list.empty() ? "" : ", ") + DefaultText(item);
      return "[" + list + "]";
    }
    default:  // booleans and integers
      return value.dump();
  }
}

std::vector<KeyRow> Prefixed(const std::string& prefix, std::vector<KeyRow> rows) {
  for (KeyRow& row : rows) row.key = prefix + "." + row.key;
  return rows;
}

}  // namespace fullcycle::lib
