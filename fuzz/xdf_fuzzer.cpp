// libFuzzer target for the XDF reader (src/core/streams/xdf_file.*). The input follows a fixed prologue
// ("XDF:", a FileHeader and the headers of a float32 IMU stream, id 1, and a string stream,
// id 2), so that the fuzzer's bytes are chunks the reader walks and decodes. A rejected file must
// be a std::runtime_error with a message; anything else escaping, a crash, an out-of-bounds read
// (ASan) or undefined behaviour (UBSan) is a finding.
//
//   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
//   build-fuzz/xdf_fuzzer -max_total_time=60
//
// Built with another compiler it becomes a driver that runs the given files, or random inputs.
#include "streams/xdf_file.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <unistd.h>

using namespace forearm;

namespace {

std::string chunk(uint16_t tag, const std::string& content) {
  const uint32_t n = uint32_t(content.size() + 2);
  std::string out(1, char(4));
  for (int i = 0; i < 4; ++i) out.push_back(char((n >> (8 * i)) & 0xFF));
  out.push_back(char(tag & 0xFF));
  out.push_back(char(tag >> 8));
  return out + content;
}

std::string id(uint32_t v) {
  return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)};
}

const std::string& prologue() {
  static const std::string p =
      "XDF:" + chunk(1, "<?xml version=\"1.0\"?><info><version>1.0</version></info>") +
      chunk(2,
            id(1) +
                "<info><name>ArmIMU</name><type>IMU</type><channel_count>6</channel_count>"
                "<nominal_srate>100</nominal_srate><channel_format>float32</channel_format>"
                "<desc><channels><channel><label>gx</label><unit>rad/s</unit></channel></channels>"
                "</desc></info>") +
      chunk(2,
            id(2) +
                "<info><name>M</name><type>Markers</type><channel_count>1</channel_count>"
                "<nominal_srate>0</nominal_srate><channel_format>string</channel_format></info>");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/forearm-xdf-fuzz-" + std::to_string(getpid()) + ".xdf";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  // The first byte picks whether the prologue comes first (most inputs) or the bytes stand alone.
  const bool with_prologue = size == 0 || data[0] % 8 != 0;
  if (with_prologue) std::fwrite(prologue().data(), 1, prologue().size(), f);
  if (size > 1) std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    const XdfFile file = probe_xdf(path);
    for (const auto& s : file.streams) {
      XdfSampleReader r(file, s.id);
      XdfSamples out;
      int64_t n = 0, got;
      while ((got = r.read(out, 64)) > 0) {
        n += got;
        out.clear();
      }
      if (n != s.samples) std::abort();  // the probe's count and the samples decoded agree
    }
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
