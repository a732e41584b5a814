// JSON text with exact numbers: doubles printed as Python's repr does (shortest round trip), so
// every value parses back to the identical double and the lines match highway-env's recordings.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace fullcycle::lib {

// JSON values keep the insertion order of their keys (highway-env's dict order).
using Json = nlohmann::ordered_json;

// Python `repr(float)`: the shortest digits that round-trip, in fixed notation for decimal
// exponents in [-4, 16) ("25.0", "0.0001", "-0.0") and scientific otherwise ("5e-05", "1e+16").
// Non-finite values print as Python's json module writes them: NaN, Infinity, -Infinity.
std::string FormatDouble(double value);

// Appends `value` as one line of Python `json.dumps` text (", " and ": " separators).
void AppendJson(std::string& out, const Json& value);

// `value` as Python `json.dumps` text.
std::string DumpJson(const Json& value);

}  // namespace fullcycle::lib
