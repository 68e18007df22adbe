// The quality report of a tetrahedral mesh: the criteria of the paper's
// Table 1 (output points and tets, slivers, interior tets, boundary
// preservation, time) and the standard ones (dihedral angles, radius ratio,
// radius-edge ratio, validity, Hausdorff distance, volume error).
#ifndef REVISED_DELAUNAY_COMPUTE_QUALITY_3_H
#define REVISED_DELAUNAY_COMPUTE_QUALITY_3_H

#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/Mesh_result_3.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/quality/hausdorff.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>
#include <RevisedDelaunay/internal/quality/validation.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Options of `compute_quality_3()`.
 *
 * **The sliver threshold A0** (paper §3.9: a tet is a sliver when the
 * standard deviation of its six edge lengths exceeds A0). The library divides
 * the population SD by the mean edge length, so A0 is scale-free. Values of
 * SD/mean for reference shapes (edge ~1):
 *
 * | tet                                              | SD/mean | min dihedral |
 * |--------------------------------------------------|---------|--------------|
 * | regular                                          | 0       | 70.5°        |
 * | cube-split corner tet (edges 1,1,1,√2,√2,√2)     | 0.1716  | 54.7°        |
 * | "square" sliver (0,0,0)(1,0,0)(0,1,0)(1,1,0.01)  | 0.1716  | 0.6°         |
 * | rhombus sliver (±1,0,0)(0,±0.7,0.02)             | 0.206   | 2.0°         |
 * | regular base, apex lowered to 30% of its height  | 0.229   | 40.3°        |
 * | cap: equilateral base, apex 0.2 over its centre  | 0.242   | 34.7°        |
 * | regular base, apex lowered to 10% of its height  | 0.263   | 15.8°        |
 * | cap, apex 0.05 over the centre                   | 0.266   | 9.8°         |
 * | kite sliver (±1,0,0)(0,±0.5,0.02)                | 0.273   | 2.6°         |
 * | wedge (0,0,0)(1,0,0)(0,1,0)(0,1,0.1)             | 0.444   | 5.7°         |
 * | needle (base 0.1, height 1)                      | 0.819   | 60.1°        |
 *
 * The default A0 = 0.25 flags caps, wedges, needles and spindles with a min
 * dihedral below ~20°, but neither the tets of the cube split (so a
 * Space-Disassembling mesh has no "paper slivers") nor fair tets down to
 * ~35°. Note the limit of the criterion: the classic sliver, four nearly
 * co-circular points, has nearly equal edges and passes any A0 that passes
 * the cube-split tets (both score exactly 3 - 2√2). That is why the report
 * also counts slivers by min dihedral angle.
 */
struct Quality_options
{
  /// A0: edge-length SD over mean edge length above which a tet is a sliver.
  double sliver_edge_sd_threshold = 0.25;
  /// Compute the (sampled) Hausdorff distance to the input surface.
  bool compute_hausdorff = true;
  /// Sample cap per side of the Hausdorff distance (bounds its cost).
  std::size_t hausdorff_max_samples = 50000;
};

/*!
 * \brief What `compute_quality_3()` measures. Angles in degrees.
 *
 * - A *boundary tet* has at least one facet on the boundary (a facet of no
 *   other cell); the *interior tets* are the others.
 * - Shape measures skip the `validity.bad_cells` (indices out of range or
 *   repeated); a set of no measured tets gives NaN extrema and means.
 * - The dihedral histogram counts *angles* (6 per tet); the sliver counts
 *   count *tets*.
 * - Fields about the input surface are NaN (counts 0) and `input_available`
 *   is false when no input is given; `input_volume`/`volume_error` are NaN
 *   too when the input is not closed.
 */
struct Quality_report
{
  static constexpr double unavailable = std::numeric_limits<double>::quiet_NaN();

  // Table 1: output size and interior tets.
  std::size_t output_points = 0;
  std::size_t output_tets = 0;
  std::size_t interior_tets = 0;
  std::size_t boundary_tets = 0;
  /// Tets whose four vertices are all on the boundary surface.
  std::size_t tets_all_vertices_on_boundary = 0;

