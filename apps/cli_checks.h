// CLI11 validators shared by the apps, with messages that say what is expected.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <string>
#include <system_error>

namespace fullcycle::apps {

// A count: decimal digits (a leading '+' allowed) with a value from 1 to 2^63 - 1. CLI11's
// PositiveNumber accepts 2.5 (the conversion to an integer then fails with another message) and
// rejects 0 as "Value 0 not in range 0.000000 to 17976931348623157...", and CLI11's conversion
// to a long saturates a larger value instead of rejecting it: this says
// `--steps: expected a positive integer, got "0"`. A value too large for an int option is left
// to CLI11's conversion ("Could not convert").
inline CLI::Validator PositiveInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const char* first = text.data() + (!text.empty() && text.front() == '+' ? 1 : 0);
        const char* last = text.data() + text.size();
        long long value = 0;
        const bool sign = first != last && *first == '-';  // from_chars takes a '-'
        const auto [end, error] = std::from_chars(first, last, value);
        if (!sign && end == last && error == std::errc() && value >= 1) return {};
        if (!sign && end == last && error == std::errc::result_out_of_range) {
          return "expected a positive integer below 2^63, got \"" + text + "\"";
        }
        return "expected a positive integer, got \"" + text + "\"";
      },
      "POSITIVE");
}

}  // namespace fullcycle::apps
