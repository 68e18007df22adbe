// Flat storage of tetrahedra in the spirit of geogram: four vertex indices
// and four neighbour indices per tet, a visit stamp, and a free list.
#ifndef REVISED_DELAUNAY_INTERNAL_TET_STORE_H
#define REVISED_DELAUNAY_INTERNAL_TET_STORE_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <cstdint>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * `v[4t+i]` is vertex i of tet t, `n[4t+i]` the tet across the facet opposite
 * vertex i (`no_index` on the hull). `stamp[t]` is `dead` for a tet on the
 * free list; otherwise it holds the last visit mark, so that marks never need
 * clearing (a new search just uses new stamp values).
 */
struct Tet_store
{
  static constexpr std::uint32_t dead = 0xFFFFFFFFu;

  std::vector<Index> v;
  std::vector<Index> n;
  std::vector<std::uint32_t> stamp;
  std::vector<Index> free_list;
  std::size_t alive = 0;

  std::size_t capacity() const { return stamp.size(); }
  bool is_alive(Index t) const { return t < stamp.size() && stamp[t] != dead; }

  void reserve(std::size_t tets)
  {
    v.reserve(4 * tets);
    n.reserve(4 * tets);
    stamp.reserve(tets);
  }

  /// A fresh tet index (reused from the free list first); contents undefined.
  Index create()
  {
    ++alive;
    if(!free_list.empty())
    {
      const Index t = free_list.back();
      free_list.pop_back();
      stamp[t] = 0;
      return t;
    }
    const Index t = static_cast<Index>(stamp.size());
    for(int i = 0; i < 4; ++i)
    {
      v.push_back(no_index);
      n.push_back(no_index);
    }
    stamp.push_back(0);
    return t;
  }

  void kill(Index t)
  {
    stamp[t] = dead;
    free_list.push_back(t);
    --alive;
  }

  /// Bytes held by the arrays (their capacities), for memory statistics.
  std::size_t memory_bytes() const
  {
    return v.capacity() * sizeof(Index) + n.capacity() * sizeof(Index) +
           stamp.capacity() * sizeof(std::uint32_t) + free_list.capacity() * sizeof(Index);
  }

  void clear()
  {
    v.clear();
    n.clear();
    stamp.clear();
    free_list.clear();
    alive = 0;
  }
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_TET_STORE_H
