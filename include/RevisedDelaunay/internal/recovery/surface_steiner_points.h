// Steiner points put on the surface for a while, then taken off it again:
// the last resort of the boundary recovery (its third and fourth passes,
// which run only where the earlier ones fail; every pass with
// Revised_delaunay_options::surface_steiner_points). TetGen's -Y takes its
// segment points off the same way (Si 2015).
//
// Third pass: a piece edge (the facets are cut into pieces) that no flip,
// cavity or free point makes is split near its midpoint; a piece whose
// edges are there but which no fill makes is split at its centroid.
// Fourth pass (recover_boundary.h, conforming_refinement()): the pieces
// refined as Delaunay refinement does, the mesh kept Delaunay
// (`split_on_edge()`, `split_at_circumcentre()`).
// Once every piece is a face, each such point p is suppressed: the pieces
// around p cut its star in two sides; each side is re-filled as a cone from
// a point pushed off p into it, over the side's link and over the polygons
// p leaves in its facets, triangulated anew. For a point on its pieces'
// plane that fill exists for every small enough push (every link face is
// strictly visible from p, so from points near it, and a point pushed along
// the sum of the pieces' normals is strictly on its side of each), unless a
// near-flat cell of its star needs a push smaller than p's rounding off the
// plane: then the side grows past that cell's far face. The fourth pass
// first tries to collapse p onto a vertex of its polygons, which leaves no
// point at all. `replace()` checks every result exactly. What is not proven is that the third pass's halving
// ends with every piece a face (doc/boundary_recovery.md, "Points on the
// surface, then off it"); the fourth's refinement ends for facets without
// small angles ("Four passes").
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_SURFACE_STEINER_POINTS_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_SURFACE_STEINER_POINTS_H

#include <RevisedDelaunay/internal/recovery/insert_free_point.h>
#include <RevisedDelaunay/internal/recovery/recover_edges.h>
#include <RevisedDelaunay/internal/recovery/recovery_workspace.h>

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

template <class GT>
class Surface_steiner_points
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

