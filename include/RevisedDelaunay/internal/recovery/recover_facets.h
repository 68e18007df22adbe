// Recovery of missing surface facets, the second half of the boundary
// recovery: flips that remove the edges crossing a facet, then patch
// cavities (the cells meeting a patch of missing facets, re-tetrahedralized
// on each side of it, as in Si and Gärtner 2005), with free Steiner points
// where a side cannot be filled without one (the Schönhardt case).
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_FACETS_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_FACETS_H

#include <RevisedDelaunay/internal/recovery/cavity_fill.h>
#include <RevisedDelaunay/internal/recovery/insert_free_point.h>
#include <RevisedDelaunay/internal/recovery/recovery_workspace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

template <class GT>
class Facet_recovery
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

public:
  explicit Facet_recovery(Recovery_workspace<GT>& ws) : m_ws(ws), m_fill(ws) {}

  /// Vertices of missing facets (outside the patch being recovered): the
  /// outer side of a patch is never left empty where one of them is.
  std::vector<char>* busy_vertices = nullptr;

  /*!
   * Flips that remove the edges crossing the facet (a, b, c), whose three
   * edges are present: a crossing edge is one of the cells around the
   * facet's edges (a cell around (a, b) that the facet enters has it as its
   * opposite edge). At most `budget` removals.
   */
  bool by_flips(Index a, Index b, Index c, std::size_t budget)
  {
    const auto& m = m_ws.mesh();
    std::vector<Index> around;
    std::vector<std::pair<Index, Index>> crossing;
    for(std::size_t step = 0; step < budget; ++step)
    {
      if(m_ws.has_face(a, b, c))
        return true;
      crossing.clear();
      const Index ends[3][2] = {{a, b}, {b, c}, {c, a}};
      for(const auto& e : ends)
      {
        m_ws.edge_cells(e[0], e[1], around);
        for(Index t : around)
          for(int i = 0; i < 4; ++i)
            for(int j = i + 1; j < 4; ++j)
            {
              const Index d = m.cells[t][i], f = m.cells[t][j];
              if(m_ws.segment_crosses_triangle(d, f, a, b, c))
                crossing.emplace_back(std::min(d, f), std::max(d, f));
            }
      }
      std::sort(crossing.begin(), crossing.end());
      crossing.erase(std::unique(crossing.begin(), crossing.end()), crossing.end());
      bool progress = false;
      for(const auto& de : crossing)
        if((progress = m_ws.remove_edge(de.first, de.second)))
          break;
      if(!progress)
        return false;
    }
    return m_ws.has_face(a, b, c);
  }

  /*!
   * Recovers a patch of missing facets (outward, joined by missing edges)
   * at once: the cells meeting the patch form a cavity that the patch cuts
   * in two; each side is re-filled as a cone from one of its vertices or
   * from a free point of its kernel. The inner side grows into the inside
   * while it is not star-shaped; the outer side, which the cut drops, may
   * be left empty where no other missing facet is. False, the mesh
   * untouched, when that does not work.
   */
  bool recover_patch(const std::vector<Triple>& missing, int growth_rounds)
  {
    std::vector<Triple> patch = missing;
    std::vector<Index> cavity;
    if(!patch_cavity(patch, cavity))
      return false;
    std::vector<Cell> faces, below, above;
    Face_set open;
    std::vector<Cell> fresh;
    std::vector<Point_3> added;
    const auto& m = m_ws.mesh();
    std::vector<Index> comp;
    Index upper = 0;
    std::unordered_set<std::uint64_t> separators;
    for(int growth = 0;; ++growth)
    {
      faces.clear();
      below.clear();
      above.clear();
      open.clear();
      fresh.clear();
      added.clear();
      m_ws.new_visit();
      for(Index c : cavity)
        m_ws.mark(c);
      absorb_inner_facets(cavity, patch);
      std::unordered_set<Index> on_boundary;
      m_ws.new_visit();
      for(Index c : cavity)
        m_ws.mark(c);
      for(Index c : cavity)
        for(int i = 0; i < 4; ++i)
        {
          const Index nb = m.neighbors[c][i];
          if(nb != no_index && m_ws.marked(nb))
            continue;
          const Cell f{m.cells[c][outward_facet[i][0]], m.cells[c][outward_facet[i][1]],
                       m.cells[c][outward_facet[i][2]], nb};
          faces.push_back(f);
          on_boundary.insert({f[0], f[1], f[2]});
        }
      for(Index c : cavity)
        for(Index v : m.cells[c])
          if(!on_boundary.count(v) && !m_ws.is_free(v))
            return false; // a fixed vertex inside: it would be lost
      // Only the patch's border (edges of one patch facet) separates.
      std::unordered_map<std::uint64_t, int> edge_uses;
      std::unordered_set<Index> patch_vertices;
      for(const Triple& t : patch)
        for(int k = 0; k < 3; ++k)
        {
          patch_vertices.insert(t[k]);
          ++edge_uses[edge_key(t[k], t[(k + 1) % 3])];
        }
      separators.clear();
      for(const Triple& t : patch)
        for(int k = 0; k < 3; ++k)
          if(edge_uses[edge_key(t[k], t[(k + 1) % 3])] == 1 && m_ws.has_edge(t[k], t[(k + 1) % 3]))
            separators.insert(edge_key(t[k], t[(k + 1) % 3]));
      comp = boundary_components(faces, separators);
      Index ncomp = 0;
      for(Index k : comp)
        ncomp = std::max(ncomp, k + 1);
      if(ncomp != 2)
        return false;
      if(!upper_component(cavity, patch, patch_vertices, faces, comp, upper))
        return false;
      for(std::size_t k = 0; k < faces.size(); ++k)
        (comp[k] == upper ? above : below).push_back(Cell{faces[k][0], faces[k][1], faces[k][2], no_index});
      for(const Triple& t : patch)
      {
        below.push_back(Cell{t[0], t[1], t[2], no_index});
        above.push_back(Cell{t[0], t[2], t[1], no_index});
        open.insert(sorted_triple(t[0], t[1], t[2]));
      }
      if(fill_star_shaped(below, fresh, added) || delaunay_side(below, fresh))
        break;
      if(growth >= growth_rounds)
        return false;
      // The inner side grows by the cells beyond it; cells on the patch's
      // border stay out (with every cell around a border edge inside, the
      // two sides would merge), and so do cells across surface facets.
      const std::size_t before = cavity.size();
      std::unordered_set<Index> in_cavity(cavity.begin(), cavity.end());
      for(std::size_t k = 0; k < faces.size(); ++k)
      {
        const Cell& f = faces[k];
        if(comp[k] != upper && f[3] != no_index && !in_cavity.count(f[3]) &&
           !m_ws.is_hard_face(sorted_triple(f[0], f[1], f[2])) && !holds_separator(f[3], separators))
        {
          in_cavity.insert(f[3]);
          cavity.push_back(f[3]);
        }
      }
      if(cavity.size() == before)
        return false;
    }
    const std::size_t inner_steiner = added.size();
    bool left_empty = false;
    if(!fill_star_shaped(above, fresh, added) && !delaunay_side(above, fresh))
    {
      // The outer side stays empty, if no other missing facet reaches it.
      for(const Cell& f : above)
        for(int j = 0; j < 3; ++j)
          if(busy_vertices && (*busy_vertices)[f[j]] && !is_patch_vertex(patch, f[j]))
            return false;
      for(const Cell& f : above)
        open.insert(sorted_triple(f[0], f[1], f[2]));
      left_empty = true;
    }
    // Steiner points got provisional indices past the end (fill_star_shaped).
    const std::size_t first_new = m.points.size();
    for(const Point_3& p : added)
      m_ws.add_point(p);
    if(!m_ws.replace(cavity, fresh, &open))
    {
      while(m_ws.mesh().points.size() > first_new)
        m_ws.remove_last_point();
      return false;
    }
    m_ws.counts().steiner_points += added.size();
    m_ws.counts().outer_regions_left_empty += left_empty;
    ++m_ws.counts().cavities;
    m_ws.counts().cavity_cells += cavity.size();
    (void)inner_steiner;
    return true;
  }

  /*!
   * A free Steiner point off the outward facet (a, b, c), a fifth of its
   * mean edge over or under its centroid, inserted by a Bowyer-Watson
   * cavity (insert_free_point.h). It gives the flips and the cavities room.
   */
  bool add_inner_point(Index a, Index b, Index c)
  {
    const auto& m = m_ws.mesh();
    const Point_3 &A = m.points[a], &B = m.points[b], &C = m.points[c];
    double P[3][3] = {{CGAL::to_double(A.x()), CGAL::to_double(A.y()), CGAL::to_double(A.z())},
                      {CGAL::to_double(B.x()), CGAL::to_double(B.y()), CGAL::to_double(B.z())},
                      {CGAL::to_double(C.x()), CGAL::to_double(C.y()), CGAL::to_double(C.z())}};
    double g[3], u[3], w[3], n[3], len = 0;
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
    // Outside first: the cut drops it, so it costs the mesh nothing.
    for(double depth : {-0.2, 0.2, -0.05, 0.05})
    {
      const Point_3 S(g[0] - depth * len * n[0] / nn, g[1] - depth * len * n[1] / nn,
                      g[2] - depth * len * n[2] / nn);
      if(m_ws.orient(A, B, C, S) == CGAL::ZERO)
        continue;
      std::vector<Index> near;
      for(Index v : {a, b, c})
      {
        std::vector<Index> star;
        m_ws.star(v, star);
        near.insert(near.end(), star.begin(), star.end());
      }
      if(insert_free_point(m_ws, S, near))
        return true;
    }
    return false;
  }

  /// Missing facets grouped into patches joined by missing edges (sorted).
  std::vector<std::vector<Triple>> missing_patches(const std::vector<Triple>& facets)
  {
    const std::vector<Index> root =
        edge_joined_roots(facets, [&](Index a, Index b) { return !m_ws.has_edge(a, b); });
    std::map<Index, std::vector<Triple>> groups;
    for(Index k = 0; k < facets.size(); ++k)
      groups[root[k]].push_back(facets[k]);
    std::vector<std::vector<Triple>> out;
    for(auto& g : groups)
      out.push_back(std::move(g.second));
    return out;
  }

