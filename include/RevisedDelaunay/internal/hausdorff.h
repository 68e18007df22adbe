// Approximate symmetric Hausdorff distance between two triangle soups, by
// deterministic sampling and AABB-tree distance queries.
#ifndef REVISED_DELAUNAY_INTERNAL_HAUSDORFF_H
#define REVISED_DELAUNAY_INTERNAL_HAUSDORFF_H

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

using Hausdorff_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Hausdorff_triangle = Hausdorff_kernel::Triangle_3;

/*!
 * \brief Result of `approximate_hausdorff_distance()`.
 *
 * `distance = max(a_to_b, b_to_a)`; each one-sided value is the largest
 * distance from a sample of one soup to the other soup. Sampling can only
 * miss the far point, so each value is a lower bound of the true one-sided
 * distance, short of it by at most the sample spacing of that side
 * (distance to a surface is 1-Lipschitz). NaN when one soup has no
 * non-degenerate triangle and the other is not empty.
 */
struct Hausdorff_result
{
  double distance = 0;
  double a_to_b = 0;
  double b_to_a = 0;
  std::size_t samples_a = 0;
  std::size_t samples_b = 0;
  double spacing_a = 0; ///< largest distance between neighbouring samples on a
  double spacing_b = 0;
};

/// Options of `approximate_hausdorff_distance()`.
struct Hausdorff_options
{
  /// Target sample spacing; 0 means "as fine as `max_samples` allows".
  double spacing = 0;
  /// Cap on the samples of each side: the spacing grows until it fits.
  std::size_t max_samples = 50000;
};

