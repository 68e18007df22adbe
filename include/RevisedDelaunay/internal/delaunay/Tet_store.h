// Flat storage of tetrahedra in the spirit of geogram: four vertex indices
// and four neighbour indices per tet, a visit stamp, and a free list.
#ifndef REVISED_DELAUNAY_INTERNAL_DELAUNAY_TET_STORE_H
#define REVISED_DELAUNAY_INTERNAL_DELAUNAY_TET_STORE_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// Allocator aligned on cache lines, so that a 32-byte tet record never
/// straddles two lines (glibc's large blocks are only 16-byte aligned).
template <class T>
struct Cache_aligned_allocator
{
  using value_type = T;
  static constexpr std::size_t alignment = 64;
  Cache_aligned_allocator() = default;
  template <class U>
  Cache_aligned_allocator(const Cache_aligned_allocator<U>&)
  {
  }
  T* allocate(std::size_t n)
  {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(alignment)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(alignment)); }
  template <class U>
  bool operator==(const Cache_aligned_allocator<U>&) const
  {
    return true;
  }
  template <class U>
  bool operator!=(const Cache_aligned_allocator<U>&) const
  {
    return false;
  }
};

/*!
 * Tet t is the record `cells[8t .. 8t+7]`: its four vertices, then the four
 * tets across the facets opposite them (`no_index` on the hull). Keeping both
 * halves in one 32-byte record means a tet costs one cache line, not two, in
 * the conflict search and the re-linking. `stamp[t]` is `dead` for a tet on
 * the free list; otherwise it holds the last visit mark, so that marks never
 * need clearing (a new search just uses new stamp values).
 */
struct Tet_store
{
  static constexpr std::uint32_t dead = 0xFFFFFFFFu;

  std::vector<Index, Cache_aligned_allocator<Index>> cells;
  std::vector<std::uint32_t> stamp;
  std::vector<Index> free_list;
  std::size_t alive = 0;

  std::size_t capacity() const { return stamp.size(); }
  bool is_alive(Index t) const { return t < stamp.size() && stamp[t] != dead; }

  Index& vert(Index t, int i) { return cells[8 * std::size_t(t) + i]; }
  Index vert(Index t, int i) const { return cells[8 * std::size_t(t) + i]; }
  Index& nbr(Index t, int i) { return cells[8 * std::size_t(t) + 4 + i]; }
  Index nbr(Index t, int i) const { return cells[8 * std::size_t(t) + 4 + i]; }

  void reserve(std::size_t tets)
  {
    cells.reserve(8 * tets);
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
    // eight push_backs inline to a few instructions; resize() is a call
    for(int i = 0; i < 8; ++i)
      cells.push_back(no_index);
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
    return cells.capacity() * sizeof(Index) + stamp.capacity() * sizeof(std::uint32_t) +
           free_list.capacity() * sizeof(Index);
  }

  void clear()
  {
    cells.clear();
    stamp.clear();
    free_list.clear();
    alive = 0;
  }
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_DELAUNAY_TET_STORE_H
