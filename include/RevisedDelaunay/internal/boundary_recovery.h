// §3.8 of the paper, and beyond: find the surface facets missing from the
// tetrahedralization, recover them by flips, and split the tets into inside
// and outside across the recovered surface.
#ifndef REVISED_DELAUNAY_INTERNAL_BOUNDARY_RECOVERY_H
#define REVISED_DELAUNAY_INTERNAL_BOUNDARY_RECOVERY_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/delaunay_predicates.h>

#include <CGAL/Kernel/global_functions.h>

#include <CGAL/enum.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

using Triple = std::array<Index, 3>;

inline Triple sorted_triple(Index a, Index b, Index c)
{
  Triple t{a, b, c};
  std::sort(t.begin(), t.end());
  return t;
}

using Triple_hash = Vertex_triple_hash; // Tetrahedral_mesh_3.h

/*!
 * A tetrahedralization under repair: cells (positively oriented) with their
 * neighbours, and dead slots left by flips. Vertex indices are the Delaunay
 * core's.
 */
template <class Point_3>
struct Working_mesh
{
  std::vector<Point_3> points;
  std::vector<std::array<Index, 4>> cells;
  std::vector<std::array<Index, 4>> neighbors;
  std::vector<char> alive;

  Triple face(Index c, int i) const
  {
    return sorted_triple(cells[c][(i + 1) & 3], cells[c][(i + 2) & 3], cells[c][(i + 3) & 3]);
  }
  int index_of(Index c, Index v) const
  {
    for(int i = 0; i < 4; ++i)
      if(cells[c][i] == v)
        return i;
    return -1;
  }
  int neighbor_index(Index c, Index nb) const
  {
    for(int i = 0; i < 4; ++i)
      if(neighbors[c][i] == nb)
        return i;
    return -1;
  }
};

/// The map from each face (sorted vertex triple) to one cell and local index.
template <class Point_3>
std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> face_map(const Working_mesh<Point_3>& m)
{
  std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> faces;
  faces.reserve(m.cells.size() * 2 + 16);
  for(Index c = 0; c < m.cells.size(); ++c)
    if(m.alive[c])
      for(int i = 0; i < 4; ++i)
        faces.emplace(m.face(c, i), std::make_pair(c, i));
  return faces;
}

/// Indices of the facets (sorted triples) that are no face of `m`.
template <class Point_3>
std::vector<Index> missing_facets(const Working_mesh<Point_3>& m, const std::vector<Triple>& facets)
{
  const auto faces = face_map(m);
  std::vector<Index> missing;
  for(Index f = 0; f < facets.size(); ++f)
    if(faces.find(facets[f]) == faces.end())
      missing.push_back(f);
  return missing;
}

/*!
 * Adjacency errors of a working mesh: a neighbour that does not point back
 * or does not share the face, a face of more than two cells. 0 when sound.
 */
template <class Point_3>
std::size_t adjacency_errors(const Working_mesh<Point_3>& m)
{
  std::size_t errors = 0;
  std::unordered_map<Triple, int, Triple_hash> count;
  for(Index c = 0; c < m.cells.size(); ++c)
  {
    if(!m.alive[c])
      continue;
    for(int i = 0; i < 4; ++i)
    {
      ++count[m.face(c, i)];
      const Index nb = m.neighbors[c][i];
      if(nb == no_index)
        continue;
      const int j = m.neighbor_index(nb, c);
      if(!m.alive[nb] || j < 0 || m.face(nb, j) != m.face(c, i))
        ++errors;
    }
  }
  for(const auto& f : count)
    errors += f.second > 2;
  return errors;
}

/*!
 * Labels the cells inside or outside. Cells connected across faces that are
 * not surface facets form components; a component touching a cell flagged
 * in `outside_seed` (the bounding cube's corners) is outside, the others take
 * the side of the centroid oracle's volume-weighted majority. When every
 * surface facet is a face, the components are exactly the pieces the surface
 * bounds, so the boundary of the inside cells is the surface facet for facet.
 * `centroid_inside[c]` is the paper's test on cell `c`; `disagreements`
 * counts the cells whose label differs from it.
 */
