// Tetrahedral_mesh_3: the mesh container every mesher of the library returns.
#ifndef REVISED_DELAUNAY_TETRAHEDRAL_MESH_3_H
#define REVISED_DELAUNAY_TETRAHEDRAL_MESH_3_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/// Index type used for vertices, cells and facets throughout the library.
using Index = std::uint32_t;
/// "No such element": a missing neighbour, a facet with no input facet.
constexpr Index no_index = std::numeric_limits<Index>::max();

/*!
 * Local facet tables. Facet `i` of a cell is the one opposite vertex `i`;
 * `outward_facet[i]` lists its three local vertices so that, for a positively
 * oriented cell (CGAL::orientation(p0,p1,p2,p3) == POSITIVE), the facet's
 * normal by the right-hand rule points out of the cell.
 */
constexpr int outward_facet[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

/// Hash of a (sorted) vertex triple, the key that matches facets.
struct Vertex_triple_hash
{
  std::size_t operator()(const std::array<Index, 3>& k) const
  {
    std::uint64_t h = k[0];
    h = h * 0x9E3779B97F4A7C15ull ^ k[1];
    h = h * 0x9E3779B97F4A7C15ull ^ k[2];
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/*!
 * A boundary facet of a tetrahedral mesh: three vertices oriented outward,
 * the cell and local facet it belongs to, and the input facet it came from
 * (`no_index` when it does not coincide with one).
 */
struct Boundary_facet
{
  std::array<Index, 3> vertices;
  Index cell;
  int local_facet;
  Index input_facet;
};

/*!
 * \brief A tetrahedral mesh as flat arrays.
 *
 * - `points`: vertex positions;
 * - `cells`: four vertex indices per tet, positively oriented;
 * - `neighbors`: `neighbors[c][i]` is the cell across facet `i` of `c`
 *   (opposite vertex `i`), or `no_index` on the boundary;
 * - `boundary`: the boundary facets, oriented outward;
 * - `input_vertex`: for each vertex, the input surface vertex it is, or
 *   `no_index` (an interior or Steiner vertex).
 *
 * `neighbors` and `boundary` are derived data: call `update_adjacency()`
 * after changing `cells`. Input facet tags are carried over by vertex triple.
 */
template <class GT = CGAL::Exact_predicates_inexact_constructions_kernel>
class Tetrahedral_mesh_3
{
public:
  using Geom_traits = GT;
  using FT = typename GT::FT;
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

  std::vector<Point_3> points;
  std::vector<Cell> cells;
  std::vector<Cell> neighbors;
  std::vector<Boundary_facet> boundary;
  std::vector<Index> input_vertex;

  std::size_t number_of_vertices() const { return points.size(); }
  std::size_t number_of_cells() const { return cells.size(); }

  void clear()
  {
    points.clear();
    cells.clear();
    neighbors.clear();
    boundary.clear();
    input_vertex.clear();
  }

  /// Sorted vertex triple of facet `i` of cell `c`, the key used to match facets.
  std::array<Index, 3> facet_key(Index c, int i) const
  {
    std::array<Index, 3> k{cells[c][(i + 1) % 4], cells[c][(i + 2) % 4], cells[c][(i + 3) % 4]};
    std::sort(k.begin(), k.end());
    return k;
  }

  /*!
   * Rebuilds `neighbors` and `boundary` from `cells`. A facet shared by more
   * than two cells is non-conforming: the extra cells see it as boundary and
   * the function returns the number of such facets (0 for a valid mesh).
   * Input facet tags of the previous `boundary` survive when the same vertex
   * triple is still on the boundary.
   */
  std::size_t update_adjacency()
  {
    neighbors.assign(cells.size(), Cell{no_index, no_index, no_index, no_index});
    // open[key] = (cell, local facet) waiting for its twin
    std::unordered_map<Key, std::pair<Index, int>, Key_hash> open;
    open.reserve(cells.size() * 2);
    std::size_t non_conforming = 0;
    for(Index c = 0; c < cells.size(); ++c)
      for(int i = 0; i < 4; ++i)
      {
        Key k = facet_key(c, i);
        auto it = open.find(k);
        if(it == open.end())
        {
          open.emplace(k, std::make_pair(c, i));
          continue;
        }
        if(it->second.first == no_index)
        {
          ++non_conforming; // third cell on an already matched facet
          continue;
        }
        neighbors[c][i] = it->second.first;
        neighbors[it->second.first][it->second.second] = c;
        it->second.first = no_index; // matched
      }
    rebuild_boundary();
    return non_conforming;
  }

  /*!
   * Rebuilds `boundary` from `neighbors` (every facet without a neighbour,
   * in cell order). Input facet tags of the previous `boundary` survive
   * when the same vertex triple is still on the boundary.
   */
  void rebuild_boundary()
  {
    std::unordered_map<Key, Index, Key_hash> tags;
    tags.reserve(boundary.size());
    for(const Boundary_facet& f : boundary)
      if(f.input_facet != no_index)
        tags.emplace(sorted(f.vertices), f.input_facet);
    boundary.clear();
    for(Index c = 0; c < cells.size(); ++c)
      for(int i = 0; i < 4; ++i)
        if(neighbors[c][i] == no_index)
        {
          Boundary_facet f;
          for(int j = 0; j < 3; ++j)
            f.vertices[j] = cells[c][outward_facet[i][j]];
          f.cell = c;
          f.local_facet = i;
          auto t = tags.find(sorted(f.vertices));
          f.input_facet = (t == tags.end()) ? no_index : t->second;
          boundary.push_back(f);
        }
  }

  /// Volume of cell `c` (positive for a positively oriented cell).
  FT volume(Index c) const
  {
    const Cell& t = cells[c];
    return GT().compute_volume_3_object()(points[t[0]], points[t[1]], points[t[2]], points[t[3]]);
  }

private:
  using Key = std::array<Index, 3>;
  using Key_hash = Vertex_triple_hash;
  static Key sorted(Key k)
  {
    std::sort(k.begin(), k.end());
    return k;
  }
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_TETRAHEDRAL_MESH_3_H
