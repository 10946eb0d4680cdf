// Without libFuzzer: run LLVMFuzzerTestOneInput on each file given, or on N random inputs
// (`hid_report_fuzzer --random 1000000`), so the target also builds and runs with g++.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--random") == 0) {
    std::mt19937_64 rng(1);
    const long n = std::atol(argv[2]);
    for (long i = 0; i < n; ++i) {
      std::vector<uint8_t> buf(rng() % 2 ? 65 : rng() % 80);  // 65: config byte + a full report
      for (auto& b : buf) b = uint8_t(rng());
      if (buf.size() > 3 && rng() % 2) {
        buf[1] = 0x01;  // an input report header, to get past the first checks
        buf[2] = 0x01;
        buf[3] = uint8_t(rng() % 3);
      }
      LLVMFuzzerTestOneInput(buf.data(), buf.size());
    }
    std::printf("%ld random inputs: no finding\n", n);
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    const std::vector<uint8_t> buf((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  return 0;
}
