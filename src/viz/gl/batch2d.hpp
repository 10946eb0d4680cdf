#pragma once
// A 2-D triangle batch with per-vertex colour: scenes describe a frame as triangles in pixel
// coordinates (origin top-left, y down, like the window, the PNG and stb_easy_font), and the
// renderer draws the whole batch in one call. Plain CPU data, so scene geometry is testable
// without GL; clear() keeps the capacity, so a steady frame allocates nothing.

#include "viz/gl/rgba_image.hpp"

#include <vector>

namespace forearm::viz {

struct Vertex2D {
  float x = 0;  // pixels from the left edge
  float y = 0;  // pixels from the top edge
  Rgba8 colour;
};
static_assert(sizeof(Vertex2D) == 12, "Vertex2D is uploaded as-is");

class Batch2D {
 public:
  Batch2D() { vertices_.reserve(16384); }

  void clear() { vertices_.clear(); }
  const std::vector<Vertex2D>& vertices() const { return vertices_; }

  void triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgba8 colour);
  // Quad a-b-c-d in order around its edge, as two triangles.
  void quad(float ax, float ay, float bx, float by, float cx, float cy, float dx, float dy,
            Rgba8 colour);
  // Filled axis-aligned rectangle [x0, x1] × [y0, y1].
  void rect(float x0, float y0, float x1, float y1, Rgba8 colour);
  // A segment drawn as a rectangle `width` pixels wide, centred on the segment.
  void line(float x0, float y0, float x1, float y1, float width, Rgba8 colour);
  // Filled circle as a triangle fan of `segments` sides.
  void disc(float cx, float cy, float radius, Rgba8 colour, int segments = 64);
  // Annulus between the two radii (circle outlines).
  void ring(float cx, float cy, float inner_radius, float outer_radius, Rgba8 colour,
            int segments = 64);

 private:
  std::vector<Vertex2D> vertices_;
};

}  // namespace forearm::viz
