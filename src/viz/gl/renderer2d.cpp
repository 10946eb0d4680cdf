#include "viz/gl/renderer2d.hpp"

#include "viz/gl/gl_program.hpp"

#include <stdexcept>
#include <string>

namespace forearm::viz {

namespace {

// Pixel coordinates (origin top-left, y down) to clip space; pixel centres stay at .5 so an
// integer-aligned rectangle covers exactly its pixels.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_position_px;
layout(location = 1) in vec4 a_colour;
uniform vec2 u_viewport_px;
out vec4 v_colour;
void main() {
  vec2 ndc = vec2(a_position_px.x / u_viewport_px.x * 2.0 - 1.0,
                  1.0 - a_position_px.y / u_viewport_px.y * 2.0);
  gl_Position = vec4(ndc, 0.0, 1.0);
  v_colour = a_colour;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec4 v_colour;
out vec4 frag_colour;
void main() { frag_colour = v_colour; }
)";

}  // namespace

Renderer2D::Renderer2D(const GlFunctions& gl) : gl_(gl) {
  program_ = build_gl_program(gl_, kVertexShader, kFragmentShader, "2-D");
  viewport_uniform_ = gl_.GetUniformLocation(program_, "u_viewport_px");

  gl_.GenVertexArrays(1, &vao_);
  gl_.GenBuffers(1, &vbo_);
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex2D),
                          reinterpret_cast<const void*>(offsetof(Vertex2D, x)));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex2D),
                          reinterpret_cast<const void*>(offsetof(Vertex2D, colour)));
  gl_.EnableVertexAttribArray(1);
  gl_.BindVertexArray(0);
  check_gl_error(gl_, "setting up the 2-D renderer");
}

Renderer2D::~Renderer2D() {
  gl_.DeleteBuffers(1, &vbo_);
  gl_.DeleteVertexArrays(1, &vao_);
  gl_.DeleteProgram(program_);
}

void Renderer2D::draw_frame(const Batch2D& batch, int width_px, int height_px, Rgba8 background) {
  gl_.Viewport(0, 0, width_px, height_px);
  gl_.ClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f,
                 background.a / 255.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  draw_overlay(batch, width_px, height_px);
}

void Renderer2D::draw_overlay(const Batch2D& batch, int width_px, int height_px) {
  const auto& vertices = batch.vertices();
  if (vertices.empty()) return;

  gl_.Viewport(0, 0, width_px, height_px);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Disable(GL_CULL_FACE);  // the batch does not keep a winding order
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Enable(GL_BLEND);
  // Alpha accumulates towards 1, so the frame (and a PNG of it) stays opaque under overlays.
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl_.UseProgram(program_);
  gl_.Uniform2f(viewport_uniform_, float(width_px), float(height_px));
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  const std::size_t bytes = vertices.size() * sizeof(Vertex2D);
  if (bytes > vbo_capacity_bytes_) {
    // Grow with headroom so a slowly growing scene does not reallocate every frame.
    vbo_capacity_bytes_ = bytes + bytes / 2;
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vbo_capacity_bytes_), nullptr, GL_STREAM_DRAW);
  }
  gl_.BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), vertices.data());
  gl_.DrawArrays(GL_TRIANGLES, 0, GLsizei(vertices.size()));
  gl_.BindVertexArray(0);
  check_gl_error(gl_, "drawing the 2-D batch");
}

}  // namespace forearm::viz
