// Modified butterfly subdivision (Zorin, Schröder, Sweldens 1996) of closed
// triangle meshes: interpolating (the input vertices keep their positions),
// one new vertex per split edge, uniform (1-to-4 everywhere) or adaptive
// (1-to-4 on selected faces, red-green closure around them).
#ifndef REVISED_DELAUNAY_BUTTERFLY_SUBDIVISION_H
#define REVISED_DELAUNAY_BUTTERFLY_SUBDIVISION_H

#include <RevisedDelaunay/Errors.h>

#include <CGAL/Dynamic_property_map.h>
#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Origin.h>

#include <boost/graph/graph_traits.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

namespace internal {

/*!
 * The edge points of the modified butterfly scheme and the 1-to-4 / 1-to-2
 * splits that insert them. Works on any `MutableFaceGraph` of triangles
 * through the BGL API, in place, so user properties of the old vertices and
 * the vertex descriptors themselves survive.
 */
template <class TriangleMesh, class VertexPointMap, class GeomTraits>
class Butterfly_subdivider
{
  using GT = boost::graph_traits<TriangleMesh>;
  using vertex_descriptor = typename GT::vertex_descriptor;
  using halfedge_descriptor = typename GT::halfedge_descriptor;
  using edge_descriptor = typename GT::edge_descriptor;
  using face_descriptor = typename GT::face_descriptor;
  using Point = typename boost::property_traits<VertexPointMap>::value_type;
  using FT = typename GeomTraits::FT;
  using Vector = typename GeomTraits::Vector_3;

public:
  Butterfly_subdivider(TriangleMesh& tm, VertexPointMap vpm, const GeomTraits& gt)
    : m_tm(tm), m_vpm(vpm), m_gt(gt)
  {}

  /// Throws unless the mesh is a closed triangle mesh (the boundary stencils
  /// are not implemented, so a border is refused rather than mishandled).
  void check_input() const
  {
    if(!CGAL::is_triangle_mesh(m_tm))
      throw Input_error(Input_error_kind::invalid_parameter,
                        "butterfly subdivision needs a triangle mesh (some face is not a triangle)");
    if(!CGAL::is_closed(m_tm))
      throw Input_error(Input_error_kind::not_closed,
                        "butterfly subdivision needs a closed mesh (the surface has a border)");
  }

  /*!
   * Splits every edge of the faces in `faces`, closes the selection (a face
   * with two split edges gets its third split too) and re-triangulates:
   * faces with three split edges 1-to-4, faces with one 1-to-2. Returns the
   * number of edges split. The new points are computed on the mesh as it was
   * before the call. If `parents` is given, it receives for each new vertex
   * (in creation order) the new vertex and the two endpoints of its edge.
   */
  template <class FaceRange>
  std::size_t subdivide(const FaceRange& selection,
                        std::vector<std::array<vertex_descriptor, 3>>* parents = nullptr)
  {
    std::vector<std::pair<halfedge_descriptor, Point>> edge_points;
    struct Face_job
    {
      face_descriptor f;
      std::array<vertex_descriptor, 3> corners;
      int split_edges;
    };
    std::vector<Face_job> jobs;
    {
      // Marks live only while the topology is unchanged.
      auto marked = get(CGAL::dynamic_edge_property_t<bool>(), m_tm);
      for(edge_descriptor e : edges(m_tm))
        put(marked, e, false);

      std::vector<face_descriptor> stack;
      auto mark = [&](halfedge_descriptor h) {
        const edge_descriptor e = edge(h, m_tm);
        if(get(marked, e))
          return;
        put(marked, e, true);
        stack.push_back(face(h, m_tm));
        stack.push_back(face(opposite(h, m_tm), m_tm));
      };
      auto marked_count = [&](face_descriptor f) {
        int n = 0;
        for(halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, m_tm), m_tm))
          n += get(marked, edge(h, m_tm)) ? 1 : 0;
        return n;
      };
      for(face_descriptor f : selection)
        for(halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, m_tm), m_tm))
          mark(h);
      // Red-green closure: a face with two split edges would need a 1-to-3
      // split with a poor angle; splitting its third edge makes it red.
      while(!stack.empty())
      {
        const face_descriptor f = stack.back();
        stack.pop_back();
        if(marked_count(f) == 2)
          for(halfedge_descriptor h : CGAL::halfedges_around_face(halfedge(f, m_tm), m_tm))
            mark(h);
      }

      for(edge_descriptor e : edges(m_tm))
        if(get(marked, e))
        {
          const halfedge_descriptor h = halfedge(e, m_tm);
          edge_points.emplace_back(h, edge_point(h));
        }
      for(face_descriptor f : faces(m_tm))
      {
        const int n = marked_count(f);
        if(n == 0)
          continue;
        CGAL_assertion(n == 1 || n == 3);
        const halfedge_descriptor h = halfedge(f, m_tm);
        jobs.push_back({f,
                        {target(h, m_tm), target(next(h, m_tm), m_tm), target(prev(h, m_tm), m_tm)},
                        n});
      }
    }

    for(const auto& [h, p] : edge_points)
    {
      const vertex_descriptor a = source(h, m_tm), b = target(h, m_tm);
      const halfedge_descriptor hnew = CGAL::Euler::split_edge(h, m_tm);
      put(m_vpm, target(hnew, m_tm), p);
      if(parents)
        parents->push_back({target(hnew, m_tm), a, b});
    }
    for(const Face_job& job : jobs)
      split_face(job.f, job.corners, job.split_edges);
    return edge_points.size();
  }

  /// The butterfly point of the edge of `h` (from the current mesh).
  Point edge_point(halfedge_descriptor h) const
  {
    const std::size_t ka = valence(source(h, m_tm)), kb = valence(target(h, m_tm));
    Vector sum = CGAL::NULL_VECTOR;
    if(ka == 6 && kb == 6)
      add_regular_stencil(h, sum);
    else if(kb == 6)
      add_valence_stencil(h, FT(1), sum);
    else if(ka == 6)
      add_valence_stencil(opposite(h, m_tm), FT(1), sum);
    else
    {
      // Both endpoints extraordinary: average of their two stencils.
      add_valence_stencil(h, FT(0.5), sum);
      add_valence_stencil(opposite(h, m_tm), FT(0.5), sum);
    }
    return m_gt.construct_translated_point_3_object()(CGAL::ORIGIN, sum);
  }

  /*!
   * Weights s_0..s_{k-1} of the neighbours of an extraordinary vertex of
   * valence k (the vertex itself has 3/4), s_0 on the edge's other endpoint.
   */
  static std::vector<double> valence_weights(std::size_t k)
  {
    if(k == 3)
      return {5.0 / 12.0, -1.0 / 12.0, -1.0 / 12.0};
    if(k == 4)
      return {3.0 / 8.0, 0.0, -1.0 / 8.0, 0.0};
    std::vector<double> s(k);
    const double pi = 3.14159265358979323846;
    for(std::size_t j = 0; j < k; ++j)
    {
      const double t = 2.0 * pi * double(j) / double(k);
      s[j] = (0.25 + std::cos(t) + 0.5 * std::cos(2.0 * t)) / double(k);
    }
    return s;
  }

