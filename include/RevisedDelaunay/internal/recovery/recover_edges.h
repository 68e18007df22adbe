// Recovery of a missing surface edge (a, b), the first half of the boundary
// recovery (after Si and Gärtner 2005; Si 2015, TetGen's -Y): flips along
// the segment first, then a cavity re-filled as a cone from a or b, then a
// free Steiner point near the segment (never on it: the surface is kept).
#ifndef REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_EDGES_H
#define REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_EDGES_H

#include <RevisedDelaunay/internal/delaunay/delaunay_predicates.h>
#include <RevisedDelaunay/internal/recovery/cavity_fill.h>
#include <RevisedDelaunay/internal/recovery/insert_free_point.h>
#include <RevisedDelaunay/internal/recovery/recovery_workspace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// Where segment (a, b) goes first when it leaves a.
struct Segment_crossing
{
  enum Kind { exists, through_face, through_edge, through_vertex, none } kind = none;
  Index cell = no_index; ///< the cell the segment enters at a
  int face = -1;         ///< through_face: the local face it crosses (opposite a)
  Index u = no_index, w = no_index; ///< kind edge: the edge it crosses; kind vertex: u
};

template <class GT>
class Edge_recovery
{
  using Point_3 = typename GT::Point_3;
  using Cell = std::array<Index, 4>;

public:
  explicit Edge_recovery(Recovery_workspace<GT>& ws) : m_ws(ws), m_fill(ws) {}

  /// The first simplex segment (a, b) crosses after a.
  Segment_crossing first_crossing(Index a, Index b)
  {
    Segment_crossing x;
    if(m_ws.has_edge(a, b))
    {
      x.kind = Segment_crossing::exists;
      return x;
    }
    std::vector<Index> star;
    m_ws.star(a, star);
    const auto& m = m_ws.mesh();
    for(Index c : star)
    {
      const int ia = m.index_of(c, a);
      int zeros = 0, zero = -1;
      if(!enters(c, a, b, &zeros, &zero))
        continue;
      x.cell = c;
      if(zeros == 0)
      {
        x.kind = Segment_crossing::through_face;
        x.face = ia;
      }
      else if(zeros == 1)
      {
        // In the plane of face `zero` (which holds a): through the edge of
        // that face opposite a.
        x.kind = Segment_crossing::through_edge;
        for(int j = 0; j < 4; ++j)
          if(j != ia && j != zero)
            (x.u == no_index ? x.u : x.w) = m.cells[c][j];
      }
      else
      {
        x.kind = Segment_crossing::through_vertex;
        const auto collinear = GT().collinear_3_object();
        for(int j = 0; j < 4; ++j)
          if(j != ia && collinear(m.points[a], m.points[b], m.points[m.cells[c][j]]))
            x.u = m.cells[c][j];
      }
      return x;
    }
    return x;
  }

  /*!
   * Flips toward edge (a, b): the face the segment crosses first is flipped
   * away (2-3), the edge it crosses first is removed (n-to-2(n-2), making
   * (a, b) itself when both are on that edge's ring), from either end, then
   * any face or edge crossed further on. At most `budget` flips.
   */
  /// Flips in a row that may leave the segment's cells no fewer.
  static constexpr std::size_t stall_limit = 16;

  bool by_flips(Index a, Index b, std::size_t budget)
  {
    // The flips need not shrink the cells along the segment at each step,
    // but a search that has not shrunk them for a while is going round.
    std::vector<Index> cells;
    segment_cavity(a, b, cells);
    std::size_t best = cells.size(), since_best = 0;
    for(std::size_t step = 0; step < budget && since_best < stall_limit; ++step)
    {
      if(step > 0)
      {
        segment_cavity(a, b, cells);
        if(cells.size() < best)
          best = cells.size(), since_best = 0;
        else
          ++since_best;
      }
      bool progress = false;
      for(int side = 0; side < 2 && !progress; ++side)
      {
        const Index s = side ? b : a, t = side ? a : b;
        const Segment_crossing x = first_crossing(s, t);
        if(x.kind == Segment_crossing::exists)
          return true;
        if(x.kind == Segment_crossing::through_vertex || x.kind == Segment_crossing::none)
          return false; // a vertex on the segment: not a clean surface
        if(x.kind == Segment_crossing::through_face)
          progress = m_ws.flip23(x.cell, x.face) || unblock_face(x.cell, x.face, s, t);
        else
          progress = remove_crossed_edge(x.u, x.w, s, t);
      }
      if(!progress)
        progress = flip_along(a, b);
      if(!progress)
        return m_ws.has_edge(a, b);
    }
    return m_ws.has_edge(a, b);
  }

  /*!
   * The cells the open segment (a, b) meets, re-filled as a cone from a (or
   * from b), the cavity growing across the faces the apex does not see
   * until it is star-shaped from it. Growth stops at surface facets.
   */
  bool by_cavity(Index a, Index b, const Triple* facet = nullptr)
  {
    std::vector<Index> cavity;
    segment_cavity(a, b, cavity);
    if(cavity.empty())
      return false;
    for(Index apex : {a, b})
      if(m_fill.cone_with_growth(cavity, apex))
        return true;
    const std::array<Index, 2> want{a, b};
    return m_fill.local_delaunay(cavity, &want) || (facet != nullptr && by_flat_quad(a, b, *facet, cavity));
  }

