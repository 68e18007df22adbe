// The inside test of the paper's radial method (§3.6), on CGAL's AABB tree.
#ifndef REVISED_DELAUNAY_AABB_INSIDE_ORACLE_3_H
#define REVISED_DELAUNAY_AABB_INSIDE_ORACLE_3_H

#include <RevisedDelaunay/internal/traits_of.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/measure.h>

#include <memory>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Inside oracle over a closed triangle mesh.
 *
 * This is the paper's radial method: `Side_of_triangle_mesh` shoots a ray
 * from the query point and counts crossings with the surface, retrying with
 * other (seeded, hence reproducible) rays when a ray grazes an edge or a
 * vertex; that is the ambiguity the paper's counter leaves open. The same
 * AABB tree answers closest-point queries, which Space-Disassembling uses to
 * snap its boundary onto the surface.
 *
 * Model of the `InsideOracle_3` concept:
 * - `CGAL::Bounded_side operator()(const Point_3&) const`
 *   (ON_BOUNDED_SIDE inside, ON_BOUNDARY exactly on the surface);
 * - `std::vector<CGAL::Bounded_side> classify(const PointRange&) const`;
 * - `bool intersects(const CGAL::Bbox_3&) const`,
 * - `Point_3 closest_point(const Point_3&) const`,
 *   `FT squared_distance(const Point_3&) const`, `CGAL::Bbox_3 bbox() const`,
 *   `FT volume() const` (the enclosed volume),
 *   `const std::vector<Point_3>& feature_points() const` (the surface vertices).
 *
 * \pre `tmesh` is a closed triangle mesh and outlives the oracle.
 */
template <class TriangleMesh, class GT = internal::Kernel_of_mesh<TriangleMesh>>
class AABB_inside_oracle_3
{
public:
  using Geom_traits = GT;
  using FT = typename GT::FT;
  using Point_3 = typename GT::Point_3;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh>;
  using AABB_tree = CGAL::AABB_tree<CGAL::AABB_traits<GT, Primitive>>;

  explicit AABB_inside_oracle_3(const TriangleMesh& tmesh)
    : m_tree(faces(tmesh).first, faces(tmesh).second, tmesh),
      m_bbox(CGAL::Polygon_mesh_processing::bbox(tmesh)),
      m_volume(CGAL::Polygon_mesh_processing::volume(tmesh))
  {
    for(auto v : vertices(tmesh))
      m_vertices.push_back(get(CGAL::vertex_point, tmesh, v));
    m_tree.build();
    m_tree.accelerate_distance_queries();
    m_side.reset(new Side(m_tree));
  }

  AABB_inside_oracle_3(const AABB_inside_oracle_3&) = delete;
  AABB_inside_oracle_3& operator=(const AABB_inside_oracle_3&) = delete;

  CGAL::Bounded_side operator()(const Point_3& p) const { return (*m_side)(p); }

  /// Classifies many points; the answers are in the order of `points`.
  template <class PointRange>
  std::vector<CGAL::Bounded_side> classify(const PointRange& points) const
  {
    std::vector<CGAL::Bounded_side> sides;
    sides.reserve(points.size());
    for(const Point_3& p : points)
      sides.push_back((*m_side)(p));
    return sides;
  }

  /// Whether the surface meets the box (a cube of Space-Disassembling, say).
  bool intersects(const CGAL::Bbox_3& box) const { return m_tree.do_intersect(box); }

  Point_3 closest_point(const Point_3& p) const { return m_tree.closest_point(p); }
  FT squared_distance(const Point_3& p) const { return m_tree.squared_distance(p); }
  CGAL::Bbox_3 bbox() const { return m_bbox; }
  /// Volume enclosed by the surface.
  FT volume() const { return m_volume; }
  /// The surface's vertices, where its tips and ridges are.
  const std::vector<Point_3>& feature_points() const { return m_vertices; }
  const AABB_tree& tree() const { return m_tree; }

private:
  using Side = CGAL::Side_of_triangle_mesh<TriangleMesh, GT, CGAL::Default, AABB_tree>;
  AABB_tree m_tree;
  CGAL::Bbox_3 m_bbox;
  FT m_volume;
  std::vector<Point_3> m_vertices;
  // Held by pointer: Side_of_triangle_mesh is neither copyable nor default-constructible.
  std::unique_ptr<Side> m_side;
};

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_AABB_INSIDE_ORACLE_3_H