private:
  std::size_t valence(vertex_descriptor v) const
  {
    std::size_t k = 0;
    for(halfedge_descriptor h : CGAL::halfedges_around_target(v, m_tm))
    {
      (void)h;
      ++k;
    }
    if(k < 3)
      throw Input_error(Input_error_kind::non_manifold,
                        "butterfly subdivision: a vertex has valence " + std::to_string(k) +
                            " (a closed triangle mesh needs at least 3)");
    return k;
  }

  void add(Vector& sum, vertex_descriptor v, const FT& w) const
  {
    const Vector pv = m_gt.construct_vector_3_object()(CGAL::ORIGIN, get(m_vpm, v));
    sum = m_gt.construct_sum_of_vectors_3_object()(sum, m_gt.construct_scaled_vector_3_object()(pv, w));
  }

  /// Third vertex of the face across the edge of `h` (a "wing" of the butterfly).
  vertex_descriptor across(halfedge_descriptor h) const
  {
    return target(next(opposite(h, m_tm), m_tm), m_tm);
  }

  /// The 10-point stencil with w = 0: endpoints 1/2, the two opposite
  /// vertices 1/8, the four wings -1/16.
  void add_regular_stencil(halfedge_descriptor h, Vector& sum) const
  {
    const halfedge_descriptor o = opposite(h, m_tm);
    add(sum, source(h, m_tm), FT(0.5));
    add(sum, target(h, m_tm), FT(0.5));
    for(halfedge_descriptor g : {h, o})
    {
      const halfedge_descriptor n = next(g, m_tm);
      add(sum, target(n, m_tm), FT(0.125));
      add(sum, across(n), FT(-0.0625));
      add(sum, across(next(n, m_tm)), FT(-0.0625));
    }
  }

  /// Zorin's stencil around the extraordinary vertex `source(h)`, whose
  /// neighbour j = 0 is `target(h)`, scaled by `scale`.
  void add_valence_stencil(halfedge_descriptor h, const FT& scale, Vector& sum) const
  {
    const vertex_descriptor v = source(h, m_tm);
    const std::vector<double> s = valence_weights(valence(v));
    add(sum, v, scale * FT(0.75));
    halfedge_descriptor g = h;
    for(std::size_t j = 0; j < s.size(); ++j)
    {
      if(s[j] != 0.0)
        add(sum, target(g, m_tm), scale * FT(s[j]));
      g = next(opposite(g, m_tm), m_tm); // next outgoing halfedge around v
    }
    CGAL_assertion(g == h);
  }

  /// Re-triangulates a face whose split edges have received their vertex:
  /// `corners` are its three old vertices, anything else on it is new.
  void split_face(face_descriptor f, const std::array<vertex_descriptor, 3>& corners, int split_edges)
  {
    auto is_new = [&](vertex_descriptor v) { return v != corners[0] && v != corners[1] && v != corners[2]; };
    halfedge_descriptor h = halfedge(f, m_tm);
    while(!is_new(target(h, m_tm)))
      h = next(h, m_tm);
    if(split_edges == 1)
    {
      // Quad (a, m, b, c): connect m to c.
      CGAL::Euler::split_face(h, next(next(h, m_tm), m_tm), m_tm);
      return;
    }
    // Hexagon with alternating old and new vertices: cut off the three
    // corners one after the other; what remains is the middle triangle.
    for(int corner = 0; corner < 3; ++corner)
      h = CGAL::Euler::split_face(h, next(next(h, m_tm), m_tm), m_tm);
  }

  TriangleMesh& m_tm;
  VertexPointMap m_vpm;
  const GeomTraits& m_gt;
};