  /*!
   * Two facets (a, b, c) and (b, a, d) that are nearly coplanar (a flat
   * face of a CAD part, rotated: its points rounded off the plane) while
   * the mesh has the other diagonal (c, d) of their quad, with faces
   * (a, c, d) and (b, c, d). The segment (a, b) then passes a rounding
   * error away from edge (c, d), on the side where the flat tet
   * T = (a, b, c, d) is positive, and neither end sees the whole segment
   * cavity. T is a valid cell there: it holds both facets. The cavity
   * becomes T and a cone over the rest R (T's two other faces and the
   * cavity's faces T does not take), from a vertex of R or a free point of
   * R's kernel. replace() checks the result, so a wrong guess costs nothing.
   * Only where T is outside the surface (beyond `facet`, one of the two,
   * outward): the cut drops it. Inside, it would be a flat tet on two
   * facets, which no later step can mend; the other fills go on there.
   */
  bool by_flat_quad(Index a, Index b, const Triple& facet, const std::vector<Index>& cavity)
  {
    const auto& m = m_ws.mesh();
    std::vector<Region_face> outer;
    m_fill.boundary(cavity, outer);
    std::vector<std::uint64_t> tried;
    for(Index c0 : cavity)
      for(int i = 0; i < 4; ++i)
        for(int j = i + 1; j < 4; ++j)
        {
          Index c = m.cells[c0][i], d = m.cells[c0][j];
          if(c == a || c == b || d == a || d == b || !m_ws.has_face(a, c, d) || !m_ws.has_face(b, c, d))
            continue;
          const std::uint64_t key = edge_key(c, d);
          if(std::find(tried.begin(), tried.end(), key) != tried.end())
            continue;
          tried.push_back(key);
          const CGAL::Orientation o = m_ws.orient(a, b, c, d);
          if(o == CGAL::ZERO)
            continue; // exactly coplanar: the segment goes through (c, d), which the flips handle
          if(o == CGAL::NEGATIVE)
            std::swap(c, d);
          const Cell t{a, b, c, d};
          Index beyond = no_index; // T's vertex off `facet`
          for(Index w : t)
            if(w != facet[0] && w != facet[1] && w != facet[2])
              beyond = w;
          if(beyond == no_index || m_ws.orient(facet[0], facet[1], facet[2], beyond) != CGAL::POSITIVE)
            continue;
          // R's faces: the cavity's, less those T takes, plus T's others seen from R.
          std::vector<Region_face> faces;
          std::array<bool, 4> taken{false, false, false, false};
          for(const Region_face& f : outer)
          {
            bool in_t = false;
            for(int k = 0; k < 4 && !in_t; ++k)
              if(sorted_triple(f.x, f.y, f.z) == sorted_triple(t[(k + 1) & 3], t[(k + 2) & 3], t[(k + 3) & 3]))
                in_t = taken[std::size_t(k)] = true;
            if(!in_t)
              faces.push_back(f);
          }
          for(int k = 0; k < 4; ++k)
            if(!taken[std::size_t(k)]) // outward from R is inward to T: T's outward face reversed
              faces.push_back(Region_face{t[outward_facet[k][1]], t[outward_facet[k][0]], t[outward_facet[k][2]],
                                          no_index, no_index});
          if(fill_with(cavity, t, faces))
            return true;
        }
    return false;
  }

  /*!
   * TetGen's point in a Schönhardt polyhedron (Si 2015, its segment
   * recovery's first Steiner point): the segment (a, b) leaves a (or b)
   * through the star of one edge (u, w) whose ring holds both a and b, and
   * no triangulation of that ring with the diagonal (a, b) is valid. Let
   * p, q be a and b in ring order around the arc the segment passes. The
   * arc's cells become a cone from a free point s of their kernel that
   * also makes (u, p, s, q) and (w, p, q, s) positive; the ring of (u, w)
   * then reads p, s, q, and removing (u, w) with the diagonal (p, q) makes
   * the edge, with the ear (p, s, q) and a triangulation of the rest of the
   * ring. The two extra conditions put s beyond the segment, seen from
   * (u, w), so that polyhedron may be empty: s is the deepest of samples
   * by the segment (deepest_sample()), checked by exact predicates. Then
   * the other arc is tried the same way (its cone's ear closes the ring
   * the long way round). The second step can fail (the rest of the ring);
   * the first is then undone. No point is ever on the surface.
   */
  bool by_schoenhardt_point(Index a, Index b)
  {
    const auto& m = m_ws.mesh();
    for(int side = 0; side < 2; ++side)
    {
      const Index from = side ? b : a, to = side ? a : b;
      const Segment_crossing x = first_crossing(from, to);
      if(x.kind == Segment_crossing::exists)
        return true;
      std::vector<std::array<Index, 2>> edges;
      if(x.kind == Segment_crossing::through_edge)
        edges.push_back({x.u, x.w});
      else if(x.kind == Segment_crossing::through_face)
      {
        const auto& c = m.cells[x.cell];
        for(int k = 1; k < 4; ++k)
          edges.push_back({c[(x.face + k) & 3], c[(x.face + k % 3 + 1) & 3]});
      }
      for(const auto& e : edges)
        if(schoenhardt_point_at(e[0], e[1], a, b))
          return true;
    }
    return false;
  }

