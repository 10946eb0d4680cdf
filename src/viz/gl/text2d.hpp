#pragma once
// Text as triangles in a Batch2D, from stb_easy_font's segment font (no textures, so it goes
// through the same one-shader batch as everything else). stb_easy_font is ASCII only; the UI
// needs φ and ° (docs/design.md: degrees at the UI), so those two are drawn here in the same style.
// Other non-ASCII characters are shown as '?'.
//
// Font units: a line box is kFontLineHeight tall, capitals and digits span y = 0 … kFontCapHeight
// from the top of the box. Integer scales with integer origins give crisp strokes.

#include "viz/gl/batch2d.hpp"

#include <string_view>

namespace forearm::viz {

inline constexpr float kFontCapHeight = 7.0f;
inline constexpr float kFontLineHeight = 12.0f;

enum class TextDirection {
  kLeftToRight,
  kBottomToTop,  // rotated 90° counter-clockwise, for vertical axis titles
};

struct TextStyle {
  float scale = 2.0f;
  Rgba8 colour{30, 30, 30, 255};
  TextDirection direction = TextDirection::kLeftToRight;
};

// Advance width of a single line of UTF-8 text, in pixels at `scale`.
float text_width(std::string_view utf8, float scale);

// Draws one line; (x, y) is the top-left of the line box before rotation (for BottomToTop
// the text starts at (x, y) and runs upwards, its tops facing left).
void draw_text(Batch2D& batch, float x, float y, std::string_view utf8, const TextStyle& style);

}  // namespace forearm::viz
