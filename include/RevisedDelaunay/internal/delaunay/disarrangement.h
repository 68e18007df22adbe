// Seeded random numbers that are identical with every standard library:
// std::mt19937_64 is specified bit for bit, the distributions are not, so the
// mapping to doubles is ours.
#ifndef REVISED_DELAUNAY_INTERNAL_DELAUNAY_DISARRANGEMENT_H
#define REVISED_DELAUNAY_INTERNAL_DELAUNAY_DISARRANGEMENT_H

#include <cstdint>
#include <random>

namespace RevisedDelaunay {
namespace internal {

class Portable_random
{
public:
  explicit Portable_random(std::uint64_t seed) : m_gen(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one draw, scaled exactly.
  double uniform01() { return static_cast<double>(m_gen() >> 11) * 0x1.0p-53; }

  /// Uniform in [-1, 1).
  double uniform_symmetric() { return 2.0 * uniform01() - 1.0; }

  std::uint64_t next() { return m_gen(); }

private:
  std::mt19937_64 m_gen;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_DELAUNAY_DISARRANGEMENT_H