  // `cavity` replaced by `t` and a cone over `faces` (outward), from one of
  // their vertices that sees the others, else from a kernel point.
  bool fill_with(const std::vector<Index>& cavity, const Cell& t, const std::vector<Region_face>& faces)
  {
    // A cheap look before replace(), which builds its maps for each apex.
    const auto& m = m_ws.mesh();
    std::vector<Index> vertices;
    for(const Region_face& f : faces)
      for(Index v : {f.x, f.y, f.z})
        if(std::find(vertices.begin(), vertices.end(), v) == vertices.end())
          vertices.push_back(v);
    for(Index v : vertices)
      if(sees(faces, m.points[v], v) && m_fill.replace_by_cone(cavity, faces, v, {t}))
        return true;
    return m_fill.cone_from_kernel_point(cavity, faces, {t});
  }

  // Whether x, vertex `self`'s point or a new point, is strictly on the
  // inner side of every one of the outward `faces` it is not on: a cone
  // from it over them is positive.
  bool sees(const std::vector<Region_face>& faces, const Point_3& x, Index self = no_index) const
  {
    const auto& m = m_ws.mesh();
    for(const Region_face& f : faces)
      if(f.x != self && f.y != self && f.z != self &&
         m_ws.orient(m.points[f.x], m.points[f.y], m.points[f.z], x) != CGAL::NEGATIVE)
        return false;
    return true;
  }

  /*!
   * A free Steiner point by the segment (a, b), the edge of the outward
   * facets f and g, off the segment along the bisector of their normals:
   * by its midpoint, or by where it first crosses a face from a, or from
   * b (attempts cycle through the three), outside the surface first (the
   * cut drops it), then inside, at a quarter of the distance to the nearer
   * end, halved every six attempts. It splits the cells along the segment,
   * which gives flips and cavities room. Never on the segment.
   */
  bool add_steiner_point(Index a, Index b, const Triple& f, const Triple& g, int attempt)
  {
    const auto& m = m_ws.mesh();
    double nf[3], ng[3], n[3];
    if(!unit_normal(f, nf) || !unit_normal(g, ng))
      return false;
    for(int k = 0; k < 3; ++k)
      n[k] = nf[k] + ng[k];
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(len > 1e-3))
      std::copy(nf, nf + 3, n), len = 1;
    const Point_3 &A = m.points[a], &B = m.points[b];
    const double pa[3] = {CGAL::to_double(A.x()), CGAL::to_double(A.y()), CGAL::to_double(A.z())};
    const double pb[3] = {CGAL::to_double(B.x()), CGAL::to_double(B.y()), CGAL::to_double(B.z())};
    // Where on the segment: the midpoint, or the first crossing from an end.
    double t = 0.5;
    const int where = attempt % 3;
    if(where != 0)
    {
      const Index s = where == 1 ? a : b, e = where == 1 ? b : a;
      const Segment_crossing x = first_crossing(s, e);
      if(x.kind == Segment_crossing::through_face)
      {
        const auto& c = m.cells[x.cell];
        const Index u = c[(x.face + 1) & 3], v = c[(x.face + 2) & 3], w = c[(x.face + 3) & 3];
        const double vs = orientation_det(m.points[u], m.points[v], m.points[w], m.points[s]);
        const double ve = orientation_det(m.points[u], m.points[v], m.points[w], m.points[e]);
        if(vs != ve)
        {
          const double ts = vs / (vs - ve); // along s -> e
          t = where == 1 ? ts : 1 - ts;
        }
      }
      else if(x.kind == Segment_crossing::through_edge)
        t = where == 1 ? 0.25 : 0.75;
    }
    t = std::min(std::max(t, 0.05), 0.95);
    const double ab[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double lab = std::sqrt(ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]);
    const double side = ((attempt / 3) % 2 == 0) ? 1.0 : -1.0;
    const double delta = side * 0.25 * std::min(t, 1 - t) * lab / double(1 << (attempt / 6)) / len;
    // A tiny fixed skew keeps the point off axis-aligned planes of the input.
    const double skew[3] = {0.61e-6 * lab, 0.37e-6 * lab, 0.83e-6 * lab};
    double q[3];
    for(int k = 0; k < 3; ++k)
      q[k] = pa[k] + t * ab[k] + delta * n[k] + skew[k];
    const Point_3 p(q[0], q[1], q[2]);
    std::vector<Index> near;
    segment_cavity(a, b, near);
    const Index c = walk_to(p, near.empty() ? m_ws.vertex_cell(a) : near.front());
    if(c == no_index)
      return false;
    near.push_back(c);
    return insert_free_point(m_ws, p, near);
  }

  /// The alive cells the open segment (a, b) meets (touching included).
  void segment_cavity(Index a, Index b, std::vector<Index>& out)
  {
    out.clear();
    const auto& m = m_ws.mesh();
    typename GT::Segment_3 seg(m.points[a], m.points[b]);
    const auto do_intersect = GT().do_intersect_3_object();
    std::vector<Index> star;
    m_ws.star(a, star);
    std::vector<Index> seeds;
    for(Index c : star)
      if(enters(c, a, b))
        seeds.push_back(c);
    m_ws.new_visit();
    for(Index c : seeds)
      if(m_ws.mark(c))
        out.push_back(c);
    for(std::size_t k = 0; k < out.size(); ++k)
    {
      const Index c = out[k];
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb == no_index || !m_ws.mark(nb))
          continue;
        const int ia = m.index_of(nb, a), ib = m.index_of(nb, b);
        bool meets;
        if(ia >= 0)
          meets = enters(nb, a, b);
        else if(ib >= 0)
          meets = enters(nb, b, a);
        else
        {
          const auto& t = m.cells[nb];
          meets = do_intersect(seg, typename GT::Tetrahedron_3(m.points[t[0]], m.points[t[1]], m.points[t[2]],
                                                                m.points[t[3]]));
        }
        if(meets)
          out.push_back(nb);
      }
    }
    std::sort(out.begin(), out.end());
  }

  /// Largest arc by_schoenhardt_point() re-fills (the twisted arcs it is
  /// for have a few cells; a longer one is left to the cavities).
  static constexpr int max_arc = 12;

