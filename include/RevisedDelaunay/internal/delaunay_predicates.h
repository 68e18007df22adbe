// Semi-static floating-point filters and plain-double evaluations of the two
// predicates of the Delaunay core: orientation and in-sphere. The filters let
// the exact policy count how often arithmetic had to go beyond double.
#ifndef REVISED_DELAUNAY_INTERNAL_DELAUNAY_PREDICATES_H
#define REVISED_DELAUNAY_INTERNAL_DELAUNAY_PREDICATES_H

#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <cmath>
#include <cstddef>

namespace RevisedDelaunay {

/// Counters updated by the predicate policies (see `Delaunay_statistics`).
struct Predicate_counters
{
  std::size_t orientation_calls = 0;
  std::size_t in_sphere_calls = 0;
  /// calls the double filter could not decide (went to exact arithmetic)
  std::size_t filter_failures = 0;
};

namespace internal {

// 3x3 determinant of the rows (a, b, c).
inline double det3(double a0, double a1, double a2, double b0, double b1, double b2,
                   double c0, double c1, double c2)
{
  return a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);
}

/*!
 * Six times the signed volume of (p, q, r, s) in plain double, the same
 * expression and rounding as CGAL's static filter for `Orientation_3`.
 */
template <class P>
inline double orientation_det(const P& p, const P& q, const P& r, const P& s)
{
  const double px = CGAL::to_double(p.x()), py = CGAL::to_double(p.y()), pz = CGAL::to_double(p.z());
  return det3(CGAL::to_double(q.x()) - px, CGAL::to_double(q.y()) - py, CGAL::to_double(q.z()) - pz,
              CGAL::to_double(r.x()) - px, CGAL::to_double(r.y()) - py, CGAL::to_double(r.z()) - pz,
              CGAL::to_double(s.x()) - px, CGAL::to_double(s.y()) - py, CGAL::to_double(s.z()) - pz);
}

/*!
 * Semi-static filter for orientation. Returns POSITIVE/NEGATIVE when the
 * double determinant is certified, and sets `certain` to false otherwise
 * (including zero, which doubles cannot certify, and under/overflow ranges).
 * The error bound is the one derived for CGAL's static filter.
 */
template <class P>
inline CGAL::Orientation filtered_orientation(const P& p, const P& q, const P& r, const P& s,
                                              bool& certain)
{
  using CGAL::to_double;
  const double px = to_double(p.x()), py = to_double(p.y()), pz = to_double(p.z());
  const double qx = to_double(q.x()) - px, qy = to_double(q.y()) - py, qz = to_double(q.z()) - pz;
  const double rx = to_double(r.x()) - px, ry = to_double(r.y()) - py, rz = to_double(r.z()) - pz;
  const double sx = to_double(s.x()) - px, sy = to_double(s.y()) - py, sz = to_double(s.z()) - pz;
  double mx = std::fabs(qx), my = std::fabs(qy), mz = std::fabs(qz);
  mx = std::fmax(mx, std::fmax(std::fabs(rx), std::fabs(sx)));
  my = std::fmax(my, std::fmax(std::fabs(ry), std::fabs(sy)));
  mz = std::fmax(mz, std::fmax(std::fabs(rz), std::fabs(sz)));
  const double lo = std::fmin(mx, std::fmin(my, mz));
  const double hi = std::fmax(mx, std::fmax(my, mz));
  certain = false;
  if(!(lo >= 1e-97 && hi < 1e102)) // also rejects NaN
    return CGAL::ZERO;
  const double det = det3(qx, qy, qz, rx, ry, rz, sx, sy, sz);
  // Twice CGAL's bound: our evaluation order differs from theirs.
  const double eps = 2 * 5.1107127829973299e-15 * mx * my * mz;
  if(det > eps) { certain = true; return CGAL::POSITIVE; }
  if(det < -eps) { certain = true; return CGAL::NEGATIVE; }
  return CGAL::ZERO;
}

/*!
 * The lifted 4x4 in-sphere determinant in plain double, positive when `t` is
 * inside the sphere of a positively oriented (p, q, r, s) (CGAL's
 * `side_of_oriented_sphere` sign convention). If `bound` is not null it
 * receives the semi-static error bound of CGAL's filter, or a negative value
 * when the magnitudes are outside its certified range.
 */
template <class P>
inline double in_sphere_det(const P& p, const P& q, const P& r, const P& s, const P& t,
                            double* bound)
{
  const double tx = CGAL::to_double(t.x()), ty = CGAL::to_double(t.y()), tz = CGAL::to_double(t.z());
  const double ptx = CGAL::to_double(p.x()) - tx, pty = CGAL::to_double(p.y()) - ty, ptz = CGAL::to_double(p.z()) - tz;
  const double qtx = CGAL::to_double(q.x()) - tx, qty = CGAL::to_double(q.y()) - ty, qtz = CGAL::to_double(q.z()) - tz;
  const double rtx = CGAL::to_double(r.x()) - tx, rty = CGAL::to_double(r.y()) - ty, rtz = CGAL::to_double(r.z()) - tz;
  const double stx = CGAL::to_double(s.x()) - tx, sty = CGAL::to_double(s.y()) - ty, stz = CGAL::to_double(s.z()) - tz;
  const double pt2 = ptx * ptx + pty * pty + ptz * ptz;
  const double qt2 = qtx * qtx + qty * qty + qtz * qtz;
  const double rt2 = rtx * rtx + rty * rty + rtz * rtz;
  const double st2 = stx * stx + sty * sty + stz * stz;
  // Expansion along the lifted column of the rows (p, r, q, s) as in CGAL's
  // filter (q and r swapped), so that POSITIVE = inside.
  const double det = pt2 * det3(qtx, qty, qtz, rtx, rty, rtz, stx, sty, stz)
                     - qt2 * det3(ptx, pty, ptz, rtx, rty, rtz, stx, sty, stz)
                     + rt2 * det3(ptx, pty, ptz, qtx, qty, qtz, stx, sty, stz)
                     - st2 * det3(ptx, pty, ptz, qtx, qty, qtz, rtx, rty, rtz);
  if(bound != nullptr)
  {
    double mx = std::fmax(std::fmax(std::fabs(ptx), std::fabs(qtx)), std::fmax(std::fabs(rtx), std::fabs(stx)));
    double my = std::fmax(std::fmax(std::fabs(pty), std::fabs(qty)), std::fmax(std::fabs(rty), std::fabs(sty)));
    double mz = std::fmax(std::fmax(std::fabs(ptz), std::fabs(qtz)), std::fmax(std::fabs(rtz), std::fabs(stz)));
    const double lo = std::fmin(mx, std::fmin(my, mz));
    const double hi = std::fmax(mx, std::fmax(my, mz));
    if(!(lo >= 1e-58 && hi < 1e61))
      *bound = -1.0;
    else
      *bound = 2 * 1.2466136531027298e-13 * mx * my * mz * hi * hi; // twice CGAL's, as above
  }
  return det;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_DELAUNAY_PREDICATES_H
