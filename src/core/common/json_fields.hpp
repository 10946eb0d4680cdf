#pragma once
// Typed reading of fields of a parsed JSON document, for files people may edit (TAC schedules
// and results): every error is one std::runtime_error "<where>: <field path>: <what is wrong>",
// e.g. "day1.json: runs[0].targets[3].radius_deg: must be > 0, got -2".

#include "common/quaternion.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace forearm {

class JsonFields {
 public:
  using json = nlohmann::json;

  // `where` names the source: a file, or "file:line" for one line of a JSON-lines file.
  explicit JsonFields(std::string where) : where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::runtime_error(where_ + ": " + (path.empty() ? std::string("(top level)") : path) +
                             ": " + what);
  }

  const json& member(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object()) fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(join(path, key), "missing");
    return *it;
  }

  double number(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_number())
      fail(join(path, key), std::string("expected a number, got ") + v.type_name());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(join(path, key), "not finite");
    return x;
  }

  // A number, or null for "undefined" (NaN).
  double number_or_nan(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (v.is_null()) return NAN;
    if (!v.is_number())
      fail(join(path, key), std::string("expected a number or null, got ") + v.type_name());
    return v.get<double>();
  }

  double positive(const json& obj, const std::string& path, const char* key) const {
    const double x = number(obj, path, key);
    if (!(x > 0)) fail(join(path, key), "must be > 0, got " + json(x).dump());
    return x;
  }

  int64_t integer(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_number_integer()) fail(join(path, key), "expected an integer");
    return v.get<int64_t>();
  }

  uint64_t unsigned_integer(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_number_unsigned()) fail(join(path, key), "expected an unsigned integer");
    return v.get<uint64_t>();
  }

  std::string string(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_string()) fail(join(path, key), "expected a string");
    return v.get<std::string>();
  }

  bool boolean(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_boolean()) fail(join(path, key), "expected true or false");
    return v.get<bool>();
  }

  Vec2 vec2(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    const std::string p = join(path, key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      fail(p, "expected [x, y] (two numbers)");
    const Vec2 out(v[0].get<double>(), v[1].get<double>());
    if (!out.allFinite()) fail(p, "not finite");
    return out;
  }

  const json& array(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key);
    if (!v.is_array()) fail(join(path, key), "expected an array");
    return v;
  }

  // A misspelt key would otherwise be ignored silently and the default used: every key of `obj`
  // must be one of `known`.
  template <typename Known>
  void reject_unknown(const json& obj, const std::string& path, const Known& known) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(std::begin(known), std::end(known), it.key()) != std::end(known)) continue;
      std::string names;
      for (const auto& k : known) names += (names.empty() ? "" : ", ") + std::string(k);
      fail(path.empty() ? it.key() : path + "." + it.key(), "unknown field (known: " + names + ")");
    }
  }

  // Runs a parser that throws std::invalid_argument (e.g. an enum name) and names the field.
  template <typename F>
  auto parsed(const std::string& path, F&& f) const {
    try {
      return f();
    } catch (const std::invalid_argument& e) {
      fail(path, e.what());
    }
  }

  static std::string join(const std::string& path, const char* key) {
    return path.empty() ? std::string(key) : path + "." + key;
  }
  static std::string index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  std::string where_;
};

}  // namespace forearm
