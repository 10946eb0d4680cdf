#pragma once
// Lit rendering of Mesh3D parts (OpenGL 3.3 core): one directional light plus ambient, depth
// test, back-face culling. Meshes are uploaded once and drawn with a model matrix per frame, so
// posing a rigid part costs one uniform, not a re-upload.
//
// Translucent parts (the target hand) are drawn after the opaque ones in two passes: depth only
// (colour writes off), then colour with blending, depth test GL_LEQUAL and depth writes off.
// The pre-pass keeps only the nearest translucent surface, so a translucent object looks like
// one layer (fingers behind the palm do not double-blend), while opaque parts in front still
// hide it.

#include "viz/gl/gl_functions.hpp"
#include "viz/gl/mesh3d.hpp"

#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace forearm::viz {

// Right-handed look-at and perspective, as gluLookAt/gluPerspective define them (camera looks
// down its −z, y up; depth to [−1, 1] clip space).
Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& centre,
                        const Eigen::Vector3f& up);
Eigen::Matrix4f perspective(float fovy_rad, float aspect, float near_m, float far_m);

struct Lighting {
  Eigen::Vector3f towards_light = Eigen::Vector3f(-0.35f, -0.55f, 0.76f).normalized();  // world
  float ambient = 0.38f;
  float diffuse = 0.62f;
};

// How one part is drawn: its own vertex colours, or one colour for the whole part, and an alpha.
struct PartStyle {
  bool use_vertex_colour = true;
  Rgba8 colour{255, 255, 255, 255};  // used when !use_vertex_colour
  float alpha = 1.0f;                // < 1: translucent (draw with draw_translucent)
};

class Renderer3D {
 public:
  using MeshId = std::size_t;

  // The context behind `gl` must be current and outlive the renderer. Throws
  // std::runtime_error with the GL info log if the shader does not build.
  explicit Renderer3D(const GlFunctions& gl);
  ~Renderer3D();
  Renderer3D(const Renderer3D&) = delete;
  Renderer3D& operator=(const Renderer3D&) = delete;

  MeshId upload(const Mesh3D& mesh);

  // Viewport, clear (colour and depth), camera and light for the parts drawn next.
  void begin_frame(int width_px, int height_px, Rgba8 background,
                   const Eigen::Matrix4f& view_projection, const Lighting& lighting = {});
  void draw_opaque(MeshId mesh, const Eigen::Isometry3f& model, const PartStyle& style = {});
  // Translucent parts: call after every opaque part; all of them in one call, so the depth
  // pre-pass covers them together.
  struct TranslucentPart {
    MeshId mesh;
    Eigen::Isometry3f model;
    PartStyle style;
  };
  void draw_translucent(const std::vector<TranslucentPart>& parts);

 private:
  struct GpuMesh {
    GLuint vao = 0, vbo = 0;
    GLsizei vertex_count = 0;
  };
  void draw_mesh(const GpuMesh& mesh, const Eigen::Isometry3f& model, const PartStyle& style);

  const GlFunctions& gl_;
  GLuint program_ = 0;
  GLint u_view_projection_ = -1, u_model_ = -1, u_normal_matrix_ = -1, u_towards_light_ = -1,
        u_ambient_ = -1, u_diffuse_ = -1, u_colour_ = -1, u_use_vertex_colour_ = -1;
  std::vector<GpuMesh> meshes_;
};

}  // namespace forearm::viz
