#include "viz/gl/batch2d.hpp"

#include <algorithm>
#include <cmath>

namespace forearm::viz {

void Batch2D::triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgba8 colour) {
  vertices_.push_back({x0, y0, colour});
  vertices_.push_back({x1, y1, colour});
  vertices_.push_back({x2, y2, colour});
}

void Batch2D::quad(float ax, float ay, float bx, float by, float cx, float cy, float dx, float dy,
                   Rgba8 colour) {
  triangle(ax, ay, bx, by, cx, cy, colour);
  triangle(ax, ay, cx, cy, dx, dy, colour);
}

void Batch2D::rect(float x0, float y0, float x1, float y1, Rgba8 colour) {
  quad(x0, y0, x1, y0, x1, y1, x0, y1, colour);
}

void Batch2D::line(float x0, float y0, float x1, float y1, float width, Rgba8 colour) {
  const float dx = x1 - x0, dy = y1 - y0;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len <= 0.0f) return;
  // Offset by half the width along the normal.
  const float nx = -dy / len * width * 0.5f, ny = dx / len * width * 0.5f;
  quad(x0 + nx, y0 + ny, x1 + nx, y1 + ny, x1 - nx, y1 - ny, x0 - nx, y0 - ny, colour);
}

void Batch2D::disc(float cx, float cy, float radius, Rgba8 colour, int segments) {
  segments = std::max(segments, 3);
  const float step = 2.0f * 3.14159265358979f / float(segments);
  float px = cx + radius, py = cy;
  for (int i = 1; i <= segments; ++i) {
    const float x = cx + radius * std::cos(step * float(i));
    const float y = cy + radius * std::sin(step * float(i));
    triangle(cx, cy, px, py, x, y, colour);
    px = x;
    py = y;
  }
}

void Batch2D::ring(float cx, float cy, float inner_radius, float outer_radius, Rgba8 colour,
                   int segments) {
  segments = std::max(segments, 3);
  const float step = 2.0f * 3.14159265358979f / float(segments);
  for (int i = 0; i < segments; ++i) {
    const float c0 = std::cos(step * float(i)), s0 = std::sin(step * float(i));
    const float c1 = std::cos(step * float(i + 1)), s1 = std::sin(step * float(i + 1));
    quad(cx + inner_radius * c0, cy + inner_radius * s0, cx + outer_radius * c0,
         cy + outer_radius * s0, cx + outer_radius * c1, cy + outer_radius * s1,
         cx + inner_radius * c1, cy + inner_radius * s1, colour);
  }
}

}  // namespace forearm::viz
