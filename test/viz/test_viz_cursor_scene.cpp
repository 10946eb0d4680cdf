// Image tests of the cursor-task scene (thesis Fig. 5.10), rendered offscreen with OSMesa and
// read back. Expected pixel positions are computed here from the layout documented in
// viz/scenes/cursor_scene.hpp (its named margins and the mapping written out there), not through the
// scene's own CursorLayout, so a wrong mapping fails. Colours are compared with a tolerance:
// software rasterisers differ by a pixel or so, and no golden files are kept.

#include "viz/scenes/cursor_scene.hpp"
#include "viz/gl/osmesa_surface.hpp"
#include "viz/gl/png_writer.hpp"
#include "viz/gl/renderer2d.hpp"

#include "support/png_read.hpp"
#include "support/run_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <unistd.h>

namespace forearm::viz {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

// The documented layout, written out independently of CursorLayout.
struct ExpectedLayout {
  double left, top, side;
  ExpectedLayout(int w, int h) {
    const int avail_w = w - kCursorMarginLeftPx - kCursorMarginRightPx;
    const int avail_h = h - kCursorMarginTopPx - kCursorMarginBottomPx;
    const int s = avail_w < avail_h ? avail_w : avail_h;
    side = s;
    left = kCursorMarginLeftPx + (avail_w - s) / 2;
    top = kCursorMarginTopPx + (avail_h - s) / 2;
  }
  // Pixel (column, row from the top) containing the point φ = (x°, y°).
  int col(double phi1_deg) const {
    return int(std::floor(left + (phi1_deg + 90.0) / 180.0 * side));
  }
  int row(double phi2_deg) const { return int(std::floor(top + (90.0 - phi2_deg) / 180.0 * side)); }
  double px_per_deg() const { return side / 180.0; }
};

// Reads the pixel at (x, y-from-top) from a bottom-up RGBA buffer, by hand.
Rgba8 pixel(const RgbaImage& image, int x, int y_top) {
  const std::size_t i = (std::size_t(image.height - 1 - y_top) * image.width + x) * 4;
  return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2], image.rgba[i + 3]};
}

::testing::AssertionResult colour_near(Rgba8 actual, Rgba8 expected, int tolerance = 30) {
  const int d = std::max({std::abs(actual.r - expected.r), std::abs(actual.g - expected.g),
                          std::abs(actual.b - expected.b)});
  if (d <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "colour (" << int(actual.r) << "," << int(actual.g) << "," << int(actual.b)
         << ") differs from (" << int(expected.r) << "," << int(expected.g) << ","
         << int(expected.b) << ") by " << d << " > " << tolerance;
}

// True if any pixel within `radius` of (x, y) has the colour: the rasteriser may put an edge
// a pixel to either side.
bool colour_near_somewhere(const RgbaImage& image, int x, int y, Rgba8 expected, int radius = 1) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (colour_near(pixel(image, x + dx, y + dy), expected)) return true;
  return false;
}

CursorSceneState state_deg(double cursor1, double cursor2, double target1, double target2,
                           double radius) {
  CursorSceneState s;
  s.cursor_rad = Vec2(deg_to_rad(cursor1), deg_to_rad(cursor2));
  s.target_rad = Vec2(deg_to_rad(target1), deg_to_rad(target2));
  s.target_radius_rad = deg_to_rad(radius);
  return s;
}

class CursorSceneImage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    surface_ = make_osmesa_surface(kWidth, kHeight).release();
    renderer_ = new Renderer2D(surface_->gl());
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete surface_;
  }

  // Renders at the surface's size, or into a second surface of another size.
  RgbaImage render(const CursorSceneState& state) {
    Batch2D batch;
    build_cursor_scene(state, kWidth, kHeight, batch);
    renderer_->draw_frame(batch, kWidth, kHeight, kCursorBackgroundColour);
    RgbaImage image;
    surface_->read_pixels(image);
    return image;
  }

  static RenderSurface* surface_;
  static Renderer2D* renderer_;
};
RenderSurface* CursorSceneImage::surface_ = nullptr;
Renderer2D* CursorSceneImage::renderer_ = nullptr;

TEST_F(CursorSceneImage, LayoutMatchesTheNumbersInTheHeaderComment) {
  // The header promises a 360-pixel square at (170, 50) for 640 × 480.
  const ExpectedLayout e(kWidth, kHeight);
  EXPECT_EQ(e.left, 170);
  EXPECT_EQ(e.top, 50);
  EXPECT_EQ(e.side, 360);
}