public:
  /*!
   * Takes over the surface `facets` (outward) as pieces, one per facet, and
   * makes the workspace keep the pieces instead of the facets until
   * `release()`.
   */
  Surface_steiner_points(Recovery_workspace<GT>& ws, Edge_recovery<GT>& edges, const std::vector<Triple>& facets)
    : m_ws(ws), m_edges(edges)
  {
    m_by_edge.reserve(3 * facets.size() / 2 + 16);
    for(Index f = 0; f < facets.size(); ++f)
      add(facets[f], f);
    m_ws.set_hard(m_hard_faces, m_hard_edges);
  }

  /// Hands the caller's sets back to the workspace.
  void release(const Face_set& faces, const Edge_set& edges) { m_ws.set_hard(faces, edges); }

  /// The pieces alive, outward, and their ids (for `split_piece()`).
  void pieces(std::vector<Triple>& out, std::vector<Index>& ids) const
  {
    out.clear();
    ids.clear();
    for(Index id = 0; id < m_tri.size(); ++id)
      if(m_alive[id])
      {
        out.push_back(m_tri[id]);
        ids.push_back(id);
      }
  }

  std::size_t inserted() const { return m_points.size(); }
  std::size_t suppressed() const { return m_suppressed; }

  /// Splits the piece edge (u, w), which is no edge of the mesh, at a point near its midpoint.
  bool split_edge(Index u, Index w)
  {
    const auto it = m_by_edge.find(edge_key(u, w));
    if(it == m_by_edge.end() || it->second[0] == no_index || it->second[1] == no_index)
      return false;
    const std::array<Index, 2> two = it->second;
    const Point_3 &U = m_ws.point(u), &W = m_ws.point(w);
    std::vector<Index> near;
    m_edges.segment_cavity(u, w, near);
    if(near.empty())
      m_ws.star(u, near);
    if(near.empty())
      return false;
    // Off the exact midpoint, and a little off the pieces' planes, when that
    // lies on a face of the mesh (a flat face of the input often is one):
    // the point need not be on the segment, its suppression removes it.
    double n[3] = {0, 0, 0}, len = 0;
    for(Index id : two)
    {
      double c[3];
      if(m_edges.unit_normal(m_tri[id], c))
        for(int k = 0; k < 3; ++k)
          n[k] += c[k];
    }
    for(int k = 0; k < 3; ++k)
      len += (CGAL::to_double(W[k]) - CGAL::to_double(U[k])) * (CGAL::to_double(W[k]) - CGAL::to_double(U[k]));
    len = std::sqrt(len);
    Index p = no_index;
    for(double off : {0.0, 1e-7, -1e-7, 1e-5, -1e-5})
      for(double t : {0.5, 0.5 + 1.0 / 64, 0.5 - 1.0 / 64})
      {
        if(p != no_index)
          break;
        double q[3];
        for(int k = 0; k < 3; ++k)
          q[k] = CGAL::to_double(U[k]) + t * (CGAL::to_double(W[k]) - CGAL::to_double(U[k])) + off * len * n[k];
        const Point_3 P(q[0], q[1], q[2]);
        const Index c = m_edges.walk_to(P, near.front());
        if(c != no_index)
          near.push_back(c);
        if(insert_free_point(m_ws, P, near, true))
        {
          p = static_cast<Index>(m_ws.mesh().points.size() - 1);
        }
      }
    if(p == no_index)
    {
      return false;
    }
    fix(p);
    split_pieces(two, u, w, p);
    return true;
  }

  /// Whether piece edge (u, w) lies inside one facet (its two pieces share the parent).
  bool inside_facet(Index u, Index w) const
  {
    const auto it = m_by_edge.find(edge_key(u, w));
    return it != m_by_edge.end() && it->second[0] != no_index && it->second[1] != no_index &&
           m_parent[it->second[0]] == m_parent[it->second[1]];
  }

  /*!
   * A facet's pieces are any triangulation of its points: a piece edge
   * inside a facet that is no edge of the mesh is flipped to the other
   * diagonal of its two pieces when that one is an edge and the two
   * pieces' quadrilateral is convex. Returns the flips made.
   */
  std::size_t flip_to_mesh()
  {
    std::vector<std::uint64_t> inner;
    for(const auto& e : m_by_edge)
      if(e.second[0] != no_index && e.second[1] != no_index && m_parent[e.second[0]] == m_parent[e.second[1]])
        inner.push_back(e.first);
    std::sort(inner.begin(), inner.end()); // deterministic
    std::size_t flips = 0;
    for(std::uint64_t key : inner)
    {
      const auto it = m_by_edge.find(key);
      if(it == m_by_edge.end() || it->second[0] == no_index || it->second[1] == no_index)
        continue;
      const Index u = Index(key >> 32), w = Index(key & 0xFFFFFFFFu);
      if(m_ws.has_edge(u, w))
        continue;
      const std::array<Index, 2> two = it->second;
      // (u, w, x) and (w, u, y), both outward.
      const auto [x, y] = apexes(two, u, w);
      if(x == no_index || y == no_index || x == y || !m_ws.has_edge(x, y) || m_by_edge.count(edge_key(x, y)))
        continue;
      if(!convex(u, w, x, y, two[0]))
        continue;
      const Index parent = m_parent[two[0]];
      kill(two[0]);
      kill(two[1]);
      add({u, y, x}, parent);
      add({y, w, x}, parent);
      ++flips;
    }
    return flips;
  }

  /// Splits piece `id`, whose edges are there but which is no face, at its centroid.
  bool split_piece(Index id)
  {
    const Triple t = m_tri[id];
    double q[3] = {0, 0, 0};
    for(Index v : t)
      for(int k = 0; k < 3; ++k)
        q[k] += CGAL::to_double(m_ws.point(v)[k]) / 3;
    const Point_3 P(q[0], q[1], q[2]);
    std::vector<Index> near, star;
    for(Index v : t)
    {
      m_ws.star(v, star);
      near.insert(near.end(), star.begin(), star.end());
    }
    const Index p = insert_near(P, near);
    if(p == no_index)
      return false;
    kill(id);
    for(int k = 0; k < 3; ++k)
      add({t[k], t[(k + 1) % 3], p}, m_parent[id]);
    return true;
  }

  /*!
   * The conforming refinement below inserts as Delaunay does, without
   * constraints: a piece may go (a point inside its circumsphere takes it
   * away) and comes back split. `hold()` makes the workspace keep the
   * pieces again, for the suppression.
   */
  void unhold() { m_ws.set_hard(m_no_faces, m_no_edges); }
  /// Suppression tries collapse() before the pushes: on the fourth pass's
  /// meshes it takes about 40% of the points off with no free point left.
  void collapse_first() { m_collapse_first = true; }
  void hold() { m_ws.set_hard(m_hard_faces, m_hard_edges); }

  /// Whether piece edge (u, w) exists (is an edge of some alive piece).
  bool is_piece_edge(Index u, Index w) const
  {
    const auto it = m_by_edge.find(edge_key(u, w));
    return it != m_by_edge.end() && (it->second[0] != no_index || it->second[1] != no_index);
  }

  /*!
   * Conforming Delaunay refinement, a segment: splits the piece edge
   * (u, w) on itself, at its midpoint or, when exactly one end is an input
   * vertex, at the power of two (in absolute units) closest to its middle,
   * measured from that end (Ruppert's concentric shells: two segments at a
   * small angle then stop splitting each other). The point is inserted as
   * by Delaunay (`unhold()`); the pieces of the facets it lies in get the
   * Delaunay property back by flips in their plane.
   */
  bool split_on_edge(Index u, Index w)
  {
    const auto it = m_by_edge.find(edge_key(u, w));
    if(it == m_by_edge.end())
      return false;
    double len2 = 0;
    for(int k = 0; k < 3; ++k)
      len2 += (coordinate(w, k) - coordinate(u, k)) * (coordinate(w, k) - coordinate(u, k));
    const double len = std::sqrt(len2);
    if(!(len > 0))
      return false;
    Index from = u, to = w;
    double t = 0.5;
    const bool u_input = !m_ws.is_surface_steiner(u), w_input = !m_ws.is_surface_steiner(w);
    if(u_input != w_input)
    {
      if(!u_input)
        std::swap(from, to);
      t = std::ldexp(1.0, int(std::lround(std::log2(len / 2)))) / len; // within [0.35, 0.71]
    }
    double q[3];
    for(int k = 0; k < 3; ++k)
      q[k] = coordinate(from, k) + t * (coordinate(to, k) - coordinate(from, k));
    const Index p = insert_surface_point(Point_3(q[0], q[1], q[2]), from, to);
    if(p == no_index)
      return false;
    for(Index f : split_pieces(it->second, u, w, p))
      make_delaunay(f);
    return true;
  }

  /*!
   * Conforming Delaunay refinement, a piece that is no face: its
   * circumcentre is inserted in its facet, unless it lies in the diametral
   * ball of an edge on the facet's border (or, numerically, outside the
   * facet): those edges are appended to `encroached` for the caller to
   * split instead (the segments first, as in Ruppert's and Shewchuk's
   * refinement). True if a point was inserted.
   */
  bool split_at_circumcentre(Index id, std::vector<std::uint64_t>& encroached)
  {
    // An earlier split of this round may have taken the piece away, or made
    // it a face: its circumcentre could then fall next to that split's point.
    if(!m_alive[id] || m_ws.has_face(m_tri[id][0], m_tri[id][1], m_tri[id][2]))
      return false;
    const Triple t = m_tri[id];
    double c[3], n[3];
    if(!circumcentre(t[0], t[1], t[2], c, n))
      return false;
    const Index parent = m_parent[id];
    // Encroached border edges of the facet; and the piece holding c.
    const std::size_t before = encroached.size();
    Index holder = no_index;
    int on_edge = -1;
    for(Index pid : m_of_parent[parent])
    {
      if(!m_alive[pid])
        continue;
      const Triple& s = m_tri[pid];
      for(int k = 0; k < 3; ++k)
      {
        const Index x = s[k], y = s[(k + 1) % 3];
        if(inside_facet(x, y))
          continue;
        double d2 = 0, r2 = 0;
        for(int j = 0; j < 3; ++j)
        {
          const double mid = (coordinate(x, j) + coordinate(y, j)) / 2, half = (coordinate(y, j) - coordinate(x, j)) / 2;
          d2 += (c[j] - mid) * (c[j] - mid);
          r2 += half * half;
        }
        if(d2 < r2)
          encroached.push_back(edge_key(x, y));
      }
      if(holder != no_index)
        continue;
      // c in piece s: on the inner side of its three edges, seen along n.
      double w[3] = {};
      bool inside = true;
      for(int k = 0; k < 3 && inside; ++k)
      {
        const Index x = s[(k + 1) % 3], y = s[(k + 2) % 3];
        double ex[3] = {}, ec[3] = {};
        for(int j = 0; j < 3; ++j)
        {
          ex[j] = coordinate(y, j) - coordinate(x, j);
          ec[j] = c[j] - coordinate(x, j);
        }
        w[k] = n[0] * (ex[1] * ec[2] - ex[2] * ec[1]) + n[1] * (ex[2] * ec[0] - ex[0] * ec[2]) +
               n[2] * (ex[0] * ec[1] - ex[1] * ec[0]);
        inside = w[k] >= 0;
      }
      if(inside)
      {
        holder = pid;
        const double sum = w[0] + w[1] + w[2];
        for(int k = 0; k < 3; ++k)
          if(w[k] <= 1e-9 * sum)
            on_edge = k; // c on the edge opposite corner k
      }
    }
    if(encroached.size() > before)
      return false;
    if(holder == no_index)
    {
      // Outside the facet, by rounding: its longest border edge instead.
      int longest = 0;
      double best = -1;
      for(int k = 0; k < 3; ++k)
      {
        double d2 = 0;
        for(int j = 0; j < 3; ++j)
          d2 += (coordinate(t[(k + 1) % 3], j) - coordinate(t[k], j)) * (coordinate(t[(k + 1) % 3], j) - coordinate(t[k], j));
        if(d2 > best)
        {
          best = d2;
          longest = k;
        }
      }
      encroached.push_back(edge_key(t[longest], t[(longest + 1) % 3]));
      return false;
    }
    if(on_edge >= 0)
    {
      const Triple& s = m_tri[holder];
      return split_on_edge(s[(on_edge + 1) % 3], s[(on_edge + 2) % 3]);
    }
    const Triple s = m_tri[holder];
    const Index p = insert_surface_point(Point_3(c[0], c[1], c[2]), s[0], s[1]);
    if(p == no_index)
      return false;
    kill(holder);
    for(int k = 0; k < 3; ++k)
      add({s[k], s[(k + 1) % 3], p}, parent);
    make_delaunay(parent);
    return true;
  }

  /// Suppresses every point put on the surface that can be (latest first,
  /// then again while that makes progress, at most 4 times); returns how
  /// many are left.
  std::size_t suppress_all()
  {
    for(int pass = 0, progress = 1; progress && pass < 4; ++pass)
    {
      progress = 0;
      for(auto it = m_points.rbegin(); it != m_points.rend(); ++it)
        if(m_ws.is_surface_steiner(*it) && suppress(*it))
        {
          ++m_suppressed;
          progress = 1;
        }
    }
    return abandon();
  }

  /// Leaves every point still on the surface there, as a Steiner point for
  /// everything downstream (its facets are missing, and the run says so);
  /// returns how many.
  std::size_t abandon()
  {
    std::size_t left = 0;
    for(Index p : m_points)
      if(m_ws.is_surface_steiner(p))
      {
        m_ws.set_surface_steiner(p, false);
        ++left;
      }
    return left;
  }

