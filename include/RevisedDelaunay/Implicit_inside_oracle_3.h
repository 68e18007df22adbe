// An inside oracle from a function of the user's: point -> inside or not
// (an implicit surface, an image, a CAD kernel's query), with no surface mesh.
#ifndef REVISED_DELAUNAY_IMPLICIT_INSIDE_ORACLE_3_H
#define REVISED_DELAUNAY_IMPLICIT_INSIDE_ORACLE_3_H

#include <CGAL/Bbox_3.h>
#include <CGAL/enum.h>
#include <CGAL/number_utils.h>

#include <type_traits>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Inside oracle over a predicate `inside(p) -> bool` and a box that
 * holds the domain: the functor-only model of `InsideOracle_3`.
 *
 * It answers `operator()`, `classify` and `bbox`, and has no surface: no
 * closest point, no volume, no feature points. Space-Disassembling then
 * (doc/space_disassembling.md, "Functor-only oracles"):
 * - classifies a cube by its corners only (a part thinner than a cube whose
 *   corners all agree is not seen);
 * - snaps each boundary vertex to the surface by bisection along the grid
 *   edges that leave it toward a node of the other side
 *   (`bisection_steps` halvings; the nearest crossing wins);
 * - skips the relaxation, the feature pull and the volume fit, which need
 *   closest points, surface vertices and the enclosed volume.
 *
 * \tparam GT geometric traits (its `Point_3` is what `inside` takes).
 * \tparam Inside a callable `bool(const GT::Point_3&)`: true inside.
 */
template <class GT, class Inside>
class Implicit_inside_oracle_3
{
public:
  using Geom_traits = GT;
  using Point_3 = typename GT::Point_3;
  /// No closest points, volume or features: the steps that need them are skipped.
  static constexpr bool has_surface = false;

  Implicit_inside_oracle_3(Inside inside, const CGAL::Bbox_3& bbox, int bisection_steps = 30)
    : m_inside(std::move(inside)), m_bbox(bbox), m_steps(bisection_steps)
  {}

  CGAL::Bounded_side operator()(const Point_3& p) const
  {
    return m_inside(p) ? CGAL::ON_BOUNDED_SIDE : CGAL::ON_UNBOUNDED_SIDE;
  }

  template <class PointRange>
  std::vector<CGAL::Bounded_side> classify(const PointRange& points) const
  {
    std::vector<CGAL::Bounded_side> out;
    for(const Point_3& p : points)
      out.push_back((*this)(p));
    return out;
  }

  CGAL::Bbox_3 bbox() const { return m_bbox; }
  /// The inside functor (an Image_level_set's notices and selection, say).
  const Inside& inside() const { return m_inside; }

  /*!
   * The point where segment [a, b] leaves the side `a` is on, by bisection;
   * a and b must be on different sides.
   */
  Point_3 crossing(const Point_3& a, const Point_3& b) const
  {
    const bool side_a = m_inside(a);
    double lo[3] = {CGAL::to_double(a.x()), CGAL::to_double(a.y()), CGAL::to_double(a.z())};
    double hi[3] = {CGAL::to_double(b.x()), CGAL::to_double(b.y()), CGAL::to_double(b.z())};
    for(int s = 0; s < m_steps; ++s)
    {
      const double mid[3] = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
      double* end = m_inside(Point_3(mid[0], mid[1], mid[2])) == side_a ? lo : hi;
      for(int k = 0; k < 3; ++k)
        end[k] = mid[k];
    }
    return Point_3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
  }

private:
  Inside m_inside;
  CGAL::Bbox_3 m_bbox;
  int m_steps;
};

/// `Implicit_inside_oracle_3<GT, Inside>` without spelling `Inside`.
template <class GT, class Inside>
Implicit_inside_oracle_3<GT, Inside> make_implicit_inside_oracle_3(Inside inside, const CGAL::Bbox_3& bbox,
                                                                   int bisection_steps = 30)
{
  return Implicit_inside_oracle_3<GT, Inside>(std::move(inside), bbox, bisection_steps);
}

namespace internal {

/// Whether an inside oracle has a surface (closest points, volume,
/// features): true unless it says `has_surface = false`.
template <class Oracle, class = void>
struct Oracle_has_surface : std::true_type
{};

template <class Oracle>
struct Oracle_has_surface<Oracle, std::void_t<decltype(Oracle::has_surface)>>
    : std::integral_constant<bool, Oracle::has_surface>
{};

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_IMPLICIT_INSIDE_ORACLE_3_H
