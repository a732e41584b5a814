// What a key table says of each config key besides how to read it: the values it accepts and
// what it means. `fullcycle-train --list-keys` prints it; docs/configuration.md is that output.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/json_text.h"

namespace fullcycle::lib {

// The values a key accepts beyond its type: an interval (of each item, for a list of numbers)
// and words. A number with an interval is finite (.inf and .nan are rejected). `conditional`
// marks a rule that depends on other keys: the interval then holds only as far as they allow,
// and config_keys_test, which checks every other interval against the loader, leaves it out.
struct Allowed {
  std::optional<double> low;   // unset: unbounded below
  std::optional<double> high;  // unset: unbounded above
  bool low_open = false;       // `low` itself is not allowed
  bool high_open = false;      // `high` itself is not allowed
  std::string note;            // more of the rule, in words
  bool finite = false;         // a number, finite (implied by an interval)
  bool conditional = false;

  // The same with `more` appended to the note (e.g. "0 = off").
  Allowed And(const std::string& more) const;
  // The same with a rule on other keys appended to the note: conditional.
  Allowed Given(const std::string& rule) const;
  bool has_interval() const { return low || high; }
  // Whether the loader enforces this of a number: an interval, or finiteness.
  bool has_bounds() const { return has_interval() || finite; }
};

Allowed Any();                               // every value of the type
Allowed Range(double low, double high);      // [low, high]
Allowed AtLeast(double low);                 // >= low
Allowed Above(double low);                   // > low
Allowed AboveUpTo(double low, double high);  // (low, high]
Allowed Finite();                            // any finite number
// Exactly one of the spellings `names` (of an enum, or a single supported value).
Allowed OneOf(const std::vector<std::string>& names);
// A rule in words only (conditional: nothing to probe).
Allowed Rule(const std::string& text);

// How a key is documented in its table: a one-line meaning (its unit first, in brackets, where
// it has one) and the values allowed.
struct KeyDoc {
  std::string meaning;
  Allowed allowed = Any();
};

// One documented key of a section.
struct KeyRow {
  std::string key;           // the dotted path below the section: "observation.features"
  std::string type;          // "integer", "number or null", "list of strings", ...
  std::string default_text;  // the default in YAML flow syntax; "" when there is none
  Allowed allowed;
  std::string meaning;
};

// "[1, 20]", "> 0", ">= 0", "finite", "`a`, `b`", the note after "; " (an integer key's bounds
// are printed as integers).
std::string AllowedText(const KeyRow& row);

// A default value in YAML flow syntax: `null`, `true`, `0.5`, `[20, 30]`, `sorted` (a string
// unquoted unless it is empty).
std::string DefaultText(const Json& value);

// Whether the row's type is an integer or a list of them (else a number's bounds apply).
bool IsIntegerType(const std::string& type);

// Rows of a nested section: `rows` with "<prefix>." before each key.
std::vector<KeyRow> Prefixed(const std::string& prefix, std::vector<KeyRow> rows);

}  // namespace fullcycle::lib
