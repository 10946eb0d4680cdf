#include "viz/panel/imgui_renderer.hpp"

#include "viz/gl/gl_program.hpp"

#include <imgui.h>

#include <cstddef>
#include <cstdint>

namespace forearm::viz {

namespace {

constexpr const char* kWhat = "operator panel";

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_projection;
out vec2 v_uv;
out vec4 v_colour;
void main() {
  v_uv = a_uv;
  v_colour = a_colour;
  gl_Position = u_projection * vec4(a_position, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec4 v_colour;
uniform sampler2D u_texture;
out vec4 frag_colour;
void main() { frag_colour = v_colour * texture(u_texture, v_uv); }
)";

}  // namespace

ImGuiRenderer::ImGuiRenderer(const GlFunctions& gl) : gl_(gl) {
  program_ = build_gl_program(gl_, kVertexShader, kFragmentShader, kWhat);
  u_projection_ = uniform_location(gl_, program_, "u_projection", kWhat);
  u_texture_ = uniform_location(gl_, program_, "u_texture", kWhat);

  gl_.GenVertexArrays(1, &vao_);
  gl_.GenBuffers(1, &vbo_);
  gl_.GenBuffers(1, &ibo_);
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);  // recorded in the VAO
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert),
                          reinterpret_cast<const void*>(offsetof(ImDrawVert, pos)));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(ImDrawVert),
                          reinterpret_cast<const void*>(offsetof(ImDrawVert, uv)));
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(ImDrawVert),
                          reinterpret_cast<const void*>(offsetof(ImDrawVert, col)));
  gl_.EnableVertexAttribArray(2);
  gl_.BindVertexArray(0);

  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  gl_.GenTextures(1, &font_texture_);
  gl_.BindTexture(GL_TEXTURE_2D, font_texture_);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(std::uintptr_t(font_texture_)));
  check_gl_error(gl_, "setting up the operator panel renderer");
}

ImGuiRenderer::~ImGuiRenderer() {
  gl_.DeleteTextures(1, &font_texture_);
  gl_.DeleteBuffers(1, &ibo_);
  gl_.DeleteBuffers(1, &vbo_);
  gl_.DeleteVertexArrays(1, &vao_);
  gl_.DeleteProgram(program_);
}

void ImGuiRenderer::render(const ImDrawData& data, int width_px, int height_px) {
  gl_.Viewport(0, 0, width_px, height_px);
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  gl_.ClearColor(bg.x, bg.y, bg.z, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (data.CmdListsCount == 0) return;

  gl_.Enable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl_.Disable(GL_CULL_FACE);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Enable(GL_SCISSOR_TEST);
  gl_.UseProgram(program_);
  gl_.Uniform1i(u_texture_, 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  // Orthographic: ImGui's display rectangle (pixels, y down) to clip space.
  const float l = data.DisplayPos.x, r = l + data.DisplaySize.x;
  const float t = data.DisplayPos.y, b = t + data.DisplaySize.y;
  const float projection[16] = {2 / (r - l), 0, 0, 0,  0, 2 / (t - b),       0,
                                0,           0, 0, -1, 0, (r + l) / (l - r), (t + b) / (b - t),
                                0,           1};
  gl_.UniformMatrix4fv(u_projection_, 1, GL_FALSE, projection);
  gl_.BindVertexArray(vao_);
  const float sx = data.DisplaySize.x > 0 ? float(width_px) / data.DisplaySize.x : 1.0f;
  const float sy = data.DisplaySize.y > 0 ? float(height_px) / data.DisplaySize.y : 1.0f;
  for (int n = 0; n < data.CmdListsCount; ++n) {
    const ImDrawList* list = data.CmdLists[n];
    gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(list->VtxBuffer.Size * sizeof(ImDrawVert)),
                   list->VtxBuffer.Data, GL_STREAM_DRAW);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(list->IdxBuffer.Size * sizeof(ImDrawIdx)),
                   list->IdxBuffer.Data, GL_STREAM_DRAW);
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback != nullptr) continue;  // the panel registers none
      const float x0 = (cmd.ClipRect.x - l) * sx, y0 = (cmd.ClipRect.y - t) * sy;
      const float x1 = (cmd.ClipRect.z - l) * sx, y1 = (cmd.ClipRect.w - t) * sy;
      if (x1 <= x0 || y1 <= y0) continue;
      gl_.Scissor(GLint(x0), GLint(float(height_px) - y1), GLsizei(x1 - x0), GLsizei(y1 - y0));
      gl_.BindTexture(GL_TEXTURE_2D, GLuint(reinterpret_cast<std::uintptr_t>(cmd.GetTexID())));
      gl_.DrawElements(GL_TRIANGLES, GLsizei(cmd.ElemCount),
                       sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(cmd.IdxOffset * sizeof(ImDrawIdx)));
    }
  }
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.BindVertexArray(0);
  check_gl_error(gl_, "drawing the operator panel");
}

}  // namespace forearm::viz
