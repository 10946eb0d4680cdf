#include "streams/device_profile.hpp"

#include "common/json_fields.hpp"
#include "common/text_file.hpp"

#include <stdexcept>

namespace forearm {
namespace {

using json = nlohmann::json;

const char* const kTopKeys[] = {"format",        "version", "name", "description",
                                "documentation", "imu",     "emg"};
const char* const kImuKeys[] = {"predicate", "channels",   "temperature",
                                "gyro_unit", "accel_unit", "axes"};
const char* const kImuChannelKeys[] = {"gx", "gy", "gz", "ax", "ay", "az"};
const char* const kEmgKeys[] = {"predicate", "channels",    "unit",
                                "raw",       "highpass_hz", "lowpass_hz"};

ChannelRef channel_ref(const JsonFields& f, const json& v, const std::string& path) {
  if (v.is_number_integer() && v.get<int64_t>() >= 0) return int(v.get<int64_t>());
  if (v.is_string() && !v.get<std::string>().empty()) return v.get<std::string>();
  f.fail(path, "expected a channel index (0, 1, …) or the stream's channel label");
}

std::string optional_string(const JsonFields& f, const json& obj, const std::string& path,
                            const char* key) {
  return obj.contains(key) ? f.string(obj, path, key) : std::string();
}

ImuProfile parse_imu(const JsonFields& f, const json& j) {
  const std::string path = "imu";
  if (!j.is_object()) f.fail(path, "expected an object");
  f.reject_unknown(j, path, kImuKeys);
  ImuProfile p;
  p.predicate = optional_string(f, j, path, "predicate");
  p.gyro_unit = optional_string(f, j, path, "gyro_unit");
  p.accel_unit = optional_string(f, j, path, "accel_unit");
  if (j.contains("channels")) {
    const json& c = j["channels"];
    const std::string cp = path + ".channels";
    if (!c.is_object()) f.fail(cp, "expected an object such as {\"gx\": 0, …, \"az\": 5}");
    f.reject_unknown(c, cp, kImuChannelKeys);
    for (int axis = 0; axis < 3; ++axis) {
      const char* g = kImuChannelKeys[axis];
      const char* a = kImuChannelKeys[3 + axis];
      if (c.contains(g)) p.gyro[axis] = channel_ref(f, c[g], JsonFields::join(cp, g));
      if (c.contains(a)) p.accel[axis] = channel_ref(f, c[a], JsonFields::join(cp, a));
    }
  }
  if (j.contains("temperature"))
    p.temperature = channel_ref(f, j["temperature"], path + ".temperature");
  if (j.contains("axes")) {
    const json& a = j["axes"];
    const std::string ap = path + ".axes";
    if (!a.is_array() || a.size() != 3 || !a[0].is_string() || !a[1].is_string() ||
        !a[2].is_string()) {
      f.fail(
          ap,
          "expected three axis names such as [\"x\", \"-y\", \"-z\"] (S's x, y, z as device axes)");
    }
    p.s_from_device = f.parsed(ap, [&] {
      return axes_from_names(
          {a[0].get<std::string>(), a[1].get<std::string>(), a[2].get<std::string>()});
    });
  }
  return p;
}

EmgProfile parse_emg(const JsonFields& f, const json& j) {
  const std::string path = "emg";
  if (!j.is_object()) f.fail(path, "expected an object");
  f.reject_unknown(j, path, kEmgKeys);
  EmgProfile p;
  p.predicate = optional_string(f, j, path, "predicate");
  p.unit = optional_string(f, j, path, "unit");
  if (j.contains("channels")) {
    const json& c = f.array(j, path, "channels");
    if (c.size() != 2) f.fail(path + ".channels", "expected two channels [u1, u2]");
    for (size_t i = 0; i < 2; ++i)
      p.channels[i] = channel_ref(f, c[i], JsonFields::index(path + ".channels", i));
  }
  if (j.contains("raw")) p.raw = f.boolean(j, path, "raw");
  if (j.contains("highpass_hz")) p.envelope.highpass_hz = f.positive(j, path, "highpass_hz");
  if (j.contains("lowpass_hz")) p.envelope.lowpass_hz = f.positive(j, path, "lowpass_hz");
  if (!p.raw && (j.contains("highpass_hz") || j.contains("lowpass_hz"))) {
    f.fail(path + ".raw",
           "the envelope filter settings need \"raw\": true (the stream carries raw sEMG)");
  }
  return p;
}

}  // namespace

Mat3 axes_from_names(const std::array<std::string, 3>& names) {
  Mat3 m = Mat3::Zero();
  bool used[3] = {false, false, false};
  for (int row = 0; row < 3; ++row) {
    std::string n = names[size_t(row)];
    double sign = 1.0;
    if (!n.empty() && (n[0] == '-' || n[0] == '+')) {
      sign = n[0] == '-' ? -1.0 : 1.0;
      n = n.substr(1);
    }
    const int col = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
    if (col < 0)
      throw std::invalid_argument("'" + names[size_t(row)] +
                                  "' is not an axis (x, y, z, -x, -y, -z)");
    if (used[col]) throw std::invalid_argument("device axis " + n + " is named twice");
    used[col] = true;
    m(row, col) = sign;
  }
  if (m.determinant() < 0) {
    throw std::invalid_argument(
        "these axes make a left-handed frame (a mirror, not a rotation): flip one sign");
  }
  return m;
}

DeviceProfile parse_device_profile(const std::string& text, const std::string& where) {
  const JsonFields f(where);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(where + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) f.fail("", "expected a JSON object");
  f.reject_unknown(doc, "", kTopKeys);
  if (f.string(doc, "", "format") != "forearm-device-profile") {
    f.fail("format", "expected \"forearm-device-profile\"");
  }
  DeviceProfile p;
  p.version = int(f.integer(doc, "", "version"));
  if (p.version != 1)
    f.fail("version", "this forearm reads version 1, got " + std::to_string(p.version));
  p.name = f.string(doc, "", "name");
  p.description = optional_string(f, doc, "", "description");
  p.documentation = optional_string(f, doc, "", "documentation");
  if (doc.contains("imu")) p.imu = parse_imu(f, doc["imu"]);
  if (doc.contains("emg")) p.emg = parse_emg(f, doc["emg"]);
  if (!p.imu && !p.emg) f.fail("", "a profile needs an \"imu\" or an \"emg\" section");
  return p;
}

DeviceProfile load_device_profile(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text) throw std::runtime_error(path + ": cannot read the device profile");
  return parse_device_profile(*text, path);
}

}  // namespace forearm
