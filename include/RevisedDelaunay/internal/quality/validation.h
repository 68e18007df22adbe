// Mesh-level validity checks: exact orientation of every cell, conformity of
// shared facets, manifoldness of the boundary, consistency of the derived
// adjacency. Used by the meshers (post-conditions), the tests and the quality
// report.
#ifndef REVISED_DELAUNAY_INTERNAL_VALIDATION_H
#define REVISED_DELAUNAY_INTERNAL_VALIDATION_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/quality/self_intersections.h>

#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Counts of everything that can be wrong with a `Tetrahedral_mesh_3`.
 *
 * Cells with an out-of-range or repeated vertex index are counted in
 * `bad_cells` and left out of every other check. A boundary facet is a facet
 * (vertex triple) of exactly one cell; facets of three or more cells are
 * non-conforming and belong neither to the interior nor to the boundary.
 */
struct Mesh_validity
{
  std::size_t vertices = 0;
  std::size_t cells = 0;
  std::size_t bad_cells = 0;      ///< out-of-range or repeated vertex index
  std::size_t inverted_cells = 0; ///< CGAL::orientation == NEGATIVE (exact)
  std::size_t flat_cells = 0;     ///< CGAL::orientation == COPLANAR (exact)
  /// Distinct vertex triples that are a facet of more than two cells.
  std::size_t non_conforming_facets = 0;
  /// Facets of two cells lying on the same side of it (the cells overlap).
  std::size_t folded_facets = 0;
  std::size_t boundary_facets = 0;
  std::size_t boundary_edges = 0;
  std::size_t boundary_vertices = 0;
  /// Boundary edges not in exactly two boundary facets.
  std::size_t non_manifold_edges = 0;
  /// Boundary edges in two boundary facets that traverse it the same way.
  std::size_t inconsistent_edges = 0;
  /// Boundary vertices whose boundary facets form more than one fan.
  std::size_t non_manifold_vertices = 0;
  /// Pairs of boundary facets that intersect other than at the vertices and
  /// edges they share (exact predicates): the mesh is not embedded.
  std::size_t boundary_self_intersections = 0;
  /// Vertices used by no (good) cell.
  std::size_t unused_vertices = 0;
  /// Entries of `neighbors` / `boundary` that disagree with `cells`:
  /// `update_adjacency()` was not called after the last change.
  std::size_t stale_adjacency = 0;

  /// Every boundary edge in exactly two facets with opposite orientations,
  /// every boundary vertex with a single fan (its link is one cycle).
  bool boundary_is_closed_manifold() const
  {
    return non_manifold_edges == 0 && inconsistent_edges == 0 && non_manifold_vertices == 0;
  }

  /*!
   * A valid mesh: well-formed, positively oriented (no inverted or flat cell),
   * conforming, not folded, with a closed 2-manifold boundary that does not
   * cross itself, and up-to-date adjacency. With positive cells, an embedded
   * boundary means an embedded mesh (every point inside is covered once).
   * Unused vertices do not make a mesh invalid (see `is_clean()`).
   */
  bool is_valid() const
  {
    return bad_cells == 0 && inverted_cells == 0 && flat_cells == 0 && non_conforming_facets == 0 &&
           folded_facets == 0 && boundary_is_closed_manifold() && boundary_self_intersections == 0 &&
           stale_adjacency == 0;
  }

  /// Valid and without unused vertices.
  bool is_clean() const { return is_valid() && unused_vertices == 0; }
};

namespace internal {

/*!
 * \brief The facet incidence of a mesh, computed from `cells` alone (not from
 * the derived `neighbors`/`boundary`), and the validity counts.
 *
 * `boundary` lists the facets of exactly one cell, oriented outward (for a
 * positive cell), and `cell_on_boundary[c]` tells whether cell `c` has one.
 * Runs in O(n log n) by sorting the 4n cell facets (deterministic, no hashing).
 */
template <class GT>
struct Mesh_analysis
{
  Mesh_validity validity;
  std::vector<Boundary_facet> boundary;
  std::vector<bool> cell_on_boundary;
  std::vector<bool> cell_is_bad;
  std::vector<bool> vertex_on_boundary;

  explicit Mesh_analysis(const Tetrahedral_mesh_3<GT>& mesh) { run(mesh); }

private:
  // A facet of the mesh seen from one cell, sortable by its vertex triple.
  struct Cell_facet
  {
    std::array<Index, 3> key; // sorted vertex triple
    Index cell;
    int local; // facet opposite local vertex `local`
  };

