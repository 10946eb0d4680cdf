#pragma once
// Draws a Batch2D with one colour shader (OpenGL 3.3 core: one VAO, one VBO, per-vertex
// colour, alpha blending for later semi-transparent overlays). The VBO only grows, so a steady
// scene uploads into the same buffer every frame without reallocating.

#include "viz/gl/batch2d.hpp"
#include "viz/gl/gl_functions.hpp"

#include <cstddef>

namespace forearm::viz {

class Renderer2D {
 public:
  // Compiles the shader and creates the buffers; the context behind `gl` must be current and
  // outlive the renderer. Throws std::runtime_error with the GL info log on failure.
  explicit Renderer2D(const GlFunctions& gl);
  ~Renderer2D();
  Renderer2D(const Renderer2D&) = delete;
  Renderer2D& operator=(const Renderer2D&) = delete;

  // Clears a width × height framebuffer to `background` and draws `batch` over it, with batch
  // pixel coordinates mapped 1:1 (origin top-left).
  void draw_frame(const Batch2D& batch, int width_px, int height_px, Rgba8 background);
  // Draws `batch` over whatever the frame holds (no clear, no depth test): overlays on a 3-D
  // scene, such as the tolerance square and the status text.
  void draw_overlay(const Batch2D& batch, int width_px, int height_px);

 private:
  const GlFunctions& gl_;
  GLuint program_ = 0;
  GLuint vao_ = 0;
  GLuint vbo_ = 0;
  GLint viewport_uniform_ = -1;
  std::size_t vbo_capacity_bytes_ = 0;
};

}  // namespace forearm::viz