private:
  /*!
   * The sample deepest inside the outward `planes` (their inner sides),
   * among points off the segment (a, b): at 1/10 to 9/10 of it, pushed
   * away from the line (u, w) or towards it and beyond, by 1/20 to 2
   * times their distance to it. TetGen samples the segment too; the exact
   * LP of kernel_point() took minutes on these thin, nearly empty
   * polyhedra (rotated CAD copies), so doubles choose and exact
   * predicates check. False if no sample is strictly inside all planes.
   */
  bool deepest_sample(const std::vector<std::array<Index, 3>>& planes, Index a, Index b, Index u, Index w,
                      Point_3& out) const
  {
    const auto& m = m_ws.mesh();
    auto xyz = [&](Index v) {
      const Point_3& P = m.points[v];
      return std::array<double, 3>{CGAL::to_double(P.x()), CGAL::to_double(P.y()), CGAL::to_double(P.z())};
    };
    struct Plane
    {
      double n[3], d;
    };
    std::vector<Plane> hs;
    for(const auto& f : planes)
    {
      Plane h;
      if(!unit_normal(f, h.n))
        return false;
      const auto p0 = xyz(f[0]);
      h.d = h.n[0] * p0[0] + h.n[1] * p0[1] + h.n[2] * p0[2];
      hs.push_back(h);
    }
    const auto A = xyz(a), B = xyz(b), U = xyz(u), W = xyz(w);
    const double uw[3] = {W[0] - U[0], W[1] - U[1], W[2] - U[2]};
    const double luw = uw[0] * uw[0] + uw[1] * uw[1] + uw[2] * uw[2];
    double best = 0, at[3] = {0, 0, 0};
    for(int i = 1; i < 10; ++i)
    {
      const double t = i / 10.0;
      const double P[3] = {A[0] + t * (B[0] - A[0]), A[1] + t * (B[1] - A[1]), A[2] + t * (B[2] - A[2])};
      const double s = ((P[0] - U[0]) * uw[0] + (P[1] - U[1]) * uw[1] + (P[2] - U[2]) * uw[2]) / luw;
      const double off[3] = {P[0] - U[0] - s * uw[0], P[1] - U[1] - s * uw[1], P[2] - U[2] - s * uw[2]};
      for(double lambda : {0.05, 0.1, 0.2, 0.4, 0.8, -0.5, -1.0, -1.5, -2.0})
      {
        const double x[3] = {P[0] + lambda * off[0], P[1] + lambda * off[1], P[2] + lambda * off[2]};
        double depth = std::numeric_limits<double>::infinity();
        for(const Plane& h : hs) // inner side: below the outward plane
          depth = std::min(depth, h.d - (h.n[0] * x[0] + h.n[1] * x[1] + h.n[2] * x[2]));
        if(depth > best)
          best = depth, std::copy(x, x + 3, at);
      }
    }
    if(!(best > 0))
      return false;
    out = Point_3(at[0], at[1], at[2]);
    return true;
  }

  // by_schoenhardt_point() at the crossed edge (u, w).
  bool schoenhardt_point_at(Index u, Index w, Index a, Index b)
  {
    if(m_ws.is_hard_edge(u, w))
      return false;
    std::vector<Index> cells, ring;
    if(!m_ws.edge_ring(u, w, cells, ring))
      return false;
    const int n = int(ring.size());
    const int ia = int(std::find(ring.begin(), ring.end(), a) - ring.begin());
    const int ib = int(std::find(ring.begin(), ring.end(), b) - ring.begin());
    if(ia == n || ib == n)
      return false;
    const auto& m = m_ws.mesh();
    // The arc the segment passes first (TetGen's), then the other one.
    const bool passes_first = m_ws.orient(u, w, a, b) == CGAL::POSITIVE;
    for(int attempt = 0; attempt < 2; ++attempt)
    {
      const bool dir = (attempt == 0) != passes_first;
      const int i = dir ? ib : ia, len = ((dir ? ia : ib) - i + n) % n;
      const Index p = ring[i], q = ring[(i + len) % n];
      if(len < 2 || len > max_arc)
        continue; // p, q adjacent (then (a, b) is an edge), or a long arc (see max_arc)
      std::vector<Index> arc;
      std::vector<Cell> old;
      for(int k = 0; k < len; ++k)
      {
        arc.push_back(cells[(i + k) % n]);
        old.push_back(m.cells[arc.back()]);
      }
      std::vector<Region_face> faces;
      m_fill.boundary(arc, faces);
      std::vector<std::array<Index, 3>> planes;
      for(const Region_face& f : faces)
        planes.push_back({f.x, f.y, f.z});
      planes.push_back({u, p, q});
      planes.push_back({w, q, p});
      Point_3 x;
      if(!deepest_sample(planes, a, b, u, w, x) || !sees(faces, x) ||
         m_ws.orient(m.points[u], m.points[p], m.points[q], x) != CGAL::NEGATIVE ||
         m_ws.orient(m.points[w], m.points[q], m.points[p], x) != CGAL::NEGATIVE)
        continue;
      const Index sv = m_ws.add_point(x);
      std::vector<Index> slots;
      if(!m_ws.replace(arc, Cavity_fill<GT>::cone(faces, sv), nullptr, &slots))
      {
        m_ws.remove_last_point();
        continue;
      }
      const std::array<Index, 2> want{a, b};
      if(m_ws.remove_edge(u, w, &want))
      {
        ++m_ws.counts().steiner_points;
        return true;
      }
      if(!m_ws.replace(slots, old))
        return false; // not expected (the old cells tile the cone's region); the cone is valid anyway
      m_ws.remove_last_point();
    }
    return false;
  }

  double squared_length(Index a, Index b) const
  {
    const auto& m = m_ws.mesh();
    double s = 0;
    for(int k = 0; k < 3; ++k)
    {
      const double d = CGAL::to_double(m.points[a][k]) - CGAL::to_double(m.points[b][k]);
      s += d * d;
    }
    return s;
  }

