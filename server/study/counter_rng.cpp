#include "server/study/counter_rng.hpp"

#include <Random123/philox.h>

namespace hstsim::study {

std::array<std::uint64_t, 4> philox4x64_10(const std::array<std::uint64_t, 4>& counter,
                                           const std::array<std::uint64_t, 2>& key) {
  r123::Philox4x64_R<10> rng;
  r123::Philox4x64_R<10>::ctr_type c = {{counter[0], counter[1], counter[2], counter[3]}};
  r123::Philox4x64_R<10>::key_type k = {{key[0], key[1]}};
  const auto out = rng(c, k);
  return {out[0], out[1], out[2], out[3]};
}

DrawStream::DrawStream(std::uint64_t seed, std::uint64_t stream, std::uint64_t parameter)
    : seed_(seed), stream_(stream), parameter_(parameter) {}

void DrawStream::refill() {
  words_ = philox4x64_10({stream_, parameter_, block_++, 0}, {seed_, 0});
  used_ = 0;
}

std::uint64_t DrawStream::next_u64() {
  if (used_ == 4) refill();
  return words_[static_cast<std::size_t>(used_++)];
}

double DrawStream::next_unit() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double DrawStream::next_open_unit() { return static_cast<double>((next_u64() >> 11) + 1) * 0x1.0p-53; }

std::uint64_t DrawStream::next_below(std::uint64_t n) {
  // The largest multiple of n that fits in 2^64 words: UINT64_MAX - (2^64 mod n) + 1, computed
  // without overflow as n * floor(2^64 / n) via (2^64 - n) / n + 1.
  const std::uint64_t per = (std::uint64_t(0) - n) / n + 1;  // floor(2^64 / n)
  const std::uint64_t limit = per * n;                       // 0 when n divides 2^64 (n = 2^k): all words pass
  for (;;) {
    const std::uint64_t u = next_u64();
    if (limit == 0 || u < limit) return u % n;
  }
}

}  // namespace hstsim::study
