// Topological flips (2-3, 3-2, 4-4 and edge removal) on the flat arrays of
// a Tetrahedral_mesh_3, for sliver elimination (paper §3.9).
//
// A flip replaces a few cells by others with the same outer faces. It is
// accepted only when every new cell is positively oriented by the exact
// orientation predicate: positive cells whose boundary is the old cavity's
// boundary tile the cavity exactly once, so the mesh stays valid. Only
// interior facets (facets with a neighbour on both sides) are ever removed,
// so boundary facets are never touched.
#ifndef REVISED_DELAUNAY_INTERNAL_FLIPS_3_H
#define REVISED_DELAUNAY_INTERNAL_FLIPS_3_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>

#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// The two measures the sliver elimination works with.
struct Tet_quality
{
  double min_dihedral; ///< radians
  double edge_sd;      ///< edge-length SD over mean, as `Tet_measures::edge_sd_ratio`
};

/*!
 * The min dihedral angle and edge SD ratio of a tet, as `tet_measures()`
 * computes them but cheaper: the smallest angle has the largest cosine, so
 * only that edge needs its atan2 (the hot spot of the flips and moves).
 */
template <class Point>
Tet_quality tet_quality(const Point& q0, const Point& q1, const Point& q2, const Point& q3)
{
  using namespace qm;
  const std::array<Vec3, 4> p{to_vec3(q0), to_vec3(q1), to_vec3(q2), to_vec3(q3)};
  static constexpr int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::array<Vec3, 4> n;
  std::array<double, 4> nn;
  for(int k = 0; k < 4; ++k)
  {
    n[k] = cross(sub(p[face[k][1]], p[face[k][0]]), sub(p[face[k][2]], p[face[k][0]]));
    nn[k] = norm(n[k]);
  }
  double best_cos = -2, len_sum = 0;
  int best = 0;
  std::array<double, 6> len;
  for(int e = 0; e < 6; ++e)
  {
    const int k = tet_edge_vertices[5 - e][0], l = tet_edge_vertices[5 - e][1];
    const double denom = nn[k] * nn[l];
    const double c = denom > 0 ? -dot(n[k], n[l]) / denom : 1; // a degenerate face: angle 0
    if(c > best_cos)
    {
      best_cos = c;
      best = e;
    }
    len[e] = norm(sub(p[tet_edge_vertices[e][1]], p[tet_edge_vertices[e][0]]));
    len_sum += len[e];
  }
  const int k = tet_edge_vertices[5 - best][0], l = tet_edge_vertices[5 - best][1];
  Tet_quality q;
  q.min_dihedral = std::atan2(norm(cross(n[k], n[l])), -dot(n[k], n[l]));
  const double mean = len_sum / 6;
  double var = 0;
  for(double x : len)
    var += (x - mean) * (x - mean);
  q.edge_sd = mean > 0 ? std::sqrt(var / 6) / mean : std::numeric_limits<double>::infinity();
  return q;
}

/*!
 * \brief Mutable state of a mesh under local modification: which cells are
 * alive, a free list of dead slots, one incident cell per vertex, a version
 * counter per cell (so that queue entries can be recognized as stale) and
 * the cached min dihedral angle and edge SD ratio of every cell.
 *
 * `neighbors` of the mesh are kept consistent by every operation;
 * `boundary` is stale until `finish()` compacts the cells and calls
 * `update_adjacency()`.
 */
template <class GT>
class Sliver_workspace_3
{
public:
  using Mesh = Tetrahedral_mesh_3<GT>;
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

  explicit Sliver_workspace_3(Mesh& mesh) : m_mesh(mesh)
  {
    const std::size_t nc = mesh.cells.size();
    m_alive.assign(nc, 1);
    m_version.assign(nc, 0);
    m_min_dihedral.resize(nc);
    m_edge_sd.resize(nc);
    m_vertex_cell.assign(mesh.points.size(), no_index);
    for(Index c = 0; c < nc; ++c)
    {
      rescore(c);
      for(Index v : mesh.cells[c])
        m_vertex_cell[v] = c;
    }
    m_on_boundary.assign(mesh.points.size(), false);
    for(Index c = 0; c < nc; ++c)
      for(int i = 0; i < 4; ++i)
        if(mesh.neighbors[c][i] == no_index)
          for(int j = 1; j < 4; ++j)
            m_on_boundary[mesh.cells[c][(i + j) % 4]] = true;
  }

