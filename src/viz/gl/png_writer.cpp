#include "viz/gl/png_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

// Static, so another library bundling stb_image_write cannot clash with this copy.
// Third-party code: its warnings are not ours to fix.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace forearm::viz {

namespace {

// stbi_write_png_to_func hands out the encoded bytes in pieces; collect the write status.
struct FileSink {
  std::FILE* file;
  bool ok;
};

void write_to_file(void* context, void* data, int size) {
  auto* sink = static_cast<FileSink*>(context);
  if (sink->ok && std::fwrite(data, 1, std::size_t(size), sink->file) != std::size_t(size))
    sink->ok = false;
}

}  // namespace

void write_png(const std::string& path, const RgbaImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != std::size_t(image.width) * image.height * 4)
    throw std::runtime_error(fmt::format("cannot write PNG '{}': image is {}x{} with {} bytes",
                                         path, image.width, image.height, image.rgba.size()));
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr)
    throw std::runtime_error(fmt::format("cannot write PNG '{}': {}", path, std::strerror(errno)));
  FileSink sink{file, true};
  // A negative stride walks from the last row (the top of a GL frame) upwards: the flip,
  // without copying the image.
  const int stride = image.width * 4;
  const unsigned char* top_row = image.rgba.data() + std::size_t(image.height - 1) * stride;
  const int encoded =
      stbi_write_png_to_func(&write_to_file, &sink, image.width, image.height, 4, top_row, -stride);
  const int saved_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!encoded || !sink.ok || !closed) {
    std::remove(path.c_str());  // no truncated PNGs left behind
    throw std::runtime_error(fmt::format(
        "cannot write PNG '{}': {}", path,
        encoded ? std::strerror(saved_errno ? saved_errno : EIO) : "PNG encoding failed"));
  }
}

}  // namespace forearm::viz