private:
  // A side of a patch cavity (outward faces), by Delaunay fill: its cells
  // are appended to `fresh`.
  bool delaunay_side(const std::vector<Cell>& side, std::vector<Cell>& fresh)
  {
    std::vector<Region_face> faces;
    for(const Cell& f : side)
      faces.push_back(Region_face{f[0], f[1], f[2], no_index});
    std::vector<Cell> cells;
    std::vector<std::size_t> missing;
    if(!m_fill.delaunay_fill(faces, cells, missing))
      return false;
    fresh.insert(fresh.end(), cells.begin(), cells.end());
    return true;
  }

  bool is_patch_vertex(const std::vector<Triple>& patch, Index v) const
  {
    for(const Triple& t : patch)
      if(t[0] == v || t[1] == v || t[2] == v)
        return true;
    return false;
  }


  /*!
   * Which of the two components of the cavity's boundary is above the
   * patch: votes of the vertices off the patch, by their side of the patch
   * facets that the cells holding them meet, and (weighted more, being
   * local) of the faces holding an edge of a patch facet.
   */
  bool upper_component(const std::vector<Index>& cavity, const std::vector<Triple>& patch,
                       const std::unordered_set<Index>& patch_vertices, const std::vector<Cell>& faces,
                       const std::vector<Index>& comp, Index& upper)
  {
    const auto& m = m_ws.mesh();
    std::unordered_map<Index, long> side_vote;
    for(Index c : cavity)
      for(const Triple& t : patch)
      {
        if(!cell_meets_patch(c, {t}))
          continue;
        for(Index v : m.cells[c])
          if(!patch_vertices.count(v))
          {
            const CGAL::Orientation o = m_ws.orient(t[0], t[1], t[2], v);
            side_vote[v] += (o == CGAL::POSITIVE) - (o == CGAL::NEGATIVE);
          }
      }
    long vote[2] = {0, 0};
    for(std::size_t k = 0; k < faces.size(); ++k)
      for(int j = 0; j < 3; ++j)
      {
        auto it = side_vote.find(faces[k][j]);
        if(it != side_vote.end())
          vote[comp[k]] += it->second > 0 ? 1 : (it->second < 0 ? -1 : 0);
      }
    for(std::size_t k = 0; k < faces.size(); ++k)
      for(const Triple& t : patch)
        for(int j = 0; j < 3; ++j)
        {
          const Index u = faces[k][j], v = faces[k][(j + 1) % 3], z = faces[k][(j + 2) % 3];
          const bool shares = (u == t[0] || u == t[1] || u == t[2]) && (v == t[0] || v == t[1] || v == t[2]);
          if(!shares || z == t[0] || z == t[1] || z == t[2])
            continue;
          const CGAL::Orientation o = m_ws.orient(t[0], t[1], t[2], z);
          vote[comp[k]] += 4 * ((o == CGAL::POSITIVE) - (o == CGAL::NEGATIVE));
        }
    if(vote[0] == 0 || vote[1] == 0 || (vote[0] > 0) == (vote[1] > 0))
      return false;
    upper = vote[0] > 0 ? 0 : 1;
    return true;
  }

  /*!
   * Adds to `patch` the surface facets that are inner faces of the cavity
   * (its cells marked), those next to the patch first; each is oriented
   * against the patch facet it shares an edge with.
   */
  void absorb_inner_facets(const std::vector<Index>& cavity, std::vector<Triple>& patch)
  {
    const auto& m = m_ws.mesh();
    std::unordered_set<Triple, Triple_hash> in_patch;
    std::unordered_map<std::uint64_t, std::pair<Index, Index>> directed;
    auto add = [&](const Triple& t) {
      patch.push_back(t);
      in_patch.insert(sorted_triple(t[0], t[1], t[2]));
      for(int k = 0; k < 3; ++k)
        directed[edge_key(t[k], t[(k + 1) % 3])] = {t[k], t[(k + 1) % 3]};
    };
    {
      std::vector<Triple> start;
      start.swap(patch);
      for(const Triple& t : start)
        add(t);
    }
    std::vector<Triple> inner;
    for(Index c : cavity)
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb == no_index || nb < c || !m_ws.marked(nb))
          continue;
        const Triple key = m.face(c, i);
        if(m_ws.is_hard_face(key) && !in_patch.count(key))
          inner.push_back(key);
      }
    std::sort(inner.begin(), inner.end());
    for(bool grown = true; grown;)
    {
      grown = false;
      for(const Triple& f : inner)
      {
        if(in_patch.count(f))
          continue;
        for(int k = 0; k < 3 && !grown; ++k)
        {
          auto it = directed.find(edge_key(f[k], f[(k + 1) % 3]));
          if(it == directed.end())
            continue;
          const Index u = it->second.first, v = it->second.second;
          const Index w = f[0] + f[1] + f[2] - u - v;
          add(Triple{v, u, w});
          grown = true;
        }
      }
    }
  }

  bool holds_separator(Index c, const std::unordered_set<std::uint64_t>& separators) const
  {
    const Cell& t = m_ws.mesh().cells[c];
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        if(separators.count(edge_key(t[i], t[j])))
          return true;
    return false;
  }

  /// Whether closed segment xy meets the open triangle (a, b, c).
  bool segment_meets_open_triangle(Index x, Index y, Index a, Index b, Index c) const
  {
    const CGAL::Orientation ox = m_ws.orient(a, b, c, x), oy = m_ws.orient(a, b, c, y);
    const auto& m = m_ws.mesh();
    const auto coplanar_orientation = GT().coplanar_orientation_3_object();
    if(ox == CGAL::ZERO && oy == CGAL::ZERO)
    {
      const Point_3 &A = m.points[a], &B = m.points[b], &C = m.points[c];
      for(Index e : {x, y})
      {
        const Point_3& E = m.points[e];
        if(coplanar_orientation(A, B, C, E) == CGAL::POSITIVE && coplanar_orientation(B, C, A, E) == CGAL::POSITIVE &&
           coplanar_orientation(C, A, B, E) == CGAL::POSITIVE)
          return true;
      }
      const Index tri[3] = {a, b, c};
      for(int k = 0; k < 3; ++k)
        if(segments_cross(x, y, tri[k], tri[(k + 1) % 3]))
          return true;
      return false;
    }
    if(ox == CGAL::ZERO || oy == CGAL::ZERO || ox == oy)
      return false;
    const CGAL::Orientation o1 = m_ws.orient(x, y, a, b), o2 = m_ws.orient(x, y, b, c),
                            o3 = m_ws.orient(x, y, c, a);
    return o1 != CGAL::ZERO && o1 == o2 && o2 == o3;
  }

  /// Whether segments xy and ab cross at a point inside both.
  bool segments_cross(Index x, Index y, Index a, Index b) const
  {
    if(x == a || x == b || y == a || y == b || m_ws.orient(x, y, a, b) != CGAL::ZERO)
      return false;
    const auto& m = m_ws.mesh();
    const auto coplanar_orientation = GT().coplanar_orientation_3_object();
    const auto collinear = GT().collinear_3_object();
    const Point_3 &X = m.points[x], &Y = m.points[y], &A = m.points[a], &B = m.points[b];
    if(collinear(X, Y, A) || collinear(X, Y, B) || collinear(A, B, X) || collinear(A, B, Y))
      return false;
    return coplanar_orientation(X, Y, A, B) == CGAL::NEGATIVE && coplanar_orientation(A, B, X, Y) == CGAL::NEGATIVE;
  }

  /// Whether (closed) cell c meets the patch's relative interior.
  bool cell_meets_patch(Index c, const std::vector<Triple>& patch)
  {
    const Cell t = m_ws.mesh().cells[c];
    for(const Triple& f : patch)
      for(int k = 0; k < 3; ++k)
      {
        const Index a = f[k], b = f[(k + 1) % 3];
        if(!m_missing_edges.count(edge_key(a, b)))
          continue;
        for(int i = 0; i < 4; ++i)
          if(segment_meets_open_triangle(a, b, t[(i + 1) & 3], t[(i + 2) & 3], t[(i + 3) & 3]))
            return true;
      }
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        for(const Triple& f : patch)
        {
          if(segment_meets_open_triangle(t[i], t[j], f[0], f[1], f[2]))
            return true;
          for(int k = 0; k < 3; ++k)
            if(segments_cross(t[i], t[j], f[k], f[(k + 1) % 3]))
              return true;
        }
    return false;
  }

  /// The cells meeting the patch, grown from the stars of its vertices.
  bool patch_cavity(const std::vector<Triple>& patch, std::vector<Index>& cavity)
  {
    const auto& m = m_ws.mesh();
    m_missing_edges.clear();
    for(const Triple& t : patch)
      for(int k = 0; k < 3; ++k)
        if(!m_ws.has_edge(t[k], t[(k + 1) % 3]))
          m_missing_edges.insert(edge_key(t[k], t[(k + 1) % 3]));
    std::vector<Index> todo, star;
    std::unordered_set<Index> seen;
    for(const Triple& t : patch)
      for(Index v : t)
      {
        m_ws.star(v, star);
        for(Index c : star)
          if(seen.insert(c).second)
            todo.push_back(c);
      }
    std::sort(todo.begin(), todo.end());
    cavity.clear();
    for(std::size_t k = 0; k < todo.size(); ++k)
    {
      const Index c = todo[k];
      if(!cell_meets_patch(c, patch))
        continue;
      cavity.push_back(c);
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb != no_index && seen.insert(nb).second)
          todo.push_back(nb);
      }
    }
    return !cavity.empty();
  }

  /// Components of the cavity's boundary faces, joined across edges that
  /// are not separators.
  static std::vector<Index> boundary_components(const std::vector<Cell>& faces,
                                                const std::unordered_set<std::uint64_t>& separators)
  {
    const std::vector<Index> root =
        edge_joined_roots(faces, [&](Index a, Index b) { return !separators.count(edge_key(a, b)); });
    std::vector<Index> comp(faces.size());
    std::unordered_map<Index, Index> id;
    for(Index k = 0; k < faces.size(); ++k)
      comp[k] = id.emplace(root[k], Index(id.size())).first->second;
    return comp;
  }

  /// Union-find of triangles (the first three entries of each) joined across
  /// the edges (a, b) that `joins` accepts: the root of each one's component.
  template <class Triangle, class Joins>
  static std::vector<Index> edge_joined_roots(const std::vector<Triangle>& triangles, const Joins& joins)
  {
    std::vector<Index> parent(triangles.size());
    for(Index k = 0; k < triangles.size(); ++k)
      parent[k] = k;
    auto find = [&](Index k) {
      while(parent[k] != k)
        k = parent[k] = parent[parent[k]];
      return k;
    };
    std::unordered_map<std::uint64_t, Index> first;
    for(Index k = 0; k < triangles.size(); ++k)
      for(int j = 0; j < 3; ++j)
      {
        const Index a = triangles[k][j], b = triangles[k][(j + 1) % 3];
        if(!joins(a, b))
          continue;
        auto it = first.emplace(edge_key(a, b), k);
        if(!it.second)
          parent[find(k)] = find(it.first->second);
      }
    for(Index k = 0; k < triangles.size(); ++k)
      parent[k] = find(k);
    return parent;
  }

  /*!
   * Fills the region bounded by the outward faces `region` with a cone from
   * a point that sees every face it is not on: a vertex of the region if
   * one does, else a point of the region's kernel (its index is past the
   * current points; the point goes in `added`). Cells go to `fresh`.
   */
  bool fill_star_shaped(const std::vector<Cell>& region, std::vector<Cell>& fresh, std::vector<Point_3>& added)
  {
    const auto& m = m_ws.mesh();
    std::vector<Index> vertices;
    for(const Cell& f : region)
      vertices.insert(vertices.end(), {f[0], f[1], f[2]});
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    auto sees_all = [&](const Point_3& p, Index self) {
      for(const Cell& f : region)
      {
        if(f[0] == self || f[1] == self || f[2] == self)
          continue;
        if(m_ws.orient(m.points[f[0]], m.points[f[1]], m.points[f[2]], p) != CGAL::NEGATIVE)
          return false;
      }
      return true;
    };
    auto cone = [&](Index apex) {
      for(const Cell& f : region)
        if(f[0] != apex && f[1] != apex && f[2] != apex)
          fresh.push_back(Cell{f[1], f[0], f[2], apex});
    };
    for(Index v : vertices)
      if(sees_all(m.points[v], v))
      {
        cone(v);
        return true;
      }
    Point_3 p;
    if(!kernel_point(m.points, region, p, m_ws.kernel_solver()) || !sees_all(p, no_index))
      return false;
    cone(static_cast<Index>(m.points.size() + added.size()));
    added.push_back(p);
    return true;
  }

  Recovery_workspace<GT>& m_ws;
  Cavity_fill<GT> m_fill;
  std::unordered_set<std::uint64_t> m_missing_edges;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_FACETS_H
