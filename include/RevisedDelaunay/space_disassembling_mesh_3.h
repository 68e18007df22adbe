// Space-Disassembling (paper §2): cubes at a granularity, 5 tets per cube with
// mirrored splits between neighbours, then a boundary re-mesh.
#ifndef REVISED_DELAUNAY_SPACE_DISASSEMBLING_MESH_3_H
#define REVISED_DELAUNAY_SPACE_DISASSEMBLING_MESH_3_H

#include <RevisedDelaunay/AABB_inside_oracle_3.h>
#include <RevisedDelaunay/Implicit_inside_oracle_3.h>
#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesh_result_3.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/run_stage.h>
#include <RevisedDelaunay/internal/quality/boundary_manifold.h>
#include <RevisedDelaunay/internal/space_disassembling/cube_split.h>
#include <RevisedDelaunay/internal/input/coordinate_range.h>
#include <RevisedDelaunay/internal/quality/self_intersections.h>
#include <RevisedDelaunay/internal/quality/surface_preservation.h>

#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Real_timer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <string>
#include <vector>

namespace RevisedDelaunay {

/// Smallest and largest granularity accepted by the grid-based meshers.
constexpr int min_granularity = 1;
constexpr int max_granularity = 1000;

struct Space_disassembling_options
{
  /// Number of cubes along the longest side of the input's bounding box.
  int granularity = 10;
  /// Move the boundary vertices onto the surface (the "boundary re-mesh").
  bool snap_boundary = true;
  /// Sweeps over the boundary vertices: a vertex blocked in one sweep may
  /// move once its neighbours have.
  int snap_passes = 4;
  /// A snap may not shrink a tet below this fraction of the smallest tet of
  /// the cube split (h^3/6): it stops the snap short of near-flat tets.
  double min_volume_ratio = 0.05;
  /// After the snap, offset the boundary along its normals so that the mesh
  /// has the surface's volume (a snapped boundary is inscribed in the surface
  /// where it is convex, so it loses volume, most on thin parts).
  bool preserve_volume = true;
  /// A surface vertex farther than this many cube edges from the snapped
  /// boundary pulls the nearest boundary vertex onto itself.
  double feature_distance = 0.25;
  /// Sweeps of boundary relaxation and interior smoothing after the snap.
  int relax_sweeps = 5;
};

namespace internal {

/// Throws unless `g` is a usable granularity.
inline void check_granularity(int g)
{
  if(g < min_granularity || g > max_granularity)
    throw Input_error(Input_error_kind::invalid_parameter,
                      "granularity " + std::to_string(g) + " is out of range [" +
                          std::to_string(min_granularity) + ", " + std::to_string(max_granularity) + "]");
}

/*!
 * The cube grid over the input's bounding box, one cube of margin on every
 * side so that the mending step can grow the mesh past the surface.
 */
struct Cube_grid
{
  std::array<int, 3> n;  // cubes per axis
  std::array<double, 3> origin;
  double h;

  Cube_grid(const CGAL::Bbox_3& bb, int g)
  {
    const double ext[3] = {bb.xmax() - bb.xmin(), bb.ymax() - bb.ymin(), bb.zmax() - bb.zmin()};
    const double longest = std::max({ext[0], ext[1], ext[2]});
    if(!(longest > 0) || !std::isfinite(longest))
      throw Input_error(Input_error_kind::empty_input, "the surface's bounding box is empty or not finite");
    check_coordinate_range(bb, "the surface");
    h = longest / g;
    for(int a = 0; a < 3; ++a)
    {
      // g cubes along the longest side; at least one along each side.
      const int inner = std::max(1, int(std::ceil(ext[a] / h - 1e-9)));
      n[a] = inner + 2;
      const double mid = 0.5 * (bb.min(a) + bb.max(a));
      origin[a] = mid - 0.5 * n[a] * h;
    }
  }

