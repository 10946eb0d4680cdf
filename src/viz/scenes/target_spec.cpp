#include "viz/scenes/target_spec.hpp"

#include "common/text.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace forearm::viz {

namespace {

constexpr double kMaxDeg = 90.0;

}  // namespace

std::optional<TargetSpec> parse_target_deg(const std::string& text, std::string& error) {
  std::vector<std::string> fields;
  for (std::size_t pos = 0;;) {
    const std::size_t comma = text.find(',', pos);
    fields.push_back(text.substr(pos, comma == std::string::npos ? comma : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  double values[3] = {0, 0, 0};
  bool ok = fields.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const std::optional<double> v = to_double(fields[i]);
    ok = v.has_value();
    if (ok) values[i] = *v;
  }
  if (!ok) {
    error = fmt::format(
        "expected X,Y,R in degrees (target centre φ1,φ2 and radius, e.g. 30,20,6), got '{}'", text);
    return std::nullopt;
  }
  const double x = values[0], y = values[1], r = values[2];
  if (std::abs(x) > kMaxDeg || std::abs(y) > kMaxDeg) {
    error = fmt::format("target centre ({}, {}) deg is outside the ±90 deg plot", x, y);
    return std::nullopt;
  }
  if (!(r > 0.0) || r > kMaxDeg) {
    error = fmt::format("target radius {} deg must be in (0, 90]", r);
    return std::nullopt;
  }
  return TargetSpec{Vec2(deg_to_rad(x), deg_to_rad(y)), deg_to_rad(r)};
}

}  // namespace forearm::viz