public:
  /// The unit normal of the triangle f (right-handed), false if it is degenerate.
  bool unit_normal(const Triple& f, double* n) const
  {
    const auto& m = m_ws.mesh();
    double P[3][3];
    for(int j = 0; j < 3; ++j)
    {
      P[j][0] = CGAL::to_double(m.points[f[j]].x());
      P[j][1] = CGAL::to_double(m.points[f[j]].y());
      P[j][2] = CGAL::to_double(m.points[f[j]].z());
    }
    const double u[3] = {P[1][0] - P[0][0], P[1][1] - P[0][1], P[1][2] - P[0][2]};
    const double w[3] = {P[2][0] - P[0][0], P[2][1] - P[0][1], P[2][2] - P[0][2]};
    n[0] = u[1] * w[2] - u[2] * w[1];
    n[1] = u[2] * w[0] - u[0] * w[2];
    n[2] = u[0] * w[1] - u[1] * w[0];
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if(!(l > 0))
      return false;
    for(int k = 0; k < 3; ++k)
      n[k] /= l;
    return true;
  }

  /*!
   * The cell strictly holding p, by a visibility walk from `start` (the
   * face to cross is picked in a rotating order so that the walk cannot
   * cycle for long), or `no_index`.
   */
  Index walk_to(const Point_3& p, Index start) const
  {
    const auto& m = m_ws.mesh();
    Index c = start;
    if(c == no_index || !m.alive[c])
      return no_index;
    for(std::size_t step = 0, turn = 0; step < m.cells.size(); ++step, ++turn)
    {
      int exit = -1;
      for(int k = 0; k < 4 && exit < 0; ++k)
      {
        const int i = int((k + turn) & 3);
        const Index x = m.cells[c][outward_facet[i][0]], y = m.cells[c][outward_facet[i][1]],
                    z = m.cells[c][outward_facet[i][2]];
        if(m_ws.orient(m.points[x], m.points[y], m.points[z], p) == CGAL::POSITIVE)
          exit = i;
      }
      if(exit < 0)
        return c;
      c = m.neighbors[c][exit];
      if(c == no_index)
        return no_index;
    }
    return no_index;
  }

  /// Whether unblock_face() may remove a reflex edge by a trial (off by default).
  void allow_reflex_trials(bool on) { m_reflex_trials = on; }

