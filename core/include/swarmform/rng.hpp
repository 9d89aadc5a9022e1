// Reproducible randomness: xoshiro256** seeded by SplitMix64, with every derived value built
// from raw bits, so that the same seed gives the same numbers with any compiler or standard
// library (std::uniform_real_distribution is implementation-defined, so it is not used).
#pragma once

#include <cstdint>

namespace swarmform {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  // Uniform in [0, 1) from the top 53 bits.
  double uniform01();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  // Uniform integer in [0, n) without modulo bias (n > 0).
  std::uint64_t below(std::uint64_t n);

 private:
  std::uint64_t s_[4];
};

}  // namespace swarmform
