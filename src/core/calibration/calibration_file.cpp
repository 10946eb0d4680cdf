#include "calibration/calibration_file.hpp"

#include "common/atomic_file.hpp"
#include "common/fnv1a.hpp"
#include "common/text_file.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>

namespace forearm {

using json = nlohmann::json;

// NaN is not JSON: unknown figures are written as null and read back as NaN.
json json_number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json json_vec3(const Vec3& v) {
  return json::array({json_number(v[0]), json_number(v[1]), json_number(v[2])});
}
json json_rows(const Mat3& m) {
  json r = json::array();
  for (int i = 0; i < 3; ++i) r.push_back(json::array({m(i, 0), m(i, 1), m(i, 2)}));
  return r;
}

namespace {

json num(double v) { return json_number(v); }
json vec(const Vec3& v) { return json_vec3(v); }
json rows(const Mat3& m) { return json_rows(m); }

struct Reader {
  std::string where;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw CalibrationFileError(where + ": " + field + ": " + what);
  }
  const json& get(const json& obj, const std::string& key, const std::string& path) const {
    if (!obj.is_object()) fail(path, "expected an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(path.empty() ? key : path + "." + key, "missing");
    return *it;
  }
  double number(const json& v, const std::string& field, bool allow_null = false) const {
    if (allow_null && v.is_null()) return NAN;
    if (!v.is_number())
      fail(field, "expected a number" + std::string(allow_null ? " or null" : ""));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "not finite");
    return d;
  }
  Vec3 vec3(const json& v, const std::string& field, bool allow_null = false) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected an array of 3 numbers");
    Vec3 r;
    for (int i = 0; i < 3; ++i)
      r[i] = number(v[i], field + "[" + std::to_string(i) + "]", allow_null);
    return r;
  }
  Mat3 mat3(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected 3 rows of 3 numbers");
    Mat3 m;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_array() || v[i].size() != 3) fail(field, "expected 3 rows of 3 numbers");
      for (int j = 0; j < 3; ++j)
        m(i, j) = number(v[i][j], field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
    return m;
  }
  double optional_number(const json& obj, const std::string& key, const std::string& path) const {
    auto it = obj.find(key);
    return it == obj.end() ? NAN : number(*it, path + "." + key, true);
  }
  Vec3 optional_vec3(const json& obj, const std::string& key, const std::string& path) const {
    auto it = obj.find(key);
    return it == obj.end() ? Vec3::Constant(NAN) : vec3(*it, path + "." + key, true);
  }
};

json triad(const TriadErrorModel& m, const char* bias_key, double bias_scale) {
  return {{"T", rows(m.misalignment)}, {"K", vec(m.scale)}, {bias_key, vec(m.bias * bias_scale)}};
}

TriadErrorModel read_triad(const Reader& r, const json& obj, const std::string& name,
                           const char* bias_key) {
  TriadErrorModel m;
  m.misalignment = r.mat3(r.get(obj, "T", name), name + ".T");
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(m.misalignment(i, i) - 1.0) > 1e-9) {
      r.fail(name + ".T", "the diagonal must be 1 (the scale factors are in K)");
    }
  }
  if (name == "accel" &&
      (m.misalignment(1, 0) != 0 || m.misalignment(2, 0) != 0 || m.misalignment(2, 1) != 0)) {
    r.fail(name + ".T",
           "must be upper triangular (eq. 3.4: the accelerometer defines the orthogonal frame)");
  }
  m.scale = r.vec3(r.get(obj, "K", name), name + ".K");
  for (int i = 0; i < 3; ++i) {
    if (!(m.scale[i] > 0)) r.fail(name + ".K", "scale factors must be positive");
  }
  m.bias = r.vec3(r.get(obj, bias_key, name), name + "." + bias_key);
  return m;
}

}  // namespace

