// Policies of the Delaunay insertion core (`Delaunay_3`): predicates,
// location, cavity check, plus the run-time disarrangement options.
#ifndef REVISED_DELAUNAY_DELAUNAY_POLICIES_H
#define REVISED_DELAUNAY_DELAUNAY_POLICIES_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/delaunay/background_grid.h>
#include <RevisedDelaunay/internal/delaunay/delaunay_predicates.h>
#include <RevisedDelaunay/internal/delaunay/disarrangement.h>

#include <CGAL/Bbox_3.h>
#include <CGAL/Default.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

namespace internal {

/*!
 * How `Exact_predicates` evaluates the traits' two predicates: the primary
 * template calls the traits' functors and nothing else, so that a kernel of
 * the user's (Epeck, a counting wrapper, a filtered kernel of their own)
 * decides every sign itself. `bound` is the static filter's error bound
 * (negative: off); only the EPICK specialization below uses it.
 */
template <class GT>
struct Exact_evaluation
{
  template <class P>
  static CGAL::Orientation orientation(const GT& gt, const P& p, const P& q, const P& r, const P& s, double,
                                       Predicate_counters&)
  {
    return gt.orientation_3_object()(p, q, r, s);
  }

  template <class P>
  static CGAL::Oriented_side side_of_oriented_sphere(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                                     const P& t, double, Predicate_counters&)
  {
    return gt.side_of_oriented_sphere_3_object()(p, q, r, s, t);
  }
};

/*!
 * EPICK: the library's static and semi-static double filters first (they
 * count how often double is not enough, for the robustness study); what
 * they cannot certify goes to the traits' own functor, which is exact.
 */
template <>
struct Exact_evaluation<CGAL::Exact_predicates_inexact_constructions_kernel>
{
  using GT = CGAL::Exact_predicates_inexact_constructions_kernel;

  template <class P>
  static CGAL::Orientation orientation(const GT& gt, const P& p, const P& q, const P& r, const P& s, double bound,
                                       Predicate_counters& c)
  {
    if(bound > 0)
    {
      // static filter first: no per-call maxima to compute
      const double det = orientation_det(p, q, r, s);
      if(det > bound)
        return CGAL::POSITIVE;
      if(det < -bound)
        return CGAL::NEGATIVE;
    }
    bool certain;
    const CGAL::Orientation o = filtered_orientation(p, q, r, s, certain);
    if(certain)
      return o;
    ++c.filter_failures;
    c.exact_evaluations += !interval_orientation_is_certain(p, q, r, s);
    return gt.orientation_3_object()(p, q, r, s);
  }

  template <class P>
  static CGAL::Oriented_side side_of_oriented_sphere(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                                     const P& t, double bound_static, Predicate_counters& c)
  {
    if(bound_static > 0)
    {
      const double det = in_sphere_det_fast(p, q, r, s, t);
      if(det > bound_static)
        return CGAL::ON_POSITIVE_SIDE;
      if(det < -bound_static)
        return CGAL::ON_NEGATIVE_SIDE;
    }
    double bound;
    const double det = in_sphere_det(p, q, r, s, t, &bound);
    if(bound >= 0)
    {
      if(det > bound)
        return CGAL::ON_POSITIVE_SIDE;
      if(det < -bound)
        return CGAL::ON_NEGATIVE_SIDE;
    }
    ++c.filter_failures;
    c.exact_evaluations += !interval_in_sphere_is_certain(p, q, r, s, t);
    return gt.side_of_oriented_sphere_3_object()(p, q, r, s, t);
  }
};

} // namespace internal