  std::size_t number_of_nodes() const { return std::size_t(n[0] + 1) * (n[1] + 1) * (n[2] + 1); }
  std::size_t number_of_cubes() const { return std::size_t(n[0]) * n[1] * n[2]; }
  std::size_t node(int i, int j, int k) const { return i + std::size_t(n[0] + 1) * (j + std::size_t(n[1] + 1) * k); }
  std::size_t cube(int i, int j, int k) const { return i + std::size_t(n[0]) * (j + std::size_t(n[1]) * k); }
  std::array<int, 3> cube_coords(std::size_t c) const
  {
    return {int(c % n[0]), int((c / n[0]) % n[1]), int(c / (std::size_t(n[0]) * n[1]))};
  }
  std::array<int, 3> node_coords(std::size_t v) const
  {
    return {int(v % (n[0] + 1)), int((v / (n[0] + 1)) % (n[1] + 1)),
            int(v / (std::size_t(n[0] + 1) * (n[1] + 1)))};
  }
  /// Grid node of corner `c` of cube `q`.
  std::size_t cube_corner(std::size_t q, int c) const
  {
    const std::array<int, 3> ijk = cube_coords(q);
    return node(ijk[0] + cube_corner_offset(c, 0), ijk[1] + cube_corner_offset(c, 1),
                ijk[2] + cube_corner_offset(c, 2));
  }
  std::array<double, 3> node_point(std::size_t v) const
  {
    const std::array<int, 3> ijk = node_coords(v);
    return {origin[0] + ijk[0] * h, origin[1] + ijk[1] * h, origin[2] + ijk[2] * h};
  }
  bool odd(std::size_t q) const
  {
    const std::array<int, 3> ijk = cube_coords(q);
    return ((ijk[0] + ijk[1] + ijk[2]) & 1) != 0;
  }
};

template <class InsideOracle, class GT, class Visitor>
class Space_disassembler_3
{
  using Point_3 = typename GT::Point_3;
  using Mesh = Tetrahedral_mesh_3<GT>;

public:
  Space_disassembler_3(const InsideOracle& oracle, const Space_disassembling_options& options, Visitor& visitor)
    : m_oracle(oracle), m_options(options), m_visitor(visitor),
      m_grid((check_granularity(options.granularity), oracle.bbox()), options.granularity)
  {}

  Mesh_result_3<GT> run()
  {
    Mesh_result_3<GT> result;
    const bool done = stage(result, "classify grid nodes", [&] { return classify_nodes(); }) &&
                      stage(result, "classify cubes", [&] { return classify_cubes(); }) &&
                      stage(result, "split cubes", [&] { return split_cubes(); }) &&
                      stage(result, "mend non-manifold boundary", [&] { return mend(result); }) &&
                      stage(result, "snap boundary", [&] { return snap(result); });
    if(!done)
    {
      result.status = Mesh_status::cancelled;
      return result;
    }
    result.mesh = std::move(m_mesh);
    return result;
  }

private:
  enum Cube_class : unsigned char { outside_cube, surface_cube, inside_cube };

  template <class F>
  bool stage(Mesh_result_3<GT>& result, const char* name, F f)
  {
    return run_stage(m_visitor, result, name, f);
  }

  Point_3 node_point(std::size_t v) const
  {
    const std::array<double, 3> p = m_grid.node_point(v);
    return Point_3(p[0], p[1], p[2]);
  }

  bool classify_nodes()
  {
    const std::size_t nn = m_grid.number_of_nodes();
    m_node_side.resize(nn);
    for(std::size_t v = 0; v < nn; ++v)
    {
      m_node_side[v] = m_oracle(node_point(v));
      if(v % 4096 == 0)
      {
        m_visitor.on_progress("classify grid nodes", v, nn);
        if(m_visitor.should_stop())
          return false;
      }
    }
    return true;
  }

  bool classify_cubes()
  {
    const std::size_t nc = m_grid.number_of_cubes();
    m_cube_class.assign(nc, outside_cube);
    for(std::size_t q = 0; q < nc; ++q)
    {
      int inside = 0, outside = 0;
      for(int c = 0; c < 8; ++c)
      {
        const CGAL::Bounded_side s = m_node_side[m_grid.cube_corner(q, c)];
        inside += (s == CGAL::ON_BOUNDED_SIDE);
        outside += (s == CGAL::ON_UNBOUNDED_SIDE);
      }
      Cube_class k = surface_cube;
      if(inside == 8 || outside == 8)
      {
        // Corners agree, yet the surface may still pass through the cube.
        const std::array<double, 3> lo = m_grid.node_point(m_grid.cube_corner(q, 0));
        const CGAL::Bbox_3 box(lo[0], lo[1], lo[2], lo[0] + m_grid.h, lo[1] + m_grid.h, lo[2] + m_grid.h);
        if constexpr(Oracle_has_surface<InsideOracle>::value)
        {
          if(!m_oracle.intersects(box))
            k = (inside == 8) ? inside_cube : outside_cube;
        }
        else
          k = (inside == 8) ? inside_cube : outside_cube; // a functor-only oracle: the corners decide
      }
      m_cube_class[q] = k;
      if(q % 4096 == 0)
      {
        m_visitor.on_progress("classify cubes", q, nc);
        if(m_visitor.should_stop())
          return false;
      }
    }
    return true;
  }