  Mesh& mesh() { return m_mesh; }
  const Mesh& mesh() const { return m_mesh; }
  std::size_t capacity() const { return m_mesh.cells.size(); }
  bool is_alive(Index c) const { return m_alive[c] != 0; }
  std::uint32_t version(Index c) const { return m_version[c]; }
  double min_dihedral(Index c) const { return m_min_dihedral[c]; }
  double edge_sd(Index c) const { return m_edge_sd[c]; }
  Index vertex_cell(Index v) const { return m_vertex_cell[v]; }
  /// Vertex on a boundary facet (fixed: flips keep the boundary as it is).
  bool on_boundary(Index v) const { return m_on_boundary[v]; }

  /// Starts a new visit (of a star, say): `first_visit()` is true once per cell.
  void new_visit() const
  {
    if(m_visit.size() < m_mesh.cells.size())
      m_visit.resize(m_mesh.cells.size(), 0);
    if(++m_visit_epoch == 0) // wrapped around: forget every old mark
    {
      std::fill(m_visit.begin(), m_visit.end(), 0);
      m_visit_epoch = 1;
    }
  }
  bool first_visit(Index c) const
  {
    if(m_visit[c] == m_visit_epoch)
      return false;
    m_visit[c] = m_visit_epoch;
    return true;
  }

  /// Recomputes the cached measures of cell `c` and makes older queue entries stale.
  void rescore(Index c)
  {
    const Cell& t = m_mesh.cells[c];
    const Tet_quality m = tet_quality(m_mesh.points[t[0]], m_mesh.points[t[1]], m_mesh.points[t[2]],
                                      m_mesh.points[t[3]]);
    m_min_dihedral[c] = m.min_dihedral;
    m_edge_sd[c] = m.edge_sd;
    ++m_version[c];
  }

  /// Local index of vertex `v` in cell `c`, or -1.
  int index_in(Index c, Index v) const
  {
    for(int i = 0; i < 4; ++i)
      if(m_mesh.cells[c][i] == v)
        return i;
    return -1;
  }

  /// Exact: the four points form a positively oriented tet.
  bool positive(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d) const
  {
    return GT().orientation_3_object()(a, b, c, d) == CGAL::POSITIVE;
  }

  /*!
   * Replaces the cells `old_cells` (alive, adjacent) by `new_cells`, whose
   * outer faces must be exactly those of the old ones. Keeps `neighbors`
   * consistent, reuses the old slots first, then dead ones, then appends.
   * Returns the slots of the new cells in `slots`.
   */
  void replace(const Index* old_cells, int n_old, const Cell* new_cells, int n_new, std::vector<Index>& slots)
  {
    // Outer faces of the cavity with the cell across them and its back index.
    std::vector<Outer>& outer = m_outer;
    outer.clear();
    for(int k = 0; k < n_old; ++k)
    {
      const Index o = old_cells[k];
      for(int i = 0; i < 4; ++i)
      {
        const Index n = m_mesh.neighbors[o][i];
        if(std::find(old_cells, old_cells + n_old, n) != old_cells + n_old)
          continue;
        int back = -1;
        if(n != no_index)
          for(int j = 0; j < 4; ++j)
            if(m_mesh.neighbors[n][j] == o)
              back = j;
        outer.push_back(Outer{m_mesh.facet_key(o, i), n, back});
      }
    }

    slots.clear();
    for(int k = 0; k < n_new; ++k)
    {
      Index s;
      if(k < n_old)
        s = old_cells[k];
      else if(!m_free.empty())
      {
        s = m_free.back();
        m_free.pop_back();
      }
      else
      {
        s = static_cast<Index>(m_mesh.cells.size());
        m_mesh.cells.push_back(Cell{});
        m_mesh.neighbors.push_back(Cell{no_index, no_index, no_index, no_index});
        m_alive.push_back(0);
        m_version.push_back(0);
        m_min_dihedral.push_back(0);
        m_edge_sd.push_back(0);
      }
      slots.push_back(s);
      m_mesh.cells[s] = new_cells[k];
      m_alive[s] = 1;
    }
    for(int k = n_new; k < n_old; ++k)
    {
      m_alive[old_cells[k]] = 0;
      ++m_version[old_cells[k]];
      m_free.push_back(old_cells[k]);
    }

    // Link the new cells: to the outside through the outer faces, to each
    // other through the faces they share.
    for(int k = 0; k < n_new; ++k)
    {
      const Index s = slots[k];
      for(int i = 0; i < 4; ++i)
      {
        const std::array<Index, 3> key = m_mesh.facet_key(s, i);
        bool found = false;
        for(std::size_t f = 0; f < outer.size() && !found; ++f)
          if(outer[f].key == key)
          {
            found = true;
            m_mesh.neighbors[s][i] = outer[f].across;
            if(outer[f].across != no_index)
              m_mesh.neighbors[outer[f].across][outer[f].back] = s;
          }
        for(int l = 0; l < n_new && !found; ++l)
          if(l != k)
            for(int j = 0; j < 4 && !found; ++j)
              if(m_mesh.facet_key(slots[l], j) == key)
              {
                found = true;
                m_mesh.neighbors[s][i] = slots[l];
              }
        CGAL_assertion(found);
      }
    }
    for(Index s : slots)
    {
      rescore(s);
      for(Index v : m_mesh.cells[s])
        m_vertex_cell[v] = s;
    }
  }

