// First-difference search over the JSON form of trajectory records.
#include "lib/trajectory_compare.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>

#include "lib/json_text.h"

namespace fullcycle::lib {
namespace {

std::string Text(const Json& value) {
  if (value.is_number_float()) {
    char buffer[40];
    std::snprintf(buffer, sizeof(buffer), "%.17g", value.get<double>());
    return buffer;
  }
  return value.dump();
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

bool SameNumber(const Json& a, const Json& b) {
  if (a.is_number_integer() && b.is_number_integer()) return a == b;
  if (a.is_number_integer() != b.is_number_integer()) return false;  // 25 vs 25.0
  return std::bit_cast<std::uint64_t>(a.get<double>()) ==
         std::bit_cast<std::uint64_t>(b.get<double>());
}

// The first differing path below `path`, filling `out`; false if none.
bool FirstDifference(const Json& expected, const Json& actual, const std::string& path,
                     Mismatch& out) {
  auto differ = [&](const std::string& at, std::string e, std::string a) {
    out.path = at;
    out.expected = std::move(e);
    out.actual = std::move(a);
    return true;
  };
  if (expected.is_number() && actual.is_number()) {
    return !SameNumber(expected, actual) && differ(path, Text(expected), Text(actual));
  }
  if (expected.type() != actual.type()) return differ(path, Text(expected), Text(actual));
  if (expected.is_object()) {
    for (const auto& [key, value] : expected.items()) {
      const auto it = actual.find(key);
      if (it == actual.end()) return differ(Join(path, key), Text(value), "(missing)");
      if (FirstDifference(value, *it, Join(path, key), out)) return true;
    }
    for (const auto& [key, value] : actual.items()) {
      if (!expected.contains(key)) return differ(Join(path, key), "(missing)", Text(value));
    }
    return false;
  }
  if (expected.is_array()) {
    if (expected.size() != actual.size()) {
      return differ(path, std::to_string(expected.size()) + " items",
                    std::to_string(actual.size()) + " items");
    }
    for (std::size_t i = 0; i < expected.size(); ++i) {
      if (FirstDifference(expected[i], actual[i], path + "[" + std::to_string(i) + "]", out)) {
        return true;
      }
    }
    return false;
  }
  return expected != actual && differ(path, Text(expected), Text(actual));
}

std::string Label(const TrajectoryRecord& record) {
  return std::string(record.type == RecordType::kReset ? "reset" : "step") + ", episode " +
         std::to_string(record.episode) + ", t " + std::to_string(record.t);
}

}  // namespace

std::optional<Mismatch> CompareRecords(const std::vector<TrajectoryRecord>& expected,
                                       const std::vector<TrajectoryRecord>& actual) {
  const std::size_t common = std::min(expected.size(), actual.size());
  for (std::size_t i = 0; i < common; ++i) {
    Mismatch mismatch;
    if (FirstDifference(RecordToJson(expected[i]), RecordToJson(actual[i]), "", mismatch)) {
      mismatch.record_index = i;
      mismatch.record_label = Label(expected[i]);
      return mismatch;
    }
  }
  if (expected.size() == actual.size()) return std::nullopt;
  Mismatch mismatch;
  mismatch.record_index = common;
  mismatch.record_label = common < expected.size() ? Label(expected[common]) + " missing"
                                                   : Label(actual[common]) + " extra";
  mismatch.expected = std::to_string(expected.size()) + " records";
  mismatch.actual = std::to_string(actual.size()) + " records";
  return mismatch;
}

std::string FormatMismatch(const Mismatch& mismatch, const std::string& file) {
  return file + ": record " + std::to_string(mismatch.record_index) + " (line " +
         std::to_string(mismatch.record_index + 2) + "; " + mismatch.record_label +
         "): " + (mismatch.path.empty() ? std::string("record count") : mismatch.path) +
         ": expected " + mismatch.expected + ", actual " + mismatch.actual;
}

}  // namespace fullcycle::lib
