// The checks behind read_surface() and prepare_surface(): each one looks for a
// single kind of bad input and throws an Input_error that names the problem and
// the first element showing it (vertex and face indices are 0-based positions in
// the polygon soup, i.e. in the file for OFF/PLY).
#ifndef REVISED_DELAUNAY_INTERNAL_SURFACE_CHECKS_H
#define REVISED_DELAUNAY_INTERNAL_SURFACE_CHECKS_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/internal/input/coordinate_range.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// `"surface 'name'"`, the subject of every message.
inline std::string surface_label(const std::string& name)
{
  return "surface '" + name + "'";
}

inline std::string plural(std::size_t n, const char* one, const char* many)
{
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

/*! \brief Throws `non_finite_coordinates` for the first point with a NaN or
 *  infinite coordinate. Must run before anything compares points. */
template <class PointRange>
void check_finite_points(const PointRange& points, const std::string& label)
{
  std::size_t bad = 0, first = 0;
  for(std::size_t i = 0; i < points.size(); ++i)
  {
    const auto& p = points[i];
    if(!(std::isfinite(CGAL::to_double(p.x())) && std::isfinite(CGAL::to_double(p.y())) &&
         std::isfinite(CGAL::to_double(p.z()))))
    {
      if(bad++ == 0)
        first = i;
    }
  }
  if(bad != 0)
  {
    std::ostringstream os;
    os << label << " has a non-finite coordinate at vertex " << first << " (" << points[first]
       << ")";
    if(bad > 1)
      os << "; " << bad << " vertices are non-finite in all";
    throw Input_error(Input_error_kind::non_finite_coordinates, os.str());
  }
}

template <class PointRange>
void check_point_range(const PointRange& points, const std::string& label)
{
  CGAL::Bbox_3 box;
  for(const auto& p : points)
    box += p.bbox();
  if(!points.empty())
    check_coordinate_range(box, label);
}

/// Throws `unreadable_file` if a polygon refers to a vertex that does not exist.
template <class PolygonRange>
void check_polygon_indices(const PolygonRange& polygons, std::size_t nb_points,
                           const std::string& label)
{
  for(std::size_t f = 0; f < polygons.size(); ++f)
    for(std::size_t v : polygons[f])
      if(v >= nb_points)
        throw Input_error(Input_error_kind::unreadable_file,
                          label + " is malformed: face " + std::to_string(f) + " refers to vertex " +
                            std::to_string(v) + " but there are only " +
                            plural(nb_points, "vertex", "vertices"));
}

/*! \brief Throws `degenerate_faces` for polygons with fewer than three
 *  vertices, a repeated vertex, or zero area (all vertices collinear, decided
 *  with the kernel's exact `collinear` predicate, so only truly flat faces are
 *  rejected; needles are accepted). */
template <class PointRange, class PolygonRange>
void check_degenerate_polygons(const PointRange& points, const PolygonRange& polygons,
                               const std::string& label)
{
  using Point = typename PointRange::value_type;
  using K = typename CGAL::Kernel_traits<Point>::Kernel;
  const auto collinear = K().collinear_3_object();

  std::size_t bad = 0;
  std::string first;
  for(std::size_t f = 0; f < polygons.size(); ++f)
  {
    const auto& poly = polygons[f];
    std::string why; // empty, or what is wrong besides zero area
    bool zero_area = false;
    std::vector<std::size_t> sorted(poly.begin(), poly.end());
    std::sort(sorted.begin(), sorted.end());
    const auto repeated = std::adjacent_find(sorted.begin(), sorted.end());
    if(poly.size() < 3)
      why = "has only " + plural(poly.size(), "vertex", "vertices");
    else if(repeated != sorted.end())
      why = "uses vertex " + std::to_string(*repeated) + " twice";
    else
    {
      // zero area <=> all vertices lie on one line (or coincide)
      zero_area = true;
      const Point& p0 = points[poly[0]];
      std::size_t k1 = 1;
      while(k1 < poly.size() && points[poly[k1]] == p0)
        ++k1;
      for(std::size_t k = k1 + 1; k < poly.size() && zero_area; ++k)
        zero_area = collinear(p0, points[poly[k1]], points[poly[k]]);
    }
    if((zero_area || !why.empty()) && bad++ == 0)
    {
      std::ostringstream os;
      os << (zero_area ? "degenerate (zero-area) face " : "degenerate face ") << f << " (vertices";
      for(std::size_t k = 0; k < poly.size(); ++k)
        os << (k == 0 ? " " : ", ") << poly[k];
      os << ")";
      if(!why.empty())
        os << ": it " << why;
      first = os.str();
    }
  }
  if(bad != 0)
    throw Input_error(Input_error_kind::degenerate_faces,
                      label + " has a " + first +
                        (bad > 1 ? "; " + std::to_string(bad) + " degenerate faces in all"
                                 : std::string()));
}

/*! \brief Throws `non_manifold` if an edge is shared by more than two faces or
 *  if the faces around a vertex form more than one fan (e.g. two solids touching
 *  at a point). Returns whether the faces are consistently oriented (every
 *  interior edge used once in each direction). */
template <class PolygonRange>
bool check_soup_manifold(const PolygonRange& polygons, const std::string& label)
{
  // undirected edge -> (number of faces, number of uses as (min -> max))
  std::map<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, std::size_t>> edges;
  for(const auto& poly : polygons)
    for(std::size_t k = 0; k < poly.size(); ++k)
    {
      const std::size_t a = poly[k], b = poly[(k + 1) % poly.size()];
      auto& e = edges[std::make_pair(std::min(a, b), std::max(a, b))];
      ++e.first;
      if(a < b)
        ++e.second;
    }

  std::size_t bad_edges = 0;
  bool consistent = true;
  std::pair<std::size_t, std::size_t> first_edge{0, 0};
  std::size_t first_count = 0;
  for(const auto& e : edges)
  {
    if(e.second.first > 2)
    {
      if(bad_edges++ == 0)
      {
        first_edge = e.first;
        first_count = e.second.first;
      }
    }
    else if(e.second.first == 2 && e.second.second != 1)
      consistent = false;
  }
  if(bad_edges != 0)
    throw Input_error(Input_error_kind::non_manifold,
                      label + " is non-manifold: edge (" + std::to_string(first_edge.first) + "," +
                        std::to_string(first_edge.second) + ") is shared by " +
                        std::to_string(first_count) + " faces" +
                        (bad_edges > 1 ? " (" + std::to_string(bad_edges) +
                                           " such edges in all)"
                                       : std::string()));

  // Around each vertex, faces sharing an edge at that vertex belong to the same
  // fan; more than one fan means the surface pinches there.
  struct Corner { std::size_t v, prev, next; };
  std::vector<Corner> corners;
  for(const auto& poly : polygons)
    for(std::size_t k = 0; k < poly.size(); ++k)
      corners.push_back({poly[k], poly[(k + poly.size() - 1) % poly.size()],
                         poly[(k + 1) % poly.size()]});
  std::stable_sort(corners.begin(), corners.end(),
                   [](const Corner& a, const Corner& b) { return a.v < b.v; });

  std::vector<std::size_t> parent;
  std::map<std::size_t, std::size_t> seen; // other vertex -> first corner using that edge
  const auto find = [&parent](std::size_t i) {
    while(parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  };
  for(std::size_t begin = 0; begin < corners.size();)
  {
    std::size_t end = begin;
    while(end < corners.size() && corners[end].v == corners[begin].v)
      ++end;
    const std::size_t n = end - begin;
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    seen.clear();
    for(std::size_t i = 0; i < n; ++i)
      for(std::size_t w : {corners[begin + i].prev, corners[begin + i].next})
      {
        auto ins = seen.insert(std::make_pair(w, i));
        if(!ins.second)
          parent[find(i)] = find(ins.first->second);
      }
    std::size_t fans = 0;
    for(std::size_t i = 0; i < n; ++i)
      fans += (find(i) == i);
    if(fans > 1)
      throw Input_error(Input_error_kind::non_manifold,
                        label + " is non-manifold: vertex " + std::to_string(corners[begin].v) +
                          " is non-manifold (" + std::to_string(fans) +
                          " separate fans of faces meet there)");
    begin = end;
  }
  return consistent;
}

/// Border edges and holes of a halfedge graph.
struct Border_summary
{
  std::size_t border_edges = 0;
  std::size_t holes = 0;
  std::size_t first_source = 0, first_target = 0; // vertices of the first border edge
};

template <class TriangleMesh>
Border_summary border_summary(const TriangleMesh& tm)
{
  Border_summary s;
  bool first = true;
  for(auto h : halfedges(tm))
    if(is_border(h, tm))
    {
      ++s.border_edges;
      if(first)
      {
        s.first_source = std::size_t(source(h, tm));
        s.first_target = std::size_t(target(h, tm));
        first = false;
      }
    }
  std::vector<typename boost::graph_traits<TriangleMesh>::halfedge_descriptor> cycles;
  CGAL::Polygon_mesh_processing::extract_boundary_cycles(tm, std::back_inserter(cycles));
  s.holes = cycles.size();
  return s;
}

inline std::string describe_border(const Border_summary& s)
{
  return plural(s.border_edges, "border edge", "border edges") + " in " +
         plural(s.holes, "hole", "holes") + " (first border edge between vertices " +
         std::to_string(s.first_source) + " and " + std::to_string(s.first_target) + ")";
}

/*! \brief Throws `self_intersecting` if faces of one connected component
 *  intersect, or `overlapping_components` if only faces of different
 *  components do. `component` gives the component of each face index. */
template <class TriangleMesh>
void check_self_intersections(const TriangleMesh& tm, const std::vector<std::size_t>& component,
                              const std::string& label)
{
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  std::vector<std::pair<face_descriptor, face_descriptor>> pairs;
  // On every core with TBB; the pairs are sorted below, so the message does
  // not depend on the number of threads.
  CGAL::Polygon_mesh_processing::self_intersections<CGAL::Parallel_if_available_tag>(tm, std::back_inserter(pairs));
  if(pairs.empty())
    return;

  // smallest pair first, so that the example in the message is deterministic
  std::vector<std::pair<std::size_t, std::size_t>> same, across;
  for(const auto& p : pairs)
  {
    std::size_t a = std::size_t(p.first), b = std::size_t(p.second);
    if(a > b)
      std::swap(a, b);
    (component[a] == component[b] ? same : across).emplace_back(a, b);
  }
  std::sort(same.begin(), same.end());
  std::sort(across.begin(), across.end());
  if(!same.empty())
    throw Input_error(Input_error_kind::self_intersecting,
                      label + " is self-intersecting: " +
                        plural(same.size(), "pair of faces intersects", "pairs of faces intersect") +
                        " (e.g. faces " + std::to_string(same[0].first) + " and " +
                        std::to_string(same[0].second) + ")");
  const auto& e = across.front();
  throw Input_error(Input_error_kind::overlapping_components,
                    label + " has overlapping components: components " +
                      std::to_string(std::min(component[e.first], component[e.second])) + " and " +
                      std::to_string(std::max(component[e.first], component[e.second])) +
                      " intersect (" +
                      plural(across.size(), "pair of faces", "pairs of faces") + ", e.g. faces " +
                      std::to_string(e.first) + " and " + std::to_string(e.second) + ")");
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_SURFACE_CHECKS_H
