// Image tests of the prosthesis scene (thesis Fig. 5.11), rendered offscreen with OSMesa. The
// expected silhouettes come from projecting the posed mesh through the camera documented in
// viz/scenes/prosthesis_scene.hpp, with the look-at and perspective written out here (not through the
// scene's own matrices), so a wrong pose or camera fails. Comparisons are tolerant: edges may
// move by a pixel or two between rasterisers; no golden images are kept.

#include "viz/gl/osmesa_surface.hpp"
#include "viz/gl/png_writer.hpp"
#include "viz/scenes/prosthesis_scene.hpp"
#include "viz/gl/renderer2d.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace forearm::viz {
namespace {

constexpr int kW = 640;
constexpr int kH = 480;

// The documented camera, by hand: gluLookAt then gluPerspective, then the viewport.
struct DocumentedCamera {
  Eigen::Vector3d eye{kProsthesisEye[0], kProsthesisEye[1], kProsthesisEye[2]};
  Eigen::Vector3d centre{kProsthesisLookAt[0], kProsthesisLookAt[1], kProsthesisLookAt[2]};
  // Pixel (x right, y down from the top) of a world point.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d f = (centre - eye).normalized();
    const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d u = s.cross(f);
    const Eigen::Vector3d d = p - eye;
    const double xc = s.dot(d), yc = u.dot(d), depth = f.dot(d);  // camera looks along f
    const double t = std::tan(deg_to_rad(kProsthesisFovYDeg) / 2);
    const double ndc_x = xc / (depth * t * double(kW) / kH), ndc_y = yc / (depth * t);
    return {(ndc_x + 1) / 2 * kW, (1 - ndc_y) / 2 * kH};
  }
};

struct Box {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  void add(double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
  void clip() {
    x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0), x1 = std::min(x1, kW - 1.0),
    y1 = std::min(y1, kH - 1.0);
  }
};

Rgba8 px(const RgbaImage& im, int x, int y) { return im.at_top_left(x, y); }
int diff(Rgba8 a, Rgba8 b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}
// Rows of the status text and the lower-left square are not the 3-D scene.
bool overlay_area(int x, int y) {
  return y < 45 || (x < 340 && y > kH - kSquareMarginPx - kSquareSidePx - 5);
}
bool is_object(const RgbaImage& im, int x, int y) {
  return !overlay_area(x, y) && diff(px(im, x, y), kProsthesisBackgroundColour) > 12;
}

Vec2 deg(double a, double b) { return Vec2(deg_to_rad(a), deg_to_rad(b)); }

class ProsthesisImage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    surface_ = make_osmesa_surface(kW, kH).release();
    scene_ = new ProsthesisScene(surface_->gl());
    overlay_ = new Renderer2D(surface_->gl());
  }
  static void TearDownTestSuite() {
    delete overlay_;
    delete scene_;
    delete surface_;
  }
  RgbaImage render(const ProsthesisSceneState& state, const char* name = nullptr) {
    scene_->draw_3d(state, kW, kH);
    Batch2D batch;
    build_prosthesis_overlay(state, kW, kH, batch);
    overlay_->draw_overlay(batch, kW, kH);
    RgbaImage image;
    surface_->read_pixels(image);
    // FOREARM_TEST_PNG_DIR=/tmp/x keeps the frames for a look.
    if (const char* dir = std::getenv("FOREARM_TEST_PNG_DIR"); dir && name)
      write_png(std::string(dir) + "/" + name + ".png", image);
    return image;
  }
  // Only the hand at φ (no target): its silhouette.
  RgbaImage render_hand(const Vec2& phi, const char* name = nullptr) {
    ProsthesisSceneState s;
    s.phi_rad = phi;
    s.show_target = false;
    return render(s, name);
  }
  // The projected bounds of every vertex of the posed model.
  Box expected_box(const Vec2& phi) {
    const DocumentedCamera cam;
    const HandModel& m = scene_->model();
    Box box;
    auto add = [&](const Mesh3D& mesh, const Eigen::Isometry3f& pose) {
      for (const Vertex3D& v : mesh.vertices) {
        const Eigen::Vector3f p =
            pose * Eigen::Vector3f(v.position[0], v.position[1], v.position[2]);
        const Eigen::Vector2d q = cam.project(p.cast<double>());
        box.add(q.x(), q.y());
      }
    };
    add(m.socket, Eigen::Isometry3f::Identity());
    add(m.rotator, rotator_pose(phi.x()));
    add(m.hand, hand_pose(phi.x(), phi.y()));
    box.clip();
    return box;
  }
  static Box rendered_box(const RgbaImage& im) {
    Box box;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (is_object(im, x, y)) box.add(x, y);
    return box;
  }
  static RenderSurface* surface_;
  static ProsthesisScene* scene_;
  static Renderer2D* overlay_;
};
RenderSurface* ProsthesisImage::surface_ = nullptr;
ProsthesisScene* ProsthesisImage::scene_ = nullptr;
Renderer2D* ProsthesisImage::overlay_ = nullptr;

