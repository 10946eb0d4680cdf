#include "viz/gl/gl_program.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace forearm::viz {

namespace {

GLuint compile(const GlFunctions& gl, GLenum type, const char* source, const char* what) {
  GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
    gl.DeleteShader(shader);
    throw std::runtime_error(fmt::format("cannot compile the {} {} shader: {}", what,
                                         type == GL_VERTEX_SHADER ? "vertex" : "fragment", log));
  }
  return shader;
}

}  // namespace

GLuint build_gl_program(const GlFunctions& gl, const char* vertex_source,
                        const char* fragment_source, const char* what) {
  GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex_source, what);
  GLuint fs = 0;
  try {
    fs = compile(gl, GL_FRAGMENT_SHADER, fragment_source, what);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);  // flagged; freed with the program
  gl.DeleteShader(fs);
  GLint ok = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
    gl.DeleteProgram(program);
    throw std::runtime_error(fmt::format("cannot link the {} shader program: {}", what, log));
  }
  return program;
}

GLint uniform_location(const GlFunctions& gl, GLuint program, const char* name, const char* what) {
  const GLint location = gl.GetUniformLocation(program, name);
  if (location < 0)
    throw std::runtime_error(fmt::format("the {} shader has no uniform {}", what, name));
  return location;
}

}  // namespace forearm::viz