template <class Point_3>
std::vector<char> classify_cells(const Working_mesh<Point_3>& m,
                                 const std::unordered_set<Triple, Triple_hash>& surface_faces,
                                 const std::vector<char>& outside_seed, const std::vector<char>& centroid_inside,
                                 const std::vector<double>& volume, std::size_t& components,
                                 std::size_t& disagreements)
{
  const std::size_t n = m.cells.size();
  std::vector<Index> comp(n, no_index);
  std::vector<char> inside(n, 0);
  std::vector<Index> stack, members;
  components = 0;
  disagreements = 0;
  for(Index s = 0; s < n; ++s)
  {
    if(!m.alive[s] || comp[s] != no_index)
      continue;
    const Index id = static_cast<Index>(components++);
    members.clear();
    stack.assign(1, s);
    comp[s] = id;
    bool seeded_outside = false;
    double vin = 0, vout = 0;
    while(!stack.empty())
    {
      const Index c = stack.back();
      stack.pop_back();
      members.push_back(c);
      seeded_outside = seeded_outside || outside_seed[c];
      (centroid_inside[c] ? vin : vout) += volume[c];
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb == no_index || comp[nb] != no_index)
          continue;
        if(surface_faces.count(m.face(c, i)))
          continue;
        comp[nb] = id;
        stack.push_back(nb);
      }
    }
    const char in = (!seeded_outside && vin > vout) ? 1 : 0;
    for(Index c : members)
    {
      inside[c] = in;
      disagreements += (in != centroid_inside[c]);
    }
  }
  return inside;
}


/// What the flip and Steiner recovery did.
struct Recovery_counts
{
  std::size_t flips23 = 0, flips32 = 0, steiner_points = 0;
};

/*!
 * \brief Recovery of missing surface facets by local flips, and by Steiner
 * points on the inner side of the surface when flips are blocked (in the
 * spirit of TetGen's `-Y`: nothing is ever inserted on the surface).
 *
 * Every change replaces a set of cells by new ones checked positively
 * oriented with exact predicates, and no change removes a face that is a
 * surface facet, so recovered facets stay. Work is bounded per facet.
 */
template <class GT>
class Facet_recovery
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

public:
  Facet_recovery(Working_mesh<Point_3>& m, const std::unordered_set<Triple, Triple_hash>& surface_faces,
                 std::vector<Index>& vertex_kind)
    : m_(m), m_surface(surface_faces), m_kind(vertex_kind)
  {
    m_vcell.assign(m_.points.size(), no_index);
    for(Index c = 0; c < m_.cells.size(); ++c)
      if(m_.alive[c])
        for(Index v : m_.cells[c])
          m_vcell[v] = c;
  }

  /// Tries to make the oriented facet (a, b, c), outward normal, a face.
  bool recover(Index a, Index b, Index c, int max_steps, int max_steiner)
  {
    int steiner = 0;
    for(int step = 0; step < max_steps; ++step)
    {
      if(has_face(a, b, c))
        return true;
      bool progress = false;
      const Index e[3][2] = {{a, b}, {b, c}, {c, a}};
      for(int k = 0; k < 3 && !progress; ++k)
        if(!has_edge(e[k][0], e[k][1]))
          progress = recover_edge_step(e[k][0], e[k][1]) || recover_edge_step(e[k][1], e[k][0]);
      bool edges = has_edge(a, b) && has_edge(b, c) && has_edge(c, a);
      if(!progress && edges)
        progress = remove_crossing_edge(a, b, c, steiner < max_steiner, steiner);
      if(!progress && !edges && steiner < max_steiner)
        progress = insert_inner_point(a, b, c, steiner);
      if(!progress)
        return has_face(a, b, c);
    }
    return has_face(a, b, c);
  }

  const Recovery_counts& counts() const { return m_counts; }

