#pragma once
// The "--target-deg X,Y,R" option: a cursor target given by a person, in degrees (docs/design.md:
// degrees only at the UI), converted to the rad the scene and the messages use.

#include "common/quaternion.hpp"

#include <optional>
#include <string>

namespace forearm::viz {

struct TargetSpec {
  Vec2 centre_rad = Vec2::Zero();
  double radius_rad = 0;
};

// Parses "X,Y,R" (φ1, φ2 of the centre and the radius, degrees; spaces allowed). The centre
// must lie within ±90° and the radius in (0, 90]. On failure returns nullopt and sets `error`
// to what is wrong, for a one-line message.
std::optional<TargetSpec> parse_target_deg(const std::string& text, std::string& error);

}  // namespace forearm::viz
