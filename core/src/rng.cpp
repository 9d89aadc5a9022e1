#include "swarmform/rng.hpp"

namespace swarmform {

std::uint64_t Rng::below(std::uint64_t n) {
  // Rejection of the incomplete last block keeps every value equally likely.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t x;
  do x = next();
  while (x >= limit);
  return x % n;
}

}  // namespace swarmform
