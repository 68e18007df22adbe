// Per-tetrahedron shape measures used by the quality report (and usable by
// the sliver policies): dihedral angles, radius ratio, radius-edge ratio and
// the paper's edge-length standard deviation criterion (§3.9).
#ifndef REVISED_DELAUNAY_INTERNAL_QUALITY_MEASURES_H
#define REVISED_DELAUNAY_INTERNAL_QUALITY_MEASURES_H

#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Local vertex pairs of the six edges of a tet, in the order used by
 * `Tet_measures::dihedral`: (0,1) (0,2) (0,3) (1,2) (1,3) (2,3).
 */
constexpr int tet_edge_vertices[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/*!
 * \brief All shape measures of one tet, computed in double precision.
 *
 * The measures are unsigned: an inverted tet gets the same values as its
 * mirror image (orientation is the business of `validation.h`, which uses
 * exact predicates).
 *
 * - `dihedral[e]`: interior dihedral angle at edge `tet_edge_vertices[e]`, radians.
 * - `radius_ratio`: 3 * inradius / circumradius, 1 for the regular tet,
 *   0 for a flat one.
 * - `radius_edge_ratio`: circumradius / shortest edge; sqrt(6)/4 ~ 0.612 for
 *   the regular tet (its minimum), +inf for a flat tet.
 * - `edge_sd_ratio`: the *population* standard deviation of the six edge
 *   lengths (divided by 6, not 5: the six edges are the whole population, not
 *   a sample of it) over their mean. 0 for the regular tet; +inf when all
 *   four points coincide.
 */
struct Tet_measures
{
  std::array<double, 6> dihedral{};
  double min_dihedral = 0;
  double max_dihedral = 0;
  double volume = 0;     ///< signed, positive for a positively oriented tet
  double six_volume = 0; ///< 6 * volume before the division (sums stay exact longer)
  double radius_ratio = 0;
  double radius_edge_ratio = 0;
  double edge_sd_ratio = 0;
  double min_edge = 0;
  double max_edge = 0;
};

// Small vector helpers, in their own namespace so that they cannot collide
// with helpers of other internal headers.
namespace qm {

/// A point or vector in plain double coordinates.
using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

/// Any CGAL point (any kernel) to doubles.
template <class Point>
Vec3 to_vec3(const Point& p)
{
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

/// Radians to degrees.
inline double to_degrees(double radians) { return radians * (180.0 / 3.14159265358979323846); }

} // namespace qm

/*!
 * Computes every measure of the tet (p[0], p[1], p[2], p[3]).
 *
 * Dihedral angles come from the face normals with atan2, which stays accurate
 * near 0 and pi where acos of a dot product loses half the digits.
 */
inline Tet_measures tet_measures(const std::array<qm::Vec3, 4>& p)
{
  using namespace qm;
  constexpr double inf = std::numeric_limits<double>::infinity();
  Tet_measures m;

  // Normals of the faces opposite each vertex, all pointing to the same side
  // (outward for a positive tet, inward for a negative one); the dihedral
  // angle only needs them consistent.
  static constexpr int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::array<Vec3, 4> n;
  double area_sum = 0;
  for(int k = 0; k < 4; ++k)
  {
    n[k] = cross(sub(p[face[k][1]], p[face[k][0]]), sub(p[face[k][2]], p[face[k][0]]));
    area_sum += 0.5 * norm(n[k]);
  }

  m.min_dihedral = inf;
  m.max_dihedral = -inf;
  std::array<double, 6> len;
  double len_sum = 0;
  for(int e = 0; e < 6; ++e)
  {
    const int i = tet_edge_vertices[e][0], j = tet_edge_vertices[e][1];
    // The two faces meeting at edge ij are those opposite the other two vertices.
    const int k = tet_edge_vertices[5 - e][0], l = tet_edge_vertices[5 - e][1];
    const double a = std::atan2(norm(cross(n[k], n[l])), -dot(n[k], n[l]));
    m.dihedral[e] = a;
    m.min_dihedral = std::min(m.min_dihedral, a);
    m.max_dihedral = std::max(m.max_dihedral, a);
    len[e] = norm(sub(p[j], p[i]));
    len_sum += len[e];
  }
  m.min_edge = *std::min_element(len.begin(), len.end());
  m.max_edge = *std::max_element(len.begin(), len.end());

  const double mean = len_sum / 6;
  double var = 0;
  for(double l : len)
    var += (l - mean) * (l - mean);
  var /= 6;
  m.edge_sd_ratio = mean > 0 ? std::sqrt(var) / mean : inf;

  // With a, b, c the edges from p0 and D = a.(b x c) = 6 * volume:
  // circumradius R = |alpha| / (2|D|), alpha = |a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b);
  // inradius r = 3|V| / area = |D| / (2 area); so 3r/R = 3 D^2 / (area |alpha|).
  const Vec3 a = sub(p[1], p[0]), b = sub(p[2], p[0]), c = sub(p[3], p[0]);
  const Vec3 bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  const double D = dot(a, bc);
  m.six_volume = D;
  m.volume = D / 6;
  const double aa = dot(a, a), bb = dot(b, b), cc = dot(c, c);
  const Vec3 alpha{aa * bc[0] + bb * ca[0] + cc * ab[0], aa * bc[1] + bb * ca[1] + cc * ab[1],
                   aa * bc[2] + bb * ca[2] + cc * ab[2]};
  const double alpha_norm = norm(alpha);
  if(D == 0 || area_sum == 0 || alpha_norm == 0)
  {
    m.radius_ratio = 0;
    m.radius_edge_ratio = inf;
  }
  else
  {
    m.radius_ratio = std::min(1.0, 3 * D * D / (area_sum * alpha_norm));
    const double R = alpha_norm / (2 * std::abs(D));
    m.radius_edge_ratio = m.min_edge > 0 ? R / m.min_edge : inf;
  }
  return m;
}

/// `tet_measures` on four CGAL points of any kernel.
template <class Point>
Tet_measures tet_measures(const Point& p0, const Point& p1, const Point& p2, const Point& p3)
{
  return tet_measures(std::array<qm::Vec3, 4>{qm::to_vec3(p0), qm::to_vec3(p1), qm::to_vec3(p2), qm::to_vec3(p3)});
}

/// The paper's sliver criterion (§3.9): edge-length SD over mean above `A0`.
inline bool is_edge_sd_sliver(const Tet_measures& m, double A0) { return !(m.edge_sd_ratio <= A0); }

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_QUALITY_MEASURES_H
