#include "viz/scenes/hand_model.hpp"

namespace forearm::viz {

namespace {

using Eigen::Vector3f;

struct Finger {
  float y;       // lateral position; the index finger is next to the thumb (+y)
  float length;  // from the knuckle to the start of the tip cap
};
constexpr Finger kFingers[] = {
    {0.031f, 0.074f}, {0.0105f, kHandMiddleFingerLength}, {-0.0105f, 0.076f}, {-0.031f, 0.060f}};

}  // namespace

HandModel make_hand_model() {
  HandModel model;
  // A socket tapering towards the wrist, like a forearm.
  add_cylinder(model.socket, Vector3f(kHandSocketStartX, 0, 0), Vector3f(kHandRotatorStartX, 0, 0),
               0.047f, 0.039f, kSocketColour, 40);
  add_cylinder(model.rotator, Vector3f(kHandRotatorStartX, 0, 0), Vector3f(-0.004f, 0, 0), 0.035f,
               0.033f, kRotatorColour, 40);
  // A nub on the rotator so a pure rotation (φ1) is visible even where the hand is hidden.
  add_box(model.rotator, Vector3f(-0.02f, 0, 0.035f), Vector3f(0.01f, 0.006f, 0.004f),
          kSocketColour);

  // The wrist: a hinge-like roll across the flexion axis (y).
  add_capsule(model.hand, Vector3f(0.004f, -0.026f, 0), Vector3f(0.004f, 0.026f, 0), 0.019f,
              kHandColour);
  const float palm_mid_x = 0.5f * (kHandPalmStartX + kHandPalmEndX);
  add_box(model.hand, Vector3f(palm_mid_x, 0, 0),
          Vector3f(0.5f * (kHandPalmEndX - kHandPalmStartX), kHandPalmHalfWidth,
                   kHandPalmHalfThickness),
          kHandColour);
  for (const Finger& f : kFingers)
    add_capsule(model.hand, Vector3f(kHandPalmEndX - 0.004f, f.y, 0),
                Vector3f(kHandPalmEndX + f.length, f.y, 0), kHandFingerRadius, kHandColour, 16, 4);
  // The thumb, in two segments, out of the palm's +y side and slightly towards the palm (−z).
  const Vector3f thumb_base(0.03f, 0.036f, -0.006f), thumb_joint(0.062f, 0.068f, -0.014f),
      thumb_tip(0.092f, 0.084f, -0.018f);
  add_capsule(model.hand, thumb_base, thumb_joint, 0.0115f, kHandColour, 16, 4);
  add_capsule(model.hand, thumb_joint, thumb_tip, 0.0098f, kHandColour, 16, 4);
  return model;
}

Eigen::Isometry3f rotator_pose(double phi1_rad) {
  return Eigen::Isometry3f(Eigen::AngleAxisf(float(phi1_rad), Vector3f::UnitX()));
}

Eigen::Isometry3f hand_pose(double phi1_rad, double phi2_rad) {
  return rotator_pose(phi1_rad) * Eigen::AngleAxisf(float(phi2_rad), Vector3f::UnitY());
}

}  // namespace forearm::viz