  // Union-find over small index sets (the fans around boundary vertices).
  static Index find(std::vector<Index>& parent, Index x)
  {
    while(parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  }

  void run(const Tetrahedral_mesh_3<GT>& mesh)
  {
    Mesh_validity& v = validity;
    const std::size_t nv = mesh.points.size(), nc = mesh.cells.size();
    v.vertices = nv;
    v.cells = nc;
    cell_on_boundary.assign(nc, false);
    cell_is_bad.assign(nc, false);
    vertex_on_boundary.assign(nv, false);

    // --- cells: indices and exact orientation --------------------------------
    std::vector<bool> used(nv, false);
    const auto orientation = GT().orientation_3_object();
    for(std::size_t c = 0; c < nc; ++c)
    {
      const auto& t = mesh.cells[c];
      bool bad = false;
      for(int i = 0; i < 4 && !bad; ++i)
      {
        bad = t[i] >= nv;
        for(int j = 0; j < i && !bad; ++j)
          bad = t[i] == t[j];
      }
      if(bad)
      {
        cell_is_bad[c] = true;
        ++v.bad_cells;
        continue;
      }
      for(int i = 0; i < 4; ++i)
        used[t[i]] = true;
      const CGAL::Orientation o =
          orientation(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
      if(o == CGAL::NEGATIVE)
        ++v.inverted_cells;
      else if(o == CGAL::COPLANAR)
        ++v.flat_cells;
    }
    v.unused_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));

    // --- facets: group the 4n cell facets by vertex triple ------------------
    std::vector<Cell_facet> facets;
    facets.reserve(4 * (nc - v.bad_cells));
    for(Index c = 0; c < nc; ++c)
      if(!cell_is_bad[c])
        for(int i = 0; i < 4; ++i)
          facets.push_back(Cell_facet{mesh.facet_key(c, i), c, i});
    std::sort(facets.begin(), facets.end(), [](const Cell_facet& a, const Cell_facet& b) {
      return std::tie(a.key, a.cell, a.local) < std::tie(b.key, b.cell, b.local);
    });

    const bool have_neighbors = mesh.neighbors.size() == nc;
    if(!have_neighbors && nc != 0)
      v.stale_adjacency += nc;
    auto neighbor = [&](Index c, int i) { return have_neighbors ? mesh.neighbors[c][i] : no_index; };

    for(std::size_t b = 0; b < facets.size();)
    {
      std::size_t e = b + 1;
      while(e < facets.size() && facets[e].key == facets[b].key)
        ++e;
      const std::size_t multiplicity = e - b;
      if(multiplicity == 1)
      {
        const Cell_facet& f = facets[b];
        Boundary_facet bf;
        for(int j = 0; j < 3; ++j)
          bf.vertices[j] = mesh.cells[f.cell][outward_facet[f.local][j]];
        bf.cell = f.cell;
        bf.local_facet = f.local;
        bf.input_facet = no_index;
        boundary.push_back(bf);
        cell_on_boundary[f.cell] = true;
        if(have_neighbors && neighbor(f.cell, f.local) != no_index)
          ++v.stale_adjacency;
      }
      else if(multiplicity == 2)
      {
        const Cell_facet &f = facets[b], &g = facets[b + 1];
        // Two cells on opposite sides traverse the facet in opposite
        // directions; the same direction means they are on the same side.
        if(same_direction(mesh, f, g))
          ++v.folded_facets;
        if(have_neighbors && (neighbor(f.cell, f.local) != g.cell || neighbor(g.cell, g.local) != f.cell))
          ++v.stale_adjacency;
      }
      else
        ++v.non_conforming_facets;
      b = e;
    }
    v.boundary_facets = boundary.size();

    // The stored boundary must be the same set of outward facets.
    if(mesh.boundary.size() != boundary.size())
      v.stale_adjacency += 1;
    else
      for(const Boundary_facet& f : mesh.boundary)
      {
        const bool ok = f.cell < nc && !cell_is_bad[f.cell] && f.local_facet >= 0 && f.local_facet < 4 &&
                        cell_on_boundary[f.cell] && neighbor(f.cell, f.local_facet) == no_index &&
                        f.vertices[0] == mesh.cells[f.cell][outward_facet[f.local_facet][0]] &&
                        f.vertices[1] == mesh.cells[f.cell][outward_facet[f.local_facet][1]] &&
                        f.vertices[2] == mesh.cells[f.cell][outward_facet[f.local_facet][2]];
        if(!ok)
          ++v.stale_adjacency;
      }

    check_boundary_manifold();
    v.boundary_self_intersections = boundary_self_intersections(mesh, boundary);
  }

  static std::size_t boundary_self_intersections(const Tetrahedral_mesh_3<GT>& mesh,
                                                 const std::vector<Boundary_facet>& facets)
  {
    std::vector<std::array<Index, 3>> triangles;
    triangles.reserve(facets.size());
    for(const Boundary_facet& f : facets)
      triangles.push_back(f.vertices);
    return crossing_triangle_pairs<GT>(mesh.points, triangles).size();
  }