  /// A new free vertex at `p` (an interior Steiner point); cells come with `replace()`.
  Index add_vertex(const Point_3& p)
  {
    const Index v = static_cast<Index>(m_mesh.points.size());
    m_mesh.points.push_back(p);
    if(m_mesh.input_vertex.size() + 1 == m_mesh.points.size())
      m_mesh.input_vertex.push_back(no_index);
    m_vertex_cell.push_back(no_index);
    m_on_boundary.push_back(false);
    return v;
  }

  /// Vertex `v` has lost its last cell (a collapse): `finish()` drops it.
  void remove_vertex(Index v)
  {
    m_vertex_cell[v] = no_index;
    m_removed.push_back(v);
  }

  /// Moves vertex `v` and rescores the cells of its star.
  void move_vertex(Index v, const Point_3& p, const std::vector<Index>& star)
  {
    m_mesh.points[v] = p;
    for(Index c : star)
      rescore(c);
  }

  /*!
   * Drops the dead cells (keeping the order of the others) and rebuilds the
   * boundary from `neighbors`, as `update_adjacency()` would but without
   * hashing every facet; input facet tags follow their vertex triple.
   */
  void finish()
  {
    std::vector<Index> new_id(m_mesh.cells.size(), no_index);
    Index w = 0;
    for(Index c = 0; c < m_mesh.cells.size(); ++c)
      if(m_alive[c])
      {
        new_id[c] = w;
        m_mesh.cells[w] = m_mesh.cells[c];
        m_mesh.neighbors[w] = m_mesh.neighbors[c];
        ++w;
      }
    m_mesh.cells.resize(w);
    m_mesh.neighbors.resize(w);
    for(auto& nb : m_mesh.neighbors)
      for(Index& n : nb)
        if(n != no_index)
          n = new_id[n];
    if(!m_removed.empty())
      drop_removed_vertices();

    std::unordered_map<std::array<Index, 3>, Index, Vertex_triple_hash> tags;
    tags.reserve(m_mesh.boundary.size());
    for(const Boundary_facet& f : m_mesh.boundary)
      if(f.input_facet != no_index)
      {
        std::array<Index, 3> k = f.vertices;
        std::sort(k.begin(), k.end());
        tags.emplace(k, f.input_facet);
      }
    m_mesh.boundary.clear();
    for(Index c = 0; c < w; ++c)
      for(int i = 0; i < 4; ++i)
        if(m_mesh.neighbors[c][i] == no_index)
        {
          Boundary_facet f;
          for(int j = 0; j < 3; ++j)
            f.vertices[j] = m_mesh.cells[c][outward_facet[i][j]];
          f.cell = c;
          f.local_facet = i;
          const auto t = tags.find(m_mesh.facet_key(c, i));
          f.input_facet = t == tags.end() ? no_index : t->second;
          m_mesh.boundary.push_back(f);
        }
  }

private:
  // Renumbers the vertices without the removed ones (order kept).
  void drop_removed_vertices()
  {
    std::vector<char> gone(m_mesh.points.size(), 0);
    for(Index v : m_removed)
      gone[v] = 1;
    std::vector<Index> new_id(m_mesh.points.size(), no_index);
    Index w = 0;
    for(Index v = 0; v < m_mesh.points.size(); ++v)
      if(!gone[v])
      {
        new_id[v] = w;
        m_mesh.points[w] = m_mesh.points[v];
        if(v < m_mesh.input_vertex.size())
          m_mesh.input_vertex[w] = m_mesh.input_vertex[v];
        ++w;
      }
    m_mesh.points.resize(w);
    if(m_mesh.input_vertex.size() > w)
      m_mesh.input_vertex.resize(w);
    for(auto& t : m_mesh.cells)
      for(Index& v : t)
        v = new_id[v];
    for(Boundary_facet& f : m_mesh.boundary)
      for(Index& v : f.vertices)
        v = new_id[v];
    m_removed.clear();
  }

