// Python-compatible JSON text: repr-style doubles and json.dumps separators.
#include "lib/json_text.h"

#include <charconv>
#include <cmath>
#include <string_view>

namespace fullcycle::lib {
namespace {

// Python repr switches to scientific notation outside 1e-4 <= |x| < 1e16.
constexpr int kMinFixedExponent = -4;
constexpr int kMaxFixedExponent = 16;  // exclusive

// Fixed notation of the digits d0 d1 ... dn-1 scaled as d0.d1...dn-1 * 10^exponent.
std::string FixedNotation(std::string_view digits, int exponent) {
  std::string text;
  const int count = static_cast<int>(digits.size());
  if (exponent < 0) {
    text = "0.";
    text.append(static_cast<std::size_t>(-exponent - 1), '0');
    text.append(digits);
    return text;
  }
  const int integer_digits = exponent + 1;
  if (count <= integer_digits) {
    text.append(digits);
    text.append(static_cast<std::size_t>(integer_digits - count), '0');
    text += ".0";
  } else {
    text.append(digits.substr(0, static_cast<std::size_t>(integer_digits)));
    text += '.';
    text.append(digits.substr(static_cast<std::size_t>(integer_digits)));
  }
  return text;
}

void AppendString(std::string& out, const std::string& text) {
  // nlohmann's escaping of a lone string (ASCII kept, control characters escaped).
  out += Json(text).dump(-1, ' ', true);
}

}  // namespace

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  char buffer[64];
  // Shortest round-trip digits in the form [-]d[.ddd]e(+|-)XX.
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::scientific);
  const std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  const bool negative = text.front() == '-';
  const std::size_t e_pos = text.find('e');
  const std::string_view mantissa = text.substr(negative ? 1 : 0, e_pos - (negative ? 1 : 0));
  int exponent = 0;
  std::from_chars(text.data() + e_pos + 1 + (text[e_pos + 1] == '+' ? 1 : 0),
                  text.data() + text.size(), exponent);
  std::string digits;
  for (const char c : mantissa) {
    if (c != '.') digits += c;
  }
  if (exponent >= kMinFixedExponent && exponent < kMaxFixedExponent) {
    std::string fixed = negative ? "-" : "";
    fixed += FixedNotation(digits, exponent);
    return fixed;
  }
  return std::string(text);  // to_chars already writes Python's "1e-05" / "1.5e+16" form
}

void AppendJson(std::string& out, const Json& value) {
  switch (value.type()) {
    case Json::value_t::object: {
      out += '{';
      bool first = true;
      for (const auto& [key, item] : value.items()) {
        if (!first) out += ", ";
        first = false;
        AppendString(out, key);
        out += ": ";
        AppendJson(out, item);
      }
      out += '}';
      return;
    }
    case Json::value_t::array: {
      out += '[';
      bool first = true;
      for (const auto& item : value) {
        if (!first) out += ", ";
        first = false;
        AppendJson(out, item);
      }
      out += ']';
      return;
    }
    case Json::value_t::string:
      AppendString(out, value.get_ref<const std::string&>());
      return;
    case Json::value_t::number_float:
      out += FormatDouble(value.get<double>());
      return;
    default:  // null, boolean, integers: nlohmann's text is Python's
      out += value.dump();
      return;
  }
}

std::string DumpJson(const Json& value) {
  std::string out;
  AppendJson(out, value);
  return out;
}

}  // namespace fullcycle::lib
