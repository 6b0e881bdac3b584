#pragma once
// The random numbers of a campaign: counter-based, so that what sample i draws is a pure function
// of (seed, i) and never of which thread, shard or machine ran it, nor of what ran before.
//
// Generator: Philox4x64-10 (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as
// 1, 2, 3", SC 2011), from D. E. Shaw Research's Random123 headers (Debian librandom123-dev).
// Key = (seed, 0); counter = (stream, parameter, block, 0). Block b yields four 64-bit words,
// consumed in order: word j of a stream is word j mod 4 of block j / 4. Each varied parameter of
// each sample has its own stream, so adding a parameter to a campaign leaves the draws of the
// others unchanged.

#include <array>
#include <cstdint>

namespace hstsim::study {

class DrawStream {
 public:
  DrawStream(std::uint64_t seed, std::uint64_t stream, std::uint64_t parameter);

  /// The next 64 random bits.
  std::uint64_t next_u64();
  /// A double in [0, 1): the top 53 bits of next_u64() times 2^-53 (every value a multiple of 2^-53).
  double next_unit();
  /// A double in (0, 1]: (top 53 bits + 1) times 2^-53, for logarithms.
  double next_open_unit();
  /// An integer uniform on [0, n), n >= 1, without modulo bias: words u >= n * floor(2^64 / n) are
  /// rejected (and the next one taken), then u mod n.
  std::uint64_t next_below(std::uint64_t n);

 private:
  void refill();

  std::uint64_t seed_, stream_, parameter_;
  std::uint64_t block_ = 0;
  std::array<std::uint64_t, 4> words_{};
  int used_ = 4;  // words of the current block already handed out
};

/// One Philox4x64-10 block, exposed for the known-answer test against Random123's vectors.
std::array<std::uint64_t, 4> philox4x64_10(const std::array<std::uint64_t, 4>& counter,
                                           const std::array<std::uint64_t, 2>& key);

}  // namespace hstsim::study