private:
  void fix(Index p)
  {
    m_ws.set_surface_steiner(p, true);
    m_points.push_back(p);
    --m_ws.counts().steiner_points; // counted apart, as a surface point
  }

  void add(const Triple& t, Index parent)
  {
    const Index id = static_cast<Index>(m_tri.size());
    m_tri.push_back(t);
    m_parent.push_back(parent);
    m_alive.push_back(1);
    m_of_parent[parent].push_back(id);
    m_hard_faces.insert(sorted_triple(t[0], t[1], t[2]));
    for(int k = 0; k < 3; ++k)
    {
      const std::uint64_t e = edge_key(t[k], t[(k + 1) % 3]);
      auto& slot = m_by_edge.emplace(e, std::array<Index, 2>{no_index, no_index}).first->second;
      (slot[0] == no_index ? slot[0] : slot[1]) = id;
      m_hard_edges.insert(e);
      if(m_ws.is_surface_steiner(t[k]))
        m_around[t[k]].push_back(id);
    }
  }

  void kill(Index id)
  {
    m_alive[id] = 0;
    // Only the living pieces stay listed (in order): a facet refined many
    // times would otherwise make every scan of its pieces quadratic.
    auto& own = m_of_parent[m_parent[id]];
    const auto at = std::find(own.begin(), own.end(), id);
    if(at != own.end())
      own.erase(at);
    const Triple& t = m_tri[id];
    m_hard_faces.erase(sorted_triple(t[0], t[1], t[2]));
    for(int k = 0; k < 3; ++k)
    {
      const std::uint64_t e = edge_key(t[k], t[(k + 1) % 3]);
      auto it = m_by_edge.find(e);
      if(it == m_by_edge.end())
        continue;
      for(Index& s : it->second)
        if(s == id)
          s = no_index;
      if(it->second[0] == no_index && it->second[1] == no_index)
      {
        m_by_edge.erase(it);
        m_hard_edges.erase(e);
      }
    }
  }

  double coordinate(Index v, int k) const { return CGAL::to_double(m_ws.point(v)[k]); }

  double squared_distance(Index a, Index b) const
  {
    double d2 = 0;
    for(int k = 0; k < 3; ++k)
      d2 += (coordinate(a, k) - coordinate(b, k)) * (coordinate(a, k) - coordinate(b, k));
    return d2;
  }

  // Inserts P, a point of the surface near the vertices u and w, by a
  // Bowyer-Watson cavity (on a face of the mesh too); returns its index,
  // marked as a surface point, or no_index.
  Index insert_surface_point(const Point_3& P, Index u, Index w)
  {
    std::vector<Index> near;
    m_edges.segment_cavity(u, w, near);
    if(near.empty())
      m_ws.star(u, near);
    return insert_near(P, near);
  }

  // The apexes x and y of the pieces `two`, (u, w, x) and (w, u, y)
  // (no_index where there is none).
  std::pair<Index, Index> apexes(const std::array<Index, 2>& two, Index u, Index w) const
  {
    Index x = no_index, y = no_index;
    for(Index id : two)
    {
      const Triple& t = m_tri[id];
      for(int k = 0; k < 3; ++k)
        if(t[k] == u && t[(k + 1) % 3] == w)
          x = t[(k + 2) % 3];
        else if(t[k] == w && t[(k + 1) % 3] == u)
          y = t[(k + 2) % 3];
    }
    return {x, y};
  }

  // The pieces `two` on edge (u, w) (no_index: none) each split in two at
  // p, a point on that edge; returns their facets.
  std::vector<Index> split_pieces(const std::array<Index, 2> two, Index u, Index w, Index p)
  {
    std::vector<Index> parents;
    for(Index id : two)
    {
      if(id == no_index)
        continue;
      const Triple t = m_tri[id];
      int k = 0;
      while(!((t[k] == u && t[(k + 1) % 3] == w) || (t[k] == w && t[(k + 1) % 3] == u)))
        ++k;
      const Index a = t[k], b = t[(k + 1) % 3], x = t[(k + 2) % 3];
      kill(id);
      add({a, p, x}, m_parent[id]);
      add({p, b, x}, m_parent[id]);
      parents.push_back(m_parent[id]);
    }
    return parents;
  }

  // Inserts P from the cells `near` (and the cell a walk from them reaches)
  // and marks it a surface point; its index, or no_index.
  Index insert_near(const Point_3& P, std::vector<Index>& near)
  {
    if(near.empty())
      return no_index;
    const Index c = m_edges.walk_to(P, near.front());
    if(c != no_index)
      near.push_back(c);
    if(!insert_free_point(m_ws, P, near, true))
      return no_index;
    const Index p = static_cast<Index>(m_ws.mesh().points.size() - 1);
    fix(p);
    return p;
  }

  // The pieces of facet f made Delaunay in its plane: an inner edge whose
  // far vertex lies inside the other piece's circumcircle (by a relative
  // margin, so that cocircular pieces do not flip back and forth) is
  // flipped when the two pieces make a convex quadrilateral. Lawson's flips
  // end (each raises the smallest angle); a guard bounds them anyway.
  void make_delaunay(Index f)
  {
    std::vector<std::uint64_t> todo;
    for(Index id : m_of_parent[f])
      if(m_alive[id])
        for(int k = 0; k < 3; ++k)
          todo.push_back(edge_key(m_tri[id][k], m_tri[id][(k + 1) % 3]));
    std::size_t guard = 16 * todo.size() + 64;
    while(!todo.empty() && guard-- > 0)
    {
      const std::uint64_t key = todo.back();
      todo.pop_back();
      const auto it = m_by_edge.find(key);
      if(it == m_by_edge.end() || it->second[0] == no_index || it->second[1] == no_index ||
         m_parent[it->second[0]] != f || m_parent[it->second[1]] != f)
        continue;
      const Index u = Index(key >> 32), w = Index(key & 0xFFFFFFFFu);
      const auto [x, y] = apexes(it->second, u, w);
      if(x == no_index || y == no_index || x == y || m_by_edge.count(edge_key(x, y)))
        continue;
      if(!in_circumcircle(u, w, x, y) || !convex(u, w, x, y, it->second[0]))
        continue;
      const std::array<Index, 2> two = it->second;
      kill(two[0]);
      kill(two[1]);
      add({u, y, x}, f);
      add({y, w, x}, f);
      for(const auto& e : {edge_key(u, y), edge_key(y, w), edge_key(w, x), edge_key(x, u)})
        todo.push_back(e);
    }
  }

  // Whether y lies inside the circumcircle of (u, w, x) (doubles, by a relative margin).
  bool in_circumcircle(Index u, Index w, Index x, Index y) const
  {
    double c[3], n[3], r2 = 0;
    if(!circumcentre(u, w, x, c, n, &r2))
      return true; // a flat piece: flipping it away can only help
    double d2 = 0;
    for(int k = 0; k < 3; ++k)
    {
      const double d = coordinate(y, k) - c[k];
      d2 += d * d;
    }
    return d2 < r2 * (1 - 1e-9);
  }

  // The circumcentre c of the triangle (u, w, x) and its (unnormalized)
  // normal n, in doubles: c = u + ((l1 e2 - l2 e1) x n) / (2 |n|^2), with
  // e1 = w - u, e2 = x - u and l1, l2 their squared lengths; the squared
  // radius in `r2` if asked. Doubles are enough: c is a candidate that the
  // exact insertion then checks. False for a flat triangle.
  bool circumcentre(Index u, Index w, Index x, double c[3], double n[3], double* r2 = nullptr) const
  {
    double a[3] = {}, e1[3] = {}, e2[3] = {};
    for(int k = 0; k < 3; ++k)
    {
      a[k] = coordinate(u, k);
      e1[k] = coordinate(w, k) - a[k];
      e2[k] = coordinate(x, k) - a[k];
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if(!(nn > 0))
      return false;
    const double l1 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2], l2 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
    const double v[3] = {l1 * e2[0] - l2 * e1[0], l1 * e2[1] - l2 * e1[1], l1 * e2[2] - l2 * e1[2]};
    const double r[3] = {v[1] * n[2] - v[2] * n[1], v[2] * n[0] - v[0] * n[2], v[0] * n[1] - v[1] * n[0]};
    for(int k = 0; k < 3; ++k)
    {
      const double rk = r[k] / (2 * nn);
      c[k] = a[k] + rk;
      if(r2)
        *r2 += rk * rk;
    }
    return true;
  }

  // Whether the triangle (a, b, c) is flat to rounding: twice its area
  // under a billionth of its longest edge squared. A point split off an
  // edge of a facet is only rounded onto it, so exact orientations call
  // the triangle it makes with that edge's ends a proper one.
  bool nearly_flat(Index a, Index b, Index c) const
  {
    double e1[3] = {}, e2[3] = {}, e3[3] = {};
    for(int k = 0; k < 3; ++k)
    {
      e1[k] = coordinate(b, k) - coordinate(a, k);
      e2[k] = coordinate(c, k) - coordinate(a, k);
      e3[k] = coordinate(c, k) - coordinate(b, k);
    }
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    auto sq = [](const double* v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; };
    const double longest = std::max({sq(e1), sq(e2), sq(e3)});
    return !(std::sqrt(sq(n)) > 1e-9 * longest);
  }

  // Whether the pieces (u, w, x) and (w, u, y) make a convex quadrilateral:
  // u and w on either side of (x, y), x and y on either side of (u, w), seen
  // along the normal of piece `id` (exact orientations with a point N off
  // their plane), and neither new piece is nearly flat: a flip to one would
  // leave a point on a facet's edge with a polygon of two vertices, which
  // no suppression can take off (anchor rotate3 at g = 20, session 25).
  bool convex(Index u, Index w, Index x, Index y, Index id) const
  {
    if(nearly_flat(u, y, x) || nearly_flat(y, w, x))
      return false;
    double n[3], g[3];
    if(!m_edges.unit_normal(m_tri[id], n))
      return false;
    double len = 0;
    for(int k = 0; k < 3; ++k)
    {
      g[k] = (coordinate(u, k) + coordinate(w, k)) / 2;
      len = std::max(len, std::abs(coordinate(u, k) - coordinate(w, k)));
    }
    const Point_3 N(g[0] + len * n[0], g[1] + len * n[1], g[2] + len * n[2]);
    const auto& P = m_ws.mesh().points;
    const CGAL::Orientation ou = m_ws.orient(P[x], P[y], N, P[u]), ow = m_ws.orient(P[x], P[y], N, P[w]);
    const CGAL::Orientation ox = m_ws.orient(P[u], P[w], N, P[x]), oy = m_ws.orient(P[u], P[w], N, P[y]);
    return !(ou == CGAL::ZERO || ow == CGAL::ZERO || ou == ow || ox == CGAL::ZERO || oy == CGAL::ZERO || ox == oy);
  }

  // Volume over the cube of the RMS edge length, of the cell (a, b, c, d)
  // made of points `P` (double).
  static double shape(const std::array<const Point_3*, 4>& P)
  {
    double x[4][3];
    for(int i = 0; i < 4; ++i)
      for(int k = 0; k < 3; ++k)
        x[i][k] = CGAL::to_double((*P[i])[k]);
    double e2 = 0;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        for(int k = 0; k < 3; ++k)
          e2 += (x[i][k] - x[j][k]) * (x[i][k] - x[j][k]);
    double d[3][3];
    for(int i = 0; i < 3; ++i)
      for(int k = 0; k < 3; ++k)
        d[i][k] = x[i + 1][k] - x[0][k];
    const double vol = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
                       d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
                       d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
    const double rms = std::sqrt(e2 / 6);
    return std::max(vol / (rms * rms * rms), std::numeric_limits<double>::min());
  }

  /*!
   * Triangulates the polygon r[0..n-1] (outward order, closed by r[n-1] ->
   * r[0]) so that each triangle makes a positive cell with `out` over it
   * and with `in` under it; the best worst shape wins (dynamic programming
   * over the chains). Appends both cells of each triangle to `fresh`, and
   * the triangles to `tris`.
   */
  bool triangulate(const std::vector<Index>& r, Index out, Index in, std::vector<Cell>& fresh,
                   std::vector<Triple>& tris) const
  {
    const int n = int(r.size());
    if(n < 3)
      return false;
    const double none = -std::numeric_limits<double>::infinity();
    std::vector<double> best(std::size_t(n * n), none);
    std::vector<int> split(std::size_t(n * n), -1);
    auto at = [n](int i, int j) { return std::size_t(i * n + j); };
    for(int i = 0; i + 1 < n; ++i)
      best[at(i, i + 1)] = std::numeric_limits<double>::infinity();
    const auto& P = m_ws.mesh().points;
    for(int len = 2; len < n; ++len)
      for(int i = 0; i + len < n; ++i)
      {
        const int j = i + len;
        for(int k = i + 1; k < j; ++k)
        {
          const double s = std::min(best[at(i, k)], best[at(k, j)]);
          if(!(s > best[at(i, j)]))
            continue;
          if(m_ws.orient(r[i], r[k], r[j], out) != CGAL::POSITIVE ||
             m_ws.orient(r[i], r[j], r[k], in) != CGAL::POSITIVE)
            continue;
          const double t = std::min(shape({&P[r[i]], &P[r[k]], &P[r[j]], &P[out]}),
                                    shape({&P[r[i]], &P[r[j]], &P[r[k]], &P[in]}));
          if(std::min(s, t) > best[at(i, j)])
          {
            best[at(i, j)] = std::min(s, t);
            split[at(i, j)] = k;
          }
        }
      }
    if(!(best[at(0, n - 1)] > 0))
      return false;
    std::vector<std::array<int, 2>> chains{{0, n - 1}};
    while(!chains.empty())
    {
      const auto ch = chains.back();
      chains.pop_back();
      if(ch[1] - ch[0] < 2)
        continue;
      const int k = split[at(ch[0], ch[1])];
      fresh.push_back(Cell{r[ch[0]], r[k], r[ch[1]], out});
      fresh.push_back(Cell{r[ch[0]], r[ch[1]], r[k], in});
      tris.push_back(Triple{r[ch[0]], r[k], r[ch[1]]});
      chains.push_back({ch[0], k});
      chains.push_back({k, ch[1]});
    }
    return true;
  }

  // Takes surface point p off the surface (see the top of the file).
  bool suppress(Index p)
  {
    const auto& m = m_ws.mesh();
    // The pieces around p, each a face, rotated to (p, x, y).
    std::vector<Index> ids;
    {
      const auto it = m_around.find(p);
      if(it == m_around.end())
        return false;
      for(Index id : it->second)
        if(m_alive[id] && std::find(ids.begin(), ids.end(), id) == ids.end())
          ids.push_back(id);
    }
    if(ids.size() < 3)
      return false;
    std::vector<Triple> fan;
    Face_set separators;
    for(Index id : ids)
    {
      Triple t = m_tri[id];
      while(t[0] != p)
        t = Triple{t[1], t[2], t[0]};
      if(!m_ws.has_face(t[0], t[1], t[2]))
        return false;
      fan.push_back(t);
      separators.insert(sorted_triple(t[0], t[1], t[2]));
    }
    // The star's two sides, apart across the pieces.
    std::vector<Index> star;
    m_ws.star(p, star);
    std::unordered_map<Index, int> side;
    for(Index c : star)
      side.emplace(c, -1);
    int sides = 0;
    for(Index s : star)
    {
      if(side[s] >= 0)
        continue;
      std::vector<Index> stack{s};
      side[s] = sides;
      while(!stack.empty())
      {
        const Index c = stack.back();
        stack.pop_back();
        for(int i = 0; i < 4; ++i)
        {
          const Index nb = m.neighbors[c][i];
          if(m.cells[c][i] == p || nb == no_index)
            continue;
          auto it = side.find(nb);
          if(it == side.end() || it->second >= 0 || separators.count(m.face(c, i)))
            continue;
          it->second = sides;
          stack.push_back(nb);
        }
      }
      ++sides;
    }
    if(sides != 2)
      return false;
    // Which side is outside the pieces: the apex of a cell on a piece lies
    // over it (outward) or under it.
    int out_side = -1;
    for(const Triple& t : fan)
      for(Index c : star)
      {
        if(m.index_of(c, t[1]) < 0 || m.index_of(c, t[2]) < 0)
          continue;
        Index apex = no_index;
        for(Index v : m.cells[c])
          if(v != t[0] && v != t[1] && v != t[2])
            apex = v;
        const int s = m_ws.orient(t[0], t[1], t[2], apex) == CGAL::POSITIVE ? side[c] : 1 - side[c];
        if(out_side >= 0 && s != out_side)
          return false; // the pieces do not agree: not a surface around p
        out_side = s;
      }
    if(out_side < 0)
      return false;
    // The push: along the sum of the pieces' outward unit normals.
    double n[3] = {0, 0, 0};
    double reach = std::numeric_limits<double>::infinity();
    for(const Triple& t : fan)
    {
      double c[3];
      if(m_edges.unit_normal(t, c))
        for(int k = 0; k < 3; ++k)
          n[k] += c[k];
      for(Index x : {t[1], t[2]})
        reach = std::min(reach, std::sqrt(squared_distance(x, p)));
    }
    const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(nl > 0) || !(reach > 0) || !std::isfinite(reach))
      return false;
    // The polygons p leaves in its facets: the pieces' far edges (x -> y)
    // of each facet, chained in outward order.
    std::unordered_map<Index, std::vector<std::array<Index, 2>>> by_parent;
    std::vector<Index> parents;
    for(std::size_t k = 0; k < fan.size(); ++k)
    {
      const Index f = m_parent[ids[k]];
      if(!by_parent.count(f))
        parents.push_back(f);
      by_parent[f].push_back({fan[k][1], fan[k][2]});
    }
    std::vector<std::vector<Index>> polygons;
    for(Index f : parents)
    {
      const auto& links = by_parent[f];
      std::unordered_map<Index, Index> next;
      std::unordered_set<Index> heads;
      for(const auto& e : links)
      {
        if(!next.emplace(e[0], e[1]).second)
          return false;
        heads.insert(e[1]);
      }
      Index start = links.front()[0];
      for(const auto& e : links)
        if(!heads.count(e[0]))
          start = e[0]; // an open chain (p on the facet's edge) starts where nothing ends
      std::vector<Index> r{start};
      for(std::size_t guard = 0; guard < links.size(); ++guard)
      {
        const auto it = next.find(r.back());
        if(it == next.end())
          break;
        if(it->second == start)
          break; // closed (p inside the facet)
        r.push_back(it->second);
      }
      if(r.size() != links.size() + 1 && r.size() != links.size())
        return false;
      polygons.push_back(r);
    }
    if(polygons.size() > 2)
      return false;

    // Take p off the surface for the try; put it back if no push works.
    std::vector<std::uint64_t> spokes;
    for(const Triple& t : fan)
      for(Index x : {t[1], t[2]})
        spokes.push_back(edge_key(p, x));
    std::sort(spokes.begin(), spokes.end());
    spokes.erase(std::unique(spokes.begin(), spokes.end()), spokes.end());
    for(const Triple& t : fan)
      m_hard_faces.erase(sorted_triple(t[0], t[1], t[2]));
    for(std::uint64_t e : spokes)
      m_hard_edges.erase(e);
    m_ws.set_surface_steiner(p, false);

    // The fourth pass's many points: a collapse adds none where it works.
    if(m_collapse_first && collapse(p, star, fan, ids, polygons))
      return true;
    bool done = false;
    std::vector<Triple> tris;
    // Every push with p's star alone first (a point it takes off is then
    // where it always was), then again letting the sides grow (below).
    for(int attempt = 0; attempt < 2 && !done; ++attempt)
    for(int halving = 1; halving <= 40 && !done; ++halving)
    {
      const int growth_rounds = attempt == 0 ? 0 : 32;
      const double delta = reach * std::ldexp(1.0, -halving);
      double qo[3], qi[3];
      for(int k = 0; k < 3; ++k)
      {
        qo[k] = coordinate(p, k) + delta * n[k] / nl;
        qi[k] = coordinate(p, k) - delta * n[k] / nl;
      }
      const Index out = m_ws.add_point(Point_3(qo[0], qo[1], qo[2]));
      const Index in = m_ws.add_point(Point_3(qi[0], qi[1], qi[2]));
      // Each side is re-filled as a cone from its pushed point over the
      // side's boundary. Where a cone cell is not positive (p lies almost in
      // the plane of a link face: a near-flat cell of its star, common on
      // the flat faces of CAD parts, blocks every push larger than p's
      // distance to that plane), the cell beyond that face joins the side,
      // up to `growth_rounds` times, so that the face is no longer on its
      // boundary.
      // The star and its sides as they are, copied only once a side grows.
      std::vector<Index> grown_cells;
      std::unordered_map<Index, int> grown_region;
      const std::vector<Index>* cells_of = &star;
      const std::unordered_map<Index, int>* region_of = &side;
      std::vector<Cell> fresh;
      bool ok = false;
      for(int growth = 0; growth <= growth_rounds; ++growth)
      {
        fresh.clear();
        std::vector<std::pair<Index, int>> grow;
        bool blocked = false;
        const std::vector<Index>& cells = *cells_of;
        const std::unordered_map<Index, int>& region = *region_of;
        for(Index c : cells)
        {
          const int sd = region.at(c);
          for(int i = 0; i < 4 && !blocked; ++i)
          {
            const Index nb = m.neighbors[c][i];
            const Triple f = m.face(c, i);
            if(separators.count(f))
              continue; // the polygons' triangles replace it
            if(nb != no_index)
            {
              const auto it = region.find(nb);
              if(it != region.end())
              {
                blocked = it->second != sd; // the sides meet off the pieces
                continue;
              }
            }
            Cell t = m.cells[c];
            t[i] = sd == out_side ? out : in;
            if(m_ws.orient(t[0], t[1], t[2], t[3]) != CGAL::POSITIVE)
            {
              if(nb == no_index || m_ws.is_hard_face(f))
                blocked = true;
              else
                grow.emplace_back(nb, sd);
            }
            fresh.push_back(t);
          }
        }
        if(blocked)
          break;
        if(grow.empty())
        {
          ok = attempt == 0 || growth > 0; // else attempt 0 made this very try
          break;
        }
        if(cells.size() > 8 * star.size() || growth == growth_rounds)
          break; // grown far from p: that push will not do
        if(cells_of == &star)
        {
          grown_cells = star;
          grown_region = side;
          cells_of = &grown_cells;
          region_of = &grown_region;
        }
        for(const auto& g : grow)
          if(grown_region.emplace(g.first, g.second).second)
            grown_cells.push_back(g.first);
      }
      tris.clear();
      for(const auto& r : polygons)
        ok = ok && triangulate(r, out, in, fresh, tris);
      if(ok && m_ws.replace(*cells_of, fresh))
      {
        done = true;
        m_ws.counts().steiner_points += 2;
        --m_ws.counts().free_points_dropped; // p, which is no free point
        break;
      }
      m_ws.remove_last_point();
      m_ws.remove_last_point();
    }
    if(!done)
    {
      for(const Triple& t : fan)
        m_hard_faces.insert(sorted_triple(t[0], t[1], t[2]));
      for(std::uint64_t e : spokes)
        m_hard_edges.insert(e);
      m_ws.set_surface_steiner(p, true);
      return false;
    }
    // The facets' new pieces, each triangle in the parent whose polygon it tiles.
    std::size_t next_tri = 0;
    std::vector<Index> tri_parent;
    for(std::size_t k = 0; k < polygons.size(); ++k)
      for(std::size_t j = 0; j + 2 < polygons[k].size(); ++j)
        tri_parent.push_back(parents[k]);
    for(Index id : ids)
      kill(id);
    for(const Triple& t : tris)
      add(t, tri_parent[next_tri++]);
    return true;
  }

  // p (already off the hard sets) collapses onto x, a vertex of every
  // polygon it leaves, nearest first: its star's cells with p replaced by
  // x, those with x gone, checked exactly by replace() (so the link
  // condition too); p's pieces become x's fan over the polygons. It adds
  // no point, where a push adds two.
  bool collapse(Index p, const std::vector<Index>& star, const std::vector<Triple>& fan, const std::vector<Index>& ids,
                const std::vector<std::vector<Index>>& polygons)
  {
    const auto& m = m_ws.mesh();
    std::vector<std::pair<double, Index>> targets;
    for(Index x : polygons.front())
    {
      bool everywhere = true;
      for(const auto& r : polygons)
        everywhere = everywhere && std::find(r.begin(), r.end(), x) != r.end();
      if(!everywhere)
        continue;
      targets.emplace_back(squared_distance(x, p), x);
    }
    std::sort(targets.begin(), targets.end());
    std::vector<Cell> fresh;
    for(const auto& target : targets)
    {
      const Index x = target.second;
      // x's fan must be proper pieces: a flat one (x on a line with a point
      // split off a facet's edge) is a face by rounding only, and its point
      // could never be taken off again (anchor rotate3 at g = 20).
      bool flat = false;
      for(const Triple& t : fan)
        flat = flat || (t[1] != x && t[2] != x && nearly_flat(x, t[1], t[2]));
      if(flat)
        continue;
      fresh.clear();
      for(Index c : star)
      {
        Cell t = m.cells[c];
        if(std::find(t.begin(), t.end(), x) != t.end())
          continue;
        for(Index& v : t)
          if(v == p)
            v = x;
        fresh.push_back(t);
      }
      if(!m_ws.replace(star, fresh))
        continue;
      --m_ws.counts().free_points_dropped; // p, which is no free point
      for(Index id : ids)
        kill(id); // a dead piece keeps its parent
      for(std::size_t k = 0; k < fan.size(); ++k)
        if(fan[k][1] != x && fan[k][2] != x)
          add({x, fan[k][1], fan[k][2]}, m_parent[ids[k]]);
      return true;
    }
    return false;
  }

  Recovery_workspace<GT>& m_ws;
  Edge_recovery<GT>& m_edges;
  std::vector<Triple> m_tri;
  std::vector<Index> m_parent;
  std::vector<char> m_alive;
  std::unordered_map<std::uint64_t, std::array<Index, 2>> m_by_edge;
  std::unordered_map<Index, std::vector<Index>> m_around; // surface point -> pieces
  std::unordered_map<Index, std::vector<Index>> m_of_parent; // facet -> its living pieces
  const Face_set m_no_faces;                                 // held while the refinement runs
  const Edge_set m_no_edges;
  std::vector<Index> m_points;                            // surface points, in order
  std::size_t m_suppressed = 0;
  bool m_collapse_first = false;
  Face_set m_hard_faces;
  Edge_set m_hard_edges;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_SURFACE_STEINER_POINTS_H