/*!
 * \brief Predicate policy: the traits' own predicates, exact for every
 * CGAL kernel with exact predicates (filtered for EPICK, exact for Epeck).
 *
 * A model of `PredicatePolicy` (doc/concepts.md): `is_exact`,
 * `orientation(gt, p, q, r, s, counters)` and
 * `side_of_oriented_sphere(gt, p, q, r, s, t, counters)` with CGAL's sign
 * conventions, where `gt` is the core's traits object. For EPICK a static
 * and a semi-static double filter run first (`internal::Exact_evaluation`'s
 * specialization): a call they cannot certify is counted as a filter
 * failure, and as an exact evaluation when interval arithmetic cannot decide
 * it either. For any other traits every sign comes from the traits'
 * functors. The in-sphere test of the core is strict, so co-spherical and
 * co-planar inputs need no perturbation.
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
   * bound. Only EPICK uses it.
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

  template <class GT, class P>
  CGAL::Orientation orientation(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                Predicate_counters& c) const
  {
    ++c.orientation_calls;
    return internal::Exact_evaluation<GT>::orientation(gt, p, q, r, s, m_orientation_bound, c);
  }

  template <class GT, class P>
  CGAL::Oriented_side side_of_oriented_sphere(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                              const P& t, Predicate_counters& c) const
  {
    ++c.in_sphere_calls;
    return internal::Exact_evaluation<GT>::side_of_oriented_sphere(gt, p, q, r, s, t, m_in_sphere_bound, c);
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

  template <class GT, class P>
  CGAL::Orientation orientation(const GT&, const P& p, const P& q, const P& r, const P& s,
                                Predicate_counters& c) const
  {
    ++c.orientation_calls;
    return K::Orientation_3()(to_double_point(p), to_double_point(q), to_double_point(r),
                              to_double_point(s));
  }

  template <class GT, class P>
  CGAL::Oriented_side side_of_oriented_sphere(const GT&, const P& p, const P& q, const P& r, const P& s,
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
 *
 * A model of `LocationPolicy` (doc/concepts.md): `Locator<Core>` is told
 * of every cell the core creates and removes, and `locate(core, p)` returns
 * a cell of `core` that contains `p` (or `no_index`), with the core's
 * `walk()` and `cell_contains()` as its tools.
 */
struct Walk_location
{
  template <class Core>
  class Locator
  {
  public:
    using Point_3 = typename Core::Point_3;
    void reset(const Core&) {}
    void expect(const Core&, std::size_t) {}
    void cells_removed(const Core&, const Index*, std::size_t) {}
    void cells_created(const Core&, const Index*, std::size_t) {}
    Index locate(Core& core, const Point_3& p) const { return core.walk(core.hint(), p); }
    std::size_t memory_bytes() const { return 0; }
  };
};

/*!
 * \brief Location policy: the paper's background grid (§3.7). A uniform
 * grid over the bounding cube, about one bucket per two vertices, holds each
 * living cell in the bucket of its centroid; the buckets follow every
 * cavity (cells removed and created are taken out and put in). A point is
 * located by testing the cells of its bucket nearest to it (the paper's set
 * of tets that may contain it: the exact test, or the volume-sum test with
 * inexact predicates) and, if none holds it, by a walk from the nearest.
 * The state is `internal::Background_grid` (internal/delaunay/background_grid.h).
 */
struct Grid_location
{
  template <class Core>
  using Locator = internal::Background_grid<Core>;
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

  /*!
   * A model of `CavityPolicy` (doc/concepts.md): called with the core's
   * `Cavity_view` once the cavity has grown; may take cells out of it and
   * returns false when nothing is left (the point is then not inserted).
   * Here: every boundary face is tested; the cell behind a face that `p`
   * does not strictly see leaves, and the new boundary is tested again,
   * until `p` sees every face.
   */
  template <class View, class Point>
  static bool check(View&& cavity, const Point& p)
  {
    bool repaired = false;
    for(;;)
    {
      std::size_t removed = 0;
      for(std::size_t k = 0; k < cavity.number_of_faces(); ++k)
        if(cavity.holds(k) && !cavity.sees(k, p))
        {
          cavity.remove(k);
          ++removed;
        }
      if(removed == 0)
        return true;
      if(!cavity.update(!repaired))
        return false;
      repaired = true;
    }
  }
};

