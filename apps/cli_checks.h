// What the apps share on their command lines: the exit code of bad input, flag parsing that
// reports a bad flag in one line with that code, and validators whose messages say what is
// expected.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>

#include "env/certified_pow.h"

namespace fullcycle::apps {

// The exit code of every app for bad input: a bad flag, config, file or value.
inline constexpr int kExitBadInput = 2;

// Parses the command line. --help prints its text and gives 0; a bad or missing flag prints
// "<program>: <what is wrong> (see --help)" on one line of stderr and gives kExitBadInput
// (CLI11_PARSE would exit 105-109, a code per error kind, after two lines). nullopt: go on.
// Subcommand callbacks run inside, as with CLI11_PARSE.
inline std::optional<int> ParseFlags(CLI::App& app, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "%s: %s (see --help)\n", program, error.what());
    return kExitBadInput;
  }
  return std::nullopt;
}

// A bad FULLCYCLE_POW_KERNEL is bad input too: reported ("<program>: FULLCYCLE_POW_KERNEL=...")
// with kExitBadInput before any work, not as an exception from the middle of a run.
inline std::optional<int> CheckPowKernelVariable(const char* program) {
  try {
    (void)env::AutoPowPath();
  } catch (const std::invalid_argument& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return kExitBadInput;
  }
  return std::nullopt;
}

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