private:
  /*!
   * The 2-3 flip of face `i` of cell `c` (holding `s`) failed: an edge of
   * the face is reflex. Removing that edge so that the two apexes of the
   * face get joined is the flip that unblocks it (TetGen's n-to-m flips);
   * else the reflex edge is removed any way that helps segment (s, t).
   */
  bool unblock_face(Index c, int i, Index s, Index t = no_index)
  {
    const auto& m = m_ws.mesh();
    const Index d = m.neighbors[c][i];
    if(d == no_index)
      return false;
    const int j = m.neighbor_index(d, c);
    if(j < 0)
      return false;
    const Index p = m.cells[d][j];
    const std::array<Index, 3> f{m.cells[c][(i + 1) & 3], m.cells[c][(i + 2) & 3], m.cells[c][(i + 3) & 3]};
    const std::array<Index, 2> want{s, p};
    for(int k = 0; k < 3; ++k)
      if(m_ws.remove_edge(f[k], f[(k + 1) % 3], &want))
        return true;
    // A reflex edge of the face (s and the apex p on either side of its
    // plane with the face's third vertex) must go: by any valid removal,
    // after shrinking its ring if need be (TetGen's flipnm). The flips are
    // a trial, kept only if the edge goes and, given the segment's other
    // end t, fewer cells then meet the segment; else they are undone
    // (TetGen's unflip), so that a failed or useless attempt leaves the
    // mesh as it was (keeping them lost kept CAD copies:
    // doc/boundary_recovery.md, "Two passes").
    if(!m_reflex_trials)
      return false;
    std::size_t before = 0;
    if(t != no_index)
    {
      std::vector<Index> cavity;
      segment_cavity(s, t, cavity);
      before = cavity.size();
    }
    for(int k = 0; k < 3; ++k)
    {
      const Index x = f[k], y = f[(k + 1) % 3], z = f[(k + 2) % 3];
      if(m_ws.orient(x, y, s, p) == m_ws.orient(x, y, s, z))
        continue;
      m_ws.begin_trial();
      std::size_t budget = shrink_budget;
      bool kept = remove_by_shrinking(x, y, link_levels, budget);
      if(kept && t != no_index)
      {
        std::vector<Index> cavity;
        segment_cavity(s, t, cavity);
        kept = cavity.size() < before;
      }
      if(kept)
      {
        m_ws.keep_trial();
        return true;
      }
      m_ws.undo_trial();
    }
    return false;
  }

  /// Removes (v, r) so that the diagonal's ends get joined: with it, or as
  /// the 3-2 flip when they are all the ring there is.
  bool remove_taking_out(Index v, Index r, const std::array<Index, 2>& diagonal)
  {
    std::vector<Index> cells, ring;
    if(!m_ws.edge_ring(v, r, cells, ring))
      return false;
    return ring.size() == 3 ? m_ws.remove_edge(v, r) : m_ws.remove_edge(v, r, &diagonal);
  }

  /// Link levels of the ring shrinking, and the edge removals one trial may try.
  static constexpr int link_levels = 4;
  static constexpr std::size_t shrink_budget = 256;

  /// Removes edge (x, y), taking vertices out of its ring first while no
  /// removal is valid.
  bool remove_by_shrinking(Index x, Index y, int levels, std::size_t& budget)
  {
    while(budget > 0)
    {
      --budget;
      if(m_ws.remove_edge(x, y))
        return true;
      if(levels == 0 || !shrink_ring(x, y, levels, budget))
        return false;
    }
    return false;
  }

  /*!
   * Takes one vertex r out of the ring of (x, y): by the 2-3 flip of the
   * face (x, y, r), or else by removing (y, r) or (x, r) with the diagonal
   * (e, d) of r's ring neighbours (so that x, or y, is an ear and the ring
   * of (x, y) gets e and d adjacent), itself shrunk one level down if need be.
   */
  bool shrink_ring(Index x, Index y, int levels, std::size_t& budget)
  {
    if(m_ws.is_hard_edge(x, y))
      return false;
    std::vector<Index> cells, ring;
    if(!m_ws.edge_ring(x, y, cells, ring) || ring.size() <= 3)
      return false;
    const auto& m = m_ws.mesh();
    const std::size_t n = ring.size();
    for(std::size_t k = 0; k < n && budget > 0; ++k)
    {
      // cells[k] is (x, y, ring[k], ring[k+1]); its face opposite ring[k+1] is (x, y, ring[k]).
      const Index c = cells[k];
      const int i = m.index_of(c, ring[(k + 1) % n]);
      if(m_ws.flip23(c, i))
        return true;
    }
    for(std::size_t k = 0; k < n && budget > 0; ++k)
    {
      const Index r = ring[k], e = ring[(k + n - 1) % n], d = ring[(k + 1) % n];
      const std::array<Index, 2> diagonal{e, d};
      for(Index axis : {y, x})
      {
        if(budget == 0)
          break;
        --budget;
        if(m_ws.is_hard_edge(axis, r))
          continue;
        if(remove_taking_out(axis, r, diagonal))
          return true;
        if(levels > 1 && shrink_ring(axis, r, levels - 1, budget) && remove_taking_out(axis, r, diagonal))
          return true;
      }
    }
    return false;
  }

  /*!
   * Removes the edge (u, w) that segment (s, t) crosses, choosing the ring
   * triangulation that makes (s, t) if t is on the ring, else the edge from
   * s to the ring vertex across (u, w) in the plane of (s, u, w) (the flip
   * of a flat region), else the best one.
   */
  bool remove_crossed_edge(Index u, Index w, Index s, Index t)
  {
    std::array<Index, 2> want{s, t};
    if(m_ws.remove_edge(u, w, &want))
      return true;
    // The ring vertices nearest the plane of (s, u, w) first: in a flat or
    // nearly flat region (a CAD face, rotated: not exactly coplanar any
    // more) the flip that helps joins s to the vertex across (u, w).
    std::vector<Index> cells, ring;
    if(m_ws.edge_ring(u, w, cells, ring))
    {
      const auto& m = m_ws.mesh();
      std::vector<std::pair<double, Index>> order;
      for(Index r : ring)
        if(r != s)
        {
          const double vol = std::abs(orientation_det(m.points[s], m.points[u], m.points[w], m.points[r]));
          order.emplace_back(vol / (1e-300 + squared_length(s, r) * std::sqrt(squared_length(u, w))), r);
        }
      std::sort(order.begin(), order.end());
      for(std::size_t k = 0; k < order.size() && k < 4; ++k)
      {
        want = {s, order[k].second};
        if(m_ws.remove_edge(u, w, &want))
          return true;
      }
    }
    if(m_ws.orient(s, t, u, w) == CGAL::ZERO && flip_in_plane(u, w, s, t))
      return true;
    return m_ws.remove_edge(u, w);
  }