  // Dihedral angles.
  double min_dihedral = unavailable;
  double max_dihedral = unavailable;
  std::size_t dihedral_angles = 0;
  std::size_t dihedral_below_5 = 0;
  std::size_t dihedral_below_10 = 0;
  std::size_t dihedral_below_20 = 0;
  std::size_t dihedral_above_160 = 0;
  std::size_t dihedral_above_170 = 0;

  // Slivers.
  double sliver_edge_sd_threshold = 0; ///< the A0 used
  std::size_t slivers_edge_sd = 0;     ///< the paper's criterion
  std::size_t slivers_min_dihedral_below_5 = 0;
  std::size_t slivers_min_dihedral_below_10 = 0;
  double max_edge_sd_ratio = unavailable;
  double mean_edge_sd_ratio = unavailable;

  // Shape.
  double min_radius_ratio = unavailable;
  double mean_radius_ratio = unavailable;
  double max_radius_edge_ratio = unavailable;

  // Validity (exact orientation, conformity, manifold boundary, unused vertices).
  Mesh_validity validity;

  // Boundary preservation and volume, against the input surface.
  bool input_available = false;
  std::size_t input_vertices = 0;
  std::size_t input_vertices_preserved = 0;
  std::size_t input_facets = 0;
  std::size_t input_facets_preserved = 0;
  double vertex_preservation = unavailable; ///< fraction in [0,1]
  double facet_preservation = unavailable;  ///< fraction in [0,1]
  double input_bbox_diagonal = unavailable;
  double hausdorff_distance = unavailable;
  double hausdorff_over_diagonal = unavailable;
  double hausdorff_sample_spacing = unavailable; ///< accuracy of the distance
  double mesh_volume = unavailable;
  double input_volume = unavailable;
  double volume_error = unavailable; ///< |mesh - input| / input, a fraction

  /// Wall time of each step of the mesher; filled by the caller.
  std::vector<Stage_time> stage_times;
  /// Wall time of `compute_quality_3()` itself.
  double quality_seconds = 0;
};

namespace internal {
// Helpers of compute_quality_3, in their own namespace to avoid collisions.
namespace cq {

using Coords = std::array<double, 3>;

template <class Point>
Coords coords(const Point& p)
{
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

inline std::array<Coords, 3> sorted_triple(Coords a, Coords b, Coords c)
{
  std::array<Coords, 3> t{a, b, c};
  std::sort(t.begin(), t.end());
  return t;
}

// Enclosed volume of a closed triangle surface: the divergence formula of
// PMP::volume, with the origin at the bbox centre (smaller cancellation) and
// the 1/6 applied once at the end. Polygons are fanned.
inline double enclosed_volume(const Surface_mesh_3& s, const Coords& origin)
{
  double six_v = 0;
  for(auto f : s.faces())
  {
    std::vector<Coords> poly;
    for(auto v : CGAL::vertices_around_face(s.halfedge(f), s))
    {
      const Coords p = coords(s.point(v));
      poly.push_back({p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]});
    }
    for(std::size_t i = 1; i + 1 < poly.size(); ++i)
      six_v += qm::dot(poly[0], qm::cross(poly[i], poly[i + 1]));
  }
  return six_v / 6;
}

} // namespace cq
} // namespace internal

/*!
 * \brief Measures `mesh` and, when `input` is not null, how well it matches
 * the input surface.
 *
 * \param mesh the mesh; its `neighbors` and `boundary` are not trusted (the
 *        boundary is recomputed from `cells`; staleness is reported in
 *        `validity.stale_adjacency`).
 * \param input the surface the mesh was built from, or nullptr.
 * \param options the sliver threshold and the Hausdorff sampling (`Quality_options`).
 *
 * Preservation does not rely on tags: an input vertex is preserved when a
 * mesh vertex used by a cell is tagged with it (`input_vertex`) or sits at
 * exactly its position; an input facet is preserved when a mesh boundary
 * facet has exactly its three vertex positions (in any order). The Hausdorff
 * distance is between the mesh boundary facets and the input faces, sampled
 * (see `internal::approximate_hausdorff_distance`), and divided by the input
 * bbox diagonal. Volume error = |sum of tet volumes - V| / |V| with V the
 * volume enclosed by the (closed) input.
 *
 * Cost: O(n log n) for n tets; angles and ratios are computed in double,
 * orientation exactly (`GT::Orientation_3`).
 */