template <class TriangleMesh, class NamedParameters>
auto make_butterfly_subdivider(TriangleMesh& tm, const NamedParameters& np)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  using Geom_traits = typename CGAL::GetGeomTraits<TriangleMesh, NamedParameters>::type;
  return std::make_pair(choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                         get_property_map(CGAL::vertex_point, tm)),
                        choose_parameter<Geom_traits>(get_parameter(np, CGAL::internal_np::geom_traits)));
}

} // namespace internal

/*!
 * \brief Modified butterfly subdivision of a closed triangle mesh, in place.
 *
 * Each round splits every face 1-to-4. The new vertex of an edge between two
 * regular (valence 6) vertices is 1/2 of each endpoint + 1/8 of each opposite
 * vertex - 1/16 of each of the four wing vertices (Zorin's 10-point stencil
 * with w = 0). If one endpoint has valence k != 6 it is 3/4 of that vertex
 * plus s_j of its j-th neighbour, j = 0 being the other endpoint (k = 3:
 * 5/12, -1/12, -1/12; k = 4: 3/8, 0, -1/8, 0; k >= 5:
 * (1/k)(1/4 + cos(2 pi j / k) + 1/2 cos(4 pi j / k))); with two
 * extraordinary endpoints it is the average of their stencils. The scheme is
 * interpolating: the input vertices keep their descriptors and positions.
 *
 * \tparam TriangleMesh a model of `MutableFaceGraph` whose faces are triangles.
 * \param tm a closed triangle mesh.
 * \param np optional named parameters:
 *   - `number_of_iterations` (default 1): rounds of subdivision;
 *   - `vertex_point_map` (default `get(CGAL::vertex_point, tm)`);
 *   - `geom_traits` (default the kernel of the point type).
 * \throws Input_error (`not_closed`) for a mesh with a border,
 *   (`invalid_parameter`) for non-triangular faces or a negative number of
 *   iterations.
 */
template <class TriangleMesh, class NamedParameters = CGAL::parameters::Default_named_parameters>
void butterfly_subdivision(TriangleMesh& tm, const NamedParameters& np = CGAL::parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const int rounds = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 1);
  if(rounds < 0)
    throw Input_error(Input_error_kind::invalid_parameter,
                      "butterfly subdivision: number_of_iterations is negative (" + std::to_string(rounds) + ")");
  auto [vpm, gt] = internal::make_butterfly_subdivider(tm, np);
  internal::Butterfly_subdivider<TriangleMesh, decltype(vpm), decltype(gt)> subdivider(tm, vpm, gt);
  subdivider.check_input();
  for(int i = 0; i < rounds; ++i)
  {
    // Copy the face list: the split adds faces while we go.
    const std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> all(faces(tm).begin(),
                                                                                      faces(tm).end());
    subdivider.subdivide(all);
  }
}

/*!
 * \brief Adaptive modified butterfly subdivision: one round on the faces in
 * `selected_faces` only.
 *
 * The selected faces are split 1-to-4. A neighbour left with two split edges
 * gets its third split as well (red), repeatedly; one with a single split
 * edge is split 1-to-2 (green). The result is a conforming closed manifold
 * and every new vertex sits at its butterfly position (computed on the mesh
 * before the call). Same named parameters as `butterfly_subdivision()`, except
 * that `number_of_iterations` is ignored (the selection names current faces).
 *
 * \return the number of edges split (new vertices).
 * \throws Input_error as `butterfly_subdivision()`.
 */
template <class TriangleMesh, class FaceRange,
          class NamedParameters = CGAL::parameters::Default_named_parameters>
std::size_t butterfly_subdivision_selected(TriangleMesh& tm, const FaceRange& selected_faces,
                                           const NamedParameters& np = CGAL::parameters::default_values())
{
  auto [vpm, gt] = internal::make_butterfly_subdivider(tm, np);
  internal::Butterfly_subdivider<TriangleMesh, decltype(vpm), decltype(gt)> subdivider(tm, vpm, gt);
  subdivider.check_input();
  const std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor> selection(
      std::begin(selected_faces), std::end(selected_faces));
  return subdivider.subdivide(selection);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_BUTTERFLY_SUBDIVISION_H
