#pragma once
// The virtual prosthesis of the repositioning task (thesis Fig. 5.11), made in code: a socket
// (the forearm), a wrist rotator, and a hand (palm, four fingers, a two-segment thumb) as
// boxes, capsules and cylinders. Units are metres.
//
// Model frame = the forearm frame B of docs/design.md: x along the forearm towards the hand, y the
// elbow flexion axis, z completing a right-handed frame. The wrist joint is at the origin, the
// socket lies along −x, the fingers along +x; at the neutral pose (φ1, φ2) = (0, 0) the palm
// faces −z and the thumb is on the +y side.
//
// Pose (two rigid groups, the rotator proximal to the flexion joint as in a prosthetic wrist):
//   rotator → B:  R_x(φ1)                     (pronation/supination about the forearm axis)
//   hand    → B:  R_x(φ1) · R_y(φ2)           (flexion/extension at the wrist, after rotation)
// so positive φ1 turns the thumb (+y) towards +z, and positive φ2 bends the fingers towards the
// palm (x̂ → (cos φ2, 0, −sin φ2) before the rotation). The socket does not move.

#include "viz/gl/mesh3d.hpp"

namespace forearm::viz {

// Key points (model frame, neutral pose) that tests and the camera reason about.
inline constexpr float kHandSocketStartX = -0.26f;  // the socket runs from here to the rotator
inline constexpr float kHandRotatorStartX = -0.035f;
inline constexpr float kHandPalmStartX = 0.015f;
inline constexpr float kHandPalmEndX = 0.105f;
inline constexpr float kHandPalmHalfWidth = 0.042f;      // in y
inline constexpr float kHandPalmHalfThickness = 0.014f;  // in z
inline constexpr float kHandFingerRadius = 0.0085f;
inline constexpr float kHandMiddleFingerLength = 0.082f;  // knuckle to the start of the cap
inline constexpr float kHandMiddleFingerTipX =
    kHandPalmEndX + kHandMiddleFingerLength + kHandFingerRadius;

inline constexpr Rgba8 kSocketColour{92, 98, 112, 255};
inline constexpr Rgba8 kRotatorColour{150, 154, 165, 255};
inline constexpr Rgba8 kHandColour{222, 196, 166, 255};

struct HandModel {
  Mesh3D socket;   // fixed
  Mesh3D rotator;  // moves with φ1
  Mesh3D hand;     // palm, fingers and thumb: moves with φ1 and φ2
};

// Builds the meshes (a few thousand triangles; call once and keep it).
HandModel make_hand_model();

// The rigid transforms above, model part → B.
Eigen::Isometry3f rotator_pose(double phi1_rad);
Eigen::Isometry3f hand_pose(double phi1_rad, double phi2_rad);

}  // namespace forearm::viz
