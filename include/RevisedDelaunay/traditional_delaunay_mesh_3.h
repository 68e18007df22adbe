// The traditional Delaunay baseline of the paper's Table 1 (vtkDelaunay3D):
// the Delaunay tetrahedralization of the surface's points alone.
#ifndef REVISED_DELAUNAY_TRADITIONAL_DELAUNAY_MESH_3_H
#define REVISED_DELAUNAY_TRADITIONAL_DELAUNAY_MESH_3_H

#include <RevisedDelaunay/AABB_inside_oracle_3.h>
#include <RevisedDelaunay/Mesh_result_3.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/recovery/working_mesh.h>
#include <RevisedDelaunay/internal/quality/surface_preservation.h>
#include <RevisedDelaunay/internal/input/coordinate_range.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>

#include <CGAL/Real_timer.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include <algorithm>
#include <array>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace RevisedDelaunay {

struct Traditional_delaunay_options
{
  /*!
   * Drop the tets whose centroid is outside the surface (the paper's §3.8
   * test applied to the baseline). Off by default: vtkDelaunay3D, the
   * paper's traditional algorithm, meshes the convex hull of the points.
   */
  bool drop_outside_tets = false;
};

/*!
 * \ingroup PkgRevisedDelaunay
 * \brief The Delaunay tetrahedralization of the vertices of `surface`, with
 * exact predicates, as vtkDelaunay3D builds it: the points are inserted in a
 * bounding cube split into 5 tets (§3.3), and the tets touching the cube's
 * corners are dropped at the end. The cube is put 1,000 times farther out
 * than the mesher's, so that the result is the convex hull of the points:
 * with a tight cube, hull tets so flat that their circumsphere reaches a
 * corner go too (vtkDelaunay3D drops those), and the hull gets pinched
 * (elephant.off: a non-manifold edge). With `drop_outside_tets`, the tets
 * whose centroid is outside the surface are dropped too.
 * Boundary facets that are surface facets carry its index in `input_facet`.
 * \tparam GT a model of `RevisedDelaunayTraits_3` (doc/concepts.md); by
 *         default the kernel of the surface's points.
 */
