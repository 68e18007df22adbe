// The paper's background grid (§3.7): buckets of the core's cells by
// centroid, kept exact under every cavity; the state of `Grid_location`.
#ifndef REVISED_DELAUNAY_INTERNAL_DELAUNAY_BACKGROUND_GRID_H
#define REVISED_DELAUNAY_INTERNAL_DELAUNAY_BACKGROUND_GRID_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * About one bucket per two vertices over the core's cube; each living cell
 * is in the bucket of its centroid (its place there is stored, so removal
 * is O(1)). `locate()` tests the `max_tests` cells of the point's bucket
 * nearest to it, then walks from the nearest. `Core` is a `Delaunay_3`.
 */
template <class Core>
class Background_grid
{
public:
  using Point_3 = typename Core::Point_3;

  /// Puts every living cell of `core` in its bucket (after the initial cube).
  void reset(const Core& core)
  {
    for(auto& b : m_buckets)
      b.clear();
    m_bucket_of.assign(core.cell_capacity(), no_index);
    m_slot_of.assign(core.cell_capacity(), no_index);
    if(m_res == 0)
      return;
    for(Index c = 0; c < core.cell_capacity(); ++c)
      if(core.is_cell(c))
        add(core, c);
  }

  /// About `vertices` vertices are coming: finer buckets if needed.
  void expect(const Core& core, std::size_t vertices)
  {
    const int res = static_cast<int>(
        std::min(256.0, std::max(1.0, std::ceil(std::cbrt(static_cast<double>(vertices) / 2.0)))));
    if(res <= m_res)
      return;
    m_res = res;
    m_buckets.assign(static_cast<std::size_t>(res) * res * res, std::vector<Index>());
    reset(core);
  }

  void cells_removed(const Core&, const Index* cells, std::size_t n)
  {
    for(std::size_t k = 0; k < n; ++k)
      remove(cells[k]);
  }

  void cells_created(const Core& core, const Index* cells, std::size_t n)
  {
    for(std::size_t k = 0; k < n; ++k)
      add(core, cells[k]);
  }

  Index locate(Core& core, const Point_3& p) const
  {
    if(m_res == 0)
      return core.walk(core.hint(), p);
    const std::vector<Index>& cells = m_buckets[bucket(core, p)];
    if(cells.empty())
      return core.walk(core.hint(), p);
    // The bucket's cells by the distance of their centroid to p: the one
    // holding p is usually among the first, and the nearest is the start
    // of the walk when none does.
    const double x[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    m_order.clear();
    for(Index c : cells)
    {
      double d = 0;
      const std::array<double, 3> g = centroid(core, c);
      for(int a = 0; a < 3; ++a)
        d += (g[a] - x[a]) * (g[a] - x[a]);
      m_order.emplace_back(d, c);
    }
    // Only the nearest few are tested: order just those.
    const std::size_t tests = std::min<std::size_t>(m_order.size(), max_tests);
    std::partial_sort(m_order.begin(), m_order.begin() + static_cast<std::ptrdiff_t>(tests), m_order.end());
    for(std::size_t k = 0; k < tests; ++k)
      if(core.cell_contains(m_order[k].second, p))
        return m_order[k].second;
    return core.walk(m_order.front().second, p);
  }

  /// Whether every living cell is in the bucket of its centroid, once, and
  /// nothing else is in any bucket (the test of the policy).
  bool is_consistent(const Core& core) const
  {
    std::size_t entries = 0, living = 0;
    for(std::size_t b = 0; b < m_buckets.size(); ++b)
      for(std::size_t k = 0; k < m_buckets[b].size(); ++k)
      {
        const Index c = m_buckets[b][k];
        ++entries;
        if(!core.is_cell(c) || m_bucket_of[c] != b || m_slot_of[c] != k || centroid_bucket(core, c) != b)
          return false;
      }
    for(Index c = 0; c < core.cell_capacity(); ++c)
      living += core.is_cell(c);
    return m_res == 0 || entries == living;
  }

  int resolution() const { return m_res; }

  std::size_t memory_bytes() const
  {
    std::size_t bytes = m_buckets.capacity() * sizeof(std::vector<Index>) +
                        (m_bucket_of.capacity() + m_slot_of.capacity()) * sizeof(Index);
    for(const auto& b : m_buckets)
      bytes += b.capacity() * sizeof(Index);
    return bytes;
  }

private:
  std::size_t bucket_of_coordinates(const Core& core, const double (&x)[3]) const
  {
    std::size_t k[3];
    for(int a = 0; a < 3; ++a)
    {
      const double f = (x[a] - core.cube_min(a)) / core.cube_size() * m_res;
      const int i = static_cast<int>(f);
      k[a] = static_cast<std::size_t>(std::min(std::max(i, 0), m_res - 1));
    }
    return (k[2] * m_res + k[1]) * m_res + k[0];
  }

  std::size_t bucket(const Core& core, const Point_3& p) const
  {
    const double x[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    return bucket_of_coordinates(core, x);
  }

  static std::array<double, 3> centroid(const Core& core, Index c)
  {
    std::array<double, 3> x{0, 0, 0};
    for(int i = 0; i < 4; ++i)
    {
      const Point_3& q = core.point(core.vertex(c, i));
      x[0] += CGAL::to_double(q.x()) / 4;
      x[1] += CGAL::to_double(q.y()) / 4;
      x[2] += CGAL::to_double(q.z()) / 4;
    }
    return x;
  }

  std::size_t centroid_bucket(const Core& core, Index c) const
  {
    const std::array<double, 3> g = centroid(core, c);
    const double x[3] = {g[0], g[1], g[2]};
    return bucket_of_coordinates(core, x);
  }

  void add(const Core& core, Index c)
  {
    if(m_res == 0)
      return;
    if(c >= m_bucket_of.size())
    {
      const std::size_t n = std::max<std::size_t>(core.cell_capacity(), std::size_t(c) + 1);
      m_bucket_of.resize(n, no_index);
      m_slot_of.resize(n, no_index);
    }
    const std::size_t b = centroid_bucket(core, c);
    m_bucket_of[c] = static_cast<Index>(b);
    m_slot_of[c] = static_cast<Index>(m_buckets[b].size());
    m_buckets[b].push_back(c);
  }

  void remove(Index c)
  {
    if(c >= m_bucket_of.size() || m_bucket_of[c] == no_index)
      return;
    std::vector<Index>& cells = m_buckets[m_bucket_of[c]];
    const Index last = cells.back();
    cells[m_slot_of[c]] = last;
    m_slot_of[last] = m_slot_of[c];
    cells.pop_back();
    m_bucket_of[c] = m_slot_of[c] = no_index;
  }

  static constexpr std::size_t max_tests = 4; // containment tests before the walk
  int m_res = 0;
  mutable std::vector<std::pair<double, Index>> m_order; // scratch of locate()
  std::vector<std::vector<Index>> m_buckets;
  std::vector<Index> m_bucket_of, m_slot_of; // per cell: its bucket and place there
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_DELAUNAY_BACKGROUND_GRID_H
