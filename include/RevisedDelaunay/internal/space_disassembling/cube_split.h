// The 5-tet split of a cube (paper §2, Fig. 2), shared by Space-Disassembling
// and by the initial mesh of the Delaunay core (§3.3).
#ifndef REVISED_DELAUNAY_INTERNAL_CUBE_SPLIT_H
#define REVISED_DELAUNAY_INTERNAL_CUBE_SPLIT_H

#include <array>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Corners of a unit cube are numbered by their bits: corner `c` sits at
 * (c & 1, (c >> 1) & 1, (c >> 2) & 1).
 *
 * The split takes the four corners of one parity as a central tet and cuts
 * off one tet at each corner of the other parity. Which parity is central
 * alternates with the parity of i+j+k of the cube: then every cube face is cut
 * along the diagonal joining its two corners of even *global* parity, and the
 * two cubes sharing the face cut it the same way, so the split is conforming.
 *
 * The returned tets are positively oriented in a right-handed frame whose
 * axes are the cube's x, y, z.
 */
inline std::array<std::array<int, 4>, 5> cube_five_tets(bool odd_cube)
{
  // Central tet on corners of even local parity {0,3,5,6}, corner tets at the
  // odd corners {1,2,4,7}, each with its three edge neighbours.
  static constexpr std::array<std::array<int, 4>, 5> even = {{
      {3, 0, 5, 6}, // central
      {0, 1, 3, 5},
      {0, 2, 6, 3},
      {0, 4, 5, 6},
      {3, 7, 6, 5},
  }};
  // The mirrored split: the same table with x flipped (corner c -> c ^ 1),
  // which swaps parities; flipping one axis reverses orientation, so swap
  // two vertices back.
  if(!odd_cube)
    return even;
  std::array<std::array<int, 4>, 5> odd{};
  for(int t = 0; t < 5; ++t)
  {
    for(int v = 0; v < 4; ++v)
      odd[t][v] = even[t][v] ^ 1;
    std::swap(odd[t][0], odd[t][1]);
  }
  return odd;
}

/// Offset of corner `c` of a cube along axis `axis` (0 or 1).
inline int cube_corner_offset(int c, int axis) { return (c >> axis) & 1; }

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_CUBE_SPLIT_H