namespace hd {

// Subdivision level of a triangle at spacing s: n segments per edge, so the
// barycentric grid has (n+1)(n+2)/2 points, among them the vertices and (for
// n >= 2) the edge midpoints.
inline std::size_t level(const Hausdorff_triangle& t, double s)
{
  double longest = 0;
  for(int i = 0; i < 3; ++i)
    longest = std::max(longest, std::sqrt(CGAL::to_double(CGAL::squared_distance(t[i], t[(i + 1) % 3]))));
  const double n = std::ceil(longest / s);
  // Even levels keep the edge midpoints on the grid.
  std::size_t k = n < 2 ? 2 : static_cast<std::size_t>(std::min(n, 1e6));
  return k + (k & 1);
}

inline std::size_t grid_size(std::size_t n) { return (n + 1) * (n + 2) / 2; }

// Longest edge of the whole soup: the spacing at which every triangle gets
// level 2 (vertices and midpoints only, the coarsest sampling allowed).
inline double longest_edge(const std::vector<Hausdorff_triangle>& soup)
{
  double l = 0;
  for(const auto& t : soup)
    for(int i = 0; i < 3; ++i)
      l = std::max(l, CGAL::to_double(CGAL::squared_distance(t[i], t[(i + 1) % 3])));
  return std::sqrt(l);
}

/*!
 * Deterministic samples of a soup: the barycentric grid of each triangle at
 * the spacing chosen. The spacing starts at `options.spacing` (or at the one
 * that would spend the budget on a uniform sampling of the total area) and
 * is multiplied by 1.25 until the count fits `max_samples`; when even the
 * coarsest sampling (vertices and edge midpoints) does not fit, that is used.
 */
inline std::vector<Hausdorff_kernel::Point_3> sample(const std::vector<Hausdorff_triangle>& soup,
                                                     const Hausdorff_options& options, double& spacing_out)
{
  std::vector<Hausdorff_kernel::Point_3> out;
  spacing_out = 0;
  if(soup.empty())
    return out;
  const double coarsest = longest_edge(soup);
  double s = options.spacing;
  if(!(s > 0))
  {
    double area = 0;
    for(const auto& t : soup)
      area += std::sqrt(CGAL::to_double(t.squared_area()));
    // A grid of spacing s covers about s^2 * sqrt(3)/4 per sample.
    s = std::sqrt(area / (0.433 * std::max<std::size_t>(options.max_samples, 1)));
  }
  if(!(s > 0)) // all triangles degenerate to points
    s = coarsest > 0 ? coarsest : 1;
  for(;;)
  {
    std::size_t count = 0;
    for(const auto& t : soup)
      count += grid_size(level(t, s));
    if(count <= options.max_samples || s >= coarsest)
      break;
    s *= 1.25;
  }

  for(const auto& t : soup)
  {
    const std::size_t n = level(t, s);
    double longest = 0;
    for(int i = 0; i < 3; ++i)
      longest = std::max(longest, std::sqrt(CGAL::to_double(CGAL::squared_distance(t[i], t[(i + 1) % 3]))));
    spacing_out = std::max(spacing_out, longest / double(n));
    for(std::size_t i = 0; i <= n; ++i)
      for(std::size_t j = 0; i + j <= n; ++j)
      {
        const double u = double(i) / double(n), v = double(j) / double(n), w = 1 - u - v;
        out.emplace_back(u * t[0].x() + v * t[1].x() + w * t[2].x(), u * t[0].y() + v * t[1].y() + w * t[2].y(),
                         u * t[0].z() + v * t[1].z() + w * t[2].z());
      }
  }
  return out;
}

// Largest distance from the samples to the soup, or NaN if the soup has no
// non-degenerate triangle (the AABB tree of CGAL needs proper triangles).
inline double one_sided(const std::vector<Hausdorff_kernel::Point_3>& samples,
                        const std::vector<Hausdorff_triangle>& soup)
{
  if(samples.empty())
    return 0;
  std::vector<Hausdorff_triangle> proper;
  proper.reserve(soup.size());
  for(const auto& t : soup)
    if(!t.is_degenerate())
      proper.push_back(t);
  if(proper.empty())
    return std::numeric_limits<double>::quiet_NaN();

  using Primitive = CGAL::AABB_triangle_primitive<Hausdorff_kernel, std::vector<Hausdorff_triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Hausdorff_kernel, Primitive>>;
  Tree tree(proper.cbegin(), proper.cend());
  tree.accelerate_distance_queries();
  double d2 = 0;
  // Start each query from the previous closest point: neighbouring samples
  // have neighbouring answers, which prunes the tree traversal early.
  auto hint = tree.closest_point_and_primitive(samples.front());
  for(const auto& p : samples)
  {
    hint = tree.closest_point_and_primitive(p, hint);
    d2 = std::max(d2, CGAL::to_double(CGAL::squared_distance(p, hint.first)));
  }
  return std::sqrt(d2);
}

} // namespace hd

/*!
 * \brief Symmetric approximate Hausdorff distance between triangle soups `a`
 * and `b` (see `Hausdorff_result` for what is approximated and how well).
 *
 * Deterministic: samples are the barycentric grid of each triangle, at a
 * spacing derived from the options, the soups' areas and longest edges only.
 * Cost: O((samples_a + samples_b) log n) after two AABB tree builds.
 */
inline Hausdorff_result approximate_hausdorff_distance(const std::vector<Hausdorff_triangle>& a,
                                                       const std::vector<Hausdorff_triangle>& b,
                                                       const Hausdorff_options& options = {})
{
  Hausdorff_result r;
  const auto sa = hd::sample(a, options, r.spacing_a);
  const auto sb = hd::sample(b, options, r.spacing_b);
  r.samples_a = sa.size();
  r.samples_b = sb.size();
  r.a_to_b = hd::one_sided(sa, b);
  r.b_to_a = hd::one_sided(sb, a);
  r.distance = std::max(r.a_to_b, r.b_to_a);
  if(std::isnan(r.a_to_b) || std::isnan(r.b_to_a))
    r.distance = std::numeric_limits<double>::quiet_NaN();
  return r;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_HAUSDORFF_H