/// \brief Cavity policy: re-triangulate the core as grown (no check).
struct No_visibility_check
{
  static constexpr bool enabled = false;

  template <class View, class Point>
  static bool check(View&&, const Point&)
  {
    return true;
  }
};

/*!
 * \brief The policies of the Delaunay core a mesher builds, as one type:
 * `revised_delaunay_mesh_3<GT, Core_policies<P, L, C>>(...)`. Each
 * parameter is a model of its concept (doc/concepts.md) or `CGAL::Default`,
 * which keeps `Delaunay_3`'s default (exact predicates, the walk, the
 * visibility check with inexact predicates only) and the disarrangement
 * `Uniform_disarrangement`.
 */
template <class PredicatePolicy = CGAL::Default, class LocationPolicy = CGAL::Default,
          class CavityPolicy = CGAL::Default, class DisarrangementPolicy = CGAL::Default>
struct Core_policies
{
  using Predicates = PredicatePolicy;
  using Location = LocationPolicy;
  using Cavity = CavityPolicy;
  /// `CGAL::Default`: `Uniform_disarrangement`, whose amplitude the
  /// mesher's options give (0, no move, unless `jitter` is set).
  using Disarrangement = DisarrangementPolicy;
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

/*!
 * \brief Disarrangement policy: none; the points are inserted where they are.
 *
 * A model of `DisarrangementPolicy` (doc/concepts.md): constructed from an
 * amplitude and a seed (ignored here), called on the points to move and
 * the optional flags of the movable ones, returns the points to insert.
 */
struct No_disarrangement
{
  explicit No_disarrangement(double = 0.0, std::uint64_t = 0) {}

  template <class Point>
  std::vector<Point> operator()(const std::vector<Point>& points, const std::vector<bool>* = nullptr) const
  {
    return points;
  }
};

/*!
 * \brief Disarrangement policy: the paper's random disarrangement (§3.5).
 * Each movable point moves by a vector whose coordinates are uniform in
 * [-a, a), a = `magnitude` times the diagonal of the points' bounding box;
 * three draws per movable point in input order from
 * `std::mt19937_64(seed)`, mapped to doubles by our own code, so the result
 * is the same with every standard library. Magnitude 0 moves nothing (and
 * converts nothing: exact points stay exact).
 */
struct Uniform_disarrangement
{
  explicit Uniform_disarrangement(double magnitude = 0.0, std::uint64_t seed = 0) : m_magnitude(magnitude), m_seed(seed)
  {}

  template <class Point>
  std::vector<Point> operator()(const std::vector<Point>& points, const std::vector<bool>* movable = nullptr) const
  {
    if(!(m_magnitude > 0.0) || points.empty())
      return points;
    CGAL::Bbox_3 b;
    for(const Point& p : points)
      b += p.bbox();
    const double diag = std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                                  CGAL::square(b.zmax() - b.zmin()));
    const double a = m_magnitude * diag;
    internal::Portable_random rng(m_seed);
    std::vector<Point> out;
    out.reserve(points.size());
    for(std::size_t i = 0; i < points.size(); ++i)
    {
      const Point& p = points[i];
      if(movable != nullptr && !(*movable)[i])
      {
        out.push_back(p);
        continue;
      }
      // Three draws per movable point, in input order: deterministic.
      const double dx = a * rng.uniform_symmetric();
      const double dy = a * rng.uniform_symmetric();
      const double dz = a * rng.uniform_symmetric();
      out.emplace_back(CGAL::to_double(p.x()) + dx, CGAL::to_double(p.y()) + dy, CGAL::to_double(p.z()) + dz);
    }
    return out;
  }

  double magnitude() const { return m_magnitude; }
  std::uint64_t seed() const { return m_seed; }

private:
  double m_magnitude;
  std::uint64_t m_seed;
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_DELAUNAY_POLICIES_H
