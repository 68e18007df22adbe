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
#include <RevisedDelaunay/internal/visit_marks.h>

#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * atan2(y, x) for y >= 0, within 1e-15 of libm's: an odd polynomial of
 * degree 19 (least squares on Chebyshev nodes) after reducing y / x to
 * [-tan(pi/8), tan(pi/8)]. Plain arithmetic, so the same bits on every
 * run; libm's atan2 was a tenth of the sliver step. x <= 0 (not reached by
 * a min dihedral, which is acute) goes to libm.
 */
inline double angle_of(double y, double x)
{
  if(!(x > 0) || !(y >= 0))
    return std::atan2(y, x);
  constexpr double pi_2 = 1.5707963267948966, pi_4 = 0.78539816339744831;
  constexpr double tan_pi_8 = 0.41421356237309503, tan_3pi_8 = 2.4142135623730949;
  double base = 0, u;
  if(y > tan_3pi_8 * x)
  {
    base = pi_2;
    u = -x / y;
  }
  else if(y > tan_pi_8 * x)
  {
    base = pi_4;
    u = (y - x) / (y + x);
  }
  else
    u = y / x;
  static constexpr double c[10] = {0.99999999999998967,  -0.33333333332934656, 0.19999999948951899,
                                   -0.14285711291125255, 0.11111014314100054,  -0.090890186897466363,
                                   0.076689609542339832, -0.064816553558310092, 0.049539964521229121,
                                   -0.02444960271983207};
  const double z = u * u;
  double p = c[9];
  for(int k = 8; k >= 0; --k)
    p = p * z + c[k];
  return base + u * p;
}

/*!
 * The face normals of a tet and the edge of its smallest dihedral angle.
 * That angle has the largest cosine; `key` is the cosine squared with its
 * sign, larger for a smaller angle, found without a square root (the
 * reciprocals keep every product near 1, so no scale in the supported
 * coordinate range overflows or underflows).
 */
struct Min_dihedral_edge
{
  std::array<qm::Vec3, 4> n;
  int k = 0, l = 0;
  double key = 1;
};

template <class Point>
Min_dihedral_edge min_dihedral_edge(const Point& q0, const Point& q1, const Point& q2, const Point& q3)
{
  using namespace qm;
  const std::array<Vec3, 4> p{to_vec3(q0), to_vec3(q1), to_vec3(q2), to_vec3(q3)};
  static constexpr int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  Min_dihedral_edge m;
  std::array<double, 4> inv;
  for(int k = 0; k < 4; ++k)
  {
    m.n[k] = cross(sub(p[face[k][1]], p[face[k][0]]), sub(p[face[k][2]], p[face[k][0]]));
    const double n2 = dot(m.n[k], m.n[k]);
    inv[k] = n2 > 0 ? 1 / n2 : 0;
  }
  m.key = -2;
  for(int e = 0; e < 6; ++e)
  {
    const int k = tet_edge_vertices[5 - e][0], l = tet_edge_vertices[5 - e][1];
    const double d = -dot(m.n[k], m.n[l]);
    // A degenerate face: angle 0 there.
    const double key = inv[k] > 0 && inv[l] > 0 ? (d * inv[k]) * (std::abs(d) * inv[l]) : 1;
    if(key > m.key)
    {
      m.key = key;
      m.k = k;
      m.l = l;
    }
  }
  return m;
}

/// The angle of `min_dihedral_edge()`'s edge (radians).
inline double min_dihedral_angle(const Min_dihedral_edge& m)
{
  return angle_of(qm::norm(qm::cross(m.n[m.k], m.n[m.l])), -qm::dot(m.n[m.k], m.n[m.l]));
}

/*!
 * The min dihedral angle of a tet (radians), as `tet_measures()` gives it
 * but cheaper (`min_dihedral_edge()`, then one angle). The sliver step
 * evaluates this for every candidate cell of every operation.
 */
template <class Point>
double tet_min_dihedral(const Point& q0, const Point& q1, const Point& q2, const Point& q3)
{
  return min_dihedral_angle(min_dihedral_edge(q0, q1, q2, q3));
}

/*!
 * The key of `min_dihedral_edge()` for an angle `bar` (radians): a tet
 * whose key is at least this has a min dihedral of at most `bar`, up to
 * rounding. +inf for a negative bar (no tet is below it).
 */
inline double min_dihedral_key_of(double bar)
{
  if(bar < 0)
    return std::numeric_limits<double>::infinity();
  const double c = std::cos(bar);
  return c * std::abs(c);
}

/// The two measures the sliver elimination works with.
struct Tet_quality
{
  double min_dihedral; ///< radians, exactly `tet_min_dihedral()`
  double edge_sd;      ///< edge-length SD over mean, as `Tet_measures::edge_sd_ratio`
};

/// The edge-length SD over the mean of a tet (the paper's sliver measure).
template <class Point>
double tet_edge_sd(const Point& q0, const Point& q1, const Point& q2, const Point& q3)
{
  using namespace qm;
  const std::array<Vec3, 4> p{to_vec3(q0), to_vec3(q1), to_vec3(q2), to_vec3(q3)};
  std::array<double, 6> len;
  double len_sum = 0;
  for(int e = 0; e < 6; ++e)
  {
    len[e] = norm(sub(p[tet_edge_vertices[e][1]], p[tet_edge_vertices[e][0]]));
    len_sum += len[e];
  }
  const double mean = len_sum / 6;
  double var = 0;
  for(double x : len)
    var += (x - mean) * (x - mean);
  return mean > 0 ? std::sqrt(var / 6) / mean : std::numeric_limits<double>::infinity();
}

