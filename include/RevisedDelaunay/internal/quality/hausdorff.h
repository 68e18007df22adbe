// Approximate symmetric Hausdorff distance between two triangle soups, by
// deterministic sampling and AABB-tree distance queries.
#ifndef REVISED_DELAUNAY_INTERNAL_HAUSDORFF_H
#define REVISED_DELAUNAY_INTERNAL_HAUSDORFF_H

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#endif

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
 * distance, short of it by about the sample spacing of that side at most
 * (distance to a surface is 1-Lipschitz, and every point of a triangle is
 * within about one spacing of a sample). NaN when one soup has no
 * non-degenerate triangle and the other is not empty.
 */
struct Hausdorff_result
{
  double distance = 0;
  double a_to_b = 0;
  double b_to_a = 0;
  std::size_t samples_a = 0;
  std::size_t samples_b = 0;
  double spacing_a = 0; ///< longest step between neighbouring samples of a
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

using Coords = std::array<double, 3>;

inline Coords coords(const Hausdorff_kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }
inline double distance(const Coords& a, const Coords& b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
// Segments per length `l` at spacing `s` (at least one).
inline std::size_t segments(double l, double s)
{
  const double n = std::ceil(l / s);
  return n < 1 ? 1 : static_cast<std::size_t>(std::min(n, 1e6));
}

/*!
 * The distinct vertices and edges of a soup (by exact coordinates), so that
 * shared ones are sampled once, and each triangle's longest edge.
 */
struct Soup_elements
{
  std::vector<Coords> vertices;
  std::vector<std::pair<Coords, Coords>> edges;
  std::vector<double> longest; // per triangle
  double total_area = 0;
  double longest_edge = 0;

  explicit Soup_elements(const std::vector<Hausdorff_triangle>& soup)
  {
    vertices.reserve(3 * soup.size());
    edges.reserve(3 * soup.size());
    longest.reserve(soup.size());
    for(const auto& t : soup)
    {
      double l = 0;
      for(int i = 0; i < 3; ++i)
      {
        const Coords a = coords(t[i]), b = coords(t[(i + 1) % 3]);
        vertices.push_back(a);
        edges.emplace_back(std::min(a, b), std::max(a, b));
        l = std::max(l, distance(a, b));
      }
      longest.push_back(l);
      longest_edge = std::max(longest_edge, l);
      total_area += std::sqrt(CGAL::to_double(t.squared_area()));
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }

  // Samples at spacing s: vertices, the inner points of each edge cut into
  // segments of at most s, the inner points of each triangle's barycentric
  // grid with n = segments(longest edge, s).
  std::size_t count(const std::vector<Hausdorff_triangle>& soup, double s) const
  {
    std::size_t c = vertices.size();
    for(const auto& e : edges)
      c += segments(distance(e.first, e.second), s) - 1;
    for(std::size_t t = 0; t < soup.size(); ++t)
    {
      const std::size_t n = segments(longest[t], s);
      c += n >= 3 ? (n - 1) * (n - 2) / 2 : 0;
    }
    return c;
  }
};

/*!
 * Deterministic samples of a soup at one spacing s (see `Soup_elements`).
 * s starts at `options.spacing`, or at the spacing that would spend the
 * budget on a uniform grid over the total area, and is multiplied by 1.25
 * until the count fits `max_samples`; at s = the longest edge only the
 * vertices remain, and that is the coarsest sampling.
 */
template <class TriangleRange>
std::vector<Hausdorff_kernel::Point_3> sample(const TriangleRange& soup,
                                              const Hausdorff_options& options, double& spacing_out)
{
  std::vector<Hausdorff_kernel::Point_3> out;
  spacing_out = 0;
  if(soup.empty())
    return out;
  const Soup_elements el(soup);
  double s = options.spacing;
  if(!(s > 0))
    // A triangular grid of spacing s covers s^2 sqrt(3)/4 per sample.
    s = std::sqrt(el.total_area / (0.433 * double(std::max<std::size_t>(options.max_samples, 1))));
  if(!(s > 0)) // every triangle degenerate
    s = el.longest_edge > 0 ? el.longest_edge : 1;
  while(s < el.longest_edge && el.count(soup, s) > options.max_samples)
    s *= 1.25;

  out.reserve(el.count(soup, s));
  for(const Coords& v : el.vertices)
    out.emplace_back(v[0], v[1], v[2]);
  for(const auto& e : el.edges)
  {
    const double l = distance(e.first, e.second);
    const std::size_t m = segments(l, s);
    spacing_out = std::max(spacing_out, l / double(m));
    for(std::size_t k = 1; k < m; ++k)
    {
      const double u = double(k) / double(m);
      out.emplace_back(e.first[0] + u * (e.second[0] - e.first[0]), e.first[1] + u * (e.second[1] - e.first[1]),
                       e.first[2] + u * (e.second[2] - e.first[2]));
    }
  }
  for(std::size_t t = 0; t < soup.size(); ++t)
  {
    const auto& tri = soup[t];
    const std::size_t n = segments(el.longest[t], s);
    spacing_out = std::max(spacing_out, el.longest[t] / double(n));
    for(std::size_t i = 1; i < n; ++i)
      for(std::size_t j = 1; i + j < n; ++j)
      {
        const double u = double(i) / double(n), v = double(j) / double(n), w = double(n - i - j) / double(n);
        out.emplace_back(u * tri[0].x() + v * tri[1].x() + w * tri[2].x(),
                         u * tri[0].y() + v * tri[1].y() + w * tri[2].y(),
                         u * tri[0].z() + v * tri[1].z() + w * tri[2].z());
      }
  }
  return out;
}

// Largest distance from the samples to the soup, or NaN if the soup has no
// non-degenerate triangle (the AABB tree of CGAL needs proper triangles).
template <class TriangleRange>
double one_sided(const std::vector<Hausdorff_kernel::Point_3>& samples,
                 const TriangleRange& soup)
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
  // No hint from the previous sample: the samples come in coordinate order,
  // so consecutive ones are often far apart, and a far hint makes the
  // traversal slower (30x on the liver) than the tree's own nearest-point
  // hint (accelerate_distance_queries). The queries are independent reads
  // of the built tree, and a maximum does not depend on the order: the
  // same value on any number of threads.
  auto farthest = [&](std::size_t begin, std::size_t end, double d2) {
    for(std::size_t k = begin; k < end; ++k)
      d2 = std::max(d2, CGAL::to_double(CGAL::squared_distance(samples[k], tree.closest_point(samples[k]))));
    return d2;
  };
#ifdef CGAL_LINKED_WITH_TBB
  const double d2 = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, samples.size(), 256), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double d) { return farthest(r.begin(), r.end(), d); },
      [](double a, double b) { return std::max(a, b); });
#else
  const double d2 = farthest(0, samples.size(), 0.0);
#endif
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
template <class TriangleRange>
Hausdorff_result approximate_hausdorff_distance(const TriangleRange& a,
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
