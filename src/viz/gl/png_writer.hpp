#pragma once
// Writes a read-back frame to PNG (stb_image_write), top row first as PNG expects: GL frames
// are bottom-up, so rows are flipped on the way out.

#include "viz/gl/rgba_image.hpp"

#include <string>

namespace forearm::viz {

// Writes `image` (rows bottom-up) as an RGBA PNG. Throws std::runtime_error naming `path` and
// the reason (errno) if it cannot be written.
void write_png(const std::string& path, const RgbaImage& image);

}  // namespace forearm::viz