/// Both measures; the angle is bit for bit `tet_min_dihedral()`'s, so that
/// cached and candidate angles compare exactly.
template <class Point>
Tet_quality tet_quality(const Point& q0, const Point& q1, const Point& q2, const Point& q3)
{
  return Tet_quality{tet_min_dihedral(q0, q1, q2, q3), tet_edge_sd(q0, q1, q2, q3)};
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
  void new_visit() const { m_visit.begin(m_mesh.cells.size()); }
  bool first_visit(Index c) const { return m_visit.first(c); }
  /// The same for vertices: `first_vertex_visit()` is true once per vertex.
  void new_vertex_visit() const { m_vertex_visit.begin(m_mesh.points.size()); }
  bool first_vertex_visit(Index v) const { return m_vertex_visit.first(v); }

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
    m_mesh.rebuild_boundary();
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
  // Visit marks; mutable as they are scratch, not state.
  mutable Visit_marks m_visit, m_vertex_visit;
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
 * False when no triangulation has all cells positive, a worst angle above
 * `reject_at_or_below` and none below `reject_below`. With a ring of 3 this
 * is the 3-2 flip, with a ring of 4 the better of the two 4-4 flips.
 */
template <class GT>
bool best_edge_removal(const Sliver_workspace_3<GT>& ws, Index u, Index v, const std::vector<Index>& cells,
                       const std::vector<Index>& ring, double reject_at_or_below, Flip_candidate& out,
                       double reject_below = -1)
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
      q = std::min(q, tet_min_dihedral(p0, p1, p2, p3));
      if(q <= reject_at_or_below || q < reject_below)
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
      worst_sd = std::max(worst_sd, tet_edge_sd(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]],
                                                mesh.points[t[3]]));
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
 * ties) and is no worse than the worst cell it removes; its `kind` is `none`
 * when there is none.
 *
 * The new cells are written in closed form, oriented from the old cells'
 * vertex order: for a 2-3 flip across the facet (f0, f1, f2) of `c`, seen
 * outward from `c` with apexes p (in `c`) and q (beyond), the cells
 * (f0, f1, p, q), (f1, f2, p, q), (f2, f0, p, q) are all positive exactly
 * when the segment pq crosses the facet, and then they tile the two old
 * cells; the edge flips go through `best_edge_removal()`.
 */
template <class GT>
Flip_candidate best_flip(const Sliver_workspace_3<GT>& ws, Index c, bool allow_23, bool allow_32, bool allow_44,
                         std::vector<Index>& scratch_cells, std::vector<Index>& scratch_ring,
                         bool allow_edge_removal = false)
{
  const auto& mesh = ws.mesh();
  Flip_candidate best, cand;
  auto best_min = [&] { return best.kind == Flip_kind::none ? -1.0 : best.min_dihedral; };
  const auto t = mesh.cells[c];
  if(allow_23)
    for(int i = 0; i < 4; ++i)
    {
      const Index n = mesh.neighbors[c][i];
      if(n == no_index)
        continue;
      int j = 0;
      while(j < 4 && mesh.neighbors[n][j] != c)
        ++j;
      if(j == 4)
        continue; // not reached in a conforming mesh
      const Index p = t[i], q = mesh.cells[n][j];
      const Index f[3] = {t[outward_facet[i][0]], t[outward_facet[i][1]], t[outward_facet[i][2]]};
      const double old_min = std::min(ws.min_dihedral(c), ws.min_dihedral(n));
      const double bar = best_min();
      double worst = 10;
      bool ok = true;
      for(int k = 0; k < 3 && ok; ++k)
      {
        cand.new_cells[k] = {f[k], f[(k + 1) % 3], p, q};
        const auto& u = cand.new_cells[k];
        const auto &p0 = mesh.points[u[0]], &p1 = mesh.points[u[1]], &p2 = mesh.points[u[2]], &p3 = mesh.points[u[3]];
        if(!ws.positive(p0, p1, p2, p3))
          ok = false;
        else
        {
          const double m = tet_min_dihedral(p0, p1, p2, p3);
          worst = std::min(worst, m);
          ok = !(m < old_min || m <= bar);
        }
      }
      if(!ok)
        continue;
      cand.kind = Flip_kind::flip_23;
      cand.old_cells[0] = c;
      cand.old_cells[1] = n;
      cand.n_old = 2;
      cand.n_new = 3;
      cand.min_dihedral = worst;
      best = cand;
    }
  if(allow_32 || allow_44 || allow_edge_removal)
    for(const auto& e : tet_edge_vertices)
    {
      const Index u = t[e[0]], v = t[e[1]];
      if(!edge_ring(ws, c, u, v, allow_edge_removal ? max_edge_removal_ring : 4, scratch_cells, scratch_ring))
        continue;
      const std::size_t degree = scratch_cells.size();
      if((degree == 3 && !allow_32) || (degree == 4 && !allow_44) || (degree >= 5 && !allow_edge_removal))
        continue;
      double old_min = 10;
      for(Index k : scratch_cells)
        old_min = std::min(old_min, ws.min_dihedral(k));
      if(best_edge_removal(ws, u, v, scratch_cells, scratch_ring, best_min(), cand, old_min))
        best = cand;
    }
  if(best.kind == Flip_kind::flip_23)
  {
    best.max_edge_sd = 0;
    for(int k = 0; k < 3; ++k)
    {
      const auto& u = best.new_cells[k];
      best.max_edge_sd = std::max(best.max_edge_sd, tet_edge_sd(mesh.points[u[0]], mesh.points[u[1]],
                                                                mesh.points[u[2]], mesh.points[u[3]]));
    }
  }
  return best;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_FLIPS_3_H