TEST_F(CursorSceneImage, ReadBackHasTheFrameSize) {
  const RgbaImage image = render(CursorSceneState{});
  EXPECT_EQ(image.width, kWidth);
  EXPECT_EQ(image.height, kHeight);
  ASSERT_EQ(image.rgba.size(), std::size_t(kWidth) * kHeight * 4);
}

TEST_F(CursorSceneImage, TargetIsRedWhileTheCursorIsOutside) {
  const auto state = state_deg(0, 0, 30, 20, 6);
  ASSERT_FALSE(cursor_in_target(state));
  const RgbaImage image = render(state);
  const ExpectedLayout e(kWidth, kHeight);
  const Rgba8 centre = pixel(image, e.col(30), e.row(20));
  EXPECT_TRUE(colour_near(centre, kCursorTargetOutColour));
  EXPECT_GT(centre.r, 150);  // red whatever the constant says
  EXPECT_LT(centre.g, 100);
  // Inside the circle, 4° from its centre: still target-coloured.
  EXPECT_TRUE(colour_near(pixel(image, e.col(34), e.row(20)), kCursorTargetOutColour));
  // Just outside its radius: plot background.
  EXPECT_TRUE(colour_near(pixel(image, e.col(30 + 6 + 1.5), e.row(20)), kCursorPlotColour));
}

TEST_F(CursorSceneImage, TargetIsGreenWhileTheCursorIsInside) {
  // Cursor 8.5° from the centre of a 12° target, diagonally, so neither the dot nor the cross
  // covers the centre pixel.
  const auto state = state_deg(36, 26, 30, 20, 12);
  ASSERT_TRUE(cursor_in_target(state));
  const RgbaImage image = render(state);
  const ExpectedLayout e(kWidth, kHeight);
  const Rgba8 centre = pixel(image, e.col(30), e.row(20));
  EXPECT_TRUE(colour_near(centre, kCursorTargetInColour));
  EXPECT_GT(centre.g, 120);
  EXPECT_LT(centre.r, 100);
}

TEST_F(CursorSceneImage, TargetTurnsRedAgainJustOutsideItsRadius) {
  // 1° beyond the radius along x, where the geometry decides, not the drawing.
  const auto state = state_deg(30 + 12 + 1, 20, 30, 20, 12);
  ASSERT_FALSE(cursor_in_target(state));
  const RgbaImage image = render(state);
  const ExpectedLayout e(kWidth, kHeight);
  EXPECT_TRUE(colour_near(pixel(image, e.col(30), e.row(20)), kCursorTargetOutColour));
}

TEST_F(CursorSceneImage, CursorIsDrawnWhereTheLayoutPutsPhi) {
  // φ = (−45°, 45°): away from the grid lines (every 30°) and from the target.
  const auto state = state_deg(-45, 45, 30, 20, 6);
  const RgbaImage image = render(state);
  const ExpectedLayout e(kWidth, kHeight);
  const int x = e.col(-45), y = e.row(45);
  EXPECT_EQ(x, 260);  // 170 + 45° × 2 px/°
  EXPECT_EQ(y, 140);  // 50 + (90° − 45°) × 2 px/°
  EXPECT_TRUE(colour_near(pixel(image, x, y), kCursorColour));
  // The dot is symmetric around that point (within a pixel).
  EXPECT_TRUE(colour_near_somewhere(image, x + 2, y + 2, kCursorColour));
  EXPECT_TRUE(colour_near_somewhere(image, x - 2, y - 2, kCursorColour));
  // The cursor-coloured pixels around it are centred on the point φ maps to (pixel centres
  // at +0.5), within a pixel: catches a cursor drawn a few pixels off.
  const double want_x = e.left + 45.0 / 180.0 * e.side, want_y = e.top + 45.0 / 180.0 * e.side;
  double sum_x = 0, sum_y = 0;
  int n = 0;
  for (int py = y - 20; py <= y + 20; ++py)
    for (int px = x - 20; px <= x + 20; ++px)
      if (colour_near(pixel(image, px, py), kCursorColour)) {
        sum_x += px + 0.5;
        sum_y += py + 0.5;
        ++n;
      }
  ASSERT_GT(n, 30);
  EXPECT_NEAR(sum_x / n, want_x, 1.0);
  EXPECT_NEAR(sum_y / n, want_y, 1.0);
  // Diagonally 8 px away is off the dot and off the cross arms: plot background.
  for (int dx : {-8, 8})
    for (int dy : {-8, 8})
      EXPECT_TRUE(colour_near(pixel(image, x + dx, y + dy), kCursorPlotColour))
          << "at offset " << dx << "," << dy;
}