  struct Outer
  {
    std::array<Index, 3> key;
    Index across;
    int back;
  };
  Mesh& m_mesh;
  std::vector<Outer> m_outer;
  std::vector<char> m_alive;
  std::vector<std::uint32_t> m_version;
  std::vector<double> m_min_dihedral;
  std::vector<double> m_edge_sd;
  std::vector<Index> m_vertex_cell;
  std::vector<bool> m_on_boundary;
  std::vector<Index> m_free;
  std::vector<Index> m_removed; // vertices without cells
  // Visit marks of `new_visit()`; mutable as they are scratch, not state.
  mutable std::vector<std::uint32_t> m_visit;
  mutable std::uint32_t m_visit_epoch = 0;
};

/// Kinds of flips.
enum class Flip_kind
{
  none,
  flip_23,
  flip_32,
  flip_44,
  edge_removal ///< an interior edge of degree 5 to `max_edge_removal_ring`, its ring re-triangulated
};

/// Largest ring (edge degree) the edge removal handles: 2(n - 2) new cells.
constexpr int max_edge_removal_ring = 7;

/*!
 * \brief A flip ready to apply: the cells it removes, the positively
 * oriented cells it creates and the worst quality among them.
 */
struct Flip_candidate
{
  Flip_kind kind = Flip_kind::none;
  std::array<Index, max_edge_removal_ring> old_cells{};
  int n_old = 0;
  std::array<std::array<Index, 4>, 2 * (max_edge_removal_ring - 2)> new_cells{};
  int n_new = 0;
  double min_dihedral = -1; ///< worst min dihedral (radians) of the new cells
  double max_edge_sd = 0;   ///< worst edge SD ratio of the new cells
};

/*!
 * Builds the candidate that replaces `old_cells` by cells on the vertex sets
 * `tuples`. Each new cell takes its orientation from an outer face of the
 * cavity it contains (seen from inside as the old cell saw it), so that the
 * new cells' boundary is the cavity's. Returns false unless every outer face
 * is used once, every other face of the new cells is shared by two of them,
 * and every new cell is positive (exact); also false as soon as a new cell's
 * min dihedral is below `reject_below` or at most `reject_at_or_below`.
 */