public:
  /*!
   * The flip of edge (u, w) in the plane it shares with the segment (a, b)
   * it crosses (an exactly planar face of the input): its two ring
   * vertices p and q in that plane make the other diagonal of the quad
   * (u, p, w, q), if that quad is strictly convex, as an edge flip of a 2D
   * triangulation would (two_cone_flip()). Repeated, this inserts the
   * segment into the plane's triangulation (Sloan's edge insertion),
   * whatever the rings above and below the plane look like.
   */
  bool flip_in_plane(Index u, Index w, Index a, Index b)
  {
    const auto& m = m_ws.mesh();
    std::vector<Index> cells, ring;
    if(!m_ws.edge_ring(u, w, cells, ring))
      return false;
    const Index ref = (a == u || a == w) ? b : a; // in the plane, off the line (u, w)
    std::vector<Index> flat;
    for(Index r : ring)
      if(m_ws.orient(u, w, ref, r) == CGAL::ZERO)
        flat.push_back(r);
    if(flat.size() != 2)
      return false;
    const auto coplanar_orientation = GT().coplanar_orientation_3_object();
    const auto collinear = GT().collinear_3_object();
    const Point_3 &U = m.points[u], &W = m.points[w], &P = m.points[flat[0]], &Q = m.points[flat[1]];
    // A strictly convex quad (u, p, w, q), else (p, q) is not inside it
    // (the collinear cases first: coplanar_orientation() needs a triangle).
    if(collinear(U, W, P) || collinear(U, W, Q) || collinear(P, Q, U) || collinear(P, Q, W) ||
       coplanar_orientation(U, W, P, Q) != CGAL::NEGATIVE || coplanar_orientation(P, Q, U, W) != CGAL::NEGATIVE)
      return false;
    return two_cone_flip(u, w, flat[0], flat[1]);
  }

  /*!
   * Removes edge (u, w) for the diagonal (p, q) of two of its ring
   * vertices: by a ring triangulation with (p, q) (remove_edge()), else by
   * the two triangles (p, q, u) and (p, q, w), which split the star of
   * (u, w) in two sides (the ring's arcs from p to q and from q to p), each
   * re-filled as a cone over its ring faces and the two triangles: from a
   * ring vertex that sees them all, else from a free point of the side's
   * kernel, else from a point ever closer to the middle of (u, w) or of
   * (p, q), on the side's side. Where (u, p, w, q) is a strictly convex
   * planar quad, a side always has such a point: those just off the plane
   * by the middle of (u, w) see its faces strictly. replace() checks it all.
   */
  bool two_cone_flip(Index u, Index w, Index p, Index q)
  {
    const std::array<Index, 2> want{p, q};
    if(m_ws.remove_edge(u, w, &want))
      return true;
    const auto& m = m_ws.mesh();
    std::vector<Index> cells, ring;
    if(!m_ws.edge_ring(u, w, cells, ring) || m_ws.is_hard_edge(u, w))
      return false;
    const std::size_t n = ring.size();
    const std::size_t ip = std::size_t(std::find(ring.begin(), ring.end(), p) - ring.begin()),
                      iq = std::size_t(std::find(ring.begin(), ring.end(), q) - ring.begin());
    if(ip == n || iq == n || (ip + 1) % n == iq || (iq + 1) % n == ip)
      return false; // not on the ring, or a ring edge
    // Cell k, (u, w, ring[k], ring[k + 1]), is on side 0 for k in [ip, iq).
    std::vector<char> side_of(cells.size(), 1);
    for(std::size_t k = ip; k != iq; k = (k + 1) % n)
      side_of[k] = 0;
    std::vector<Region_face> outer, side[2];
    m_fill.boundary(cells, outer);
    for(const Region_face& f : outer)
      side[std::size_t(side_of[std::size_t(std::find(cells.begin(), cells.end(), f.cell) - cells.begin())])].push_back(f);
    // Each side's ring vertex farthest from the plane of (p, q, u) tells
    // which way the side lies from the new triangles.
    const Point_3 U = m.points[u], W = m.points[w], P = m.points[p], Q = m.points[q]; // add_point() may move them
    Index ref[2] = {no_index, no_index};
    for(int sd = 0; sd < 2; ++sd)
    {
      double far = 0;
      for(std::size_t k = sd == 0 ? (ip + 1) % n : (iq + 1) % n; k != (sd == 0 ? iq : ip); k = (k + 1) % n)
      {
        const double d = std::abs(orientation_det(P, Q, U, m.points[ring[k]]));
        if(d > far || ref[sd] == no_index)
          far = d, ref[sd] = ring[k];
      }
    }
    if(ref[0] == no_index || ref[1] == no_index)
      return false;
    const CGAL::Orientation o0 = m_ws.orient(p, q, u, ref[0]), o1 = m_ws.orient(p, q, w, ref[0]);
    if(o0 == CGAL::ZERO || o1 == CGAL::ZERO || m_ws.orient(p, q, u, ref[1]) != -o0 ||
       m_ws.orient(p, q, w, ref[1]) != -o1)
      return false; // the triangles do not part the sides
    // Outward from side 0 is away from ref[0].
    side[0].push_back(o0 == CGAL::NEGATIVE ? Region_face{p, q, u, no_index} : Region_face{q, p, u, no_index});
    side[0].push_back(o1 == CGAL::NEGATIVE ? Region_face{p, q, w, no_index} : Region_face{q, p, w, no_index});
    side[1].push_back(o0 == CGAL::NEGATIVE ? Region_face{q, p, u, no_index} : Region_face{p, q, u, no_index});
    side[1].push_back(o1 == CGAL::NEGATIVE ? Region_face{q, p, w, no_index} : Region_face{p, q, w, no_index});

    std::vector<Cell> fresh;
    std::size_t added = 0;
    auto take_back = [&]() {
      for(; added > 0; --added)
        m_ws.remove_last_point();
      return false;
    };
    double normal[3];
    if(!unit_normal(Triple{p, q, u}, normal))
      return false;
    for(int sd = 0; sd < 2; ++sd)
    {
      const std::vector<Region_face>& faces = side[sd];
      Index apex = no_index;
      for(std::size_t k = 0; k < n && apex == no_index; ++k)
        if(ring[k] != p && ring[k] != q && sees(faces, m.points[ring[k]], ring[k]))
          apex = ring[k];
      if(apex == no_index)
      {
        std::vector<std::array<Index, 3>> tri;
        for(const Region_face& f : faces)
          tri.push_back({f.x, f.y, f.z});
        Point_3 x;
        bool found = kernel_point(m.points, tri, x, m_ws.kernel_solver()) && sees(faces, x);
        // Else by the middle of (u, w) or of (p, q), off the triangles, ever closer.
        const double sign = m_ws.orient(p, q, u, ref[sd]) == CGAL::POSITIVE ? 1.0 : -1.0;
        const double h0 = 0.25 * std::sqrt(std::min(squared_length(u, w), squared_length(p, q)));
        for(int halving = 0; halving < 40 && !found; ++halving)
          for(int mid = 0; mid < 2 && !found; ++mid)
          {
            const Point_3 &A = mid == 0 ? U : P, &B = mid == 0 ? W : Q;
            const double h = sign * h0 / double(std::uint64_t(1) << halving);
            x = Point_3((CGAL::to_double(A.x()) + CGAL::to_double(B.x())) / 2 + h * normal[0],
                        (CGAL::to_double(A.y()) + CGAL::to_double(B.y())) / 2 + h * normal[1],
                        (CGAL::to_double(A.z()) + CGAL::to_double(B.z())) / 2 + h * normal[2]);
            found = sees(faces, x);
          }
        if(!found)
          return take_back();
        apex = m_ws.add_point(x);
        ++added;
      }
      const std::vector<Cell> cone = Cavity_fill<GT>::cone(faces, apex);
      fresh.insert(fresh.end(), cone.begin(), cone.end());
    }
    if(!m_ws.replace(cells, fresh))
      return take_back();
    ++m_ws.counts().cavities;
    m_ws.counts().cavity_cells += cells.size();
    m_ws.counts().steiner_points += added;
    return true;
  }

