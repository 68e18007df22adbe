// Semi-static floating-point filters and plain-double evaluations of the two
// predicates of the Delaunay core: orientation and in-sphere. The filters let
// the exact policy count how often arithmetic had to go beyond double.
#ifndef REVISED_DELAUNAY_INTERNAL_DELAUNAY_DELAUNAY_PREDICATES_H
#define REVISED_DELAUNAY_INTERNAL_DELAUNAY_DELAUNAY_PREDICATES_H

#include <CGAL/Interval_nt.h>
#include <CGAL/Simple_cartesian.h>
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
  /// of those, the calls interval arithmetic could not decide either: the
  /// ones the kernel evaluated with exact (multi-precision) numbers
  std::size_t exact_evaluations = 0;
};

namespace internal {

// Branchy max/min: std::fmax is a libm call unless -ffast-math.
inline double dmax(double a, double b) { return a > b ? a : b; }
inline double dmin(double a, double b) { return a < b ? a : b; }

// Error factors of the filters (CGAL's static-filter constants, doubled
// because our evaluation order differs from theirs): the absolute error of the
// determinant is below factor * mx * my * mz (orientation) and
// factor * mx * my * mz * max(mx, my, mz)^2 (in-sphere), where m* are the
// maxima of the absolute coordinate differences on each axis.
constexpr double orientation_error_factor = 2 * 5.1107127829973299e-15;
constexpr double in_sphere_error_factor = 2 * 1.2466136531027298e-13;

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
  mx = dmax(mx, dmax(std::fabs(rx), std::fabs(sx)));
  my = dmax(my, dmax(std::fabs(ry), std::fabs(sy)));
  mz = dmax(mz, dmax(std::fabs(rz), std::fabs(sz)));
  const double lo = dmin(mx, dmin(my, mz));
  const double hi = dmax(mx, dmax(my, mz));
  certain = false;
  if(!(lo >= 1e-97 && hi < 1e102)) // also rejects NaN
    return CGAL::ZERO;
  const double det = det3(qx, qy, qz, rx, ry, rz, sx, sy, sz);
  // Twice CGAL's bound: our evaluation order differs from theirs.
  const double eps = orientation_error_factor * mx * my * mz;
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
  // Laplace expansion by the (x, y) and (z, lift) column pairs of the rows
  // (p, r, q, s), the row order of CGAL's filter, so that POSITIVE = inside.
  // Rows: 1 = p, 2 = r, 3 = q, 4 = s.
  const double xy12 = ptx * rty - pty * rtx, xy13 = ptx * qty - pty * qtx, xy14 = ptx * sty - pty * stx;
  const double xy23 = rtx * qty - rty * qtx, xy24 = rtx * sty - rty * stx, xy34 = qtx * sty - qty * stx;
  const double zw12 = ptz * rt2 - pt2 * rtz, zw13 = ptz * qt2 - pt2 * qtz, zw14 = ptz * st2 - pt2 * stz;
  const double zw23 = rtz * qt2 - rt2 * qtz, zw24 = rtz * st2 - rt2 * stz, zw34 = qtz * st2 - qt2 * stz;
  const double det = (xy12 * zw34 - xy13 * zw24 + xy14 * zw23) + (xy23 * zw14 - xy24 * zw13 + xy34 * zw12);
  if(bound != nullptr)
  {
    double mx = dmax(dmax(std::fabs(ptx), std::fabs(qtx)), dmax(std::fabs(rtx), std::fabs(stx)));
    double my = dmax(dmax(std::fabs(pty), std::fabs(qty)), dmax(std::fabs(rty), std::fabs(sty)));
    double mz = dmax(dmax(std::fabs(ptz), std::fabs(qtz)), dmax(std::fabs(rtz), std::fabs(stz)));
    const double lo = dmin(mx, dmin(my, mz));
    const double hi = dmax(mx, dmax(my, mz));
    if(!(lo >= 1e-58 && hi < 1e61))
      *bound = -1.0;
    else
      *bound = in_sphere_error_factor * mx * my * mz * hi * hi;
  }
  return det;
}

