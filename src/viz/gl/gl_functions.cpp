#include "viz/gl/gl_functions.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>

namespace forearm::viz {

namespace {

// Parses the leading "major.minor" of GL_VERSION; returns false if it is not there.
bool parse_gl_version(const char* version, int& major, int& minor) {
  return version != nullptr && std::sscanf(version, "%d.%d", &major, &minor) == 2;
}

}  // namespace

GlFunctions load_gl_functions(GetProcAddress get, const std::string& provider) {
  if (get == nullptr) throw std::runtime_error("no get-proc-address function to load OpenGL");
  GlFunctions gl;
#define FOREARM_GL_LOAD(type, name)                               \
  gl.name = reinterpret_cast<type>(get("gl" #name));              \
  if (gl.name == nullptr)                                         \
    throw std::runtime_error(                                     \
        fmt::format("OpenGL function gl{} not available from {} " \
                    "(needs an OpenGL 3.3 core context)",         \
                    #name, provider));
  FOREARM_GL_FUNCTIONS(FOREARM_GL_LOAD)
#undef FOREARM_GL_LOAD

  // Mesa hands out dispatch stubs for any name, so a non-null pointer does not prove the
  // context has the function: the version does.
  const auto* version = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  int major = 0, minor = 0;
  if (!parse_gl_version(version, major, minor))
    throw std::runtime_error(fmt::format("cannot read GL_VERSION from the context ({})", provider));
  if (major < 3 || (major == 3 && minor < 3))
    throw std::runtime_error(
        fmt::format("OpenGL {} context from {}, need 3.3 core or newer", version, provider));
  return gl;
}

std::string gl_description(const GlFunctions& gl) {
  auto str = [&](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(gl.GetString(name));
    return std::string(s ? s : "?");
  };
  return str(GL_VERSION) + ", " + str(GL_RENDERER);
}

void check_gl_error(const GlFunctions& gl, const char* what) {
  GLenum first = gl.GetError();
  if (first == GL_NO_ERROR) return;
  for (int i = 0; i < 16 && gl.GetError() != GL_NO_ERROR; ++i) {}
  throw std::runtime_error(fmt::format("OpenGL error 0x{:04x} in {}", first, what));
}

}  // namespace forearm::viz