json calibration_to_json(const ImuCalibration& c) {
  json j;
  j["format"] = "forearm-calibration";
  j["version"] = kCalibrationFileVersion;
  j["model"] = "a0 = T_a K_a (a_m - b_a(T)), w0 = T_g K_g (w_m - b_g(T)); thesis eq. 3.2-3.5";
  j["device_serial"] = c.device_serial;
  j["created_utc"] = c.created_utc;
  j["source"] = c.source;
  j["g_m_s2"] = c.g_m_s2;

  json a = triad(c.accel, "b_m_s2", 1.0);
  a["misalignment_deg"] = {{"alpha_yz", rad_to_deg(-c.accel.misalignment(0, 1))},
                           {"alpha_zy", rad_to_deg(c.accel.misalignment(0, 2))},
                           {"alpha_zx", rad_to_deg(-c.accel.misalignment(1, 2))}};
  a["sigma"] = {{"misalignment_deg", vec(c.accel_misalignment_sigma_rad * kDegPerRad)},
                {"K", vec(c.accel_scale_sigma)},
                {"b_m_s2", vec(c.accel_bias_sigma_m_s2)}};
  a["poses"] = c.poses;
  a["held_out_mae_before_m_s2"] = num(c.accel_mae_before_m_s2);
  a["held_out_mae_after_m_s2"] = num(c.accel_mae_after_m_s2);
  j["accel"] = a;

  json g = triad(c.gyro, "b_rad_s", 1.0);
  const Mat3& t = c.gyro.misalignment;
  g["misalignment_deg"] = {{"beta_yz", rad_to_deg(-t(0, 1))}, {"beta_zy", rad_to_deg(t(0, 2))},
                           {"beta_xz", rad_to_deg(t(1, 0))},  {"beta_zx", rad_to_deg(-t(1, 2))},
                           {"beta_xy", rad_to_deg(-t(2, 0))}, {"beta_yx", rad_to_deg(t(2, 1))}};
  json ms = json::array();
  for (double s : c.gyro_misalignment_sigma_rad) ms.push_back(num(rad_to_deg(s)));
  g["sigma"] = {{"misalignment_deg", ms},
                {"K", vec(c.gyro_scale_sigma)},
                {"b_rad_s", vec(c.gyro_bias_sigma_rad_s)}};
  g["transitions"] = c.transitions;
  g["held_out_direction_rms_before_deg"] = num(rad_to_deg(c.gyro_rms_before_rad));
  g["held_out_direction_rms_after_deg"] = num(rad_to_deg(c.gyro_rms_after_rad));
  j["gyro"] = g;

  if (c.temperature.present) {
    const auto& tm = c.temperature;
    json ac = json::array(), gc = json::array();
    for (int i = 0; i < 3; ++i) {
      ac.push_back(vec(tm.accel_m_s2[i]));
      gc.push_back(vec(tm.gyro_rad_s[i]));
    }
    j["temperature"] = {{"reference_c", tm.reference_c},
                        {"order", tm.order},
                        {"span_c", tm.span_c},
                        {"accel_bias_m_s2_per_K^i", ac},
                        {"gyro_bias_rad_s_per_K^i", gc}};
  } else {
    j["temperature"] = nullptr;
  }
  return j;
}

