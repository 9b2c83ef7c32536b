#pragma once
// A JSON object seen through its key path, for strict scene parsing: typed getters with
// defaults, required keys, and a finish() that rejects every key that was never read. Errors are
// SceneError("<file>: <key.path>: <problem>").

#include "apps/scene.hpp"

#include <nlohmann/json.hpp>

#include <climits>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace inflate_app {

using nlohmann::json;

// The text of a scene file as JSON, strictly: a syntax error, a number beyond the range of a
// double (1e400) or a key given twice in one object (JSON would keep the last silently) raise
// SceneError(file, key path where the parser stopped, problem with the line). Every scene reader
// (run, mesh, gas) parses through it.
json parse_scene_json(const std::string& text, const std::string& file);
// The text of a scene file; SceneError(path, "", ...) if it cannot be read or is larger than
// 256 MB (a scene of 30 000 gas compartments is 2 MB; /dev/zero would never end).
std::string read_scene_file(const std::string& path);

// A JSON object seen through its key path; remembers which keys were read so that unknown keys
// can be reported.
class Section {
 public:
  Section(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {
    if (!j_.is_object()) fail("", "must be an object");
  }

  bool has(const std::string& key) const { return j_.contains(key); }

  double number(const std::string& key, double fallback, bool required = false) {
    seen_.insert(key);
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (a number)");
      return fallback;
    }
    const json& v = j_.at(key);
    if (!v.is_number()) fail(key, "must be a number, got " + std::string(v.type_name()));
    return v.get<double>();
  }
  double required_number(const std::string& key) { return number(key, 0, true); }

  // A whole number in [lo, hi], checked as the JSON number it is before any conversion (1e10
  // compartments must not become -2147483648).
  long integer(const std::string& key, long fallback, long lo, long hi, bool required = false) {
    seen_.insert(key);
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (a whole number)");
      return fallback;
    }
    const json& v = j_.at(key);
    if (!v.is_number()) fail(key, "must be a whole number, got " + std::string(v.type_name()));
    if (v.is_number_integer()) {  // exact: no double round trip for large integers
      const bool fits = !v.is_number_unsigned() || v.get<unsigned long long>() <= static_cast<unsigned long long>(LLONG_MAX);
      const bool in = fits && v.get<long long>() >= lo && v.get<long long>() <= hi;
      if (!in) fail(key, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
      return static_cast<long>(v.get<long long>());
    }
    const double d = v.get<double>();
    std::ostringstream shown;
    shown << d;
    if (!(d == std::floor(d))) fail(key, "must be a whole number, got " + shown.str());
    if (!(d >= static_cast<double>(lo) && d <= static_cast<double>(hi)))
      fail(key, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + shown.str());
    return static_cast<long>(d);
  }

  std::string text(const std::string& key, const std::string& fallback, bool required = false) {
    seen_.insert(key);
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (a string)");
      return fallback;
    }
    const json& v = j_.at(key);
    if (!v.is_string()) fail(key, "must be a string, got " + std::string(v.type_name()));
    return v.get<std::string>();
  }

  bool boolean(const std::string& key, bool fallback) {
    seen_.insert(key);
    if (!j_.contains(key)) return fallback;
    const json& v = j_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false, got " + std::string(v.type_name()));
    return v.get<bool>();
  }

  std::vector<std::string> strings(const std::string& key) {
    seen_.insert(key);
    std::vector<std::string> out;
    if (!j_.contains(key)) return out;
    const json& v = j_.at(key);
    if (!v.is_array()) fail(key, "must be an array of strings");
    for (const json& s : v) {
      if (!s.is_string()) fail(key, "must be an array of strings");
      out.push_back(s.get<std::string>());
    }
    return out;
  }

  // An array of numbers (absent: fallback); with size > 0 it must have exactly that many.
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback, std::size_t size = 0) {
    seen_.insert(key);
    if (!j_.contains(key)) return fallback;
    const json& v = j_.at(key);
    const std::string what = size ? "an array of " + std::to_string(size) + " numbers" : "an array of numbers";
    if (!v.is_array() || (size && v.size() != size)) fail(key, "must be " + what);
    std::vector<double> out;
    for (const json& x : v) {
      if (!x.is_number()) fail(key, "must be " + what);
      out.push_back(x.get<double>());
    }
    return out;
  }

  Section section(const std::string& key, bool required = false) {
    seen_.insert(key);
    static const json empty = json::object();
    if (!j_.contains(key)) {
      if (required) fail(key, "is required (an object)");
      return Section(empty, join(key), file_);
    }
    return Section(j_.at(key), join(key), file_);
  }

  // The value at key as written; a missing key is "is required" (never the JSON library's error).
  const json& raw(const std::string& key) {
    seen_.insert(key);
    if (!j_.contains(key)) fail(key, "is required");
    return j_.at(key);
  }

  // Rejects keys that were never read.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(it.key(), "unknown key");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw SceneError(file_, key.empty() ? path_ : join(key), problem);
  }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }

 private:
  const json& j_;
  std::string path_;
  std::string file_;  // a copy: a Section made from a temporary name must not dangle (ASan: stack-use-after-scope)
  std::set<std::string> seen_;
};


inline void require_positive(Section& s, const std::string& key, double v) {
  if (!(v > 0)) s.fail(key, "must be > 0, got " + std::to_string(v));
}
inline void require_non_negative(Section& s, const std::string& key, double v) {
  if (!(v >= 0)) s.fail(key, "must be >= 0, got " + std::to_string(v));
}
inline void require_finite_non_negative(Section& s, const std::string& key, double v) {
  if (!(v >= 0 && std::isfinite(v))) s.fail(key, "must be finite and >= 0, got " + std::to_string(v));
}

// [[t, value], ...] with increasing t.
inline std::vector<std::pair<double, double>> read_table(Section& s, const std::string& key) {
  const json& v = s.raw(key);
  std::vector<std::pair<double, double>> out;
  if (!v.is_array()) s.fail(key, "must be an array of [time, value] pairs");
  for (const json& row : v) {
    if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
      s.fail(key, "must be an array of [time, value] pairs");
    out.emplace_back(row[0].get<double>(), row[1].get<double>());
  }
  return out;
}

}  // namespace inflate_app