private:
  /*!
   * Whether segment (a, b), a being a vertex of c, enters the closed cone of
   * c at a: b on no face's outer side, a's faces taken with b for their
   * other vertex. `zeros` counts the faces b is in the plane of, `zero` the
   * last such vertex slot.
   */
  bool enters(Index c, Index a, Index b, int* zeros = nullptr, int* zero = nullptr) const
  {
    const auto& m = m_ws.mesh();
    const int ia = m.index_of(c, a);
    for(int j = 0; j < 4; ++j)
    {
      if(j == ia)
        continue;
      std::array<Point_3, 4> q;
      for(int k = 0; k < 4; ++k)
        q[k] = m.points[m.cells[c][k]];
      q[j] = m.points[b];
      const CGAL::Orientation o = m_ws.orient(q[0], q[1], q[2], q[3]);
      if(o == CGAL::NEGATIVE)
        return false;
      if(o == CGAL::ZERO && zeros)
      {
        ++*zeros;
        *zero = j;
      }
    }
    return true;
  }


  // Whether the open segments (a, b) and (x, y) cross at one point.
  bool crosses_segment(Index a, Index b, Index x, Index y) const
  {
    if(a == x || a == y || b == x || b == y || m_ws.orient(a, b, x, y) != CGAL::ZERO)
      return false;
    const auto& m = m_ws.mesh();
    const auto coplanar_orientation = GT().coplanar_orientation_3_object();
    const auto collinear = GT().collinear_3_object();
    const Point_3 &A = m.points[a], &B = m.points[b], &X = m.points[x], &Y = m.points[y];
    if(collinear(A, B, X) || collinear(A, B, Y) || collinear(X, Y, A))
      return false;
    return coplanar_orientation(A, B, X, Y) == CGAL::NEGATIVE && coplanar_orientation(X, Y, A, B) == CGAL::NEGATIVE;
  }

  /// Flips any face the segment crosses, or removes any edge it crosses.
  bool flip_along(Index a, Index b)
  {
    std::vector<Index> cavity;
    segment_cavity(a, b, cavity);
    const auto& m = m_ws.mesh();
    std::vector<std::pair<Index, int>> faces;
    std::vector<std::pair<Index, Index>> edges;
    for(Index c : cavity)
    {
      const auto t = m.cells[c];
      for(int i = 0; i < 4; ++i)
      {
        const Index nb = m.neighbors[c][i];
        if(nb != no_index && nb > c && m_ws.segment_crosses_triangle(a, b, t[(i + 1) & 3], t[(i + 2) & 3], t[(i + 3) & 3]))
          faces.emplace_back(c, i);
        for(int j = i + 1; j < 4; ++j)
          if(crosses_segment(a, b, t[i], t[j]))
            edges.emplace_back(std::min(t[i], t[j]), std::max(t[i], t[j]));
      }
    }
    for(const auto& f : faces)
      if(m.alive[f.first] && m_ws.flip23(f.first, f.second))
        return true;
    for(const auto& f : faces)
      if(m.alive[f.first] && unblock_face(f.first, f.second, m.cells[f.first][f.second]))
        return true;
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for(const auto& e : edges)
      if(remove_crossed_edge(e.first, e.second, a, b))
        return true;
    return false;
  }

  Recovery_workspace<GT>& m_ws;
  Cavity_fill<GT> m_fill;
  bool m_reflex_trials = false;
};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RECOVERY_RECOVER_EDGES_H