TEST_F(CursorSceneImage, CursorContrastsWithPlotAndTarget) {
  // Checks the palette the tests rely on: the cursor must differ from what it moves over.
  for (Rgba8 other :
       {kCursorPlotColour, kCursorTargetOutColour, kCursorTargetInColour, kCursorGridColour})
    EXPECT_FALSE(colour_near(kCursorColour, other, 60));
}

TEST_F(CursorSceneImage, BackgroundAwayFromTargetAndCursorIsBackground) {
  const auto state = state_deg(-45, 45, 30, 20, 6);
  const RgbaImage image = render(state);
  const ExpectedLayout e(kWidth, kHeight);
  // Inside the plot, between grid lines, far from both.
  EXPECT_TRUE(colour_near(pixel(image, e.col(-75), e.row(-75)), kCursorPlotColour));
  EXPECT_TRUE(colour_near(pixel(image, e.col(75), e.row(-45)), kCursorPlotColour));
  EXPECT_TRUE(colour_near(pixel(image, e.col(15), e.row(75)), kCursorPlotColour));
  // Outside the plot, in the right margin and below the axis title.
  EXPECT_TRUE(colour_near(pixel(image, kWidth - 5, kHeight / 2), kCursorBackgroundColour));
  EXPECT_TRUE(colour_near(pixel(image, 5, kHeight - 3), kCursorBackgroundColour));
  // The φ = 0 axes are drawn in their own colour.
  EXPECT_TRUE(
      colour_near_somewhere(image, int(e.left + e.side / 2), e.row(-75), kCursorAxisColour));
}

TEST_F(CursorSceneImage, MovingTheSetPointMovesTheCursor) {
  const ExpectedLayout e(kWidth, kHeight);
  const RgbaImage before = render(state_deg(-45, 45, 30, 20, 6));
  const RgbaImage after = render(state_deg(45, -15, 30, 20, 6));
  EXPECT_TRUE(colour_near(pixel(before, e.col(-45), e.row(45)), kCursorColour));
  EXPECT_TRUE(colour_near(pixel(before, e.col(45), e.row(-15)), kCursorPlotColour));
  EXPECT_TRUE(colour_near(pixel(after, e.col(-45), e.row(45)), kCursorPlotColour));
  EXPECT_TRUE(colour_near(pixel(after, e.col(45), e.row(-15)), kCursorColour));
}

TEST_F(CursorSceneImage, CursorBeyondTheRangeStaysOnTheBorder) {
  const ExpectedLayout e(kWidth, kHeight);
  const RgbaImage image = render(state_deg(120, 45, 30, 20, 6));
  // Clamped to φ1 = 90°, the right edge of the plot.
  EXPECT_TRUE(colour_near_somewhere(image, int(e.left + e.side) - 3, e.row(45), kCursorColour, 2));
}

TEST_F(CursorSceneImage, TickLabelsAndTitlesAreDrawn) {
  const RgbaImage image = render(CursorSceneState{});
  const ExpectedLayout e(kWidth, kHeight);
  // Some dark text pixels below the plot (x labels, x title) and left of it (y labels).
  auto dark_pixels = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += pixel(image, x, y).r < 90;
    return n;
  };
  const int bottom = int(e.top + e.side);
  EXPECT_GT(dark_pixels(int(e.left), bottom + 6, int(e.left + e.side), bottom + 30), 50);
  EXPECT_GT(dark_pixels(int(e.left), bottom + 30, int(e.left + e.side), kHeight), 50);
  EXPECT_GT(dark_pixels(0, int(e.top), int(e.left) - 6, int(e.top + e.side)), 50);
  EXPECT_GT(dark_pixels(0, 0, kWidth, kCursorMarginTopPx - 6), 50);  // the status line
}

TEST(CursorSceneOtherSizes, LayoutCentresTheSquareInAWideFrame) {
  constexpr int w = 1000, h = 500;
  auto surface = make_osmesa_surface(w, h);
  Renderer2D renderer(surface->gl());
  Batch2D batch;
  build_cursor_scene(state_deg(-45, 45, 30, 20, 6), w, h, batch);
  renderer.draw_frame(batch, w, h, kCursorBackgroundColour);
  RgbaImage image;
  surface->read_pixels(image);
  const ExpectedLayout e(w, h);
  EXPECT_EQ(e.side, 380);
  EXPECT_EQ(e.left, 90 + (880 - 380) / 2);
  EXPECT_TRUE(colour_near(pixel(image, e.col(-45), e.row(45)), kCursorColour));
  EXPECT_TRUE(colour_near(pixel(image, e.col(30), e.row(20)), kCursorTargetOutColour));
  // Left of the centred square is margin, not plot.
  EXPECT_TRUE(colour_near(pixel(image, int(e.left) - 70, int(e.top) + 5), kCursorBackgroundColour));
}

