#include "viz/scenes/prosthesis_scene.hpp"

#include "viz/scenes/status_overlay.hpp"
#include "viz/gl/text2d.hpp"

#include <cmath>
#include <cstdio>

namespace forearm::viz {

namespace {

constexpr float kLabelScale = 2.0f;
constexpr float kLabelGapPx = 10.0f;
constexpr Rgba8 kSquareEdgeColour{40, 40, 40, 255};
constexpr Rgba8 kLabelColour{30, 30, 30, 255};

Eigen::Vector3f vec(const float (&v)[3]) { return {v[0], v[1], v[2]}; }

}  // namespace

bool prosthesis_in_tolerance(const ProsthesisSceneState& state) {
  return (state.phi_rad - state.target_rad).norm() <= state.tolerance_rad;
}

Eigen::Matrix4f prosthesis_view_projection(int width_px, int height_px) {
  const float aspect = float(width_px) / float(std::max(height_px, 1));
  return perspective(float(deg_to_rad(kProsthesisFovYDeg)), aspect, kProsthesisNearM,
                     kProsthesisFarM) *
         look_at(vec(kProsthesisEye), vec(kProsthesisLookAt), Eigen::Vector3f::UnitZ());
}

void build_prosthesis_overlay(const ProsthesisSceneState& state, int width_px, int height_px,
                              Batch2D& out) {
  const float x0 = float(kSquareMarginPx), x1 = x0 + float(kSquareSidePx);
  const float y1 = float(height_px - kSquareMarginPx), y0 = y1 - float(kSquareSidePx);
  out.rect(x0 - 2, y0 - 2, x1 + 2, y1 + 2, kSquareEdgeColour);
  out.rect(x0, y0, x1, y1, prosthesis_in_tolerance(state) ? kSquareInColour : kSquareOutColour);
  char label[48];
  std::snprintf(label, sizeof(label), "tolerance +/-%.0f°", rad_to_deg(state.tolerance_rad));
  draw_text(out, x1 + kLabelGapPx, std::round(y1 - kFontLineHeight * kLabelScale), label,
            TextStyle{kLabelScale, kLabelColour, TextDirection::kLeftToRight});

  StatusLines status;
  status.control_active = state.control_active;
  status.frozen = state.frozen;
  status.mouse_input = state.mouse_input;
  status.phi_rad = state.phi_rad;
  status.detail = state.status_detail;
  draw_status_lines(status, width_px, out);
}

ProsthesisScene::ProsthesisScene(const GlFunctions& gl) : model_(make_hand_model()), renderer_(gl) {
  socket_ = renderer_.upload(model_.socket);
  rotator_ = renderer_.upload(model_.rotator);
  hand_ = renderer_.upload(model_.hand);
}

void ProsthesisScene::draw_3d(const ProsthesisSceneState& state, int width_px, int height_px) {
  renderer_.begin_frame(width_px, height_px, kProsthesisBackgroundColour,
                        prosthesis_view_projection(width_px, height_px));
  // A non-finite set-point is not drawn (the readout shows it); the socket always is.
  renderer_.draw_opaque(socket_, Eigen::Isometry3f::Identity());
  const Vec2& phi = state.phi_rad;
  if (std::isfinite(phi.x()) && std::isfinite(phi.y())) {
    renderer_.draw_opaque(rotator_, rotator_pose(phi.x()));
    renderer_.draw_opaque(hand_, hand_pose(phi.x(), phi.y()));
  }
  const Vec2& t = state.target_rad;
  if (state.show_target && std::isfinite(t.x()) && std::isfinite(t.y())) {
    const PartStyle style{false, kTargetHandColour, state.target_alpha};
    renderer_.draw_translucent({{hand_, hand_pose(t.x(), t.y()), style}});
  }
}

}  // namespace forearm::viz
