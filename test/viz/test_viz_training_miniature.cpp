// The operator panel's training miniature: a click maps to the φ whose spot on the participant's
// plot is the same spot of the square, checked against the participant's own pixel mapping
// (cursor_scene's CursorLayout, mouse_input's mouse_to_phi), an independent implementation.
#include "viz/panel/training_miniature.hpp"

#include "viz/scenes/cursor_scene.hpp"
#include "viz/input/mouse_input.hpp"

#include <gtest/gtest.h>

namespace forearm::viz {
namespace {

TEST(TrainingMiniature, CornersCentreAndClamping) {
  const MiniatureRect r{100, 40, 200};
  auto deg = [](const Vec2& v) { return Vec2(v * kDegPerRad); };
  EXPECT_NEAR((deg(miniature_to_phi(200, 140, r)) - Vec2(0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((deg(miniature_to_phi(100, 40, r)) - Vec2(-90, 90)).norm(), 0, 1e-9);
  EXPECT_NEAR((deg(miniature_to_phi(300, 240, r)) - Vec2(90, -90)).norm(), 0, 1e-9);
  // 200 px span 180°: 0.9° per pixel; right and up are positive.
  EXPECT_NEAR((deg(miniature_to_phi(210, 130, r)) - Vec2(9, 9)).norm(), 0, 1e-9);
  EXPECT_NEAR((deg(miniature_to_phi(-50, 900, r)) - Vec2(-90, -90)).norm(), 0, 1e-9);
}

TEST(TrainingMiniature, TheSpotClickedIsTheSameSpotOfTheParticipantsPlot) {
  const MiniatureRect r{12.5f, 300, 160};
  const CursorLayout p = CursorLayout::for_frame(640, 480);
  for (double u : {0.05, 0.3, 0.5, 0.71, 0.98}) {
    for (double w : {0.1, 0.5, 0.64, 0.9}) {
      // The same relative position in both squares.
      const Vec2 from_panel =
          miniature_to_phi(r.left_px + u * r.side_px, r.top_px + w * r.side_px, r);
      const Vec2 from_screen =
          mouse_to_phi(p.left_px + u * p.side_px, p.top_px + w * p.side_px, 640, 480);
      EXPECT_NEAR((from_panel - from_screen).norm(), 0, 1e-9) << u << " " << w;
      // And drawn back where it was clicked.
      float x = 0, y = 0;
      phi_to_miniature(from_panel, r, x, y);
      EXPECT_NEAR(x, r.left_px + u * r.side_px, 1e-3);
      EXPECT_NEAR(y, r.top_px + w * r.side_px, 1e-3);
    }
  }
}

}  // namespace
}  // namespace forearm::viz
