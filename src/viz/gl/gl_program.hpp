#pragma once
// Compiling and linking one vertex + fragment shader pair, shared by every renderer (2-D batch,
// 3-D meshes, the operator panel), so each reports a failed compile the same way: an exception
// carrying the GL info log and which renderer's shader it was.

#include "viz/gl/gl_functions.hpp"

namespace forearm::viz {

// Returns the linked program. Throws std::runtime_error "cannot compile the <what> vertex
// shader: <log>" (or fragment / link) and leaves no GL objects behind on failure.
GLuint build_gl_program(const GlFunctions& gl, const char* vertex_source,
                        const char* fragment_source, const char* what);

// The uniform's location; throws std::runtime_error naming it if the program has no such
// (active) uniform, so a typo in a shader or a caller is caught at start-up, not as a black frame.
GLint uniform_location(const GlFunctions& gl, GLuint program, const char* name, const char* what);

}  // namespace forearm::viz