template <class GT>
bool make_flip_candidate(const Sliver_workspace_3<GT>& ws, const Index* old_cells, int n_old,
                         const std::array<Index, 4>* tuples, int n_new, Flip_kind kind, Flip_candidate& out,
                         double reject_below = -1, double reject_at_or_below = -1)
{
  const auto& mesh = ws.mesh();
  // Outer faces, oriented outward as their old cell has them.
  std::array<std::array<Index, 3>, 16> okey, oface;
  int n_outer = 0;
  for(int k = 0; k < n_old; ++k)
  {
    const Index o = old_cells[k];
    for(int i = 0; i < 4; ++i)
    {
      const Index n = mesh.neighbors[o][i];
      if(std::find(old_cells, old_cells + n_old, n) != old_cells + n_old)
        continue;
      okey[n_outer] = mesh.facet_key(o, i);
      for(int j = 0; j < 3; ++j)
        oface[n_outer][j] = mesh.cells[o][outward_facet[i][j]];
      ++n_outer;
    }
  }

  std::array<int, 16> used{};
  std::array<std::array<Index, 3>, 16> inner;
  std::array<int, 16> inner_count{};
  int n_inner = 0;
  for(int k = 0; k < n_new; ++k)
  {
    const std::array<Index, 4>& t = tuples[k];
    bool oriented = false;
    for(int i = 0; i < 4; ++i)
    {
      std::array<Index, 3> key{t[(i + 1) % 4], t[(i + 2) % 4], t[(i + 3) % 4]};
      std::sort(key.begin(), key.end());
      int f = 0;
      while(f < n_outer && okey[f] != key)
        ++f;
      if(f < n_outer)
      {
        ++used[f];
        if(!oriented)
        {
          // Facet 0 of (apex, a, b, c) is (a, b, c) seen outward.
          out.new_cells[k] = {t[i], oface[f][0], oface[f][1], oface[f][2]};
          oriented = true;
        }
        continue;
      }
      int g = 0;
      while(g < n_inner && inner[g] != key)
        ++g;
      if(g == n_inner)
      {
        if(n_inner == 16)
          return false;
        inner[n_inner++] = key;
      }
      ++inner_count[g];
    }
    if(!oriented)
      return false;
  }
  for(int f = 0; f < n_outer; ++f)
    if(used[f] != 1)
      return false;
  for(int g = 0; g < n_inner; ++g)
    if(inner_count[g] != 2)
      return false;

  double worst = 10, worst_sd = 0;
  for(int k = 0; k < n_new; ++k)
  {
    const auto& c = out.new_cells[k];
    const auto &p0 = mesh.points[c[0]], &p1 = mesh.points[c[1]], &p2 = mesh.points[c[2]], &p3 = mesh.points[c[3]];
    if(!ws.positive(p0, p1, p2, p3))
      return false;
    const Tet_quality m = tet_quality(p0, p1, p2, p3);
    // Pruning: the caller would discard a candidate this bad anyway.
    if(m.min_dihedral < reject_below || m.min_dihedral <= reject_at_or_below)
      return false;
    worst = std::min(worst, m.min_dihedral);
    worst_sd = std::max(worst_sd, m.edge_sd);
  }
  out.kind = kind;
  out.n_old = n_old;
  std::copy(old_cells, old_cells + n_old, out.old_cells.begin());
  out.n_new = n_new;
  out.min_dihedral = worst;
  out.max_edge_sd = worst_sd;
  return true;
}

/*!
 * The cells around the interior edge (u, v) of cell `c`, in order, and the
 * ring of their other vertices: cell `k` is {u, v, ring[k], ring[k+1]}.
 * Returns false for a boundary edge (the ring is open) or a ring longer than
 * `max_size`.
 */
template <class GT>
bool edge_ring(const Sliver_workspace_3<GT>& ws, Index c, Index u, Index v, int max_size, std::vector<Index>& cells,
               std::vector<Index>& ring)
{
  const auto& mesh = ws.mesh();
  cells.clear();
  ring.clear();
  Index x = no_index, y = no_index;
  for(Index w : mesh.cells[c])
    if(w != u && w != v)
      (x == no_index ? x : y) = w;
  Index cur = c;
  for(;;)
  {
    cells.push_back(cur);
    ring.push_back(x);
    // Leave through the facet opposite x (it holds u, v, y).
    const Index next = mesh.neighbors[cur][ws.index_in(cur, x)];
    if(next == no_index)
      return false;
    if(next == c)
      return true;
    if(static_cast<int>(cells.size()) >= max_size)
      return false;
    Index z = no_index;
    for(Index w : mesh.cells[next])
      if(w != u && w != v && w != y)
        z = w;
    x = y;
    y = z;
    cur = next;
  }
}

/*!
 * The best edge removal of the interior edge (u, v) whose cells and ring
 * `edge_ring()` gave: the n cells around it become the 2(n - 2) cells
 * (u, t) and (v, t) over a triangulation t of the ring polygon, the one
 * whose worst min dihedral is largest, found by dynamic programming over
 * the polygon's chains (Shewchuk, "Two discrete optimization algorithms for
 * the topological improvement of tetrahedral meshes"). Every new cell must
 * be positive (exact): positive cells with the cavity's outer faces tile it.
 * False when no triangulation has all cells positive and a worst angle above
 * `reject_at_or_below`.
 */
