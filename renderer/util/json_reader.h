#pragma once
// Typed, range-checked reading of one JSON object, for every input the renderer parses.
// Each getter names the full key path in its error; finish() rejects the keys nobody asked for,
// so a misspelt option is an error instead of a silently ignored default.
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/input_error.h"
#include "util/printable.h"

namespace mcrt {

// A value as a message quotes it: its compact JSON, at most a short prefix.
inline std::string shown_json(const nlohmann::json& value) {
  return printable_prefix(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), kQuotedPrefixBytes);
}

class JsonReader {
 public:
  // `path` is the object's own key path ("" for the top level, "integrator.roulette" ...).
  JsonReader(const nlohmann::json& object, std::string path) : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) throw InputError(path_.empty() ? "job" : path_, "expected a JSON object");
  }

  // An empty key is shown as "" so that the path still names it.
  std::string key_path(const std::string& key) const {
    const std::string shown = key.empty() ? "\"\"" : key;
    return path_.empty() ? shown : path_ + "." + shown;
  }
  bool has(const std::string& key) const { return object_.contains(key) && !object_.at(key).is_null(); }

  // The raw value, marked as read; null when absent.
  const nlohmann::json& value(const std::string& key) {
    read_.insert(key);
    static const nlohmann::json null_value;
    return object_.contains(key) ? object_.at(key) : null_value;
  }

  int64_t integer(const std::string& key, int64_t fallback, int64_t min,
                  int64_t max = std::numeric_limits<int64_t>::max()) {
    const nlohmann::json& v = value(key);
    if (v.is_null()) return fallback;
    if (!v.is_number_integer()) throw InputError(key_path(key), expected_integer(min, max) + ", got " + shown_json(v));
    const int64_t i = v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(std::numeric_limits<int64_t>::max())
                          ? std::numeric_limits<int64_t>::max()
                          : v.get<int64_t>();
    if (i < min || i > max) throw InputError(key_path(key), expected_integer(min, max) + ", got " + shown_json(v));
    return i;
  }

  // A finite number in [min, max], or in (min, max] when `min_exclusive`.
  double number(const std::string& key, double fallback, double min, double max, bool min_exclusive = false) {
    const nlohmann::json& v = value(key);
    if (v.is_null()) return fallback;
    const std::string range = std::string(min_exclusive ? "(" : "[") + format(min) + ", " + format(max) + "]";
    if (!v.is_number()) throw InputError(key_path(key), "expected a number in " + range + ", got " + shown_json(v));
    const double d = v.get<double>();
    if (!(d <= max) || !(min_exclusive ? d > min : d >= min))
      throw InputError(key_path(key), "expected a number in " + range + ", got " + shown_json(v));
    return d;
  }

  bool boolean(const std::string& key, bool fallback) {
    const nlohmann::json& v = value(key);
    if (v.is_null()) return fallback;
    if (!v.is_boolean()) throw InputError(key_path(key), "expected true or false, got " + shown_json(v));
    return v.get<bool>();
  }

  // A string; empty `fallback` with `required` makes it mandatory.
  std::string string(const std::string& key, const std::string& fallback, bool required = false) {
    const nlohmann::json& v = value(key);
    if (v.is_null()) {
      if (required) throw InputError(key_path(key), "required, expected a string");
      return fallback;
    }
    if (!v.is_string()) throw InputError(key_path(key), "expected a string, got " + shown_json(v));
    return v.get<std::string>();
  }

  // One of `choices`.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices) {
    const std::string s = string(key, fallback);
    for (const std::string& c : choices)
      if (s == c) return s;
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
    throw InputError(key_path(key), "expected one of " + list + ", got " + quoted_prefix(s));
  }

  // Every key of the object was read, or the first stray one is an error.
  void finish() const {
    for (const auto& [key, unused] : object_.items())
      if (!read_.count(key)) throw InputError(key_path(printable_prefix(key, kQuotedPrefixBytes)), "unknown key");
  }

 private:
  static std::string format(double d) { return nlohmann::json(d).dump(); }
  static std::string expected_integer(int64_t min, int64_t max) {
    if (max == std::numeric_limits<int64_t>::max()) return "expected an integer >= " + std::to_string(min);
    return "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  }

  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace mcrt
