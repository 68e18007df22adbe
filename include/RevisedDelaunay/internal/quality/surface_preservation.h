// Which facets and vertices of a surface a tetrahedral mesh keeps, matched
// by exact coordinates: a vertex is kept when a mesh vertex sits exactly on
// it, a facet when a boundary facet of the mesh has exactly its corners.
#ifndef REVISED_DELAUNAY_INTERNAL_SURFACE_PRESERVATION_H
#define REVISED_DELAUNAY_INTERNAL_SURFACE_PRESERVATION_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

struct Point_key_hash
{
  std::size_t operator()(const std::array<double, 3>& p) const
  {
    std::uint64_t h = 0;
    for(double x : p)
    {
      std::uint64_t b;
      x = (x == 0) ? 0.0 : x; // -0 and +0 are the same point
      std::memcpy(&b, &x, sizeof b);
      h = (h ^ b) * 0x9E3779B97F4A7C15ull;
      h ^= h >> 31;
    }
    return static_cast<std::size_t>(h);
  }
};

template <class Point>
std::array<double, 3> point_key(const Point& p)
{
  std::array<double, 3> k{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  for(double& x : k)
    x = (x == 0) ? 0.0 : x;
  return k;
}

/*!
 * The facets (outward vertex triples into `points`) and the points of a
 * surface that `mesh` does not keep, by index, sorted.
 */
template <class GT, class Point>
void missing_surface_elements(const Tetrahedral_mesh_3<GT>& mesh, const std::vector<Point>& points,
                              const std::vector<std::array<Index, 3>>& facets, std::vector<Index>& missing_facets,
                              std::vector<Index>& missing_vertices)
{
  missing_facets.clear();
  missing_vertices.clear();
  std::unordered_map<std::array<double, 3>, Index, Point_key_hash> vertex_at;
  vertex_at.reserve(2 * mesh.points.size() + 1);
  for(Index v = 0; v < mesh.points.size(); ++v)
    vertex_at.emplace(point_key(mesh.points[v]), v);
  std::vector<Index> image(points.size(), no_index);
  for(Index i = 0; i < points.size(); ++i)
  {
    auto it = vertex_at.find(point_key(points[i]));
    if(it == vertex_at.end())
      missing_vertices.push_back(i);
    else
      image[i] = it->second;
  }
  std::unordered_set<std::array<Index, 3>, Vertex_triple_hash> boundary;
  boundary.reserve(2 * mesh.boundary.size() + 1);
  for(const Boundary_facet& b : mesh.boundary)
  {
    std::array<Index, 3> k = b.vertices;
    std::sort(k.begin(), k.end());
    boundary.insert(k);
  }
  for(Index f = 0; f < facets.size(); ++f)
  {
    std::array<Index, 3> k{image[facets[f][0]], image[facets[f][1]], image[facets[f][2]]};
    std::sort(k.begin(), k.end());
    if(k[2] == no_index || !boundary.count(k))
      missing_facets.push_back(f);
  }
}

/*!
 * Fills `result.missing_facets` and `result.missing_vertices` for the
 * triangle mesh `surface`, its vertices and faces numbered in iteration
 * order (the indices of a garbage-free `Surface_mesh`).
 */
template <class TriangleMesh, class Result>
void record_missing_surface(const TriangleMesh& surface, Result& result)
{
  using Point = typename Result::Point_3;
  std::vector<Point> points;
  std::map<typename boost::graph_traits<TriangleMesh>::vertex_descriptor, Index> id;
  const auto vpm = get(CGAL::vertex_point, surface);
  for(auto v : vertices(surface))
  {
    id.emplace(v, Index(points.size()));
    const auto& p = get(vpm, v);
    points.push_back(Point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
  }
  std::vector<std::array<Index, 3>> facets;
  for(auto f : faces(surface))
  {
    const auto h = halfedge(f, surface);
    facets.push_back({id.at(source(h, surface)), id.at(target(h, surface)), id.at(target(next(h, surface), surface))});
  }
  missing_surface_elements(result.mesh, points, facets, result.missing_facets, result.missing_vertices);
}

/// "N facets missing (first: facet 12 (vertices 3, 4, 5), ...)", for messages.
inline std::string describe_missing_facets(const std::vector<Index>& missing,
                                           const std::vector<std::array<Index, 3>>& facets, std::size_t first = 3)
{
  std::string s = std::to_string(missing.size()) + " of " + std::to_string(facets.size()) + " facets missing";
  if(missing.empty())
    return s;
  s += " (first: ";
  for(std::size_t k = 0; k < missing.size() && k < first; ++k)
  {
    const auto& t = facets[missing[k]];
    s += (k ? ", " : "") + std::string("facet ") + std::to_string(missing[k]) + " (vertices " + std::to_string(t[0]) +
         " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + ")";
  }
  return s + (missing.size() > first ? ", ...)" : ")");
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_SURFACE_PRESERVATION_H