template <class GT>
bool best_edge_removal(const Sliver_workspace_3<GT>& ws, Index u, Index v, const std::vector<Index>& cells,
                       const std::vector<Index>& ring, double reject_at_or_below, Flip_candidate& out)
{
  const auto& mesh = ws.mesh();
  const int n = static_cast<int>(ring.size());
  if(n < 3 || n > max_edge_removal_ring)
    return false;
  // The orientation of the old cell {u, v, r0, r1} as a permutation of
  // (u, r0, r1, v) tells which way the ring turns around the edge, hence
  // how the new cells (u, ri, rk, rj) and (v, ri, rk, rj), i < k < j, are
  // written positively.
  bool even = true;
  {
    std::array<Index, 4> t = mesh.cells[cells[0]];
    const std::array<Index, 4> want{u, ring[0], ring[1], v};
    for(int i = 0; i < 4; ++i)
      for(int j = i; j < 4; ++j)
        if(t[j] == want[i])
        {
          if(j != i)
          {
            std::swap(t[i], t[j]);
            even = !even;
          }
          break;
        }
  }
  auto cell_pair = [&](int i, int k, int j, std::array<Index, 4>& cu, std::array<Index, 4>& cv) {
    if(even)
    {
      cu = {u, ring[i], ring[k], ring[j]};
      cv = {v, ring[k], ring[i], ring[j]};
    }
    else
    {
      cu = {u, ring[k], ring[i], ring[j]};
      cv = {v, ring[i], ring[k], ring[j]};
    }
  };
  constexpr int N = max_edge_removal_ring;
  // Worst angle of the cell pair on triangle (i, k, j); -1 if not positive
  // or not better than the bar.
  std::array<double, N * N * N> pair_q;
  pair_q.fill(-2); // not computed
  auto triangle_q = [&](int i, int k, int j) {
    double& q = pair_q[(i * N + k) * N + j];
    if(q > -2)
      return q;
    std::array<Index, 4> cu, cv;
    cell_pair(i, k, j, cu, cv);
    q = 10;
    for(const auto* c : {&cu, &cv})
    {
      const auto &p0 = mesh.points[(*c)[0]], &p1 = mesh.points[(*c)[1]], &p2 = mesh.points[(*c)[2]],
                 &p3 = mesh.points[(*c)[3]];
      if(!ws.positive(p0, p1, p2, p3))
      {
        q = -1;
        break;
      }
      q = std::min(q, tet_quality(p0, p1, p2, p3).min_dihedral);
      if(q <= reject_at_or_below)
      {
        q = -1;
        break;
      }
    }
    return q;
  };
  // best[i][j]: the best worst angle over the triangulations of the chain
  // ring[i..j] closed by the diagonal (i, j); split[i][j] its apex.
  std::array<std::array<double, N>, N> best;
  std::array<std::array<int, N>, N> split;
  for(int i = 0; i + 1 < n; ++i)
    best[i][i + 1] = 10;
  for(int len = 2; len < n; ++len)
    for(int i = 0; i + len < n; ++i)
    {
      const int j = i + len;
      best[i][j] = -1;
      split[i][j] = -1;
      for(int k = i + 1; k < j; ++k)
      {
        const double sub = std::min(best[i][k], best[k][j]);
        if(sub <= best[i][j])
          continue;
        const double q = std::min(sub, triangle_q(i, k, j));
        if(q > best[i][j])
        {
          best[i][j] = q;
          split[i][j] = k;
        }
      }
    }
  if(!(best[0][n - 1] > reject_at_or_below) || best[0][n - 1] < 0)
    return false;
  // Unfold the splits into the new cells.
  out.n_new = 0;
  double worst_sd = 0;
  std::array<std::pair<int, int>, N> stack;
  int top = 0;
  stack[top++] = {0, n - 1};
  while(top > 0)
  {
    const auto [i, j] = stack[--top];
    if(j - i < 2)
      continue;
    const int k = split[i][j];
    std::array<Index, 4> cu, cv;
    cell_pair(i, k, j, cu, cv);
    for(const auto* c : {&cu, &cv})
    {
      out.new_cells[out.n_new++] = *c;
      const auto& t = *c;
      worst_sd = std::max(worst_sd, tet_quality(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]],
                                                mesh.points[t[3]]).edge_sd);
    }
    stack[top++] = {i, k};
    stack[top++] = {k, j};
  }
  out.kind = n == 3 ? Flip_kind::flip_32 : n == 4 ? Flip_kind::flip_44 : Flip_kind::edge_removal;
  out.n_old = n;
  std::copy(cells.begin(), cells.end(), out.old_cells.begin());
  out.min_dihedral = best[0][n - 1];
  out.max_edge_sd = worst_sd;
  return true;
}

