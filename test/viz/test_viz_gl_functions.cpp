// The GL function table: every entry comes from the context's get-proc-address, a missing one
// is named in the error, and a context older than 3.3 is refused rather than drawing nothing.

#include "viz/gl/gl_functions.hpp"
#include "viz/gl/osmesa_surface.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace forearm::viz {
namespace {

const GLubyte* APIENTRY old_version(GLenum) {
  return reinterpret_cast<const GLubyte*>("2.1 Mesa 22.3.6");
}
void APIENTRY dummy() {}

// Provides every name except glDrawArrays, with harmless stubs (never called).
void* all_but_draw_arrays(const char* name) {
  if (std::strcmp(name, "glDrawArrays") == 0) return nullptr;
  if (std::strcmp(name, "glGetString") == 0) return reinterpret_cast<void*>(&old_version);
  return reinterpret_cast<void*>(&dummy);
}

void* reports_gl_2_1(const char* name) {
  if (std::strcmp(name, "glGetString") == 0) return reinterpret_cast<void*>(&old_version);
  return reinterpret_cast<void*>(&dummy);
}

TEST(GlFunctions, MissingFunctionIsNamed) {
  try {
    load_gl_functions(&all_but_draw_arrays, "testProcAddress");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("glDrawArrays"), std::string::npos) << what;
    EXPECT_NE(what.find("testProcAddress"), std::string::npos) << what;
  }
}

TEST(GlFunctions, OldContextIsRefused) {
  try {
    load_gl_functions(&reports_gl_2_1, "testProcAddress");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("3.3"), std::string::npos) << e.what();
  }
}

TEST(GlFunctions, OsmesaGivesACoreContextOfAtLeast33) {
  auto surface = make_osmesa_surface(64, 64);
  const GlFunctions& gl = surface->gl();
#define FOREARM_GL_CHECK(type, name) EXPECT_NE(gl.name, nullptr) << "gl" #name;
  FOREARM_GL_FUNCTIONS(FOREARM_GL_CHECK)
#undef FOREARM_GL_CHECK
  GLint major = 0, minor = 0, profile = 0;
  gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  gl.GetIntegerv(GL_MINOR_VERSION, &minor);
  gl.GetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(major > 3 || (major == 3 && minor >= 3)) << major << "." << minor;
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT) << gl_description(gl);
  EXPECT_NE(gl_description(gl).find("Core"), std::string::npos) << gl_description(gl);
}

TEST(GlFunctions, ClearColourReachesTheOffscreenBuffer) {
  // The black-frame failure (gl* resolved to the wrong library) shows up as zeros here.
  auto surface = make_osmesa_surface(8, 8);
  const GlFunctions& gl = surface->gl();
  gl.ClearColor(1.0f, 0.5f, 0.0f, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  RgbaImage image;
  surface->read_pixels(image);
  ASSERT_EQ(image.rgba.size(), 8u * 8u * 4u);
  EXPECT_EQ(image.rgba[0], 255);
  EXPECT_NEAR(image.rgba[1], 128, 2);
  EXPECT_EQ(image.rgba[2], 0);
}

}  // namespace
}  // namespace forearm::viz