// φ1 turns about the forearm axis, φ2 bends at the wrist: the silhouette's bounds follow the
// documented pose and camera for each, to a few pixels.
TEST_F(ProsthesisImage, SilhouetteBoundsMatchTheDocumentedPoseAndCamera) {
  for (const Vec2& phi :
       {deg(0, 0), deg(60, 0), deg(-70, 0), deg(0, 60), deg(0, -50), deg(30, -40), deg(-45, 45)}) {
    SCOPED_TRACE(::testing::Message()
                 << "phi = (" << rad_to_deg(phi.x()) << "°, " << rad_to_deg(phi.y()) << "°)");
    const Box want = expected_box(phi);
    const Box got = rendered_box(render_hand(phi));
    EXPECT_NEAR(got.x0, want.x0, 4);
    EXPECT_NEAR(got.x1, want.x1, 4);
    EXPECT_NEAR(got.y0, want.y0, 4);
    EXPECT_NEAR(got.y1, want.y1, 4);
  }
}

// The part of the silhouette that changes: at least a tenth of the neutral one, for each joint.
TEST_F(ProsthesisImage, RotationAndFlexionVisiblyChangeTheSilhouette) {
  const RgbaImage neutral = render_hand(deg(0, 0), "neutral");
  for (const Vec2& phi : {deg(60, 0), deg(0, 60)}) {
    const RgbaImage posed = render_hand(phi, phi.x() != 0 ? "rotated" : "flexed");
    int changed = 0, area = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        area += is_object(neutral, x, y);
        changed += is_object(neutral, x, y) != is_object(posed, x, y);
      }
    EXPECT_GT(changed, area / 10) << "φ = " << rad_to_deg(phi.x()) << ", " << rad_to_deg(phi.y());
  }
}

// Flexion moves the fingertips down towards the palm side: the projected tip of the flexed middle
// finger is hand, where the neutral tip was is background.
TEST_F(ProsthesisImage, FlexedFingertipIsWhereThePoseSays) {
  const DocumentedCamera cam;
  const Eigen::Vector3f tip(kHandMiddleFingerTipX - 2 * kHandFingerRadius, 0.0105f, 0);
  const RgbaImage flexed = render_hand(deg(0, 60));
  const Eigen::Vector2d now = cam.project((hand_pose(0, deg_to_rad(60)) * tip).cast<double>());
  const Eigen::Vector2d before = cam.project(tip.cast<double>());
  EXPECT_GT(now.y(), before.y() + 40);  // further down the image
  EXPECT_TRUE(is_object(flexed, int(now.x()), int(now.y())));
  EXPECT_FALSE(is_object(flexed, int(before.x()), int(before.y())));
  const RgbaImage neutral = render_hand(deg(0, 0));
  EXPECT_TRUE(is_object(neutral, int(before.x()), int(before.y())));
  // The hand is lit: its skin colour, somewhat shaded, not the background nor black.
  const Rgba8 c = px(neutral, int(before.x()), int(before.y()));
  EXPECT_GT(c.r, c.b) << "skin is warmer than blue";
  EXPECT_GT(c.r, 60);
}

// Where only the target hand is, the pixel is a blend: background + alpha · (target − background),
// with "target" the same pixel with the target drawn opaque.
TEST_F(ProsthesisImage, TargetHandIsTranslucent) {
  const DocumentedCamera cam;
  const Eigen::Vector2d p = cam.project(Eigen::Vector3d(0.15, 0.0105, 0));  // neutral middle finger
  ProsthesisSceneState s;
  s.phi_rad = deg(0, 70);  // the hand bent away from the neutral finger
  s.target_alpha = 1.0f;
  const RgbaImage opaque = render(s);
  s.target_alpha = kTargetHandAlpha;
  const RgbaImage blended = render(s, "translucent");
  const Rgba8 bg = kProsthesisBackgroundColour, o = px(opaque, int(p.x()), int(p.y())),
              b = px(blended, int(p.x()), int(p.y()));
  ASSERT_GT(diff(o, bg), 40) << "the probe must be on the target hand";
  EXPECT_GT(o.b, o.r) << "the target hand is blue";
  EXPECT_GT(diff(b, bg), 15) << "the target is visible";
  EXPECT_GT(diff(b, o), 15) << "but not opaque";
  auto blend = [&](int bgc, int oc) { return bgc + kTargetHandAlpha * (oc - bgc); };
  EXPECT_NEAR(b.r, blend(bg.r, o.r), 8);
  EXPECT_NEAR(b.g, blend(bg.g, o.g), 8);
  EXPECT_NEAR(b.b, blend(bg.b, o.b), 8);
  EXPECT_EQ(b.a, 255) << "the frame stays opaque";
}

