#pragma once
// Reading a PNG back in a test (stb_image): its size and pixels as 8-bit RGBA, top row first.

#include <string>
#include <vector>

namespace forearm::test {

struct PngImage {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> rgba;  // width * height * 4 bytes, row by row from the top
};

// Throws std::runtime_error naming the path (and stb_image's reason) if it cannot be read.
PngImage read_png(const std::string& path);

}  // namespace forearm::test
