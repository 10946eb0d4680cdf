#include "viz/gl/renderer3d.hpp"

#include "viz/gl/gl_program.hpp"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace forearm::viz {

namespace {

constexpr const char* kWhat = "3-D";

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_view_projection;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
out vec4 v_colour;
void main() {
  gl_Position = u_view_projection * u_model * vec4(a_position, 1.0);
  v_normal = u_normal_matrix * a_normal;
  v_colour = a_colour;
}
)";

// Lambert plus ambient; the normal is renormalised per fragment since interpolation shortens it.
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec4 v_colour;
uniform vec3 u_towards_light;
uniform float u_ambient;
uniform float u_diffuse;
uniform vec4 u_colour;
uniform int u_use_vertex_colour;
out vec4 frag_colour;
void main() {
  vec3 base = u_use_vertex_colour != 0 ? v_colour.rgb : u_colour.rgb;
  float lambert = max(dot(normalize(v_normal), u_towards_light), 0.0);
  frag_colour = vec4(base * min(u_ambient + u_diffuse * lambert, 1.0), u_colour.a);
}
)";

}  // namespace

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& centre,
                        const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (centre - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.row(0) << s.transpose(), -s.dot(eye);
  m.row(1) << u.transpose(), -u.dot(eye);
  m.row(2) << -f.transpose(), f.dot(eye);
  return m;
}

Eigen::Matrix4f perspective(float fovy_rad, float aspect, float near_m, float far_m) {
  const float f = 1.0f / std::tan(0.5f * fovy_rad);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0f * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0f;
  return m;
}

Renderer3D::Renderer3D(const GlFunctions& gl) : gl_(gl) {
  program_ = build_gl_program(gl_, kVertexShader, kFragmentShader, kWhat);
  try {
    u_view_projection_ = uniform_location(gl_, program_, "u_view_projection", kWhat);
    u_model_ = uniform_location(gl_, program_, "u_model", kWhat);
    u_normal_matrix_ = uniform_location(gl_, program_, "u_normal_matrix", kWhat);
    u_towards_light_ = uniform_location(gl_, program_, "u_towards_light", kWhat);
    u_ambient_ = uniform_location(gl_, program_, "u_ambient", kWhat);
    u_diffuse_ = uniform_location(gl_, program_, "u_diffuse", kWhat);
    u_colour_ = uniform_location(gl_, program_, "u_colour", kWhat);
    u_use_vertex_colour_ = uniform_location(gl_, program_, "u_use_vertex_colour", kWhat);
  } catch (...) {
    gl_.DeleteProgram(program_);
    throw;
  }
  check_gl_error(gl_, "setting up the 3-D renderer");
}

Renderer3D::~Renderer3D() {
  for (GpuMesh& m : meshes_) {
    gl_.DeleteBuffers(1, &m.vbo);
    gl_.DeleteVertexArrays(1, &m.vao);
  }
  gl_.DeleteProgram(program_);
}

Renderer3D::MeshId Renderer3D::upload(const Mesh3D& mesh) {
  GpuMesh m;
  m.vertex_count = GLsizei(mesh.vertices.size());
  gl_.GenVertexArrays(1, &m.vao);
  gl_.GenBuffers(1, &m.vbo);
  gl_.BindVertexArray(m.vao);
  gl_.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * sizeof(Vertex3D)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex3D),
                          reinterpret_cast<const void*>(offsetof(Vertex3D, position)));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex3D),
                          reinterpret_cast<const void*>(offsetof(Vertex3D, normal)));
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex3D),
                          reinterpret_cast<const void*>(offsetof(Vertex3D, colour)));
  gl_.EnableVertexAttribArray(2);
  gl_.BindVertexArray(0);
  check_gl_error(gl_, "uploading a 3-D mesh");
  meshes_.push_back(m);
  return meshes_.size() - 1;
}

void Renderer3D::begin_frame(int width_px, int height_px, Rgba8 background,
                             const Eigen::Matrix4f& view_projection, const Lighting& lighting) {
  gl_.Viewport(0, 0, width_px, height_px);
  gl_.ClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f,
                 background.a / 255.0f);
  gl_.DepthMask(GL_TRUE);  // glClear honours the depth mask
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.Enable(GL_CULL_FACE);
  gl_.CullFace(GL_BACK);
  gl_.Disable(GL_BLEND);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.UseProgram(program_);
  gl_.UniformMatrix4fv(u_view_projection_, 1, GL_FALSE, view_projection.data());
  const Eigen::Vector3f l = lighting.towards_light.normalized();
  gl_.Uniform3f(u_towards_light_, l.x(), l.y(), l.z());
  gl_.Uniform1f(u_ambient_, lighting.ambient);
  gl_.Uniform1f(u_diffuse_, lighting.diffuse);
}

void Renderer3D::draw_mesh(const GpuMesh& mesh, const Eigen::Isometry3f& model,
                           const PartStyle& style) {
  const Eigen::Matrix4f m = model.matrix();
  // Rigid transforms only: the rotation part is its own normal matrix.
  const Eigen::Matrix3f n = model.linear();
  gl_.UniformMatrix4fv(u_model_, 1, GL_FALSE, m.data());
  gl_.UniformMatrix3fv(u_normal_matrix_, 1, GL_FALSE, n.data());
  gl_.Uniform4f(u_colour_, style.colour.r / 255.0f, style.colour.g / 255.0f,
                style.colour.b / 255.0f, style.alpha);
  gl_.Uniform1i(u_use_vertex_colour_, style.use_vertex_colour ? 1 : 0);
  gl_.BindVertexArray(mesh.vao);
  gl_.DrawArrays(GL_TRIANGLES, 0, mesh.vertex_count);
}

void Renderer3D::draw_opaque(MeshId mesh, const Eigen::Isometry3f& model, const PartStyle& style) {
  draw_mesh(meshes_.at(mesh), model, style);
}

void Renderer3D::draw_translucent(const std::vector<TranslucentPart>& parts) {
  gl_.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  for (const TranslucentPart& p : parts) draw_mesh(meshes_.at(p.mesh), p.model, p.style);
  gl_.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl_.DepthMask(GL_FALSE);
  gl_.DepthFunc(GL_LEQUAL);
  gl_.Enable(GL_BLEND);
  // Alpha accumulates towards 1, so the frame (and a PNG of it) stays opaque under overlays.
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  for (const TranslucentPart& p : parts) draw_mesh(meshes_.at(p.mesh), p.model, p.style);
  gl_.DepthMask(GL_TRUE);
  gl_.DepthFunc(GL_LESS);
  gl_.Disable(GL_BLEND);
  gl_.BindVertexArray(0);
  check_gl_error(gl_, "drawing translucent 3-D parts");
}

}  // namespace forearm::viz