/*!
 * The same determinant as `in_sphere_det()`, bit for bit (the same operations
 * on the same operands), written for the static filter: the x and y columns
 * are consumed before z and the lift are formed, so that about 14 values are
 * live instead of 20 and x86-64's 16 SSE registers do not spill.
 */
template <class P>
inline double in_sphere_det_fast(const P& p, const P& q, const P& r, const P& s, const P& t)
{
  using CGAL::to_double;
  const double tx = to_double(t.x()), ty = to_double(t.y());
  const double ptx = to_double(p.x()) - tx, pty = to_double(p.y()) - ty;
  const double qtx = to_double(q.x()) - tx, qty = to_double(q.y()) - ty;
  const double rtx = to_double(r.x()) - tx, rty = to_double(r.y()) - ty;
  const double stx = to_double(s.x()) - tx, sty = to_double(s.y()) - ty;
  // rows 1 = p, 2 = r, 3 = q, 4 = s, as in in_sphere_det()
  const double xy12 = ptx * rty - pty * rtx, xy13 = ptx * qty - pty * qtx, xy14 = ptx * sty - pty * stx;
  const double xy23 = rtx * qty - rty * qtx, xy24 = rtx * sty - rty * stx, xy34 = qtx * sty - qty * stx;
  const double pxy = ptx * ptx + pty * pty, qxy = qtx * qtx + qty * qty;
  const double rxy = rtx * rtx + rty * rty, sxy = stx * stx + sty * sty;
  const double tz = to_double(t.z());
  const double ptz = to_double(p.z()) - tz, qtz = to_double(q.z()) - tz;
  const double rtz = to_double(r.z()) - tz, stz = to_double(s.z()) - tz;
  const double pt2 = pxy + ptz * ptz, qt2 = qxy + qtz * qtz;
  const double rt2 = rxy + rtz * rtz, st2 = sxy + stz * stz;
  const double zw12 = ptz * rt2 - pt2 * rtz, zw13 = ptz * qt2 - pt2 * qtz, zw14 = ptz * st2 - pt2 * stz;
  const double zw23 = rtz * qt2 - rt2 * qtz, zw24 = rtz * st2 - rt2 * stz, zw34 = qtz * st2 - qt2 * stz;
  return (xy12 * zw34 - xy13 * zw24 + xy14 * zw23) + (xy23 * zw14 - xy24 * zw13 + xy34 * zw12);
}

// Whether interval arithmetic decides the predicate: EPICK's second stage,
// after its static filter, before exact numbers. Called only after our
// double filters failed, to count the exact evaluations; costs nothing on
// the fast path.
using Interval_kernel = CGAL::Simple_cartesian<CGAL::Interval_nt<false>>;

template <class P>
inline Interval_kernel::Point_3 to_interval_point(const P& p)
{
  return Interval_kernel::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}

template <class P>
inline bool interval_orientation_is_certain(const P& p, const P& q, const P& r, const P& s)
{
  CGAL::Protect_FPU_rounding<true> rounding; // Interval_nt<false> needs rounding towards +inf
  return CGAL::is_certain(Interval_kernel::Orientation_3()(to_interval_point(p), to_interval_point(q),
                                                            to_interval_point(r), to_interval_point(s)));
}

template <class P>
inline bool interval_in_sphere_is_certain(const P& p, const P& q, const P& r, const P& s, const P& t)
{
  CGAL::Protect_FPU_rounding<true> rounding;
  return CGAL::is_certain(Interval_kernel::Side_of_oriented_sphere_3()(
      to_interval_point(p), to_interval_point(q), to_interval_point(r), to_interval_point(s), to_interval_point(t)));
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_DELAUNAY_DELAUNAY_PREDICATES_H
