#pragma once
// Draws Dear ImGui's draw lists through our GL function table. Why not the imgui_impl_opengl3
// backend built into libimgui.a: it loads GL through its own loader (dlopen of libGL and
// glXGetProcAddress), which would bring libGL into the process and, under OSMesa, call the
// wrong driver (the black-frame problem gl_functions.hpp describes). This is the same few draw
// calls on the context the panel's surface provides, headless or windowed.

#include "viz/gl/gl_functions.hpp"

struct ImDrawData;

namespace forearm::viz {

class ImGuiRenderer {
 public:
  // Uploads the current ImGui context's font atlas; that context and the GL context behind `gl`
  // must be current, and outlive the renderer. Throws std::runtime_error on GL failure.
  explicit ImGuiRenderer(const GlFunctions& gl);
  ~ImGuiRenderer();
  ImGuiRenderer(const ImGuiRenderer&) = delete;
  ImGuiRenderer& operator=(const ImGuiRenderer&) = delete;

  // Draws `data` (from ImGui::GetDrawData()) over a width × height framebuffer; clears first.
  void render(const ImDrawData& data, int width_px, int height_px);

 private:
  const GlFunctions& gl_;
  GLuint program_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0, font_texture_ = 0;
  GLint u_projection_ = -1, u_texture_ = -1;
};

}  // namespace forearm::viz
