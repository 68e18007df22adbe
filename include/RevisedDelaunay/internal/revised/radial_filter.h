// §3.6 of the paper: keep the preset points inside the surface (the radial
// method, i.e. the ray-crossing oracle), and drop those too close to it.
#ifndef REVISED_DELAUNAY_INTERNAL_RADIAL_FILTER_H
#define REVISED_DELAUNAY_INTERNAL_RADIAL_FILTER_H

#include <RevisedDelaunay/AABB_inside_oracle_3.h>

#include <CGAL/Bbox_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// What the radial filter did with the preset points.
struct Radial_filter_counts
{
  std::size_t preset = 0;
  std::size_t outside = 0;      ///< not strictly inside (radial test)
  std::size_t inside = 0;       ///< passed the radial test
  std::size_t margin = 0;       ///< inside, but closer than the margin to the surface
  std::size_t protection = 0;   ///< inside a surface facet's protecting ball
  std::size_t kept = 0;
};

/*!
 * Diametral (smallest enclosing) ball of a triangle: centre and squared
 * radius. For an obtuse triangle it is the ball on the longest edge.
 */
template <class Point_3>
void diametral_ball(const Point_3& a, const Point_3& b, const Point_3& c, std::array<double, 3>& center,
                    double& r2)
{
  const double P[3][3] = {{CGAL::to_double(a.x()), CGAL::to_double(a.y()), CGAL::to_double(a.z())},
                          {CGAL::to_double(b.x()), CGAL::to_double(b.y()), CGAL::to_double(b.z())},
                          {CGAL::to_double(c.x()), CGAL::to_double(c.y()), CGAL::to_double(c.z())}};
  auto d2 = [&](int i, int j) {
    double s = 0;
    for(int k = 0; k < 3; ++k)
      s += (P[i][k] - P[j][k]) * (P[i][k] - P[j][k]);
    return s;
  };
  const double e[3] = {d2(1, 2), d2(0, 2), d2(0, 1)}; // opposite vertex 0, 1, 2
  for(int i = 0; i < 3; ++i)
  {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if(e[i] >= e[j] + e[k]) // obtuse (or right) at vertex i: ball on edge jk
    {
      for(int m = 0; m < 3; ++m)
        center[m] = 0.5 * (P[j][m] + P[k][m]);
      r2 = 0.25 * e[i];
      return;
    }
  }
  // Circumcentre of an acute triangle, in the plane of the triangle.
  double u[3], v[3];
  for(int m = 0; m < 3; ++m)
  {
    u[m] = P[1][m] - P[0][m];
    v[m] = P[2][m] - P[0][m];
  }
  const double w[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double uu = e[2], vv = e[1];
  // c = (|u|^2 (v x w) + |v|^2 (w x u)) / (2 |w|^2)
  const double vxw[3] = {v[1] * w[2] - v[2] * w[1], v[2] * w[0] - v[0] * w[2], v[0] * w[1] - v[1] * w[0]};
  const double wxu[3] = {w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]};
  r2 = 0;
  for(int m = 0; m < 3; ++m)
  {
    const double off = (uu * vxw[m] + vv * wxu[m]) / (2 * w2);
    center[m] = P[0][m] + off;
    r2 += off * off;
  }
}

/// What the radial filter says of one point.
enum class Radial_verdict
{
  outside,    ///< not strictly inside (radial test)
  margin,     ///< inside, but closer than the margin to the surface
  protection, ///< inside a surface facet's protecting ball
  kept
};

/*!
 * The radial test and the margin, one point at a time: a point is kept when
 * it is strictly inside the surface, at least `margin` from it and, if
 * `protect_scale > 0`, outside every surface facet's diametral ball scaled
 * by `protect_scale`. A facet whose diametral ball holds no other vertex is
 * a Delaunay face (it is Gabriel), so the protection keeps the interior
 * points from breaking surface facets. The verdict depends on the point
 * alone, so a caller may ask only for the points its cheaper tests keep.
 */
template <class TriangleMesh, class GT>
class Radial_filter
{
public:
  using Oracle = AABB_inside_oracle_3<TriangleMesh, GT>;

  Radial_filter(const Oracle& oracle, const TriangleMesh& surface, double margin, double protect_scale)
    : m_oracle(oracle), m_surface(surface), m_margin2(margin * margin), m_protect2(protect_scale * protect_scale)
  {
    // The largest protecting radius, to skip the facet query far from the surface.
    if(protect_scale > 0)
      for(auto f : faces(surface))
        m_max_r2 = std::max(m_max_r2, ball_of(f).second * m_protect2);
    m_max_r = std::sqrt(m_max_r2);
  }

  /// The verdict on `p`; `squared_distance`, if given, gets p's squared
  /// distance to the surface when the radial test passes.
  template <class Point_3>
  Radial_verdict operator()(const Point_3& p, double* squared_distance = nullptr) const
  {
    if(m_oracle(p) != CGAL::ON_BOUNDED_SIDE)
      return Radial_verdict::outside;
    const double d2 = CGAL::to_double(m_oracle.squared_distance(p));
    if(squared_distance != nullptr)
      *squared_distance = d2;
    if(d2 < m_margin2)
      return Radial_verdict::margin;
    if(m_protect2 > 0 && d2 < m_max_r2)
    {
      const double r = m_max_r;
      const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y()), z = CGAL::to_double(p.z());
      m_near.clear();
      m_oracle.tree().all_intersected_primitives(CGAL::Bbox_3(x - r, y - r, z - r, x + r, y + r, z + r),
                                                 std::back_inserter(m_near));
      for(auto f : m_near)
      {
        const auto [c, r2] = ball_of(f);
        const double dx = x - c[0], dy = y - c[1], dz = z - c[2];
        if(dx * dx + dy * dy + dz * dz < r2 * m_protect2)
          return Radial_verdict::protection;
      }
    }
    return Radial_verdict::kept;
  }

private:
  template <class Face>
  std::pair<std::array<double, 3>, double> ball_of(Face f) const
  {
    auto h = halfedge(f, m_surface);
    std::pair<std::array<double, 3>, double> b;
    diametral_ball(m_surface.point(source(h, m_surface)), m_surface.point(target(h, m_surface)),
                   m_surface.point(target(next(h, m_surface), m_surface)), b.first, b.second);
    return b;
  }

  const Oracle& m_oracle;
  const TriangleMesh& m_surface;
  double m_margin2, m_protect2;
  double m_max_r2 = 0, m_max_r = 0;
  mutable std::vector<typename Oracle::Primitive::Id> m_near; // scratch
};

/*!
 * `Radial_filter` on every point of `points`, with the counts.
 * Returns the kept points in their input order.
 */
template <class TriangleMesh, class GT, class Point_3>
std::vector<Point_3> radial_filter(const AABB_inside_oracle_3<TriangleMesh, GT>& oracle, const TriangleMesh& surface,
                                   const std::vector<Point_3>& points, double margin, double protect_scale,
                                   Radial_filter_counts& counts)
{
  counts = Radial_filter_counts();
  counts.preset = points.size();
  const Radial_filter<TriangleMesh, GT> filter(oracle, surface, margin, protect_scale);
  std::vector<Point_3> kept;
  for(const Point_3& p : points)
  {
    const Radial_verdict v = filter(p);
    counts.inside += v != Radial_verdict::outside;
    counts.outside += v == Radial_verdict::outside;
    counts.margin += v == Radial_verdict::margin;
    counts.protection += v == Radial_verdict::protection;
    if(v == Radial_verdict::kept)
      kept.push_back(p);
  }
  counts.kept = kept.size();
  return kept;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_RADIAL_FILTER_H
