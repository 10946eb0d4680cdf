#pragma once
// FNV-1a, 64 bit (Fowler, Noll and Vo; the offset basis and prime of its published
// specification, draft-eastlake-fnv): the hash behind the content ids forearm writes into files
// (TAC schedule ids "fnv1a64:…", calibration ids). Not std::hash, whose value may change between
// runs, builds and platforms; an id that tells contents apart, not a signature.

#include <cstdint>
#include <string_view>

namespace forearm {

constexpr uint64_t kFnv1a64OffsetBasis = 0xcbf29ce484222325ull;  // 14695981039346656037
constexpr uint64_t kFnv1a64Prime = 0x100000001b3ull;             // 2^40 + 2^8 + 0xb3

// Each byte is xor-ed into the hash, which is then multiplied by the prime (mod 2^64). `basis`
// is the published offset basis unless an existing id was made with another (calibration_id).
constexpr uint64_t fnv1a64(std::string_view bytes, uint64_t basis = kFnv1a64OffsetBasis) {
  uint64_t h = basis;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= kFnv1a64Prime;
  }
  return h;
}

}  // namespace forearm