ImuCalibration calibration_from_json(const json& j, const std::string& where) {
  const Reader r{where};
  if (!j.is_object()) r.fail("(top level)", "expected a JSON object");
  const json& format = r.get(j, "format", "");
  if (!format.is_string() || format.get<std::string>() != "forearm-calibration") {
    r.fail("format", "expected \"forearm-calibration\"; this is not a forearm calibration file");
  }
  const json& version = r.get(j, "version", "");
  if (!version.is_number_integer()) r.fail("version", "expected an integer");
  const int v = version.get<int>();
  if (v > kCalibrationFileVersion) {
    r.fail("version", std::to_string(v) + " is newer than this forearm reads (" +
                          std::to_string(kCalibrationFileVersion) + "): update forearm");
  }
  if (v < 1) r.fail("version", "must be at least 1");
  ImuCalibration c;
  auto string_field = [&](const char* key) -> std::string {
    auto it = j.find(key);
    if (it == j.end() || it->is_null()) return "";
    if (!it->is_string()) r.fail(key, "expected a string");
    return it->get<std::string>();
  };
  c.device_serial = string_field("device_serial");
  c.created_utc = string_field("created_utc");
  c.source = string_field("source");
  c.g_m_s2 = r.number(r.get(j, "g_m_s2", ""), "g_m_s2");
  if (!(c.g_m_s2 > 0)) r.fail("g_m_s2", "must be positive");

  const json& a = r.get(j, "accel", "");
  c.accel = read_triad(r, a, "accel", "b_m_s2");
  if (auto it = a.find("sigma"); it != a.end() && it->is_object()) {
    c.accel_misalignment_sigma_rad =
        r.optional_vec3(*it, "misalignment_deg", "accel.sigma") * kRadPerDeg;
    c.accel_scale_sigma = r.optional_vec3(*it, "K", "accel.sigma");
    c.accel_bias_sigma_m_s2 = r.optional_vec3(*it, "b_m_s2", "accel.sigma");
  }
  if (auto it = a.find("poses"); it != a.end())
    c.poses = static_cast<int>(r.number(*it, "accel.poses"));
  c.accel_mae_before_m_s2 = r.optional_number(a, "held_out_mae_before_m_s2", "accel");
  c.accel_mae_after_m_s2 = r.optional_number(a, "held_out_mae_after_m_s2", "accel");

  const json& g = r.get(j, "gyro", "");
  c.gyro = read_triad(r, g, "gyro", "b_rad_s");
  if (auto it = g.find("sigma"); it != g.end() && it->is_object()) {
    if (auto m = it->find("misalignment_deg"); m != it->end()) {
      if (!m->is_array() || m->size() != 6)
        r.fail("gyro.sigma.misalignment_deg", "expected an array of 6 numbers");
      for (int i = 0; i < 6; ++i) {
        c.gyro_misalignment_sigma_rad[i] =
            r.number((*m)[i], "gyro.sigma.misalignment_deg[" + std::to_string(i) + "]", true) *
            kRadPerDeg;
      }
    }
    c.gyro_scale_sigma = r.optional_vec3(*it, "K", "gyro.sigma");
    c.gyro_bias_sigma_rad_s = r.optional_vec3(*it, "b_rad_s", "gyro.sigma");
  }
  if (auto it = g.find("transitions"); it != g.end())
    c.transitions = static_cast<int>(r.number(*it, "gyro.transitions"));
  c.gyro_rms_before_rad =
      r.optional_number(g, "held_out_direction_rms_before_deg", "gyro") * kRadPerDeg;
  c.gyro_rms_after_rad =
      r.optional_number(g, "held_out_direction_rms_after_deg", "gyro") * kRadPerDeg;

  auto t = j.find("temperature");
  if (t != j.end() && !t->is_null()) {
    auto& tm = c.temperature;
    tm.present = true;
    tm.reference_c = r.number(r.get(*t, "reference_c", "temperature"), "temperature.reference_c");
    tm.order = static_cast<int>(r.number(r.get(*t, "order", "temperature"), "temperature.order"));
    if (tm.order < 0 || tm.order > 3) r.fail("temperature.order", "must be 0 to 3");
    tm.span_c = r.optional_number(*t, "span_c", "temperature");
    for (const char* key : {"accel_bias_m_s2_per_K^i", "gyro_bias_rad_s_per_K^i"}) {
      const std::string field = std::string("temperature.") + key;
      const json& arr = r.get(*t, key, "temperature");
      if (!arr.is_array() || arr.size() != 3)
        r.fail(field, "expected 3 rows (orders 1, 2, 3) of 3 axes");
      auto& dst = key[0] == 'a' ? tm.accel_m_s2 : tm.gyro_rad_s;
      for (int i = 0; i < 3; ++i) dst[i] = r.vec3(arr[i], field + "[" + std::to_string(i) + "]");
    }
  }
  return c;
}

std::string calibration_id(const ImuCalibration& c) {
  // FNV-1a: stable across runs and platforms, unlike std::hash. From a basis one decimal digit
  // short of the published one (1469598103934665603 for 14695981039346656037): every calibration
  // id made so far, in files and logs, was made with it, so it stays.
  const uint64_t h = fnv1a64(calibration_to_json(c).dump(), 1469598103934665603ull);
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", unsigned((h >> 32) ^ (h & 0xffffffffu)));
  return (c.device_serial.empty() ? std::string("unknown") : c.device_serial) + "-" + hex;
}

void save_calibration_file(const std::string& path, const ImuCalibration& c) {
  try {
    write_file_atomically(path, calibration_to_json(c).dump(2) + "\n");
  } catch (const AtomicFileError& e) {
    throw CalibrationFileError(e.what());
  }
}

ImuCalibration load_calibration_file(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text)
    throw CalibrationFileError("cannot open calibration file '" + path +
                               "': " + std::strerror(errno));
  json j;
  try {
    j = json::parse(*text);
  } catch (const json::parse_error& e) {
    throw CalibrationFileError(path + ": not valid JSON: " + e.what());
  }
  return calibration_from_json(j, path);
}

}  // namespace forearm