  Point_3 tet_centroid(std::size_t q, const std::array<int, 4>& t) const
  {
    double s[3] = {0, 0, 0};
    for(int c : t)
    {
      const std::array<double, 3> p = m_grid.node_point(m_grid.cube_corner(q, c));
      for(int a = 0; a < 3; ++a)
        s[a] += p[a];
    }
    return Point_3(s[0] / 4, s[1] / 4, s[2] / 4);
  }

  bool split_cubes()
  {
    const std::size_t nc = m_grid.number_of_cubes();
    m_keep.assign(nc * 5, false);
    for(std::size_t q = 0; q < nc; ++q)
    {
      if(m_cube_class[q] == outside_cube)
        continue;
      const auto tets = cube_five_tets(m_grid.odd(q));
      for(int t = 0; t < 5; ++t)
        m_keep[q * 5 + t] = (m_cube_class[q] == inside_cube) ||
                            m_oracle(tet_centroid(q, tets[t])) == CGAL::ON_BOUNDED_SIDE;
    }
    if(std::find(m_keep.begin(), m_keep.end(), true) == m_keep.end())
      throw Input_error(Input_error_kind::invalid_parameter,
                        "granularity " + std::to_string(m_options.granularity) +
                            " is too coarse for this surface: no tet has its centroid inside");
    return true;
  }

  /// Builds m_mesh from m_keep; vertices numbered in grid order, so the same
  /// input gives the same mesh.
  void build_mesh()
  {
    m_mesh.clear();
    m_vertex_node.clear();
    std::vector<Index> node_vertex(m_grid.number_of_nodes(), no_index);
    for(std::size_t tet = 0; tet < m_keep.size(); ++tet)
    {
      if(!m_keep[tet])
        continue;
      const std::size_t q = tet / 5;
      const auto t = cube_five_tets(m_grid.odd(q))[tet % 5];
      typename Mesh::Cell cell;
      for(int j = 0; j < 4; ++j)
      {
        const std::size_t node = m_grid.cube_corner(q, t[j]);
        if(node_vertex[node] == no_index)
        {
          node_vertex[node] = Index(m_mesh.points.size());
          m_mesh.points.push_back(node_point(node));
          m_vertex_node.push_back(node);
        }
        cell[j] = node_vertex[node];
      }
      m_mesh.cells.push_back(cell);
    }
    m_mesh.input_vertex.assign(m_mesh.points.size(), no_index);
    m_mesh.update_adjacency();
  }

  /// Grid tets (cube * 5 + local tet) having grid node `node` as a vertex.
  template <class F>
  void for_each_tet_at_node(std::size_t node, F f) const
  {
    const std::array<int, 3> ijk = m_grid.node_coords(node);
    for(int c = 0; c < 8; ++c)
    {
      // The cube having this node as its corner number c.
      const int i = ijk[0] - cube_corner_offset(c, 0), j = ijk[1] - cube_corner_offset(c, 1),
                k = ijk[2] - cube_corner_offset(c, 2);
      if(i < 0 || j < 0 || k < 0 || i >= m_grid.n[0] || j >= m_grid.n[1] || k >= m_grid.n[2])
        continue;
      const std::size_t q = m_grid.cube(i, j, k);
      const auto tets = cube_five_tets(m_grid.odd(q));
      for(int t = 0; t < 5; ++t)
        if(std::find(tets[t].begin(), tets[t].end(), c) != tets[t].end())
          f(q * 5 + t);
    }
  }

  /*!
   * Where kept cubes meet along an edge only or at a vertex only, the boundary
   * is not a manifold. Such a vertex is mended by filling every grid tet
   * around it when its grid node is inside the surface, which makes it
   * interior, and by carving them all away when it is outside, which removes
   * it; either way the volume moves toward the surface's. A node mended twice
   * is filled from then on, and filling only adds tets of a finite grid, so
   * the loop ends.
   */
  bool mend(Mesh_result_3<GT>& result)
  {
    std::size_t filled = 0, carved = 0, rounds = 0;
    std::vector<unsigned char> times_mended(m_grid.number_of_nodes(), 0);
    for(;;)
    {
      build_mesh();
      const std::vector<Index> bad = non_manifold_boundary_vertices(m_mesh);
      if(bad.empty())
        break;
      ++rounds;
      bool changed = false;
      for(Index v : bad)
      {
        const std::size_t node = m_vertex_node[v];
        const bool fill = times_mended[node] > 0 || m_node_side[node] == CGAL::ON_BOUNDED_SIDE;
        times_mended[node] = 1;
        for_each_tet_at_node(node, [&](std::size_t tet) {
          if(m_keep[tet] != fill)
          {
            m_keep[tet] = fill;
            changed = true;
            ++(fill ? filled : carved);
          }
        });
      }
      if(!changed)
      {
        result.notices.push_back("could not mend " + std::to_string(bad.size()) + " non-manifold boundary vertices");
        break;
      }
      if(m_visitor.should_stop())
        return false;
    }
    if(filled + carved > 0)
      result.notices.push_back("mended the non-manifold boundary by adding " + std::to_string(filled) +
                               " and removing " + std::to_string(carved) + " tets in " +
                               std::to_string(rounds) + " rounds");
    if(m_mesh.cells.empty())
      throw Input_error(Input_error_kind::invalid_parameter,
                        "granularity " + std::to_string(m_options.granularity) +
                            " is too coarse for this surface: no tet is left");
    return true;
  }

