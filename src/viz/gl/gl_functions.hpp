#pragma once
// The OpenGL 3.3-core entry points the viz uses, as a table of function pointers filled from a
// context's get-proc-address (glfwGetProcAddress or OSMesaGetProcAddress).
//
// Why a table and not plain gl* calls: the viz must not link libGL. libOSMesa exports its own
// gl* symbols, and if libGL were linked too its symbols would win, so OSMesa frames would come
// out silently black. A GLFW window's context comes through GLFW's own dlopen of libGL. With a
// table, every call goes to the context that provided the pointers, whichever backend it is.
//
// To use another function, add it to FOREARM_GL_FUNCTIONS; loading fails with an error naming
// any function the context does not provide.

#include <GL/glcorearb.h>

#include <string>

namespace forearm::viz {

// The shape of glfwGetProcAddress/OSMesaGetProcAddress, with the result as a plain pointer.
using GetProcAddress = void* (*)(const char* name);

// X(type, name): `name` is the GL function without its "gl" prefix.
#define FOREARM_GL_FUNCTIONS(X)                                                  \
  X(PFNGLGETERRORPROC, GetError)                                                 \
  X(PFNGLGETSTRINGPROC, GetString)                                               \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                           \
  X(PFNGLVIEWPORTPROC, Viewport)                                                 \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                             \
  X(PFNGLCLEARPROC, Clear)                                                       \
  X(PFNGLENABLEPROC, Enable)                                                     \
  X(PFNGLDISABLEPROC, Disable)                                                   \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                               \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                               \
  X(PFNGLFINISHPROC, Finish)                                                     \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                           \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                             \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                             \
  X(PFNGLCREATESHADERPROC, CreateShader)                                         \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                         \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                       \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                           \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                 \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                         \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                       \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                         \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)                             \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                           \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                         \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                               \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                       \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                             \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                             \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                               \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                   \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                   \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                             \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                             \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                             \
  X(PFNGLBUFFERDATAPROC, BufferData)                                             \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                                       \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                       \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                           \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                   \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                             \
  /* 3-D scenes: depth, culling, matrices, a depth-only pre-pass */              \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                               \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                               \
  X(PFNGLCULLFACEPROC, CullFace)                                                 \
  X(PFNGLCOLORMASKPROC, ColorMask)                                               \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                               \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                               \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                               \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                               \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                                 \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                 \
  /* the operator panel (Dear ImGui): a font texture, scissored indexed draws */ \
  X(PFNGLGENTEXTURESPROC, GenTextures)                                           \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                     \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                                           \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                                       \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                             \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                       \
  X(PFNGLSCISSORPROC, Scissor)                                                   \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)

struct GlFunctions {
#define FOREARM_GL_DECLARE(type, name) type name = nullptr;
  FOREARM_GL_FUNCTIONS(FOREARM_GL_DECLARE)
#undef FOREARM_GL_DECLARE
};

// Fills the table from `get` (the context must be current). Throws std::runtime_error naming
// the first missing function and `provider` (e.g. "OSMesaGetProcAddress"), or when the context
// is older than OpenGL 3.3.
GlFunctions load_gl_functions(GetProcAddress get, const std::string& provider);

// "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)", for logs.
std::string gl_description(const GlFunctions& gl);

// Throws std::runtime_error naming `what` if the GL error flag is set (and clears all flags).
void check_gl_error(const GlFunctions& gl, const char* what);

}  // namespace forearm::viz
