// Beyond §3.4: graded layers of interior points under the surface, so that
// the tets between small surface triangles and the lattice (spacing h) grow
// gradually instead of spanning the gap in one sliver-prone step.
#ifndef REVISED_DELAUNAY_INTERNAL_GRADED_LAYERS_H
#define REVISED_DELAUNAY_INTERNAL_GRADED_LAYERS_H

#include <RevisedDelaunay/AABB_inside_oracle_3.h>
#include <RevisedDelaunay/internal/revised/radial_filter.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// Settings of `graded_layer_points()`.
struct Graded_layer_options
{
  /// Spacing of a layer over the previous one's, and of the first layer
  /// over the surface's edge length there.
  double growth = 1.6;
  /// Layers stop once their spacing reaches this fraction of h.
  double last_spacing = 0.5;
  /// Depth of a layer below the previous one, as a fraction of its spacing
  /// (0.8: about the height of a regular tet on the layer's triangles).
  double depth_ratio = 0.8;
  /// A point is dropped when an earlier point (lattice or layer) is closer
  /// than this fraction of its spacing, or when the surface is closer than
  /// this fraction of its depth (thin parts: the opposite sheet).
  double min_distance_ratio = 0.7;
  double min_depth_ratio = 0.6;
};

/*!
 * Points under the surface in layers: layer k of vertex v sits on the
 * inward normal of v at depth d_k, with spacing s_k = e_v growth^k (e_v
 * the mean length of the edges at v) and d_k = d_{k-1} + depth_ratio s_k,
 * while s_k < last_spacing h (none where the surface is as coarse as that). Points are kept in order (vertex by vertex,
 * layer by layer: deterministic) when they are strictly inside and outside
 * every facet's protecting ball (`radial_filter`), and far enough from the
 * surface and from the points kept before (`existing` first: the lattice).
 */
template <class TriangleMesh, class GT, class Point_3>
std::vector<Point_3> graded_layer_points(const AABB_inside_oracle_3<TriangleMesh, GT>& oracle,
                                         const TriangleMesh& surface, double h, const std::vector<Point_3>& existing,
                                         double protect_scale, const Graded_layer_options& options = {})
{
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Vector_3 = typename GT::Vector_3;
  struct Candidate
  {
    Point_3 p;
    double spacing, depth;
  };
  std::vector<Candidate> candidates;
  for(auto v : vertices(surface))
  {
    double sum = 0;
    int n = 0;
    for(auto hv : halfedges_around_target(halfedge(v, surface), surface))
    {
      sum += std::sqrt(CGAL::to_double(CGAL::squared_distance(surface.point(source(hv, surface)), surface.point(v))));
      ++n;
    }
    if(n == 0)
      continue;
    const Vector_3 normal = PMP::compute_vertex_normal(v, surface);
    const double e = sum / n;
    if(!(e > 0) || !(options.growth > 1))
      continue; // coincident vertices, or layers that would never end
    double depth = 0;
    for(double s = e * options.growth; s < options.last_spacing * h; s *= options.growth)
    {
      depth += options.depth_ratio * s;
      candidates.push_back({surface.point(v) - normal * depth, s, depth});
    }
  }

  // Deterministic hash grid over the kept points (cell = h / 4).
  const double cell = h / 4;
  auto key = [&](double x, double y, double z) {
    return std::array<std::int64_t, 3>{std::int64_t(std::floor(x / cell)), std::int64_t(std::floor(y / cell)),
                                       std::int64_t(std::floor(z / cell))};
  };
  struct Key_hash
  {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const
    {
      return std::size_t(std::uint64_t(k[0]) * 73856093u) ^ std::size_t(std::uint64_t(k[1]) * 19349663u) ^
             std::size_t(std::uint64_t(k[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::array<double, 3>>, Key_hash> grid;
  auto add = [&](const Point_3& p) {
    const std::array<double, 3> x{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
    grid[key(x[0], x[1], x[2])].push_back(x);
  };
  auto near = [&](const Point_3& p, double r) {
    const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y()), z = CGAL::to_double(p.z());
    const auto lo = key(x - r, y - r, z - r), hi = key(x + r, y + r, z + r);
    for(std::int64_t i = lo[0]; i <= hi[0]; ++i)
      for(std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for(std::int64_t k = lo[2]; k <= hi[2]; ++k)
        {
          const auto it = grid.find({i, j, k});
          if(it == grid.end())
            continue;
          for(const auto& q : it->second)
            if((q[0] - x) * (q[0] - x) + (q[1] - y) * (q[1] - y) + (q[2] - z) * (q[2] - z) < r * r)
              return true;
        }
    return false;
  };
  for(const Point_3& p : existing)
    add(p);

  // Each candidate in order: kept if no point kept before (the lattice
  // first) is within its spacing's share, the radial test and the facet
  // protection of §3.6 pass, and the surface is far enough. The last two
  // depend on the point alone, so they run only on the candidates the
  // spacing keeps (most are not: neighbouring vertices' layers overlap),
  // and the result is the same as filtering every candidate first.
  const Radial_filter<TriangleMesh, GT> radial(oracle, surface, 0.0, protect_scale);
  std::vector<Point_3> kept;
  for(const Candidate& c : candidates)
  {
    if(near(c.p, options.min_distance_ratio * c.spacing))
      continue;
    double d2 = 0;
    if(radial(c.p, &d2) != Radial_verdict::kept)
      continue;
    if(d2 < options.min_depth_ratio * options.min_depth_ratio * c.depth * c.depth)
      continue;
    add(c.p);
    kept.push_back(c.p);
  }
  return kept;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_GRADED_LAYERS_H