int vertices_coloured(const Batch2D& batch, Rgba8 colour) {
  int n = 0;
  for (const Vertex2D& v : batch.vertices())
    n += v.colour.r == colour.r && v.colour.g == colour.g && v.colour.b == colour.b;
  return n;
}

TEST(CursorSceneGeometry, NonFiniteInputDrawsNoCursorAndNoTarget) {
  // A NaN set-point must not reach the rasteriser as NaN vertices.
  auto state = state_deg(0, 0, 30, 20, 6);
  Batch2D batch;
  build_cursor_scene(state, kWidth, kHeight, batch);
  EXPECT_GT(vertices_coloured(batch, kCursorColour), 0);
  EXPECT_GT(vertices_coloured(batch, kCursorTargetOutColour), 0);

  state.cursor_rad.x() = std::nan("");
  state.target_rad.y() = std::nan("");
  batch.clear();
  build_cursor_scene(state, kWidth, kHeight, batch);
  EXPECT_FALSE(cursor_in_target(state));
  EXPECT_EQ(vertices_coloured(batch, kCursorColour), 0);
  EXPECT_EQ(vertices_coloured(batch, kCursorTargetOutColour), 0);
  for (const Vertex2D& v : batch.vertices()) ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y));
}

TEST(CursorInTarget, UsesTheDistanceInPhiSpace) {
  EXPECT_TRUE(cursor_in_target(state_deg(30, 20, 30, 20, 6)));
  EXPECT_TRUE(cursor_in_target(state_deg(34, 24, 30, 20, 6)));   // 5.66° away
  EXPECT_FALSE(cursor_in_target(state_deg(35, 25, 30, 20, 6)));  // 7.07° away
  EXPECT_FALSE(cursor_in_target(state_deg(0, 0, 30, 20, 6)));
}

// --- PNG round trip -----------------------------------------------------------------------------

TEST_F(CursorSceneImage, PngRoundTripKeepsPixelsAndOrientation) {
  const auto state = state_deg(-45, 45, 30, 20, 6);
  const RgbaImage image = render(state);
  const test::TempDir dir("viz-png");
  const std::string path = dir.path() + "/frame.png";
  write_png(path, image);

  const test::PngImage png = test::read_png(path);
  ASSERT_EQ(png.width, kWidth);
  ASSERT_EQ(png.height, kHeight);
  // PNG rows are top-down: row y of the file is row y from the top of the frame.
  auto png_pixel = [&](int x, int y) {
    const unsigned char* p = png.rgba.data() + (std::size_t(y) * png.width + x) * 4;
    return Rgba8{p[0], p[1], p[2], p[3]};
  };
  const ExpectedLayout e(kWidth, kHeight);
  struct Probe {
    int x, y;
  };
  for (Probe p : {Probe{e.col(-45), e.row(45)}, Probe{e.col(30), e.row(20)}, Probe{5, kHeight - 3},
                  Probe{e.col(-75), e.row(-75)}, Probe{0, 0}, Probe{kWidth - 1, kHeight - 1}}) {
    const Rgba8 a = png_pixel(p.x, p.y), b = pixel(image, p.x, p.y);
    EXPECT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a) << "at " << p.x << "," << p.y;
  }
  // Upper half of the file holds the cursor at φ2 = 45° (not flipped).
  EXPECT_TRUE(colour_near(png_pixel(e.col(-45), e.row(45)), kCursorColour));
  EXPECT_TRUE(colour_near(png_pixel(e.col(30), e.row(20)), kCursorTargetOutColour));
}

TEST(PngWriter, FailureNamesThePath) {
  RgbaImage image;
  image.width = 2;
  image.height = 2;
  image.rgba.assign(16, 255);
  const std::string path = "/nonexistent-dir-for-forearm/frame.png";
  try {
    write_png(path, image);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(PngWriter, RejectsAnInconsistentImage) {
  RgbaImage image;
  image.width = 4;
  image.height = 4;
  image.rgba.assign(10, 0);
  EXPECT_THROW(write_png("/tmp/never-written.png", image), std::runtime_error);
}

}  // namespace
}  // namespace forearm::viz