  // True when the two cells see the shared facet with the same cyclic order.
  static bool same_direction(const Tetrahedral_mesh_3<GT>& mesh, const Cell_facet& f, const Cell_facet& g)
  {
    std::array<Index, 3> a, b;
    for(int j = 0; j < 3; ++j)
    {
      a[j] = mesh.cells[f.cell][outward_facet[f.local][j]];
      b[j] = mesh.cells[g.cell][outward_facet[g.local][j]];
    }
    // Rotate b so that it starts with a[0], then compare the next vertex.
    for(int r = 0; r < 3; ++r)
      if(b[r] == a[0])
        return b[(r + 1) % 3] == a[1];
    return false;
  }

  void check_boundary_manifold()
  {
    Mesh_validity& v = validity;
    const std::size_t nf = boundary.size();

    // Directed half-edges (from, to, facet) of the boundary facets.
    struct Half_edge
    {
      Index lo, hi;
      bool forward; // from == lo
      Index facet;
    };
    std::vector<Half_edge> half_edges;
    half_edges.reserve(3 * nf);
    for(Index f = 0; f < nf; ++f)
      for(int j = 0; j < 3; ++j)
      {
        const Index a = boundary[f].vertices[j], b = boundary[f].vertices[(j + 1) % 3];
        half_edges.push_back(Half_edge{std::min(a, b), std::max(a, b), a < b, f});
        vertex_on_boundary[a] = true;
      }
    std::sort(half_edges.begin(), half_edges.end(), [](const Half_edge& x, const Half_edge& y) {
      return std::tie(x.lo, x.hi, x.forward, x.facet) < std::tie(y.lo, y.hi, y.forward, y.facet);
    });

    // Fans around each vertex: corner (f, j) of facet f at its j-th vertex is
    // slot 3f+j; two corners at the same vertex are joined when their facets
    // share an edge through that vertex.
    std::vector<Index> parent(3 * nf);
    std::iota(parent.begin(), parent.end(), Index(0));
    auto corner = [&](Index f, Index vertex) {
      const auto& t = boundary[f].vertices;
      return 3 * f + (t[0] == vertex ? 0 : (t[1] == vertex ? 1 : 2));
    };
    auto unite = [&](Index x, Index y) {
      x = find(parent, x);
      y = find(parent, y);
      if(x != y)
        parent[std::max(x, y)] = std::min(x, y);
    };

    for(std::size_t b = 0; b < half_edges.size();)
    {
      std::size_t e = b + 1;
      while(e < half_edges.size() && half_edges[e].lo == half_edges[b].lo && half_edges[e].hi == half_edges[b].hi)
        ++e;
      ++v.boundary_edges;
      if(e - b != 2)
        ++v.non_manifold_edges;
      else
      {
        const Half_edge &x = half_edges[b], &y = half_edges[b + 1];
        if(x.forward == y.forward)
          ++v.inconsistent_edges;
        // A manifold edge glues the fans of its two endpoints.
        unite(corner(x.facet, x.lo), corner(y.facet, x.lo));
        unite(corner(x.facet, x.hi), corner(y.facet, x.hi));
      }
      b = e;
    }

    // One fan per boundary vertex: count the distinct fan roots per vertex.
    std::vector<std::pair<Index, Index>> vertex_root;
    vertex_root.reserve(3 * nf);
    for(Index f = 0; f < nf; ++f)
      for(int j = 0; j < 3; ++j)
        vertex_root.emplace_back(boundary[f].vertices[j], find(parent, 3 * f + j));
    std::sort(vertex_root.begin(), vertex_root.end());
    vertex_root.erase(std::unique(vertex_root.begin(), vertex_root.end()), vertex_root.end());
    for(std::size_t b = 0; b < vertex_root.size();)
    {
      std::size_t e = b + 1;
      while(e < vertex_root.size() && vertex_root[e].first == vertex_root[b].first)
        ++e;
      ++v.boundary_vertices;
      if(e - b > 1)
        ++v.non_manifold_vertices;
      b = e;
    }
  }
};

} // namespace internal

/*!
 * \brief Checks a mesh: exact orientation of every cell, conformity, boundary
 * manifoldness, adjacency consistency and unused vertices.
 *
 * Orientation uses `GT::Orientation_3`, which is exact for EPICK (filtered
 * predicates). Everything else is combinatorial. O(n log n).
 */
template <class GT>
Mesh_validity check_validity(const Tetrahedral_mesh_3<GT>& mesh)
{
  return internal::Mesh_analysis<GT>(mesh).validity;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_VALIDATION_H
