#pragma once
// A read-back frame: 8-bit RGBA, rows bottom-up as glReadPixels returns them. Kept in GL's
// order so read-back is one copy; the PNG writer flips, and at_top_left() reads in the
// top-left-origin pixel coordinates the scenes are laid out in.

#include <cstdint>
#include <vector>

namespace forearm::viz {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

struct RgbaImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row 0 = bottom of the frame

  // Pixel (x, y) with y counted down from the top row (scene coordinates).
  Rgba8 at_top_left(int x, int y) const {
    const std::uint8_t* p = &rgba[(std::size_t(height - 1 - y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
};

}  // namespace forearm::viz
