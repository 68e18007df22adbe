// Visit marks by index, for the local walks of the recovery and the sliver
// step (stars, cavities, rings): cleared in O(1) between visits.
#ifndef REVISED_DELAUNAY_INTERNAL_VISIT_MARKS_H
#define REVISED_DELAUNAY_INTERNAL_VISIT_MARKS_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Marks for a visit of cells or vertices by index: `first()` is true once
 * per index between two `begin()`s. A new visit only bumps an epoch; the
 * marks are cleared when it wraps around.
 */
struct Visit_marks
{
  std::vector<std::uint32_t> mark;
  std::uint32_t epoch = 0;

  /// Starts a visit of indices below `size` (more may come with `grow()`).
  void begin(std::size_t size)
  {
    grow(size);
    if(++epoch == 0)
    {
      std::fill(mark.begin(), mark.end(), 0);
      epoch = 1;
    }
  }
  /// Room for indices below `size`, unmarked, in the current visit.
  void grow(std::size_t size)
  {
    if(mark.size() < size)
      mark.resize(size, 0);
  }
  bool first(Index i)
  {
    if(mark[i] == epoch)
      return false;
    mark[i] = epoch;
    return true;
  }
  bool marked(Index i) const { return i < mark.size() && mark[i] == epoch; }
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_VISIT_MARKS_H
