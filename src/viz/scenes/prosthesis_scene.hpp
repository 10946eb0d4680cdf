#pragma once
// The prosthesis repositioning scene (thesis Fig. 5.11, §5.4): the virtual hand (hand_model)
// at the current set-point (φ1, φ2), lit; the target configuration (neutral by default) as a
// semi-transparent blue hand (drawn after the opaque parts, see renderer3d.hpp); a square in the
// lower left, red while the set-point is outside the tolerance and green inside; the status lines
// of status_overlay at the top.
//
// Camera (world = the hand model's frame B, metres; see hand_model.hpp): a perspective camera
// at kProsthesisEye looking at kProsthesisLookAt with +z up in the image, vertical field of view
// kProsthesisFovYDeg, aspect W/H, near/far planes kProsthesisNear/FarM:
//   clip = perspective(fovy, W/H, near, far) · look_at(eye, look_at, up) · (x, y, z, 1)
//   pixel x = (ndc_x + 1)/2 · W,  pixel y = (1 − ndc_y)/2 · H       (origin top-left, y down)
// (look_at and perspective as gluLookAt/gluPerspective.) The camera is in front of and above the
// hand on its −y side, so the forearm runs left to right across the frame, the fingers point
// right, the back of the hand faces the viewer, and flexion (φ2 > 0) moves the fingers down.
//
// Tolerance square, pixels (origin top-left): [kSquareMarginPx, kSquareMarginPx + kSquareSidePx]
// in x and [H − kSquareMarginPx − kSquareSidePx, H − kSquareMarginPx] in y. "Inside" means
// |φ − φ_target| ≤ tolerance (Euclidean in φ, the boundary counts; the circle of Fig. 5.13).
//
// The target shows the hand only: the socket never moves and the rotator is a cylinder about
// its own axis, so translucent copies of them would only z-fight with the opaque ones.

#include "common/quaternion.hpp"
#include "viz/gl/batch2d.hpp"
#include "viz/scenes/hand_model.hpp"
#include "viz/gl/renderer3d.hpp"

#include <string>

namespace forearm::viz {

inline constexpr float kProsthesisEye[3] = {0.03f, -0.30f, 0.36f};
inline constexpr float kProsthesisLookAt[3] = {0.0f, 0.0f, -0.02f};
inline constexpr float kProsthesisFovYDeg = 45.0f;
inline constexpr float kProsthesisNearM = 0.05f;
inline constexpr float kProsthesisFarM = 5.0f;

inline constexpr int kSquareMarginPx = 20;
inline constexpr int kSquareSidePx = 60;

inline constexpr Rgba8 kProsthesisBackgroundColour{196, 204, 216, 255};
inline constexpr Rgba8 kTargetHandColour{40, 110, 235, 255};
inline constexpr float kTargetHandAlpha = 0.4f;
inline constexpr Rgba8 kSquareOutColour{214, 39, 40, 255};  // red, as the cursor targets
inline constexpr Rgba8 kSquareInColour{44, 160, 44, 255};   // green

struct ProsthesisSceneState {
  Vec2 phi_rad = Vec2::Zero();     // (φ1, φ2), the last set-point
  Vec2 target_rad = Vec2::Zero();  // the configuration to reach: neutral in the thesis' task
  double tolerance_rad = deg_to_rad(9.0);
  bool show_target = true;
  float target_alpha = kTargetHandAlpha;  // 1 draws the target opaque (tests compare with it)
  bool control_active = false;
  bool frozen = false;
  bool mouse_input = false;
  std::string status_detail;  // the task's progress (run, trial, time)
};

bool prosthesis_in_tolerance(const ProsthesisSceneState& state);

// The documented camera for a W × H frame (projection · view).
Eigen::Matrix4f prosthesis_view_projection(int width_px, int height_px);

// The 2-D part: the square, its label and the status lines (pure data, testable without GL).
void build_prosthesis_overlay(const ProsthesisSceneState& state, int width_px, int height_px,
                              Batch2D& out);

// The 3-D part: owns the uploaded hand meshes.
class ProsthesisScene {
 public:
  // The context behind `gl` must be current and outlive the scene.
  explicit ProsthesisScene(const GlFunctions& gl);

  // Clears the frame to kProsthesisBackgroundColour and draws the hands; draw the overlay after.
  void draw_3d(const ProsthesisSceneState& state, int width_px, int height_px);

  const HandModel& model() const { return model_; }

 private:
  HandModel model_;
  Renderer3D renderer_;
  Renderer3D::MeshId socket_ = 0, rotator_ = 0, hand_ = 0;
};

}  // namespace forearm::viz