/*!
 * \brief The best flip removing cell `c`: every 2-3 flip across one of its
 * interior facets, every 3-2 flip of one of its edges of degree 3 and every
 * 4-4 flip (both diagonals) of one of its edges of degree 4, and the best
 * edge removal of each of its interior edges of degree 5 to
 * `max_edge_removal_ring` (if `allow_edge_removal`). Returns the
 * candidate whose worst new cell has the largest min dihedral (first one on
 * ties); its `kind` is `none` when no flip is possible.
 */
template <class GT>
Flip_candidate best_flip(const Sliver_workspace_3<GT>& ws, Index c, bool allow_23, bool allow_32, bool allow_44,
                         std::vector<Index>& scratch_cells, std::vector<Index>& scratch_ring,
                         bool allow_edge_removal = false)
{
  const auto& mesh = ws.mesh();
  Flip_candidate best, cand;
  auto consider = [&](const Index* olds, int n_old, const std::array<Index, 4>* tuples, int n_new, Flip_kind k) {
    // A flip that makes a cell worse than the worst one it removes is never
    // accepted, nor is one no better than the best so far.
    double old_min = 10;
    for(int j = 0; j < n_old; ++j)
      old_min = std::min(old_min, ws.min_dihedral(olds[j]));
    const double best_min = best.kind == Flip_kind::none ? -1 : best.min_dihedral;
    if(make_flip_candidate(ws, olds, n_old, tuples, n_new, k, cand, old_min, best_min) &&
       (best.kind == Flip_kind::none || cand.min_dihedral > best.min_dihedral))
      best = cand;
  };
  const auto t = mesh.cells[c];
  if(allow_23)
    for(int i = 0; i < 4; ++i)
    {
      const Index n = mesh.neighbors[c][i];
      if(n == no_index)
        continue;
      const Index p = t[i];
      const Index a = t[(i + 1) % 4], b = t[(i + 2) % 4], d = t[(i + 3) % 4];
      Index q = no_index;
      for(Index w : mesh.cells[n])
        if(w != a && w != b && w != d)
          q = w;
      if(q == no_index || q == p)
        continue;
      const std::array<Index, 4> tuples[3] = {{p, q, a, b}, {p, q, b, d}, {p, q, d, a}};
      const Index olds[2] = {c, n};
      consider(olds, 2, tuples, 3, Flip_kind::flip_23);
    }
  if(allow_32 || allow_44 || allow_edge_removal)
    for(const auto& e : tet_edge_vertices)
    {
      const Index u = t[e[0]], v = t[e[1]];
      if(!edge_ring(ws, c, u, v, allow_edge_removal ? max_edge_removal_ring : 4, scratch_cells, scratch_ring))
        continue;
      const auto& r = scratch_ring;
      if(scratch_cells.size() == 3 && allow_32)
      {
        const std::array<Index, 4> tuples[2] = {{u, r[0], r[1], r[2]}, {v, r[0], r[1], r[2]}};
        consider(scratch_cells.data(), 3, tuples, 2, Flip_kind::flip_32);
      }
      else if(scratch_cells.size() == 4 && allow_44)
        for(int s = 0; s < 2; ++s)
        {
          // New edge r[s] r[s+2]; the other two ring vertices become apexes.
          const Index a = r[s], b = r[s + 1], cc = r[s + 2], d = r[(s + 3) % 4];
          const std::array<Index, 4> tuples[4] = {{a, cc, b, u}, {a, cc, b, v}, {a, cc, d, u}, {a, cc, d, v}};
          consider(scratch_cells.data(), 4, tuples, 4, Flip_kind::flip_44);
        }
      else if(scratch_cells.size() >= 5 && allow_edge_removal)
      {
        double old_min = 10;
        for(Index k : scratch_cells)
          old_min = std::min(old_min, ws.min_dihedral(k));
        const double bar = std::max(old_min, best.kind == Flip_kind::none ? -1 : best.min_dihedral);
        if(best_edge_removal(ws, u, v, scratch_cells, scratch_ring, bar, cand))
          best = cand;
      }
    }
  return best;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_FLIPS_3_H
