#include "viz/gl/text2d.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // third-party header of static functions
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include <cstdint>
#include <vector>

namespace forearm::viz {

namespace {

// Glyphs stb_easy_font lacks, as rectangles in font units (x, y, w, h), same stroke width.
struct Segment {
  float x, y, w, h;
};
constexpr Segment kPhiGlyph[] = {{2, 0, 1, 10},  // stem, ascender to descender
                                 {1, 2, 3, 1},
                                 {1, 6, 3, 1},
                                 {0, 3, 1, 3},
                                 {4, 3, 1, 3}};  // round bowl at x-height
constexpr float kPhiAdvance = 6;
constexpr Segment kDegreeGlyph[] = {{0, 0, 3, 1}, {0, 2, 3, 1}, {0, 0, 1, 3}, {2, 0, 1, 3}};
constexpr float kDegreeAdvance = 4;

enum class Special { kNone, kPhi, kDegree, kUnknown };

// Decodes the character at utf8[i]; returns its byte length. ASCII printable → `ascii`.
std::size_t next_char(std::string_view s, std::size_t i, char& ascii, Special& special) {
  const auto c = static_cast<unsigned char>(s[i]);
  special = Special::kNone;
  if (c < 0x80) {
    ascii = (c >= 32 && c < 127) ? char(c) : ' ';
    return 1;
  }
  std::size_t len = (c >= 0xF0) ? 4 : (c >= 0xE0) ? 3 : (c >= 0xC0) ? 2 : 1;
  if (i + len > s.size()) len = s.size() - i;
  const auto c1 = len > 1 ? static_cast<unsigned char>(s[i + 1]) : 0;
  if (c == 0xCF && c1 == 0x86)
    special = Special::kPhi;  // U+03C6
  else if (c == 0xC2 && c1 == 0xB0)
    special = Special::kDegree;  // U+00B0
  else
    special = Special::kUnknown;
  return len;
}

float ascii_advance(char c) { return float(stb_easy_font_charinfo[c - 32].advance & 15); }

// Maps font units (u along the text, v down the glyph) to pixels.
struct Placement {
  float x, y, scale;
  bool vertical;
  void map(float u, float v, float& px, float& py) const {
    if (vertical) {
      px = x + v * scale;
      py = y - u * scale;
    } else {
      px = x + u * scale;
      py = y + v * scale;
    }
  }
  void rect(Batch2D& batch, float u, float v, float w, float h, Rgba8 colour) const {
    float ax, ay, bx, by, cx, cy, dx, dy;
    map(u, v, ax, ay);
    map(u + w, v, bx, by);
    map(u + w, v + h, cx, cy);
    map(u, v + h, dx, dy);
    batch.quad(ax, ay, bx, by, cx, cy, dx, dy, colour);
  }
};

// stb_easy_font writes quads as 4 vertices of {x, y, z: float; rgba: uint8[4]}.
struct EasyFontVertex {
  float x, y, z;
  std::uint8_t rgba[4];
};
static_assert(sizeof(EasyFontVertex) == 16, "stb_easy_font vertex layout");

// Up to kRunMax ASCII characters are drawn per stb call (~270 bytes each, at most 20 quads),
// longer runs in parts. The scratch buffer is allocated once per thread, on first use.
constexpr std::size_t kRunMax = 128;
constexpr std::size_t kScratchVertices = kRunMax * 80;
std::vector<EasyFontVertex>& scratch_buffer() {
  thread_local std::vector<EasyFontVertex> scratch(kScratchVertices);
  return scratch;
}

void flush_run(Batch2D& batch, const Placement& at, float& pen_u, char* run, std::size_t& n,
               Rgba8 colour) {
  if (n == 0) return;
  run[n] = '\0';
  std::vector<EasyFontVertex>& scratch = scratch_buffer();
  const int quads = stb_easy_font_print(pen_u, 0.0f, run, nullptr, scratch.data(),
                                        int(scratch.size() * sizeof(EasyFontVertex)));
  for (int q = 0; q < quads; ++q) {
    const EasyFontVertex* v = &scratch[std::size_t(q) * 4];
    float p[4][2];
    for (int k = 0; k < 4; ++k) at.map(v[k].x, v[k].y, p[k][0], p[k][1]);
    batch.quad(p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], p[3][0], p[3][1], colour);
  }
  for (std::size_t k = 0; k < n; ++k) pen_u += ascii_advance(run[k]);
  n = 0;
}

}  // namespace

float text_width(std::string_view utf8, float scale) {
  float units = 0;
  for (std::size_t i = 0; i < utf8.size();) {
    char ascii = ' ';
    Special special;
    i += next_char(utf8, i, ascii, special);
    switch (special) {
      case Special::kNone:
        units += ascii_advance(ascii);
        break;
      case Special::kPhi:
        units += kPhiAdvance;
        break;
      case Special::kDegree:
        units += kDegreeAdvance;
        break;
      case Special::kUnknown:
        units += ascii_advance('?');
        break;
    }
  }
  return units * scale;
}

void draw_text(Batch2D& batch, float x, float y, std::string_view utf8, const TextStyle& style) {
  const Placement at{x, y, style.scale, style.direction == TextDirection::kBottomToTop};
  char run[kRunMax + 1];
  std::size_t n = 0;
  float pen_u = 0;
  for (std::size_t i = 0; i < utf8.size();) {
    char ascii = ' ';
    Special special;
    i += next_char(utf8, i, ascii, special);
    if (special == Special::kNone || special == Special::kUnknown) {
      run[n++] = special == Special::kNone ? ascii : '?';
      if (n == kRunMax) flush_run(batch, at, pen_u, run, n, style.colour);
      continue;
    }
    flush_run(batch, at, pen_u, run, n, style.colour);
    if (special == Special::kPhi) {
      for (const Segment& s : kPhiGlyph) at.rect(batch, pen_u + s.x, s.y, s.w, s.h, style.colour);
      pen_u += kPhiAdvance;
    } else {
      for (const Segment& s : kDegreeGlyph)
        at.rect(batch, pen_u + s.x, s.y, s.w, s.h, style.colour);
      pen_u += kDegreeAdvance;
    }
  }
  flush_run(batch, at, pen_u, run, n, style.colour);
}

}  // namespace forearm::viz
