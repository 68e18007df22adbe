// Policies of the Delaunay insertion core (`Delaunay_3`): predicates,
// location, cavity check, plus the run-time disarrangement options.
#ifndef REVISED_DELAUNAY_DELAUNAY_POLICIES_H
#define REVISED_DELAUNAY_DELAUNAY_POLICIES_H

#include <RevisedDelaunay/internal/delaunay/delaunay_predicates.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <cstdint>

namespace RevisedDelaunay {

/*!
 * \brief Predicate policy: the kernel's exact predicates (EPICK filters).
 *
 * A PredicatePolicy provides `is_exact`, `orientation(p,q,r,s,counters)` and
 * `side_of_oriented_sphere(p,q,r,s,t,counters)` with CGAL's sign conventions.
 * Here a semi-static double filter runs first; when it cannot certify the
 * sign, the call is counted as a filter failure and handed to the kernel's
 * own predicate, which is exact for EPICK; it is also counted as an exact
 * evaluation when interval arithmetic (the kernel's next stage) cannot
 * decide it either. The in-sphere test of the core is
 * strict, so co-spherical and co-planar inputs need no perturbation.
 */
struct Exact_predicates
{
  static constexpr bool is_exact = true;

  /*!
   * Enables a static filter (one precomputed error bound, CGAL's "static"
   * stage) for points whose coordinate differences are at most `extent` in
   * absolute value on every axis; `Delaunay_3` calls it with the side of its
   * cube, which holds every vertex. The semi-static filter and the exact
   * predicate remain behind it, so signs stay exact. 0 disables it; so does
   * an extent outside [1e-30, 1e30], where under- or overflow would void the
   * bound.
   */
  void set_coordinate_extent(double extent)
  {
    m_orientation_bound = m_in_sphere_bound = -1.0;
    if(!(extent >= 1e-30 && extent <= 1e30))
      return;
    // The semi-static bounds below are increasing in the per-axis maxima of
    // the differences; all of them are <= e here.
    const double e = extent * (1.0 + 1e-12); // margin for the rounding of e
    m_orientation_bound = internal::orientation_error_factor * e * e * e;
    m_in_sphere_bound = internal::in_sphere_error_factor * e * e * e * e * e;
  }

  template <class P>
  CGAL::Orientation orientation(const P& p, const P& q, const P& r, const P& s,
                                Predicate_counters& c) const
  {
    ++c.orientation_calls;
    if(m_orientation_bound > 0)
    {
      // static filter first: no per-call maxima to compute
      const double det = internal::orientation_det(p, q, r, s);
      if(det > m_orientation_bound)
        return CGAL::POSITIVE;
      if(det < -m_orientation_bound)
        return CGAL::NEGATIVE;
    }
    bool certain;
    const CGAL::Orientation o = internal::filtered_orientation(p, q, r, s, certain);
    if(certain)
      return o;
    ++c.filter_failures;
    c.exact_evaluations += !internal::interval_orientation_is_certain(p, q, r, s);
    return CGAL::orientation(p, q, r, s);
  }

  template <class P>
  CGAL::Oriented_side side_of_oriented_sphere(const P& p, const P& q, const P& r, const P& s,
                                              const P& t, Predicate_counters& c) const
  {
    ++c.in_sphere_calls;
    if(m_in_sphere_bound > 0)
    {
      const double det = internal::in_sphere_det_fast(p, q, r, s, t);
      if(det > m_in_sphere_bound)
        return CGAL::ON_POSITIVE_SIDE;
      if(det < -m_in_sphere_bound)
        return CGAL::ON_NEGATIVE_SIDE;
    }
    double bound;
    const double det = internal::in_sphere_det(p, q, r, s, t, &bound);
    if(bound >= 0)
    {
      if(det > bound)
        return CGAL::ON_POSITIVE_SIDE;
      if(det < -bound)
        return CGAL::ON_NEGATIVE_SIDE;
    }
    ++c.filter_failures;
    c.exact_evaluations += !internal::interval_in_sphere_is_certain(p, q, r, s, t);
    return CGAL::side_of_oriented_sphere(p, q, r, s, t);
  }

private:
  double m_orientation_bound = -1.0; // static filter off until an extent is set
  double m_in_sphere_bound = -1.0;
};

/*!
 * \brief Predicate policy: the same tests in plain double
 * (`CGAL::Simple_cartesian<double>`), for robustness studies.
 *
 * Signs may be wrong near degeneracies; the core then bounds its walks,
 * checks every cavity before changing the mesh and counts each failure.
 */
struct Inexact_predicates
{
  static constexpr bool is_exact = false;
  using K = CGAL::Simple_cartesian<double>;

  template <class P>
  static K::Point_3 to_double_point(const P& p)
  {
    return K::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }

  template <class P>
  CGAL::Orientation orientation(const P& p, const P& q, const P& r, const P& s,
                                Predicate_counters& c) const
  {
    ++c.orientation_calls;
    return K::Orientation_3()(to_double_point(p), to_double_point(q), to_double_point(r),
                              to_double_point(s));
  }

  template <class P>
  CGAL::Oriented_side side_of_oriented_sphere(const P& p, const P& q, const P& r, const P& s,
                                              const P& t, Predicate_counters& c) const
  {
    ++c.in_sphere_calls;
    return K::Side_of_oriented_sphere_3()(to_double_point(p), to_double_point(q), to_double_point(r),
                                          to_double_point(s), to_double_point(t));
  }
};

/*!
 * \brief Location policy: walk from the last created tet (the remembered
 * hint), choosing among the faces in a pseudo-random order.
 */
struct Walk_location
{
  static constexpr bool uses_grid = false;
};

/*!
 * \brief Location policy: the paper's background grid (§3.7). A uniform grid
 * over the bounding cube keeps, per bucket, a tet created near it; location
 * starts there and ends with the containment test (the volume-sum test with
 * inexact predicates).
 */
struct Grid_location
{
  static constexpr bool uses_grid = true;
};

/*!
 * \brief Cavity policy: the paper's visibility check (§3.7, Fig. 6-7). Every
 * boundary face of the core is oriented; a tet of the core behind a face that
 * P does not strictly see is removed, until the core is star-shaped from P.
 * Vertices that the reduced core would swallow are reported as lost.
 */
struct Visibility_check
{
  static constexpr bool enabled = true;
};

/// \brief Cavity policy: re-triangulate the core as grown (no check).
struct No_visibility_check
{
  static constexpr bool enabled = false;
};

/*!
 * \brief Random disarrangement (§3.5): each movable point moves by a vector
 * whose coordinates are uniform in [-a, a), a = `magnitude` times the length
 * of the diagonal of the inserted points' bounding box. Magnitude 0 is "none".
 * The generator is `std::mt19937_64(seed)` with our own mapping to doubles,
 * so the result is the same with every standard library.
 */
struct Disarrangement_options
{
  double magnitude = 0.0; ///< the paper uses 1e-4
  std::uint64_t seed = 0;
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_DELAUNAY_POLICIES_H