// The opaque hand in front hides the target behind it (depth test on the translucent pass).
TEST_F(ProsthesisImage, OpaqueHandInFrontHidesTheTarget) {
  ProsthesisSceneState s;
  s.phi_rad = deg(0, 0);
  s.target_rad = deg(0, 0);
  const RgbaImage both = render(s);
  const RgbaImage alone = render_hand(deg(0, 0));
  const DocumentedCamera cam;
  // The top of the palm's back, nearer the camera than anything of the (identical) target.
  const Eigen::Vector2d p = cam.project(Eigen::Vector3d(0.06, -0.02, kHandPalmHalfThickness));
  EXPECT_LE(diff(px(both, int(p.x()), int(p.y())), px(alone, int(p.x()), int(p.y()))), 3 * 255 / 10)
      << "at most the equal-depth tint, never the target instead of the hand";
}

TEST_F(ProsthesisImage, SquareIsRedOutsideAndGreenInsideTheTolerance) {
  const int cx = kSquareMarginPx + kSquareSidePx / 2, cy = kH - kSquareMarginPx - kSquareSidePx / 2;
  struct Case {
    Vec2 phi;
    bool inside;
  };
  // Tolerance 9°, Euclidean: (9, 0) is on the boundary (inside), (7, 7) is 9.9° away (outside).
  for (const Case& c : {Case{deg(20, 0), false}, Case{deg(5, 5), true}, Case{deg(9, 0), true},
                        Case{deg(9.5, 0), false}, Case{deg(7, 7), false}, Case{deg(0, -8), true}}) {
    ProsthesisSceneState s;
    s.phi_rad = c.phi;
    EXPECT_EQ(prosthesis_in_tolerance(s), c.inside);
    const Rgba8 got = px(render(s), cx, cy);
    const Rgba8 want = c.inside ? kSquareInColour : kSquareOutColour;
    EXPECT_LE(diff(got, want), 20) << rad_to_deg(c.phi.x()) << ", " << rad_to_deg(c.phi.y());
  }
  // The tolerance comes from the state (TASK_STATE's target_radius_rad), not a constant.
  ProsthesisSceneState wide;
  wide.phi_rad = deg(20, 0);
  wide.tolerance_rad = deg_to_rad(25);
  EXPECT_LE(diff(px(render(wide), cx, cy), kSquareInColour), 20);
}

TEST_F(ProsthesisImage, NonFiniteSetPointDrawsTheSocketOnly) {
  const RgbaImage im = render_hand(Vec2(NAN, 0));
  const DocumentedCamera cam;
  const Eigen::Vector2d palm = cam.project(Eigen::Vector3d(0.06, 0, 0));
  const Eigen::Vector2d socket = cam.project(Eigen::Vector3d(-0.15, 0, 0.04));
  EXPECT_FALSE(is_object(im, int(palm.x()), int(palm.y())));
  EXPECT_TRUE(is_object(im, int(socket.x()), int(socket.y())));
}

TEST(HandModel, MeshIsClosedOutwardAndSmall) {
  const HandModel m = make_hand_model();
  for (const Mesh3D* mesh : {&m.socket, &m.rotator, &m.hand}) {
    ASSERT_EQ(mesh->vertices.size() % 3, 0u);
    ASSERT_GT(mesh->triangle_count(), 10u);
    // Counter-clockwise from outside: each face normal agrees with its vertices' normals.
    int disagree = 0;
    for (std::size_t i = 0; i < mesh->vertices.size(); i += 3) {
      auto p = [&](int k) {
        const float* v = mesh->vertices[i + k].position;
        return Eigen::Vector3f(v[0], v[1], v[2]);
      };
      const Eigen::Vector3f face = (p(1) - p(0)).cross(p(2) - p(0));
      const float* n = mesh->vertices[i].normal;
      disagree += face.dot(Eigen::Vector3f(n[0], n[1], n[2])) < 0;
    }
    EXPECT_EQ(disagree, 0);
  }
  EXPECT_LT(m.socket.triangle_count() + m.rotator.triangle_count() + m.hand.triangle_count(),
            20000u);
}

TEST(HandModel, PoseRotatesAboutTheForearmAxisThenBendsAtTheWrist) {
  // φ1 = 90°: the thumb side (+y) turns up (+z); the forearm axis stays.
  const Eigen::Vector3f y = hand_pose(deg_to_rad(90), 0) * Eigen::Vector3f::UnitY();
  EXPECT_NEAR(y.z(), 1, 1e-6);
  EXPECT_NEAR((hand_pose(deg_to_rad(90), 0) * Eigen::Vector3f::UnitX()).x(), 1, 1e-6);
  // φ2 = 90°: the fingers (+x) point to the palm side (−z).
  EXPECT_NEAR((hand_pose(0, deg_to_rad(90)) * Eigen::Vector3f::UnitX()).z(), -1, 1e-6);
  // Both: flexion happens in the rotated frame (the rotator is proximal).
  const Eigen::Vector3f x = hand_pose(deg_to_rad(90), deg_to_rad(90)) * Eigen::Vector3f::UnitX();
  EXPECT_NEAR(x.y(), 1, 1e-6);
}

}  // namespace
}  // namespace forearm::viz