  /// Cells around each vertex (CSR) and the boundary flags, for the moves.
  void build_incidence()
  {
    const std::size_t nv = m_mesh.points.size();
    m_star_start.assign(nv + 1, 0);
    for(const auto& c : m_mesh.cells)
      for(Index v : c)
        ++m_star_start[v + 1];
    for(std::size_t i = 0; i < nv; ++i)
      m_star_start[i + 1] += m_star_start[i];
    m_star.resize(m_star_start[nv]);
    std::vector<Index> fill(m_star_start.begin(), m_star_start.end() - 1);
    for(Index c = 0; c < m_mesh.cells.size(); ++c)
      for(Index v : m_mesh.cells[c])
        m_star[fill[v]++] = c;
    m_on_boundary.assign(nv, false);
    for(const Boundary_facet& f : m_mesh.boundary)
      for(Index v : f.vertices)
        m_on_boundary[v] = true;
  }

  /// Whether vertex `v` may sit at `q`: every tet around it stays positively
  /// oriented (exactly) and above the volume floor.
  bool valid_at(Index v, const Point_3& q) const
  {
    const double min_volume = m_options.min_volume_ratio * m_grid.h * m_grid.h * m_grid.h / 6;
    const auto orientation = GT().orientation_3_object();
    const auto volume = GT().compute_volume_3_object();
    for(Index k = m_star_start[v]; k < m_star_start[v + 1]; ++k)
    {
      std::array<Point_3, 4> p;
      for(int j = 0; j < 4; ++j)
      {
        const Index w = m_mesh.cells[m_star[k]][j];
        p[j] = (w == v) ? q : m_mesh.points[w];
      }
      if(orientation(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE ||
         CGAL::to_double(volume(p[0], p[1], p[2], p[3])) < min_volume)
        return false;
    }
    return true;
  }

  /// Moves `v` toward `target`, retrying at half the distance down to 1/16.
  /// Returns the fraction of the way it went (0: it stayed).
  double move_toward(Index v, const Point_3& target)
  {
    const Point_3 p = m_mesh.points[v];
    for(double t = 1; t >= 1.0 / 16; t /= 2)
    {
      const Point_3 q = (t == 1) ? target : p + t * (target - p);
      if(valid_at(v, q))
      {
        m_mesh.points[v] = q;
        return t;
      }
    }
    return 0;
  }

  /*!
   * The boundary re-mesh: moves each boundary vertex onto its closest point
   * on the surface, without inverting a tet (`move_toward`). Then, since a
   * polyhedron with its vertices on a convex surface lies inside it, offsets
   * the boundary along its normals to give back the volume lost that way.
   */
  bool snap(Mesh_result_3<GT>& result)
  {
    if(!m_options.snap_boundary)
      return true;
    build_incidence();
    bool cancelled = false;
    if constexpr(!Oracle_has_surface<InsideOracle>::value)
    {
      embedded_phase(result, "snap", [&] { cancelled = !snap_by_bisection(result); });
      result.notices.push_back("the oracle has no surface (a functor): relaxation, feature pull and volume fit "
                               "skipped");
      return !cancelled;
    }
    else
    {
      embedded_phase(result, "snap", [&] { cancelled = !snap_passes(result); });
      if(cancelled)
        return false;
      embedded_phase(result, "relaxation", [&] { relax(result); });
      embedded_phase(result, "feature pull", [&] { attract_to_features(result); });
      if(m_options.preserve_volume)
        embedded_phase(result, "volume fit", [&] { fit_volume(result); });
      return true;
    }
  }

  /*!
   * Runs `moves()`, then takes back moves until the boundary crosses
   * itself nowhere: first the vertices of the facets that cross, then the
   * vertices of every cell left not positive by that. The state before was
   * embedded, so this ends, at worst where it started. The vertices taken
   * back then try half, then a quarter, of their move, checked the same
   * way. With positive cells, an embedded boundary means an embedded mesh.
   */
  template <class Moves>
  void embedded_phase(Mesh_result_3<GT>& result, const char* name, Moves moves)
  {
    std::vector<Point_3> base = m_mesh.points;
    moves();
    const std::vector<Point_3> target = m_mesh.points;
    std::vector<std::array<Index, 3>> triangles;
    for(const Boundary_facet& f : m_mesh.boundary)
      triangles.push_back(f.vertices);
    std::size_t undone = 0;
    for(int level = 0; level < 3; ++level)
    {
      const std::vector<Index> back = take_back_crossings(triangles, base);
      if(level == 0)
        undone = back.size();
      if(back.empty())
        break;
      // The state is embedded again: try part of each move taken back.
      base = m_mesh.points;
      const double t = 1.0 / double(2 << level);
      for(Index v : back)
      {
        const Point_3 q = base[v] + t * (target[v] - base[v]);
        if(star_positive(v, q))
          m_mesh.points[v] = q;
      }
    }
    take_back_crossings(triangles, base);
    if(undone > 0)
      result.notices.push_back(std::string("took back ") + std::to_string(undone) + " vertex moves of the " + name +
                               " that made the boundary cross itself");
  }

  /// Moves vertices back to `base` until no boundary facets cross (see
  /// `embedded_phase()`); returns the vertices moved back.
  std::vector<Index> take_back_crossings(const std::vector<std::array<Index, 3>>& triangles,
                                         const std::vector<Point_3>& base)
  {
    std::vector<Index> back;
    for(;;)
    {
      const auto pairs = crossing_triangle_pairs<GT>(m_mesh.points, triangles);
      if(pairs.empty())
        break;
      std::vector<Index> todo;
      for(const auto& p : pairs)
        for(std::size_t f : {p.first, p.second})
          for(Index v : triangles[f])
            if(m_mesh.points[v] != base[v])
              todo.push_back(v);
      if(todo.empty())
        break; // cannot happen: facets that did not move did not cross
      while(!todo.empty())
      {
        std::vector<Index> next;
        for(Index v : todo)
        {
          if(m_mesh.points[v] == base[v])
            continue;
          m_mesh.points[v] = base[v];
          back.push_back(v);
          for(Index k = m_star_start[v]; k < m_star_start[v + 1]; ++k)
          {
            const auto& c = m_mesh.cells[m_star[k]];
            if(!positive(c))
              for(Index w : c)
                if(m_mesh.points[w] != base[w])
                  next.push_back(w);
          }
        }
        todo.swap(next);
      }
    }
    std::sort(back.begin(), back.end());
    back.erase(std::unique(back.begin(), back.end()), back.end());
    return back;
  }

  bool positive(const typename Mesh::Cell& c) const
  {
    return GT().orientation_3_object()(m_mesh.points[c[0]], m_mesh.points[c[1]], m_mesh.points[c[2]],
                                       m_mesh.points[c[3]]) == CGAL::POSITIVE;
  }

  /// Whether every cell around v stays positive with v at q.
  bool star_positive(Index v, const Point_3& q)
  {
    const Point_3 p = m_mesh.points[v];
    m_mesh.points[v] = q;
    bool ok = true;
    for(Index k = m_star_start[v]; k < m_star_start[v + 1] && ok; ++k)
      ok = positive(m_mesh.cells[m_star[k]]);
    m_mesh.points[v] = p;
    return ok;
  }

  /*!
   * The snap of a functor-only oracle: each boundary vertex moves toward the
   * nearest point where a grid edge or face diagonal leaving its node
   * changes side, found by bisection (`Implicit_inside_oracle_3::crossing`).
   */
  bool snap_by_bisection(Mesh_result_3<GT>& result)
  {
    const std::size_t nv = m_mesh.points.size();
    std::vector<Point_3> target(nv);
    std::vector<char> has_target(nv, 0);
    std::size_t boundary_vertices = 0, found = 0;
    for(Index v = 0; v < nv; ++v)
    {
      if(!m_on_boundary[v])
        continue;
      ++boundary_vertices;
      const std::size_t node = m_vertex_node[v];
      const CGAL::Bounded_side side = m_node_side[node];
      if(side == CGAL::ON_BOUNDARY)
        continue;
      const std::array<int, 3> ijk = m_grid.node_coords(node);
      double best = std::numeric_limits<double>::infinity();
      for(int dx = -1; dx <= 1; ++dx)
        for(int dy = -1; dy <= 1; ++dy)
          for(int dz = -1; dz <= 1; ++dz)
          {
            const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
            if(steps == 0 || steps == 3)
              continue; // the node itself; cube diagonals are no mesh edges
            const int i = ijk[0] + dx, j = ijk[1] + dy, k = ijk[2] + dz;
            if(i < 0 || j < 0 || k < 0 || i > m_grid.n[0] || j > m_grid.n[1] || k > m_grid.n[2])
              continue;
            const std::size_t other = m_grid.node(i, j, k);
            if(m_node_side[other] == side || m_node_side[other] == CGAL::ON_BOUNDARY)
              continue;
            const Point_3 x = m_oracle.crossing(node_point(node), node_point(other));
            const double d = CGAL::to_double(CGAL::squared_distance(x, m_mesh.points[v]));
            if(d < best)
            {
              best = d;
              target[v] = x;
              has_target[v] = 1;
            }
          }
      found += has_target[v];
    }
    std::size_t full = 0;
    for(int pass = 0; pass < m_options.snap_passes; ++pass)
    {
      bool moved_any = false;
      full = 0;
      for(Index v = 0; v < nv; ++v)
      {
        if(!has_target[v])
          continue;
        if(m_mesh.points[v] == target[v])
        {
          ++full;
          continue;
        }
        moved_any |= move_toward(v, target[v]) > 0;
      }
      if(m_visitor.should_stop())
        return false;
      m_visitor.on_progress("snap boundary", pass + 1, m_options.snap_passes);
      if(!moved_any)
        break;
    }
    result.notices.push_back("snapped " + std::to_string(full) + " of " + std::to_string(boundary_vertices) +
                             " boundary vertices onto the surface by bisection (" + std::to_string(found) +
                             " with a crossing next to them)");
    return true;
  }

  bool snap_passes(Mesh_result_3<GT>& result)
  {
    const std::size_t nv = m_mesh.points.size();
    std::vector<bool> done(nv, false);
    std::size_t boundary_vertices = 0;
    for(Index v = 0; v < nv; ++v)
      boundary_vertices += m_on_boundary[v];
    for(int pass = 0; pass < m_options.snap_passes; ++pass)
    {
      bool moved_any = false;
      for(Index v = 0; v < nv; ++v)
      {
        if(!m_on_boundary[v] || done[v])
          continue;
        const Point_3 target = m_oracle.closest_point(m_mesh.points[v]);
        if(m_mesh.points[v] == target)
        {
          done[v] = true;
          continue;
        }
        const double t = move_toward(v, target);
        moved_any |= (t > 0);
        done[v] = (t == 1);
      }
      if(m_visitor.should_stop())
        return false;
      m_visitor.on_progress("snap boundary", pass + 1, m_options.snap_passes);
      if(!moved_any)
        break;
    }
    std::size_t full = 0, partial = 0;
    for(Index v = 0; v < nv; ++v)
      if(m_on_boundary[v])
      {
        if(done[v])
          ++full;
        else if(m_mesh.points[v] != node_point(m_vertex_node[v]))
          ++partial;
      }
    result.notices.push_back("snapped " + std::to_string(full) + " of " + std::to_string(boundary_vertices) +
                             " boundary vertices onto the surface, " + std::to_string(partial) +
                             " part of the way");
    return true;
  }

  /*!
   * Closest points bunch up where the surface curves, leaving long boundary
   * edges that cut across it. Each sweep moves every boundary vertex halfway
   * to the average of its boundary neighbours and back onto the surface, and
   * every interior vertex to the average of its neighbours, which also frees
   * the boundary vertices that an interior one blocked. Every move is checked
   * by `move_toward`.
   */
  void relax(Mesh_result_3<GT>& result)
  {
    if(m_options.relax_sweeps <= 0)
      return;
    const std::size_t nv = m_mesh.points.size();
    // Neighbours of each vertex: across boundary edges for boundary vertices,
    // across any edge for interior ones.
    std::vector<std::vector<Index>> nbr(nv);
    for(const Boundary_facet& f : m_mesh.boundary)
      for(int j = 0; j < 3; ++j)
        nbr[f.vertices[j]].push_back(f.vertices[(j + 1) % 3]);
    for(const auto& c : m_mesh.cells)
      for(int a = 0; a < 4; ++a)
        if(!m_on_boundary[c[a]])
          for(int b = 0; b < 4; ++b)
            if(b != a)
              nbr[c[a]].push_back(c[b]);
    for(auto& l : nbr)
    {
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
    std::size_t moves = 0;
    for(int sweep = 0; sweep < m_options.relax_sweeps; ++sweep)
      for(Index v = 0; v < nv; ++v)
      {
        if(nbr[v].empty())
          continue;
        double s[3] = {0, 0, 0};
        for(Index w : nbr[v])
          for(int a = 0; a < 3; ++a)
            s[a] += CGAL::to_double(m_mesh.points[w][a]);
        const double k = 1.0 / nbr[v].size();
        Point_3 target(s[0] * k, s[1] * k, s[2] * k);
        if(m_on_boundary[v])
          target = m_oracle.closest_point(CGAL::midpoint(m_mesh.points[v], target));
        moves += move_toward(v, target) > 0;
      }
    result.notices.push_back("relaxed the mesh with " + std::to_string(moves) + " vertex moves");
  }

  /*!
   * No boundary vertex has a surface tip or ridge as its closest point, so
   * the snap cuts them off. Each surface vertex farther than
   * `feature_distance * h` from the mesh boundary pulls the nearest boundary
   * vertex onto itself (the farthest such vertex wins), which keeps every
   * boundary vertex on the surface.
   */
  void attract_to_features(Mesh_result_3<GT>& result)
  {
    using Triangle_3 = typename GT::Triangle_3;
    using Tree = CGAL::AABB_tree<CGAL::AABB_traits<GT, CGAL::AABB_triangle_primitive<GT, typename std::vector<Triangle_3>::const_iterator>>>;
    const std::vector<Point_3>& features = m_oracle.feature_points();
    const double tau = m_options.feature_distance * m_grid.h;
    // Boundary vertices hashed by grid cell, to find the nearest one.
    auto cell_of = [&](const Point_3& p) {
      std::array<long, 3> c;
      for(int a = 0; a < 3; ++a)
        c[a] = long(std::floor((CGAL::to_double(p[a]) - m_grid.origin[a]) / m_grid.h));
      return c;
    };
    auto key = [&](const std::array<long, 3>& c) {
      return (std::uint64_t(c[0] + 4) * std::uint64_t(m_grid.n[1] + 8) + std::uint64_t(c[1] + 4)) *
                 std::uint64_t(m_grid.n[2] + 8) + std::uint64_t(c[2] + 4);
    };
    std::size_t attracted = 0;
    for(int pass = 0; pass < 4; ++pass)
    {
      std::vector<Triangle_3> triangles;
      triangles.reserve(m_mesh.boundary.size());
      for(const Boundary_facet& f : m_mesh.boundary)
        triangles.emplace_back(m_mesh.points[f.vertices[0]], m_mesh.points[f.vertices[1]], m_mesh.points[f.vertices[2]]);
      Tree tree(triangles.begin(), triangles.end());
      tree.accelerate_distance_queries();
      std::unordered_map<std::uint64_t, std::vector<Index>> buckets;
      for(Index v = 0; v < m_mesh.points.size(); ++v)
        if(m_on_boundary[v])
          buckets[key(cell_of(m_mesh.points[v]))].push_back(v);

      std::vector<std::pair<double, std::size_t>> pull(m_mesh.points.size(), {0., features.size()});
      for(std::size_t i = 0; i < features.size(); ++i)
      {
        const double d = std::sqrt(CGAL::to_double(tree.squared_distance(features[i])));
        if(d <= tau)
          continue;
        const std::array<long, 3> c = cell_of(features[i]);
        Index nearest = no_index;
        double best = 0;
        for(long dx = -2; dx <= 2; ++dx)
          for(long dy = -2; dy <= 2; ++dy)
            for(long dz = -2; dz <= 2; ++dz)
            {
              auto it = buckets.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
              if(it == buckets.end())
                continue;
              for(Index v : it->second)
              {
                const double e = CGAL::to_double(CGAL::squared_distance(m_mesh.points[v], features[i]));
                if(nearest == no_index || e < best || (e == best && v < nearest))
                  nearest = v, best = e;
              }
            }
        if(nearest != no_index && d > pull[nearest].first)
          pull[nearest] = {d, i};
      }
      std::size_t moved = 0;
      for(Index v = 0; v < m_mesh.points.size(); ++v)
        if(pull[v].second < features.size() && move_toward(v, features[pull[v].second]) == 1)
          ++moved;
      attracted += moved;
      if(moved == 0)
        break;
    }
    if(attracted > 0)
      result.notices.push_back("pulled " + std::to_string(attracted) + " boundary vertices onto surface tips and ridges");
  }

  double mesh_volume() const
  {
    double v = 0;
    for(Index c = 0; c < m_mesh.cells.size(); ++c)
      v += CGAL::to_double(m_mesh.volume(c));
    return v;
  }

  /// Offsets the boundary along its area-weighted vertex normals by
  /// (lost volume) / (boundary area), a few times, to match the input volume.
  void fit_volume(Mesh_result_3<GT>& result)
  {
    using Vector_3 = typename GT::Vector_3;
    const double target = CGAL::to_double(m_oracle.volume());
    const double before = mesh_volume();
    double current = before;
    for(int it = 0; it < 4 && std::abs(current - target) > 1e-4 * target; ++it)
    {
      std::vector<Vector_3> normal(m_mesh.points.size(), CGAL::NULL_VECTOR);
      double area = 0;
      for(const Boundary_facet& f : m_mesh.boundary)
      {
        const Point_3& a = m_mesh.points[f.vertices[0]];
        const Vector_3 n = CGAL::cross_product(m_mesh.points[f.vertices[1]] - a, m_mesh.points[f.vertices[2]] - a) / 2;
        area += std::sqrt(CGAL::to_double(n.squared_length()));
        for(Index v : f.vertices)
          normal[v] = normal[v] + n;
      }
      if(!(area > 0))
        break;
      const double delta = (target - current) / area;
      for(Index v = 0; v < m_mesh.points.size(); ++v)
      {
        const double len = std::sqrt(CGAL::to_double(normal[v].squared_length()));
        if(m_on_boundary[v] && len > 0)
          move_toward(v, m_mesh.points[v] + (delta / len) * normal[v]);
      }
      current = mesh_volume();
    }
    result.notices.push_back("offset the boundary to fit the volume: " + std::to_string(100 * (before - target) / target) +
                             "% -> " + std::to_string(100 * (current - target) / target) + "%");
  }

  const InsideOracle& m_oracle;
  Space_disassembling_options m_options;
  Visitor& m_visitor;
  Cube_grid m_grid;
  std::vector<CGAL::Bounded_side> m_node_side;
  std::vector<Cube_class> m_cube_class;
  std::vector<bool> m_keep;  // per grid tet: cube * 5 + local tet
  Mesh m_mesh;
  std::vector<std::size_t> m_vertex_node;
  std::vector<Index> m_star_start, m_star;
  std::vector<bool> m_on_boundary;
};

} // namespace internal

/*!
 * \brief Space-Disassembling with a given inside oracle (a model of
 * `InsideOracle_3`, see AABB_inside_oracle_3.h).
 *
 * Cuts the oracle's bounding box into cubes (`options.granularity` along the
 * longest side), keeps the inside cubes and the tets of the surface cubes
 * whose centroid is inside, mends non-manifold spots, and snaps the boundary
 * onto the surface without inverting a tet.
 * \throws Input_error for a granularity out of range or too coarse.
 */
template <class GT = CGAL::Default, class InsideOracle, class Visitor>
Mesh_result_3<internal::Traits_of_oracle<GT, InsideOracle>> space_disassembling_mesh_3_with_oracle(const InsideOracle& oracle,
                                                         const Space_disassembling_options& options,
                                                         Visitor& visitor)
{
  return internal::Space_disassembler_3<InsideOracle, internal::Traits_of_oracle<GT, InsideOracle>, Visitor>(
             oracle, options, visitor)
      .run();
}

/// `space_disassembling_mesh_3_with_oracle()` without a visitor.
template <class GT = CGAL::Default, class InsideOracle>
Mesh_result_3<internal::Traits_of_oracle<GT, InsideOracle>>
space_disassembling_mesh_3_with_oracle(const InsideOracle& oracle, const Space_disassembling_options& options = {})
{
  Default_mesher_visitor visitor;
  return space_disassembling_mesh_3_with_oracle<GT>(oracle, options, visitor);
}

/*!
 * \brief Space-Disassembling mesh of the volume bounded by `surface`, a
 * closed triangle mesh (check it first with `prepare_surface()`).
 * \tparam GT a model of `RevisedDelaunayTraits_3` (doc/concepts.md); by
 *         default the kernel of the surface's points. The inside oracle is
 *         `AABB_inside_oracle_3<TriangleMesh, GT>`.
 */
template <class GT = CGAL::Default, class TriangleMesh, class Visitor>
Mesh_result_3<internal::Traits_of_mesh<GT, TriangleMesh>>
space_disassembling_mesh_3(const TriangleMesh& surface, const Space_disassembling_options& options, Visitor& visitor)
{
  using Traits = internal::Traits_of_mesh<GT, TriangleMesh>;
  internal::check_granularity(options.granularity);
  const AABB_inside_oracle_3<TriangleMesh, Traits> oracle(surface);
  Mesh_result_3<Traits> result = space_disassembling_mesh_3_with_oracle<Traits>(oracle, options, visitor);
  if(result.status == Mesh_status::success)
    internal::record_missing_surface(surface, result);
  return result;
}

template <class GT = CGAL::Default, class TriangleMesh>
Mesh_result_3<internal::Traits_of_mesh<GT, TriangleMesh>>
space_disassembling_mesh_3(const TriangleMesh& surface, const Space_disassembling_options& options = {})
{
  Default_mesher_visitor visitor;
  return space_disassembling_mesh_3<GT>(surface, options, visitor);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_SPACE_DISASSEMBLING_MESH_3_H