private:
  CGAL::Orientation orient(Index p, Index q, Index r, Index s) const
  {
    return CGAL::orientation(m_.points[p], m_.points[q], m_.points[r], m_.points[s]);
  }

  /// Cells around vertex v (its star), by walking across faces holding v.
  const std::vector<Index>& star(Index v)
  {
    m_star.clear();
    const Index s = m_vcell[v];
    if(s == no_index || !m_.alive[s] || m_.index_of(s, v) < 0)
      return m_star;
    m_star.push_back(s);
    for(std::size_t k = 0; k < m_star.size(); ++k)
    {
      const Index c = m_star[k];
      const int iv = m_.index_of(c, v);
      for(int i = 0; i < 4; ++i)
      {
        if(i == iv)
          continue;
        const Index nb = m_.neighbors[c][i];
        if(nb != no_index && std::find(m_star.begin(), m_star.end(), nb) == m_star.end())
          m_star.push_back(nb);
      }
    }
    return m_star;
  }

  bool has_edge(Index a, Index b)
  {
    for(Index c : star(a))
      if(m_.index_of(c, b) >= 0)
        return true;
    return false;
  }

  bool has_face(Index a, Index b, Index c)
  {
    for(Index t : star(a))
      if(m_.index_of(t, b) >= 0 && m_.index_of(t, c) >= 0)
        return true;
    return false;
  }

  /// Cells around edge (a, b).
  std::vector<Index> ring(Index a, Index b)
  {
    std::vector<Index> r;
    for(Index c : star(a))
      if(m_.index_of(c, b) >= 0)
        r.push_back(c);
    return r;
  }

  /*!
   * Replaces the cells `old` by `fresh` (checked positive here) when both
   * tile the same region: faces of `fresh` pair among themselves or with the
   * outer faces of `old`. Returns false, with the mesh untouched, otherwise,
   * or if an inner face of `old` that disappears is a surface facet.
   */
  bool replace(const std::vector<Index>& old, const std::vector<Cell>& fresh)
  {
    for(const Cell& t : fresh)
      if(orient(t[0], t[1], t[2], t[3]) != CGAL::POSITIVE)
        return false;
    std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> outer;
    std::unordered_set<Triple, Triple_hash> inner_old;
    for(Index c : old)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m_.neighbors[c][i];
        const Triple f = m_.face(c, i);
        if(nb != no_index && std::find(old.begin(), old.end(), nb) != old.end())
          inner_old.insert(f);
        else
        {
          // The neighbour's local index of this face, found by its vertices.
          int j = -1;
          if(nb != no_index)
            for(int k = 0; k < 4; ++k)
              if(m_.face(nb, k) == f)
                j = k;
          if(nb != no_index && (j < 0 || !m_.alive[nb]))
            return false;
          outer.emplace(f, std::make_pair(nb, j));
        }
      }
    std::unordered_map<Triple, std::pair<int, int>, Triple_hash> fresh_faces; // face -> (cell k, local)
    std::unordered_set<Triple, Triple_hash> inner_new;
    std::size_t used_outer = 0;
    for(int k = 0; k < int(fresh.size()); ++k)
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = sorted_triple(fresh[k][(i + 1) & 3], fresh[k][(i + 2) & 3], fresh[k][(i + 3) & 3]);
        if(outer.count(f))
        {
          ++used_outer;
          continue;
        }
        auto it = fresh_faces.find(f);
        if(it == fresh_faces.end())
          fresh_faces.emplace(f, std::make_pair(k, i));
        else
        {
          inner_new.insert(f);
          fresh_faces.erase(it);
        }
      }
    if(!fresh_faces.empty() || used_outer != outer.size())
      return false;
    for(const Triple& f : inner_old)
      if(!inner_new.count(f) && m_surface.count(f))
        return false;
    // Commit: reuse the old slots, then append.
    std::vector<Index> id(fresh.size());
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      if(k < old.size())
        id[k] = old[k];
      else
      {
        id[k] = static_cast<Index>(m_.cells.size());
        m_.cells.push_back(Cell());
        m_.neighbors.push_back(Cell());
        m_.alive.push_back(1);
      }
    }
    for(std::size_t k = fresh.size(); k < old.size(); ++k)
      m_.alive[old[k]] = 0;
    std::unordered_map<Triple, std::pair<Index, int>, Triple_hash> open;
    for(std::size_t k = 0; k < fresh.size(); ++k)
    {
      const Index t = id[k];
      m_.cells[t] = fresh[k];
      for(int i = 0; i < 4; ++i)
      {
        const Triple f = m_.face(t, i);
        auto o = outer.find(f);
        if(o != outer.end())
        {
          m_.neighbors[t][i] = o->second.first;
          if(o->second.first != no_index)
            m_.neighbors[o->second.first][o->second.second] = t;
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
    return true;
  }

  /*!
   * 2-3 flip of face i of cell c: the two apexes get joined. The new cells
   * are oriented combinatorially, from the outward order (u, v, w) of the
   * face in c; `replace()` then checks them with exact predicates, so a
   * non-convex pair (an inverted new cell) is refused, never re-oriented.
   */
  bool flip23(Index c, int i)
  {
    const Index d = m_.neighbors[c][i];
    if(d == no_index)
      return false;
    const Index p = m_.cells[c][i];
    int j = -1;
    for(int k = 0; k < 4; ++k)
      if(m_.neighbors[d][k] == c)
        j = k;
    if(j < 0)
      return false;
    const Index q = m_.cells[d][j];
    const Index u = m_.cells[c][outward_facet[i][0]], v = m_.cells[c][outward_facet[i][1]],
                w = m_.cells[c][outward_facet[i][2]];
    if(m_surface.count(sorted_triple(u, v, w)))
      return false;
    const std::vector<Cell> fresh{Cell{u, v, p, q}, Cell{v, w, p, q}, Cell{w, u, p, q}};
    if(!replace({c, d}, fresh))
      return false;
    ++m_counts.flips23;
    return true;
  }

  /// 3-2 flip of the edge (d, e) if it has three cells around it.
  bool flip32(Index d, Index e)
  {
    const std::vector<Index> r = ring(d, e);
    if(r.size() != 3)
      return false;
    std::vector<Index> others;
    for(Index c : r)
      for(Index v : m_.cells[c])
        if(v != d && v != e && std::find(others.begin(), others.end(), v) == others.end())
          others.push_back(v);
    if(others.size() != 3)
      return false;
    // Cyclic order around d->e from the first ring cell: (d, e, x, y) is an
    // even permutation of that (positive) cell.
    Index x = no_index, y = no_index;
    for(Index v : m_.cells[r[0]])
      if(v != d && v != e)
        (x == no_index ? x : y) = v;
    const Index want[4] = {d, e, x, y};
    int pos[4];
    for(int k = 0; k < 4; ++k)
      pos[k] = m_.index_of(r[0], want[k]);
    int inversions = 0;
    for(int k = 0; k < 4; ++k)
      for(int l = k + 1; l < 4; ++l)
        inversions += pos[k] > pos[l];
    if(inversions % 2 == 1)
      std::swap(x, y);
    Index z = no_index;
    for(Index v : others)
      if(v != x && v != y)
        z = v;
    const std::vector<Cell> fresh{Cell{x, y, z, e}, Cell{y, x, z, d}};
    if(!replace(r, fresh))
      return false;
    ++m_counts.flips32;
    return true;
  }

  /// Removes edge (d, e): 3-2 flip, after 2-3 flips lowering its degree.
  bool remove_edge(Index d, Index e)
  {
    for(int guard = 0; guard < 16; ++guard)
    {
      if(flip32(d, e))
        return true;
      const std::vector<Index> r = ring(d, e);
      if(r.size() <= 3)
        return false;
      bool flipped = false;
      // A face (d, e, x) between two ring cells: flip it away (degree - 1).
      for(Index c : r)
      {
        for(int i = 0; i < 4 && !flipped; ++i)
        {
          const Index v = m_.cells[c][i];
          if(v == d || v == e)
            continue;
          // face i of c holds d, e and one more vertex
          const Index nb = m_.neighbors[c][i];
          if(nb == no_index || std::find(r.begin(), r.end(), nb) == r.end())
            continue;
          flipped = flip23(c, i);
        }
        if(flipped)
          break;
      }
      if(!flipped)
        return false;
    }
    return false;
  }

  /// One step toward edge (a, b): flips the first face segment ab crosses
  /// from a, or removes the first edge it crosses.
  bool recover_edge_step(Index a, Index b)
  {
    const std::vector<Index> s = star(a);
    for(Index c : s)
    {
      const int ia = m_.index_of(c, a);
      int zero = -1, nzero = 0;
      bool inside = true;
      for(int j = 0; j < 4 && inside; ++j)
      {
        if(j == ia)
          continue;
        Index q[4] = {m_.cells[c][0], m_.cells[c][1], m_.cells[c][2], m_.cells[c][3]};
        q[j] = b;
        const CGAL::Orientation o = orient(q[0], q[1], q[2], q[3]);
        if(o == CGAL::NEGATIVE)
          inside = false;
        else if(o == CGAL::ZERO)
        {
          zero = j;
          ++nzero;
        }
      }
      if(!inside)
        continue;
      if(nzero == 0)
        return flip23(c, ia) || flip_along(c, ia, a, b);
      if(nzero == 1)
      {
        // ab runs in the plane of face `zero`: it crosses the edge of that
        // face opposite a.
        Index u = no_index, w = no_index;
        for(int j = 0; j < 4; ++j)
          if(j != ia && j != zero)
            (u == no_index ? u : w) = m_.cells[c][j];
        return remove_edge(u, w);
      }
      return false; // through a vertex: nothing a flip can do
    }
    return false;
  }

  /*!
   * When the first face on segment ab cannot be flipped, flips another face
   * the segment crosses further on (it unblocks the first one often). The
   * walk starts across face `i` of cell `c` and stops at a degeneracy.
   */
  bool flip_along(Index c, int i, Index a, Index b)
  {
    std::vector<std::pair<Index, int>> crossed;
    Index cur = m_.neighbors[c][i], prev = c;
    for(int guard = 0; guard < 256 && cur != no_index; ++guard)
    {
      if(m_.index_of(cur, b) >= 0)
        break;
      int exit = -1;
      for(int f = 0; f < 4 && exit < 0; ++f)
      {
        if(m_.neighbors[cur][f] == prev)
          continue;
        const Index u = m_.cells[cur][(f + 1) & 3], v = m_.cells[cur][(f + 2) & 3], w = m_.cells[cur][(f + 3) & 3];
        if(crosses(a, b, u, v, w))
          exit = f;
      }
      if(exit < 0)
        break;
      crossed.emplace_back(cur, exit);
      prev = cur;
      cur = m_.neighbors[cur][exit];
    }
    for(const auto& f : crossed)
      if(flip23(f.first, f.second))
        return true;
    return false;
  }

  /// Whether segment (d, e) crosses the open triangle (a, b, c).
  bool crosses(Index d, Index e, Index a, Index b, Index c) const
  {
    if(d == a || d == b || d == c || e == a || e == b || e == c)
      return false;
    const CGAL::Orientation od = orient(a, b, c, d), oe = orient(a, b, c, e);
    if(od == CGAL::ZERO || oe == CGAL::ZERO || od == oe)
      return false;
    const CGAL::Orientation o1 = orient(d, e, a, b), o2 = orient(d, e, b, c), o3 = orient(d, e, c, a);
    return o1 != CGAL::ZERO && o1 == o2 && o2 == o3;
  }

  /*!
   * With the three edges present, an edge crossing the triangle is what keeps
   * the facet out. Remove it by flips, else split it at a point on the inner
   * side of the facet (a Steiner point inside the volume).
   */
  bool remove_crossing_edge(Index a, Index b, Index c, bool allow_steiner, int& steiner)
  {
    // Crossing edges are edges of the cells around the triangle's edges.
    std::vector<std::pair<Index, Index>> crossing;
    const Index ends[3][2] = {{a, b}, {b, c}, {c, a}};
    for(const auto& en : ends)
    for(Index t : ring(en[0], en[1]))
      for(int i = 0; i < 4; ++i)
        for(int j = i + 1; j < 4; ++j)
        {
          const Index d = m_.cells[t][i], e = m_.cells[t][j];
          if(crosses(d, e, a, b, c))
            crossing.emplace_back(std::min(d, e), std::max(d, e));
        }
    std::sort(crossing.begin(), crossing.end());
    crossing.erase(std::unique(crossing.begin(), crossing.end()), crossing.end());
    for(const auto& de : crossing)
      if(remove_edge(de.first, de.second))
        return true;
    if(!allow_steiner || crossing.empty())
      return false;
    // Split the first crossing edge on the inner side: for the outward facet
    // (a, b, c), inner points x have orientation(a, b, c, x) NEGATIVE.
    const Index d = crossing.front().first, e = crossing.front().second;
    const bool d_inner = orient(a, b, c, d) == CGAL::NEGATIVE;
    const Index in = d_inner ? d : e, out = d_inner ? e : d;
    const double sd = std::abs(signed_volume(a, b, c, in)), se = std::abs(signed_volume(a, b, c, out));
    const double t_cross = sd / (sd + se); // crossing point from `in` toward `out`
    const double t = 0.5 * t_cross;         // halfway between `in` and the surface
    const Point_3& P = m_.points[in];
    const Point_3& Q = m_.points[out];
    const Point_3 s(CGAL::to_double(P.x()) + t * (CGAL::to_double(Q.x()) - CGAL::to_double(P.x())),
                    CGAL::to_double(P.y()) + t * (CGAL::to_double(Q.y()) - CGAL::to_double(P.y())),
                    CGAL::to_double(P.z()) + t * (CGAL::to_double(Q.z()) - CGAL::to_double(P.z())));
    if(!split_edge(in, out, s))
      return false;
    ++steiner;
    ++m_counts.steiner_points;
    return true;
  }

  /*!
   * A facet with an edge that flips cannot create: a Steiner point on the
   * inner side, off the facet's centroid by a fifth of its mean edge along
   * the inward normal, splits the cell holding it (1-4); the flips then get
   * new vertices to work with. Never on the surface.
   */
  bool insert_inner_point(Index a, Index b, Index c, int& steiner)
  {
    const Point_3 &A = m_.points[a], &B = m_.points[b], &C = m_.points[c];
    double g[3], n[3], u[3], w[3];
    const double P[3][3] = {{CGAL::to_double(A.x()), CGAL::to_double(A.y()), CGAL::to_double(A.z())},
                            {CGAL::to_double(B.x()), CGAL::to_double(B.y()), CGAL::to_double(B.z())},
                            {CGAL::to_double(C.x()), CGAL::to_double(C.y()), CGAL::to_double(C.z())}};
    double len = 0;
    for(int k = 0; k < 3; ++k)
    {
      g[k] = (P[0][k] + P[1][k] + P[2][k]) / 3;
      u[k] = P[1][k] - P[0][k];
      w[k] = P[2][k] - P[0][k];
    }
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(nn > 0))
      return false;
    for(int i = 0; i < 3; ++i)
    {
      double e = 0;
      for(int k = 0; k < 3; ++k)
        e += (P[(i + 1) % 3][k] - P[i][k]) * (P[(i + 1) % 3][k] - P[i][k]);
      len += std::sqrt(e) / 3;
    }
    // (a, b, c) is outward: the inner side is against its normal.
    const Point_3 S(g[0] - 0.2 * len * n[0] / nn, g[1] - 0.2 * len * n[1] / nn, g[2] - 0.2 * len * n[2] / nn);
    if(CGAL::orientation(A, B, C, S) != CGAL::NEGATIVE)
      return false;
    // The cell holding S, among the cells around the facet's vertices.
    for(Index v : {a, b, c})
      for(Index cell : std::vector<Index>(star(v)))
      {
        bool inside = true;
        for(int i = 0; i < 4 && inside; ++i)
        {
          Point_3 q[4] = {m_.points[m_.cells[cell][0]], m_.points[m_.cells[cell][1]], m_.points[m_.cells[cell][2]],
                          m_.points[m_.cells[cell][3]]};
          q[i] = S;
          inside = CGAL::orientation(q[0], q[1], q[2], q[3]) == CGAL::POSITIVE;
        }
        if(!inside)
          continue;
        const Index s = static_cast<Index>(m_.points.size());
        m_.points.push_back(S);
        m_kind.push_back(no_index);
        m_vcell.push_back(no_index);
        std::vector<Cell> fresh;
        for(int i = 0; i < 4; ++i)
        {
          Cell t = m_.cells[cell];
          t[i] = s;
          fresh.push_back(t);
        }
        if(!replace({cell}, fresh))
        {
          m_.points.pop_back();
          m_kind.pop_back();
          m_vcell.pop_back();
          return false;
        }
        ++steiner;
        ++m_counts.steiner_points;
        return true;
      }
    return false;
  }

  double signed_volume(Index p, Index q, Index r, Index s) const
  {
    return internal::orientation_det(m_.points[p], m_.points[q], m_.points[r], m_.points[s]);
  }

  /// Splits edge (d, e) at s: every cell around it becomes two.
  bool split_edge(Index d, Index e, const Point_3& s)
  {
    const std::vector<Index> r = ring(d, e);
    if(r.empty())
      return false;
    const Index v = static_cast<Index>(m_.points.size());
    m_.points.push_back(s);
    m_kind.push_back(no_index);
    m_vcell.push_back(no_index);
    std::vector<Cell> fresh;
    for(Index c : r)
    {
      Cell t1 = m_.cells[c], t2 = m_.cells[c];
      for(int i = 0; i < 4; ++i)
      {
        if(t1[i] == e)
          t1[i] = v;
        if(t2[i] == d)
          t2[i] = v;
      }
      fresh.push_back(t1);
      fresh.push_back(t2);
    }
    if(!replace(r, fresh))
    {
      m_.points.pop_back();
      m_kind.pop_back();
      m_vcell.pop_back();
      return false;
    }
    return true;
  }

  Working_mesh<Point_3>& m_;
  const std::unordered_set<Triple, Triple_hash>& m_surface;
  std::vector<Index>& m_kind;
  std::vector<Index> m_vcell;
  std::vector<Index> m_star;
  Recovery_counts m_counts;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_BOUNDARY_RECOVERY_H