template <class GT>
Quality_report compute_quality_3(const Tetrahedral_mesh_3<GT>& mesh, const Surface_mesh_3* input,
                                 const Quality_options& options = {})
{
  const auto start = std::chrono::steady_clock::now();
  Quality_report r;
  const internal::Mesh_analysis<GT> analysis(mesh);
  r.validity = analysis.validity;
  r.output_points = mesh.points.size();
  r.output_tets = mesh.cells.size();
  r.sliver_edge_sd_threshold = options.sliver_edge_sd_threshold;

  // --- per-tet measures ------------------------------------------------------
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double deg = 180.0 / 3.14159265358979323846;
  double min_dih = inf, max_dih = -inf, min_rr = inf, sum_rr = 0, max_re = -inf, max_sd = -inf, sum_sd = 0;
  double six_volume = 0;
  std::size_t measured = 0;
  for(Index c = 0; c < mesh.cells.size(); ++c)
  {
    if(analysis.cell_is_bad[c])
      continue;
    const auto& t = mesh.cells[c];
    if(analysis.cell_on_boundary[c])
      ++r.boundary_tets;
    else
      ++r.interior_tets;
    if(analysis.vertex_on_boundary[t[0]] && analysis.vertex_on_boundary[t[1]] &&
       analysis.vertex_on_boundary[t[2]] && analysis.vertex_on_boundary[t[3]])
      ++r.tets_all_vertices_on_boundary;

    const internal::Tet_measures m =
        internal::tet_measures(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
    ++measured;
    six_volume += m.six_volume;
    for(double a : m.dihedral)
    {
      const double d = a * deg;
      r.dihedral_below_5 += d < 5;
      r.dihedral_below_10 += d < 10;
      r.dihedral_below_20 += d < 20;
      r.dihedral_above_160 += d > 160;
      r.dihedral_above_170 += d > 170;
    }
    const double mind = m.min_dihedral * deg;
    min_dih = std::min(min_dih, mind);
    max_dih = std::max(max_dih, m.max_dihedral * deg);
    r.slivers_min_dihedral_below_5 += mind < 5;
    r.slivers_min_dihedral_below_10 += mind < 10;
    r.slivers_edge_sd += internal::is_edge_sd_sliver(m, options.sliver_edge_sd_threshold);
    min_rr = std::min(min_rr, m.radius_ratio);
    sum_rr += m.radius_ratio;
    max_re = std::max(max_re, m.radius_edge_ratio);
    max_sd = std::max(max_sd, m.edge_sd_ratio);
    sum_sd += m.edge_sd_ratio;
  }
  r.dihedral_angles = 6 * measured;
  r.mesh_volume = six_volume / 6;
  if(measured > 0)
  {
    r.min_dihedral = min_dih;
    r.max_dihedral = max_dih;
    r.min_radius_ratio = min_rr;
    r.mean_radius_ratio = sum_rr / double(measured);
    r.max_radius_edge_ratio = max_re;
    r.max_edge_sd_ratio = max_sd;
    r.mean_edge_sd_ratio = sum_sd / double(measured);
  }

  // --- against the input surface --------------------------------------------
  if(input != nullptr)
  {
    using internal::cq::Coords;
    const Surface_mesh_3& s = *input;
    r.input_available = true;
    r.input_vertices = s.number_of_vertices();
    r.input_facets = s.number_of_faces();

    // Vertices: tagged, or at an exact position of a used mesh vertex.
    std::vector<bool> used(mesh.points.size(), false);
    for(Index c = 0; c < mesh.cells.size(); ++c)
      if(!analysis.cell_is_bad[c])
        for(Index v : mesh.cells[c])
          used[v] = true;
    std::vector<Coords> positions;
    std::vector<bool> tagged(s.number_of_vertices(), false);
    for(Index v = 0; v < mesh.points.size(); ++v)
      if(used[v])
      {
        positions.push_back(internal::cq::coords(mesh.points[v]));
        if(v < mesh.input_vertex.size() && mesh.input_vertex[v] < tagged.size())
          tagged[mesh.input_vertex[v]] = true;
      }
    std::sort(positions.begin(), positions.end());
    CGAL::Bbox_3 bbox;
    for(auto v : s.vertices())
    {
      bbox += s.point(v).bbox();
      const Coords p = internal::cq::coords(s.point(v));
      const bool tag = std::size_t(v.idx()) < tagged.size() && tagged[v.idx()];
      r.input_vertices_preserved += tag || std::binary_search(positions.begin(), positions.end(), p);
    }

    // Facets: a boundary facet with the same three positions.
    std::vector<std::array<Coords, 3>> boundary_triples;
    std::vector<internal::Hausdorff_triangle> boundary_soup;
    boundary_triples.reserve(analysis.boundary.size());
    boundary_soup.reserve(analysis.boundary.size());
    for(const Boundary_facet& f : analysis.boundary)
    {
      const auto& p0 = mesh.points[f.vertices[0]];
      const auto& p1 = mesh.points[f.vertices[1]];
      const auto& p2 = mesh.points[f.vertices[2]];
      boundary_triples.push_back(
          internal::cq::sorted_triple(internal::cq::coords(p0), internal::cq::coords(p1), internal::cq::coords(p2)));
      auto to_point = [](const Coords& c) { return Surface_kernel::Point_3(c[0], c[1], c[2]); };
      boundary_soup.emplace_back(to_point(internal::cq::coords(p0)), to_point(internal::cq::coords(p1)),
                                 to_point(internal::cq::coords(p2)));
    }
    std::sort(boundary_triples.begin(), boundary_triples.end());
    std::vector<internal::Hausdorff_triangle> input_soup;
    input_soup.reserve(s.number_of_faces());
    for(auto f : s.faces())
    {
      std::vector<Surface_kernel::Point_3> poly;
      for(auto v : CGAL::vertices_around_face(s.halfedge(f), s))
        poly.push_back(s.point(v));
      for(std::size_t i = 1; i + 1 < poly.size(); ++i)
        input_soup.emplace_back(poly[0], poly[i], poly[i + 1]);
      if(poly.size() == 3)
        r.input_facets_preserved += std::binary_search(
            boundary_triples.begin(), boundary_triples.end(),
            internal::cq::sorted_triple(internal::cq::coords(poly[0]), internal::cq::coords(poly[1]), internal::cq::coords(poly[2])));
    }
    if(r.input_vertices > 0)
      r.vertex_preservation = double(r.input_vertices_preserved) / double(r.input_vertices);
    if(r.input_facets > 0)
      r.facet_preservation = double(r.input_facets_preserved) / double(r.input_facets);

    if(r.input_vertices > 0)
    {
      const double dx = bbox.xmax() - bbox.xmin(), dy = bbox.ymax() - bbox.ymin(), dz = bbox.zmax() - bbox.zmin();
      r.input_bbox_diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);

      if(CGAL::is_closed(s))
      {
        const Coords centre{(bbox.xmin() + bbox.xmax()) / 2, (bbox.ymin() + bbox.ymax()) / 2,
                            (bbox.zmin() + bbox.zmax()) / 2};
        r.input_volume = internal::cq::enclosed_volume(s, centre);
        // An inward-oriented surface encloses the same volume.
        const double v = std::abs(r.input_volume);
        if(v > 0)
          r.volume_error = std::abs(r.mesh_volume - v) / v;
      }
    }

    if(options.compute_hausdorff)
    {
      internal::Hausdorff_options ho;
      ho.max_samples = options.hausdorff_max_samples;
      const internal::Hausdorff_result h = internal::approximate_hausdorff_distance(boundary_soup, input_soup, ho);
      r.hausdorff_distance = h.distance;
      r.hausdorff_sample_spacing = std::max(h.spacing_a, h.spacing_b);
      if(r.input_bbox_diagonal > 0)
        r.hausdorff_over_diagonal = h.distance / r.input_bbox_diagonal;
    }
  }

  r.quality_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_COMPUTE_QUALITY_3_H
