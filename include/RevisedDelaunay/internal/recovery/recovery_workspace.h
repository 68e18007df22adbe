// The working mesh of the boundary recovery, with what the recovery needs
// to change it locally: vertex stars and edge rings, the replacement of a
// set of cells by another one with the same outer faces (checked with the
// traits' exact orientation), and the flips built on it (2-3, 3-2 and the
// n-to-2(n-2) edge removal).
//
// Every change keeps three things: each new cell is positively oriented, the
// new cells tile exactly the region of the old ones (or leave open a region
// the caller allows to stay empty), and no surface facet, surface edge or
// non-free vertex that was present disappears. Free vertices (interior
// lattice points and Steiner points) may disappear: they are the recovery's
// room to move.
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVERY_WORKSPACE_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVERY_WORKSPACE_H

#include <RevisedDelaunay/internal/recovery/kernel_point.h>
#include <RevisedDelaunay/internal/recovery/working_mesh.h>
#include <RevisedDelaunay/internal/visit_marks.h>

#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

using Face_set = std::unordered_set<Triple, Triple_hash>;

inline std::uint64_t edge_key(Index a, Index b)
{
  return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

using Edge_set = std::unordered_set<std::uint64_t>;

/// What the recovery changed, counted by operation.
struct Recovery_counts
{
  std::size_t flips23 = 0, flips32 = 0, edge_removals = 0;
  std::size_t cavities = 0;       ///< cavities re-filled (edges and patches)
  std::size_t cavity_cells = 0;   ///< cells those cavities replaced
  std::size_t steiner_points = 0; ///< free points added (never on the surface)
  std::size_t outer_regions_left_empty = 0;
  std::size_t free_points_dropped = 0; ///< interior points a cavity swallowed
};

template <class GT>
class Recovery_workspace
{
public:
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

  /*!
   * `kind[v]` is the surface vertex that core vertex `v` is, or `no_index`;
   * vertices below `corners` are the bounding cube's corners. Surface
   * vertices and corners are fixed; the others are free.
   */
  Recovery_workspace(Working_mesh<Point_3>& m, const Face_set& hard_faces, const Edge_set& hard_edges,
                     std::vector<Index>& kind, Index corners, const GT& traits = GT())
    : m_(m), m_hard_faces(&hard_faces), m_hard_edges(&hard_edges), m_kind(kind), m_corners(corners),
      m_orientation(traits.orientation_3_object())
  {
    m_vcell.assign(m_.points.size(), no_index);
    m_cell_stamp.grow(m_.cells.size());
    for(Index c = 0; c < m_.cells.size(); ++c)
    {
      if(!m_.alive[c])
      {
        m_free.push_back(c);
        continue;
      }
      for(Index v : m_.cells[c])
        m_vcell[v] = c;
    }
  }

  Working_mesh<Point_3>& mesh() { return m_; }
  const Working_mesh<Point_3>& mesh() const { return m_; }
  const Point_3& point(Index v) const { return m_.points[v]; }
  bool is_free(Index v) const { return v >= m_corners && m_kind[v] == no_index; }
  bool is_hard_face(const Triple& sorted) const { return m_hard_faces->count(sorted) != 0; }
  bool is_hard_edge(Index a, Index b) const { return m_hard_edges->count(edge_key(a, b)) != 0; }

  /// The `kind` of a point on the surface that the recovery put there and
  /// will take off again (surface_steiner_points.h): fixed while it is there.
  static constexpr Index surface_steiner = no_index - 1;
  bool is_surface_steiner(Index v) const { return m_kind[v] == surface_steiner; }
  /// Fixes free vertex v on the surface, or frees it again.
  void set_surface_steiner(Index v, bool on) { m_kind[v] = on ? surface_steiner : no_index; }
  /// The surface that must stay: its facets (sorted) and edges. The sets are
  /// the caller's; a recovery that subdivides the surface swaps in its own.
  void set_hard(const Face_set& faces, const Edge_set& edges)
  {
    m_hard_faces = &faces;
    m_hard_edges = &edges;
  }
  Recovery_counts& counts() { return m_counts; }
  const Recovery_counts& counts() const { return m_counts; }

  /// The solver of the Steiner points' kernel program (kernel_point.h).
  Kernel_solver kernel_solver() const { return m_kernel_solver; }
  void set_kernel_solver(Kernel_solver solver) { m_kernel_solver = solver; }
  Index vertex_cell(Index v) const { return m_vcell[v]; }

  CGAL::Orientation orient(const Point_3& p, const Point_3& q, const Point_3& r, const Point_3& s) const
  {
    return m_orientation(p, q, r, s);
  }
  CGAL::Orientation orient(Index p, Index q, Index r, Index s) const
  {
    return m_orientation(m_.points[p], m_.points[q], m_.points[r], m_.points[s]);
  }

  /// Whether the open segment (d, e) crosses the open triangle (a, b, c) at one point.
  bool segment_crosses_triangle(Index d, Index e, Index a, Index b, Index c) const
  {
    if(d == a || d == b || d == c || e == a || e == b || e == c)
      return false;
    const CGAL::Orientation od = orient(a, b, c, d), oe = orient(a, b, c, e);
    if(od == CGAL::ZERO || oe == CGAL::ZERO || od == oe)
      return false;
    const CGAL::Orientation o1 = orient(d, e, a, b), o2 = orient(d, e, b, c), o3 = orient(d, e, c, a);
    return o1 != CGAL::ZERO && o1 == o2 && o2 == o3;
  }

  /// Starts a visit: `mark(c)` is then true once per cell.
  void new_visit() { m_cell_stamp.begin(m_.cells.size()); }
  bool mark(Index c) { return m_cell_stamp.first(c); }
  bool marked(Index c) const { return m_cell_stamp.marked(c); }

  /// Cells holding vertex v, by a walk across the faces holding v.
  void star(Index v, std::vector<Index>& out)
  {
    out.clear();
    const Index s = m_vcell[v];
    if(s == no_index || !m_.alive[s] || m_.index_of(s, v) < 0)
      return;
    new_visit();
    mark(s);
    out.push_back(s);
    for(std::size_t k = 0; k < out.size(); ++k)
    {
      const Index c = out[k];
      const int iv = m_.index_of(c, v);
      for(int i = 0; i < 4; ++i)
      {
        if(i == iv)
          continue;
        const Index nb = m_.neighbors[c][i];
        if(nb != no_index && mark(nb))
          out.push_back(nb);
      }
    }
  }

  bool has_edge(Index a, Index b)
  {
    star(a, m_tmp);
    for(Index c : m_tmp)
      if(m_.index_of(c, b) >= 0)
        return true;
    return false;
  }

  bool has_face(Index a, Index b, Index c)
  {
    star(a, m_tmp);
    for(Index t : m_tmp)
      if(m_.index_of(t, b) >= 0 && m_.index_of(t, c) >= 0)
        return true;
    return false;
  }

  /// Cells holding edge (a, b), in no order.
  void edge_cells(Index a, Index b, std::vector<Index>& out)
  {
    star(a, m_tmp);
    out.clear();
    for(Index c : m_tmp)
      if(m_.index_of(c, b) >= 0)
        out.push_back(c);
  }

  /*!
   * The cells around edge (u, w) in turning order and the ring of their
   * other vertices: cell k is the positive cell {u, w, ring[k], ring[k+1]}
   * (indices modulo n). False when the ring is open (the edge is on the
   * working mesh's boundary) or (u, w) is no edge.
   */
  bool edge_ring(Index u, Index w, std::vector<Index>& cells, std::vector<Index>& ring)
  {
    cells.clear();
    ring.clear();
    Index start = no_index;
    {
      std::vector<Index> around;
      edge_cells(u, w, around);
      if(around.empty())
        return false;
      start = around.front();
    }
    // In the start cell, order the two other vertices x, y so that
    // (u, w, x, y) is an even permutation of the (positive) cell.
    Index x, y;
    other_two(start, u, w, x, y);
    if(!even_permutation(start, u, w, x, y))
      std::swap(x, y);
    Index c = start;
    for(std::size_t guard = 0; guard <= m_.cells.size(); ++guard)
    {
      cells.push_back(c);
      ring.push_back(x);
      // Next cell: across the face (u, w, y), opposite x.
      const Index nb = m_.neighbors[c][m_.index_of(c, x)];
      if(nb == no_index)
        return false;
      if(nb == start)
        return true;
      Index p, q;
      other_two(nb, u, w, p, q);
      const Index z = (p == y) ? q : p;
      x = y;
      y = z;
      c = nb;
    }
    return false;
  }

  /// A new free vertex; it gets cells from `replace()`.
  Index add_point(const Point_3& p)
  {
    const Index v = static_cast<Index>(m_.points.size());
    m_.points.push_back(p);
    m_kind.push_back(no_index);
    m_vcell.push_back(no_index);
    return v;
  }
  /// Takes back the last `add_point()` when its cells were refused.
  void remove_last_point()
  {
    m_.points.pop_back();
    m_kind.pop_back();
    m_vcell.pop_back();
  }

  /*!
   * Replaces the alive cells `old` by the vertex tuples `fresh`. Accepted
   * only if every fresh cell is positively oriented (exact), each fresh face
   * is either shared by exactly two fresh cells, on its two sides, or is an
   * outer face of `old` (used once, by a cell on the side the old one was),
   * and every outer face of `old` is used; faces in `may_open`
   * may stay with a cell on one side only (the region beyond is left
   * empty). Refused, with the mesh untouched, if it would remove a hard
   * face or edge, or a fixed vertex. Free vertices no fresh cell keeps are
   * dropped. Returns the slots of the fresh cells in `slots` if not null.
   */
  bool replace(const std::vector<Index>& old, const std::vector<Cell>& fresh, const Face_set* may_open = nullptr,
               std::vector<Index>* slots = nullptr)
  {
    for(const Cell& t : fresh)
      if(orient(t[0], t[1], t[2], t[3]) != CGAL::POSITIVE)
        return false;
    new_visit();
    for(Index c : old)
      mark(c);
    struct Outer
    {
      Index across;
      int back;
      int uses;
      Index cell; // the old cell on it, and the face's slot there
      int local;
    };
    std::unordered_map<Triple, Outer, Triple_hash> outer;
    std::vector<Triple> inner_old;
    outer.reserve(4 * old.size());
    for(Index c : old)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_.neighbors[c][i];
        const Triple f = m_.face(c, i);
        if(nb != no_index && marked(nb))
        {
          if(nb > c)
            inner_old.push_back(f);
          continue;
        }
        int back = -1;
        if(nb != no_index)
        {
          back = m_.neighbor_index(nb, c);
          if(back < 0 || !m_.alive[nb])
            return false;
        }
        if(!outer.emplace(f, Outer{nb, back, 0, c, i}).second)
          return false; // the old cells are not a proper region
      }
    std::unordered_map<Triple, std::pair<int, int>, Triple_hash> open_fresh; // face -> (cell, local)
    std::unordered_set<Triple, Triple_hash> inner_new;
    open_fresh.reserve(4 * fresh.size());
    for(int k = 0; k < int(fresh.size()); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = sorted_triple(fresh[k][(i + 1) & 3], fresh[k][(i + 2) & 3], fresh[k][(i + 3) & 3]);
        auto o = outer.find(f);
        if(o != outer.end())
        {
          if(++o->second.uses > 1)
            return false;
          // The new cell must lie on the region's side of the face, as the
          // old one did: its apex put in the old cell keeps it positive.
          // (Matching the faces as sets alone would let a cell fold out.)
          Cell t = m_.cells[o->second.cell];
          t[o->second.local] = fresh[k][i];
          if(orient(t[0], t[1], t[2], t[3]) != CGAL::POSITIVE)
            return false;
          continue;
        }
        if(inner_new.count(f))
          return false; // a third cell on one face
        auto it = open_fresh.find(f);
        if(it == open_fresh.end())
          open_fresh.emplace(f, std::make_pair(k, i));
        else
        {
          // The two cells must lie on opposite sides of the face: the other
          // one's apex put in this one makes it negative.
          Cell t = fresh[std::size_t(it->second.first)];
          t[it->second.second] = fresh[std::size_t(k)][i];
          if(orient(t[0], t[1], t[2], t[3]) != CGAL::NEGATIVE)
            return false;
          inner_new.insert(f);
          open_fresh.erase(it);
        }
      }
    for(const auto& f : open_fresh)
      if(!may_open || !may_open->count(f.first))
        return false;
    for(const auto& o : outer)
      if(o.second.uses == 0 && (!may_open || !may_open->count(o.first)))
        return false;
    for(const Triple& f : inner_old)
      if(!inner_new.count(f) && m_hard_faces->count(f))
        return false;
    // Fixed vertices and hard edges must stay: in a fresh cell, or in an
    // outer face that keeps its cell beyond.
    std::unordered_set<Index> kept;
    std::unordered_set<std::uint64_t> kept_edges;
    for(const Cell& t : fresh)
      for(int i = 0; i < 4; ++i)
      {
        kept.insert(t[i]);
        for(int j = i + 1; j < 4; ++j)
          kept_edges.insert(edge_key(t[i], t[j]));
      }
    for(const auto& o : outer)
      if(o.second.across != no_index)
        for(int j = 0; j < 3; ++j)
        {
          kept.insert(o.first[j]);
          kept_edges.insert(edge_key(o.first[j], o.first[(j + 1) % 3]));
        }
    std::vector<Index> dropped;
    for(Index c : old)
      for(int i = 0; i < 4; ++i)
      {
        const Index v = m_.cells[c][i];
        if(!kept.count(v))
        {
          if(!is_free(v))
            return false;
          dropped.push_back(v);
        }
        for(int j = i + 1; j < 4; ++j)
          if(m_hard_edges->count(edge_key(v, m_.cells[c][j])) && !kept_edges.count(edge_key(v, m_.cells[c][j])))
            return false;
      }
    if(m_journal_on)
    {
      Change change;
      change.fresh = fresh;
      for(Index c : old)
        change.old.push_back(m_.cells[c]);
      m_journal.push_back(std::move(change));
    }
    commit(old, fresh, outer, slots);
    std::sort(dropped.begin(), dropped.end());
    dropped.erase(std::unique(dropped.begin(), dropped.end()), dropped.end());
    for(Index v : dropped)
      m_vcell[v] = no_index;
    m_counts.free_points_dropped += dropped.size();
    return true;
  }

  /*!
   * A trial: the changes from `begin_trial()` on are kept by `keep_trial()`
   * or undone, newest first, by `undo_trial()` (TetGen's unflip: flips that
   * prepare an edge removal that then fails would only scramble the mesh).
   * No point is added or removed in a trial; trials do not nest.
   */
  void begin_trial()
  {
    m_journal.clear();
    m_journal_on = true;
    m_trial_counts = m_counts;
  }
  void keep_trial()
  {
    m_journal_on = false;
    m_journal.clear();
  }
  /// False if a change could not be undone (the mesh is then valid, with
  /// the changes after it undone and the rest kept).
  bool undo_trial()
  {
    m_journal_on = false;
    bool all = true;
    std::vector<Index> slots;
    for(std::size_t k = m_journal.size(); k-- > 0 && all;)
    {
      const Change& change = m_journal[k];
      slots.clear();
      for(const Cell& t : change.fresh)
      {
        const Index c = cell_of(t);
        if(c == no_index)
        {
          all = false;
          break;
        }
        slots.push_back(c);
      }
      all = all && replace(slots, change.old);
    }
    m_journal.clear();
    if(all)
      m_counts = m_trial_counts;
    return all;
  }

  /// The alive cell with exactly the vertex tuple t, or `no_index`.
  Index cell_of(const Cell& t)
  {
    star(t[0], m_tmp);
    for(Index c : m_tmp)
      if(m_.cells[c] == t)
        return c;
    return no_index;
  }

  /// 2-3 flip of face i of cell c (refused on a hard face or a reflex edge).
  bool flip23(Index c, int i)
  {
    const Index d = m_.neighbors[c][i];
    if(d == no_index || is_hard_face(m_.face(c, i)))
      return false;
    const int j = m_.neighbor_index(d, c);
    if(j < 0)
      return false;
    const Index p = m_.cells[c][i], q = m_.cells[d][j];
    const Index u = m_.cells[c][outward_facet[i][0]], v = m_.cells[c][outward_facet[i][1]],
                w = m_.cells[c][outward_facet[i][2]];
    const std::vector<Cell> fresh{Cell{u, v, p, q}, Cell{v, w, p, q}, Cell{w, u, p, q}};
    if(!replace({c, d}, fresh))
      return false;
    ++m_counts.flips23;
    return true;
  }

  /*!
   * Removes edge (u, w), not a hard one: the n cells around it become the
   * 2(n - 2) cells {u, t} and {w, t} over a triangulation t of its ring,
   * the valid one with the best worst shape (dynamic programming over the
   * ring's chains). With `want`, only triangulations holding the diagonal
   * (want[0], want[1]) of the ring count: it makes that edge.
   */
  bool remove_edge(Index u, Index w, const std::array<Index, 2>* want = nullptr)
  {
    if(is_hard_edge(u, w))
      return false;
    if(!edge_ring(u, w, m_ring_cells, m_ring))
      return false;
    const int n = int(m_ring.size());
    if(n < 3 || n > max_ring)
      return false;
    for(Index c : m_ring_cells)
      for(int i = 0; i < 4; ++i)
      {
        const Index v = m_.cells[c][i];
        if(v != u && v != w && is_hard_face(sorted_triple(u, w, v)))
          return false;
      }
    // Rotate the ring so that the wanted diagonal starts at 0.
    int shift = 0, q = -1;
    if(want)
    {
      int p = -1;
      for(int k = 0; k < n; ++k)
      {
        if(m_ring[k] == (*want)[0])
          p = k;
        if(m_ring[k] == (*want)[1])
          q = k;
      }
      if(p < 0 || q < 0)
        return false;
      shift = p;
      q = (q - p + n) % n;
      if(q == 1 || q == n - 1)
        return false; // a ring edge, not a diagonal
    }
    std::vector<Index> r(n + 1);
    for(int k = 0; k <= n; ++k)
      r[k] = m_ring[(k + shift) % n];
    // best[i][j]: worst shape of the best triangulation of chain r_i..r_j
    // closed by the diagonal (r_i, r_j); split[i][j] its apex.
    const double none = -std::numeric_limits<double>::infinity();
    std::vector<double> best((n + 1) * (n + 1), none);
    std::vector<int> split((n + 1) * (n + 1), -1);
    auto at = [n](int i, int j) { return i * (n + 1) + j; };
    for(int i = 0; i + 1 <= n; ++i)
      best[at(i, i + 1)] = std::numeric_limits<double>::infinity();
    for(int len = 2; len < n; ++len)
      for(int i = 0; i + len <= n; ++i)
      {
        const int j = i + len;
        for(int k = i + 1; k < j; ++k)
        {
          const double s = std::min(best[at(i, k)], best[at(k, j)]);
          if(!(s > best[at(i, j)]))
            continue;
          const double t = triangle_shape(u, w, r[i], r[k], r[j]);
          const double v = std::min(s, t);
          if(v > best[at(i, j)])
          {
            best[at(i, j)] = v;
            split[at(i, j)] = k;
          }
        }
      }
    std::vector<std::pair<int, int>> chains;
    if(want)
    {
      if(!(best[at(0, q)] > 0) || !(best[at(q, n)] > 0))
        return false;
      chains = {{0, q}, {q, n}};
    }
    else
    {
      if(!(best[at(0, n - 1)] > 0))
        return false;
      chains = {{0, n - 1}};
    }
    std::vector<Cell> fresh;
    while(!chains.empty())
    {
      const auto ch = chains.back();
      chains.pop_back();
      if(ch.second - ch.first < 2)
        continue;
      const int k = split[at(ch.first, ch.second)];
      fresh.push_back(Cell{u, r[ch.first], r[k], r[ch.second]});
      fresh.push_back(Cell{w, r[ch.first], r[ch.second], r[k]});
      chains.push_back({ch.first, k});
      chains.push_back({k, ch.second});
    }
    const std::vector<Index> old = m_ring_cells;
    if(!replace(old, fresh))
      return false;
    ++m_counts.edge_removals;
    if(n == 3)
      ++m_counts.flips32;
    return true;
  }

  /// Largest edge degree `remove_edge()` handles (its search is cubic in it).
  static constexpr int max_ring = 64;

private:
  void other_two(Index c, Index u, Index w, Index& x, Index& y) const
  {
    x = y = no_index;
    for(Index v : m_.cells[c])
      if(v != u && v != w)
        (x == no_index ? x : y) = v;
  }

  // Whether (a, b, x, y) is an even permutation of cell c's vertices.
  bool even_permutation(Index c, Index a, Index b, Index x, Index y) const
  {
    const Index want[4] = {a, b, x, y};
    int pos[4];
    for(int k = 0; k < 4; ++k)
      pos[k] = m_.index_of(c, want[k]);
    int inversions = 0;
    for(int k = 0; k < 4; ++k)
      for(int l = k + 1; l < 4; ++l)
        inversions += pos[k] > pos[l];
    return inversions % 2 == 0;
  }

  /*!
   * Shape of the two cells an edge removal makes over ring triangle
   * (a, b, c): the smaller of their volumes over the cube of their RMS edge
   * length (scale-free, positive for a valid pair), or -inf if one is not
   * positive (exact).
   */
  double triangle_shape(Index u, Index w, Index a, Index b, Index c) const
  {
    if(orient(u, a, b, c) != CGAL::POSITIVE || orient(w, a, c, b) != CGAL::POSITIVE)
      return -std::numeric_limits<double>::infinity();
    return std::min(shape(u, a, b, c), shape(w, a, c, b));
  }

  double shape(Index p, Index q, Index r, Index s) const
  {
    const Point_3* P[4] = {&m_.points[p], &m_.points[q], &m_.points[r], &m_.points[s]};
    double x[4][3];
    for(int k = 0; k < 4; ++k)
    {
      x[k][0] = CGAL::to_double(P[k]->x());
      x[k][1] = CGAL::to_double(P[k]->y());
      x[k][2] = CGAL::to_double(P[k]->z());
    }
    double e2 = 0;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        for(int a = 0; a < 3; ++a)
          e2 += (x[i][a] - x[j][a]) * (x[i][a] - x[j][a]);
    const double d[3][3] = {{x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]},
                            {x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]},
                            {x[3][0] - x[0][0], x[3][1] - x[0][1], x[3][2] - x[0][2]}};
    const double vol = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
                       d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                       d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
    const double rms = std::sqrt(e2 / 6);
    // A positive cell of tiny rounded volume still counts as valid.
    return std::max(vol / (rms * rms * rms), std::numeric_limits<double>::min());
  }

  template <class Outer_map>
  void commit(const std::vector<Index>& old, const std::vector<Cell>& fresh, const Outer_map& outer,
              std::vector<Index>* slots_out)
  {
    std::vector<Index> slot(fresh.size());
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      if(k < old.size())
        slot[k] = old[k];
      else if(!m_free.empty())
      {
        slot[k] = m_free.back();
        m_free.pop_back();
        m_.alive[slot[k]] = 1;
      }
      else
      {
        slot[k] = static_cast<Index>(m_.cells.size());
        m_.cells.push_back(Cell());
        m_.neighbors.push_back(Cell());
        m_.alive.push_back(1);
      }
    }
    for(std::size_t k = fresh.size(); k < old.size(); ++k)
    {
      m_.alive[old[k]] = 0;
      m_free.push_back(old[k]);
    }
    // Outer faces left open lose their cell beyond's link.
    for(const auto& o : outer)
      if(o.second.uses == 0 && o.second.across != no_index)
        m_.neighbors[o.second.across][o.second.back] = no_index;
    std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> open;
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      const Index t = slot[k];
      m_.cells[t] = fresh[k];
      m_.neighbors[t] = Cell{no_index, no_index, no_index, no_index};
    }
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      const Index t = slot[k];
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = m_.face(t, i);
        auto o = outer.find(f);
        if(o != outer.end())
        {
          m_.neighbors[t][i] = o->second.across;
          if(o->second.across != no_index)
            m_.neighbors[o->second.across][o->second.back] = t;
          continue;
        }
        auto it = open.find(f);
        if(it == open.end())
          open.emplace(f, std::make_pair(t, i));
        else
        {
          m_.neighbors[t][i] = it->second.first;
          m_.neighbors[it->second.first][it->second.second] = t;
        }
      }
      for(Index v : fresh[k])
        m_vcell[v] = t;
    }
    // A vertex of the region's boundary may have pointed into it.
    for(const auto& o : outer)
      if(o.second.across != no_index)
        for(Index v : o.first)
        {
          const Index s = m_vcell[v];
          if(s == no_index || !m_.alive[s] || m_.index_of(s, v) < 0)
            m_vcell[v] = o.second.across;
        }
    m_cell_stamp.grow(m_.cells.size());
    if(slots_out)
      *slots_out = slot;
  }

  Working_mesh<Point_3>& m_;
  const Face_set* m_hard_faces;
  const Edge_set* m_hard_edges;
  std::vector<Index>& m_kind;
  Index m_corners;
  typename GT::Orientation_3 m_orientation;
  std::vector<Index> m_vcell;
  std::vector<Index> m_free;
  Visit_marks m_cell_stamp;
  std::vector<Index> m_tmp, m_ring_cells, m_ring;
  Recovery_counts m_counts;
  struct Change
  {
    std::vector<Cell> old, fresh;
  };
  std::vector<Change> m_journal;
  bool m_journal_on = false;
  Recovery_counts m_trial_counts;
  Kernel_solver m_kernel_solver = Kernel_solver::exact;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVERY_WORKSPACE_H