template <class GT = CGAL::Default, class TriangleMesh, class Visitor>
Mesh_result_3<internal::Traits_of_mesh<GT, TriangleMesh>>
traditional_delaunay_mesh_3(const TriangleMesh& surface, const Traditional_delaunay_options& options,
                            Visitor& visitor)
{
  using Traits = internal::Traits_of_mesh<GT, TriangleMesh>;
  using Point_3 = typename Traits::Point_3;
  using Surface = CGAL::Surface_mesh<Point_3>;
  Mesh_result_3<Traits> result;
  Surface sm;
  if constexpr(std::is_same<TriangleMesh, Surface>::value)
    sm = surface;
  else
    CGAL::copy_face_graph(surface, sm);
  sm.collect_garbage();
  if(sm.number_of_vertices() < 4)
    throw Input_error(Input_error_kind::empty_input, "the surface has fewer than 4 vertices");
  internal::check_coordinate_range(CGAL::Polygon_mesh_processing::bbox(sm), "the surface");

  auto stage = [&](const char* name, auto f) {
    if(visitor.should_stop())
      return false;
    visitor.on_stage_begin(name);
    CGAL::Real_timer timer;
    timer.start();
    f();
    visitor.on_stage_end(name, timer.time());
    result.stage_times.push_back({name, timer.time()});
    return true;
  };

  std::vector<Point_3> points;
  for(auto v : sm.vertices())
    points.push_back(sm.point(v));
  Tetrahedral_mesh_3<Traits> mesh;
  std::size_t dropped = 0;
  const bool done =
      stage("Delaunay insertion", [&] {
        // Corners far out: the cut at them then leaves the convex hull (near
        // the box, flat hull facets have circumspheres reaching a corner).
        Delaunay_3<Traits> dt(points, 1e3);
        const Insert_report r = dt.insert(points);
        if(r.duplicates > 0)
          result.notices.push_back(std::to_string(r.duplicates) + " duplicate surface points inserted once");
        mesh = dt.to_mesh(true);
      }) &&
      stage("cut outside tets", [&] {
        if(!options.drop_outside_tets)
          return;
        const AABB_inside_oracle_3<Surface, Traits> oracle(sm);
        std::vector<typename Tetrahedral_mesh_3<Traits>::Cell> kept;
        for(const auto& c : mesh.cells)
        {
          double s[3] = {0, 0, 0};
          for(Index v : c)
          {
            s[0] += CGAL::to_double(mesh.points[v].x());
            s[1] += CGAL::to_double(mesh.points[v].y());
            s[2] += CGAL::to_double(mesh.points[v].z());
          }
          if(oracle(Point_3(s[0] / 4, s[1] / 4, s[2] / 4)) == CGAL::ON_BOUNDED_SIDE)
            kept.push_back(c);
          else
            ++dropped;
        }
        mesh.cells.swap(kept);
        // Drop the vertices no kept tet uses, keeping their order.
        std::vector<Index> id(mesh.points.size(), no_index);
        for(const auto& c : mesh.cells)
          for(Index v : c)
            id[v] = 0;
        Tetrahedral_mesh_3<Traits> compact;
        for(Index v = 0; v < mesh.points.size(); ++v)
          if(id[v] == 0)
          {
            id[v] = static_cast<Index>(compact.points.size());
            compact.points.push_back(mesh.points[v]);
            compact.input_vertex.push_back(mesh.input_vertex[v]);
          }
        for(const auto& c : mesh.cells)
          compact.cells.push_back({id[c[0]], id[c[1]], id[c[2]], id[c[3]]});
        compact.update_adjacency();
        mesh = std::move(compact);
      }) &&
      stage("tag boundary", [&] {
        std::unordered_map<std::array<Index, 3>, Index, internal::Triple_hash> facet_of;
        Index f = 0;
        for(auto face : sm.faces())
        {
          auto h = sm.halfedge(face);
          std::array<Index, 3> t{Index(sm.source(h)), Index(sm.target(h)), Index(sm.target(sm.next(h)))};
          std::sort(t.begin(), t.end());
          facet_of.emplace(t, f++);
        }
        std::size_t tagged = 0;
        for(Boundary_facet& b : mesh.boundary)
        {
          std::array<Index, 3> t{mesh.input_vertex[b.vertices[0]], mesh.input_vertex[b.vertices[1]],
                                 mesh.input_vertex[b.vertices[2]]};
          std::sort(t.begin(), t.end());
          auto it = facet_of.find(t);
          b.input_facet = it == facet_of.end() ? no_index : it->second;
          tagged += it != facet_of.end();
        }
        result.notices.push_back("traditional: " + std::to_string(mesh.cells.size()) + " tets (" +
                                 (options.drop_outside_tets ? std::to_string(dropped) + " dropped by centroid test"
                                                            : std::string("convex hull")) +
                                 "), " + std::to_string(tagged) + " of " + std::to_string(sm.number_of_faces()) +
                                 " surface facets on the boundary");
      });
  if(!done)
  {
    result.status = Mesh_status::cancelled;
    return result;
  }
  result.mesh = std::move(mesh);
  internal::record_missing_surface(sm, result);
  return result;
}

template <class GT = CGAL::Default, class TriangleMesh>
Mesh_result_3<internal::Traits_of_mesh<GT, TriangleMesh>>
traditional_delaunay_mesh_3(const TriangleMesh& surface, const Traditional_delaunay_options& options = {})
{
  Default_mesher_visitor visitor;
  return traditional_delaunay_mesh_3<GT>(surface, options, visitor);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_TRADITIONAL_DELAUNAY_MESH_3_H
