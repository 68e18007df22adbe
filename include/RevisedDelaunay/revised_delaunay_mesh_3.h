// The revised Delaunay mesher (paper §3): surface optimization, preset
// interior points, radial filter, Delaunay insertion, boundary preservation
// and recovery, sliver elimination.
#ifndef REVISED_DELAUNAY_REVISED_DELAUNAY_MESH_3_H
#define REVISED_DELAUNAY_REVISED_DELAUNAY_MESH_3_H

#include <RevisedDelaunay/AABB_inside_oracle_3.h>
#include <RevisedDelaunay/Delaunay_policies.h>
#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesh_result_3.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/optimize_surface_3.h>
#include <RevisedDelaunay/internal/run_stage.h>
#include <RevisedDelaunay/internal/input/coordinate_range.h>
#include <RevisedDelaunay/internal/recovery/recover_boundary.h>
#include <RevisedDelaunay/internal/quality/surface_preservation.h>
#include <RevisedDelaunay/internal/revised/preset_points.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>
#include <RevisedDelaunay/internal/revised/radial_filter.h>
#include <RevisedDelaunay/internal/revised/graded_layers.h>
#if __has_include(<RevisedDelaunay/eliminate_slivers_3.h>)
#include <RevisedDelaunay/eliminate_slivers_3.h>
#define REVISED_DELAUNAY_HAS_SLIVER_ELIMINATION 1
#endif

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Real_timer.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/*!
 * \brief Settings of `revised_delaunay_mesh_3()`. Defaults and their
 * measured reasons are in doc/revised_delaunay.md.
 */
struct Revised_delaunay_options
{
  /// Cubes along the longest side of the surface's bounding box: h = side / g.
  int granularity = 10;
  /// §3.2: what the surface optimization may do (target edge length h).
  /// `none` by default: the input's facets, vertices and volume are kept
  /// exactly; `automatic` simplifies dense inputs (input vertices go) and
  /// refines coarse ones by butterfly (the volume moves toward the smooth
  /// surface, +2.6% on sphere.off at g = 10); see doc/revised_delaunay.md.
  Surface_mode surface_mode = Surface_mode::none;
  /// `remesh` mode: surface edges of remesh_ratio * h, after
  /// `remesh_iterations` rounds of CGAL's isotropic remeshing.
  double remesh_ratio = 0.35;
  int remesh_iterations = 5;
  /// §3.4: lattice of the preset interior points (bcc: far fewer slivers).
  Lattice lattice = Lattice::bcc;
  /// §3.5: move the interior points (never the surface points) at random.
  bool jitter = false;
  /// Jitter amplitude, relative to the diagonal of the points' box (the paper's 1e-4).
  double jitter_magnitude = 1e-4;
  unsigned seed = 0;
  /// Beyond §3.4: layers of interior points under the surface, their spacing
  /// growing from the surface's edge length to h / 2
  /// (internal/revised/graded_layers.h).
  bool graded_layers = false;
  /// §3.6: drop interior points closer to the surface than this fraction of h.
  double surface_margin = 0.3;
  /// Drop interior points inside a surface facet's diametral ball scaled by
  /// this factor (0: off), so that they do not break surface facets.
  double facet_protection = 1.0;
  /// §3.8: recover the missing surface edges and facets and cut along the surface.
  bool recover_boundary = true;
  /// Experimental, off by default: put points on the surface (halving what
  /// is missing), then take each off again, in every pass of the recovery
  /// where its fills leave facets missing, not only in the last
  /// (internal/recovery/recover_boundary.h, surface_steiner_points.h).
  bool surface_steiner_points = false;
  /// Recover the boundary by the conforming Delaunay refinement alone (the
  /// recovery's fourth pass, which otherwise runs only where the first three
  /// leave a facet missing): points on the facets, every one taken off
  /// again (internal/recovery/recover_boundary.h). Off by default: where
  /// the first pass succeeds it puts far fewer points.
  bool conforming_recovery = false;
  /// §3.9: flips and smoothing of the interior (sliver engineer's function).
  bool eliminate_slivers = true;
  /// Run §3.9 also when the boundary recovery left a facet missing. The run
  /// fails then whatever the sliver step does, so by default it is skipped
  /// and the failure comes at once (anchor rotated: 4 s instead of 53 s);
  /// on, for a caller who takes the failed mesh anyway (`rd_mesh
  /// --allow-missing-facets`).
  bool eliminate_slivers_after_failed_recovery = false;
  /// The sliver step's last step (Sliver_options::secure_boundary_pushes):
  /// boundary vertices that a mass-spring push would leave folded get a new
  /// star. Off saves its time (femur at g = 20: 18% of the run, bunny 17%).
  bool secure_boundary_pushes = true;
};

/// What `revised_delaunay_mesh_3()` did, step by step.
struct Revised_delaunay_report
{
  // §3.2
  std::string surface_applied = "none";
  std::size_t points_layers = 0; ///< interior points of the graded layers
  std::size_t surface_vertices = 0, surface_facets = 0;
  double spacing = 0; ///< h
  // §3.4 - 3.6
  std::size_t points_preset = 0;
  std::size_t points_inside = 0;        ///< passed the radial test
  std::size_t points_dropped_margin = 0;
  std::size_t points_dropped_protection = 0;
  std::size_t points_dropped_recovery = 0; ///< interior points swallowed by recovery cavities
  std::size_t interior_points_offered = 0; ///< given to the core in the last round
  std::size_t interior_points_inserted = 0;
  std::size_t surface_points_inserted = 0;
  // §3.7 - 3.8
  std::size_t points_failed = 0;     ///< not inserted (inexact predicates)
  std::size_t lost_vertices = 0;     ///< swallowed by a core (events)
  std::size_t lost_reinserted = 0;
  std::size_t lost_remaining = 0;    ///< lost surface vertices never re-inserted
  std::size_t tets_before_cut = 0;   ///< of the whole cube
  std::size_t tets_removed_outside = 0;
  std::size_t centroid_tests = 0;         ///< cells the cut tested by their centroid
  std::size_t centroid_disagreements = 0; ///< of them: cut across the surface, not by the centroid
  std::size_t missing_facets_found = 0;   ///< after the insertion
  std::size_t missing_edges_found = 0;
  std::size_t edges_still_missing = 0;
  std::size_t facets_recovered = 0;
  std::size_t facets_still_missing = 0;
  std::size_t recovery_rounds = 0;
  std::size_t steiner_points = 0;         ///< free Steiner points of the recovery (never on the surface)
  std::size_t surface_points_put = 0;     ///< put on the surface for a while (surface_steiner_points) ...
  std::size_t surface_points_left = 0;    ///< ... and of them not taken off (their facets are missing)
  std::size_t flips = 0;                  ///< 2-3 flips and edge removals of the recovery
  std::size_t patches_refilled = 0;       ///< cavities re-filled (around edges and facet patches)
  std::size_t outer_regions_left_empty = 0; ///< outer sides of patches left empty (the cut drops them)
  std::size_t adjacency_errors = 0;       ///< self-check of the repaired tetrahedralization (0)
  /// Facets the recovery's first pass left, 0 if none (then no second pass
  /// ran); those the second left, 0 if none (then no third pass ran); those
  /// the third left, 0 if none (then no fourth pass ran); the pass whose
  /// mesh was kept, 1 to 4 (internal/recovery/recover_boundary.h).
  std::size_t first_pass_missing = 0;
  std::size_t second_pass_missing = 0;
  std::size_t third_pass_missing = 0;
  int kept_pass = 1;
  bool boundary_is_surface = false;       ///< cut by flood fill across the surface facets
  // §3.9
  bool slivers_eliminated = false;
  double min_dihedral_before = 0, min_dihedral_after = 0;
  std::size_t below_5_before = 0, below_5_after = 0, below_10_before = 0, below_10_after = 0;
  std::size_t sliver_flips = 0;         ///< 2-3, 3-2 and 4-4 flips
  std::size_t sliver_edge_removals = 0; ///< edges of degree 5 to 7 removed
  std::size_t sliver_moves = 0, sliver_collapses = 0, sliver_steiner_points = 0;
  /// Boundary vertices linked to an interior vertex, and those left with
  /// boundary neighbours only (Sliver_options::anchor_boundary_vertices).
  std::size_t anchored_vertices = 0, unanchored_vertices = 0;
  /// Thin ears re-filled thicker, and those left (Sliver_options::thicken_boundary_ears).
  std::size_t thickened_ears = 0, thin_ears_left = 0;
  /// Boundary vertices whose mass-spring push left a tet inverted, given a
  /// new star, and those still failing (Sliver_options::secure_boundary_pushes).
  std::size_t secured_pushes = 0, unsecured_pushes = 0;
  /// The sliver step's time by part (Sliver_elimination_report).
  double sliver_seconds_passes = 0, sliver_seconds_anchoring = 0, sliver_seconds_ears = 0,
         sliver_seconds_pushes = 0;
  /// Why §3.9 did not run, if it was asked for and skipped.
  std::string slivers_skipped;

  /// One line per step, as also put in `Mesh_result_3::notices`.
  std::vector<std::string> lines() const
  {
    std::vector<std::string> l;
    auto s = [](std::size_t v) { return std::to_string(v); };
    l.push_back("surface: " + surface_applied + " (" + s(surface_vertices) + " vertices, " + s(surface_facets) +
                " facets), h = " + std::to_string(spacing));
    l.push_back("preset points: " + s(points_preset) + ", inside " + s(points_inside) + ", dropped by margin " +
                s(points_dropped_margin) + ", by facet protection " + s(points_dropped_protection) +
                ", by recovery " + s(points_dropped_recovery) + "; graded layers " + s(points_layers));
    l.push_back("inserted: " + s(surface_points_inserted) + " surface points, " + s(interior_points_inserted) +
                " of " + s(interior_points_offered) + " interior points, " + s(points_failed) + " failed");
    l.push_back("lost vertices: " + s(lost_vertices) + ", re-inserted " + s(lost_reinserted) +
                ", surface vertices still lost " + s(lost_remaining));
    l.push_back("boundary: " + s(missing_facets_found) + " missing facets found (" + s(missing_edges_found) +
                " missing edges), " + s(facets_recovered) + " recovered, " + s(facets_still_missing) +
                " still missing (" + s(edges_still_missing) + " edges), " + s(steiner_points) +
                " free Steiner points, " + s(flips) + " flips, " + s(patches_refilled) + " cavities re-filled (" +
                s(outer_regions_left_empty) + " outer sides left empty), " + s(recovery_rounds) + " rounds, " +
                s(adjacency_errors) + " adjacency errors" +
                (first_pass_missing ? "; the first pass left " + s(first_pass_missing) + " facets" +
                                          (second_pass_missing ? ", the second " + s(second_pass_missing)
                                                               : std::string()) +
                                          (third_pass_missing ? ", the third " + s(third_pass_missing)
                                                              : std::string()) +
                                          ", pass " + std::to_string(kept_pass) + " was kept"
                                    : std::string()) +
                (surface_points_put ? ", " + s(surface_points_put) + " points put on the surface and " +
                                          s(surface_points_left) + " of them left on it"
                                    : std::string()));
    l.push_back("cut: " + s(tets_removed_outside) + " of " + s(tets_before_cut) + " tets removed (" +
                (boundary_is_surface ? "across the surface facets" : "by centroid test") + "), " +
                s(centroid_disagreements) + " of " + s(centroid_tests) + " tested differ from the centroid test");
    if(slivers_eliminated)
      l.push_back("slivers: min dihedral " + std::to_string(min_dihedral_before) + " -> " +
                  std::to_string(min_dihedral_after) + " deg, tets < 5 deg " + s(below_5_before) + " -> " +
                  s(below_5_after) + ", < 10 deg " + s(below_10_before) + " -> " + s(below_10_after) + "; " +
                  s(sliver_flips) + " flips, " + s(sliver_edge_removals) + " edge removals, " + s(sliver_moves) +
                  " moves, " + s(sliver_collapses) + " collapses, " + s(sliver_steiner_points) + " Steiner points; boundary vertices anchored " +
                  s(anchored_vertices) + ", left with boundary neighbours only " + s(unanchored_vertices) +
                  "; thin ears thickened " + s(thickened_ears) + ", left " + s(thin_ears_left) +
                  "; pushes secured " + s(secured_pushes) + ", still failing " + s(unsecured_pushes) +
                  "; seconds: passes " + std::to_string(sliver_seconds_passes) + ", anchoring " +
                  std::to_string(sliver_seconds_anchoring) + ", ears " + std::to_string(sliver_seconds_ears) +
                  ", pushes " + std::to_string(sliver_seconds_pushes));
    else if(!slivers_skipped.empty())
      l.push_back("slivers: skipped: " + slivers_skipped);
    return l;
  }
};

namespace internal {

/// Min dihedral (degrees) and counts of tets under 5 and 10 degrees.
template <class GT>
void dihedral_summary(const Tetrahedral_mesh_3<GT>& m, double& min_deg, std::size_t& below5, std::size_t& below10)
{
  min_deg = 180;
  below5 = below10 = 0;
  for(const auto& c : m.cells)
  {
    const Tet_measures t = tet_measures(m.points[c[0]], m.points[c[1]], m.points[c[2]], m.points[c[3]]);
    const double d = qm::to_degrees(t.min_dihedral);
    min_deg = std::min(min_deg, d);
    below5 += d < 5;
    below10 += d < 10;
  }
}

template <class GT, class Policies, class Visitor>
class Revised_mesher_3
{
  using Core = Delaunay_3<GT, typename Policies::Predicates, typename Policies::Location, typename Policies::Cavity>;
  using Disarrangement =
      typename CGAL::Default::Get<typename Policies::Disarrangement, Uniform_disarrangement>::type;

  using Point_3 = typename GT::Point_3;
  using Surface = CGAL::Surface_mesh<Point_3>;
  using Mesh = Tetrahedral_mesh_3<GT>;
  using Oracle = AABB_inside_oracle_3<Surface, GT>;

public:
  Revised_mesher_3(const Surface& input, const Revised_delaunay_options& options, Visitor& visitor)
    : m_input(input), m_options(options), m_visitor(visitor)
  {
    check_granularity(options.granularity);
    check_coordinate_range(CGAL::Polygon_mesh_processing::bbox(input), "the surface");
    if(!(options.jitter_magnitude >= 0) || !std::isfinite(options.jitter_magnitude))
      throw Input_error(Input_error_kind::invalid_parameter, "jitter magnitude must be finite and >= 0");
    if(!(options.surface_margin >= 0) || !(options.surface_margin < 1))
      throw Input_error(Input_error_kind::invalid_parameter, "surface margin must be in [0, 1) (a fraction of h)");
    if(!(options.facet_protection >= 0) || !std::isfinite(options.facet_protection))
      throw Input_error(Input_error_kind::invalid_parameter, "facet protection must be finite and >= 0");
  }

  Mesh_result_3<GT> run(Revised_delaunay_report& report)
  {
    Mesh_result_3<GT> result;
    m_report = Revised_delaunay_report();
    const bool done = stage(result, "optimize surface", [&] { return optimize(result); }) &&
                      stage(result, "preset interior points", [&] { return preset(); }) &&
                      stage(result, "Delaunay insertion", [&] { return insert(); }) &&
                      stage(result, "boundary recovery", [&] { return recover_stage(); }) &&
                      stage(result, "cut outside tets", [&] { return cut(); }) &&
                      stage(result, "eliminate slivers", [&] { return slivers(result); });
    report = m_report;
    if(!done)
    {
      result.status = Mesh_status::cancelled;
      return result;
    }
    for(const std::string& l : m_report.lines())
      result.notices.push_back(l);
    check_promise(result);
    result.mesh = std::move(m_mesh);
    return result;
  }

  /*!
   * The mesher promises every facet and vertex of the (optimized) surface
   * and a sound tetrahedralization: any loss makes the run fail, with the
   * mesh still returned for inspection.
   */
  void check_promise(Mesh_result_3<GT>& result) const
  {
    missing_surface_elements(m_mesh, m_surface_points, m_facets, result.missing_facets, result.missing_vertices);
    std::string why;
    if(!result.missing_facets.empty())
    {
      why = describe_missing_facets(result.missing_facets, m_facets);
      // Where they went: a facet the recovery could not make leaves the cut
      // without it, and the cut's centroid tests then lose more.
      const std::size_t before_cut = m_report.facets_still_missing;
      if(!m_options.recover_boundary)
        why += " (boundary recovery off: " + std::to_string(before_cut) + " missing before the cut)";
      else if(result.missing_facets.size() > before_cut)
        why += " (" + std::to_string(before_cut) + " still missing after the boundary recovery, the others lost by the cut)";
    }
    if(!result.missing_vertices.empty())
      why += (why.empty() ? "" : "; ") + std::to_string(result.missing_vertices.size()) + " surface vertices lost (first: " +
             std::to_string(result.missing_vertices.front()) + ")";
    if(m_report.adjacency_errors > 0)
      why += (why.empty() ? "" : "; ") + std::to_string(m_report.adjacency_errors) + " adjacency errors";
    if(why.empty())
      return;
    result.status = Mesh_status::failed;
    result.failure = "the surface was not kept: " + why;
  }

private:
  template <class F>
  bool stage(Mesh_result_3<GT>& result, const char* name, F f)
  {
    return run_stage(m_visitor, result, name, f);
  }

  // §3.2
  bool optimize(Mesh_result_3<GT>& result)
  {
    m_h = granularity_spacing(m_input, m_options.granularity);
    Surface_optimization_options so;
    so.mode = m_options.surface_mode;
    so.target_edge_length = m_h;
    so.remesh_ratio = m_options.remesh_ratio;
    so.remesh_iterations = m_options.remesh_iterations;
    Surface_optimization_report sr;
    m_surface = optimized_surface(so, sr);
    for(const std::string& n : sr.notices)
      result.notices.push_back("surface: " + n);
    m_report.surface_applied = sr.applied;
    m_report.spacing = m_h;
    m_report.surface_vertices = m_surface.number_of_vertices();
    m_report.surface_facets = m_surface.number_of_faces();
    // Surface points and facets by vertex index (Surface_mesh indices are dense
    // after optimize_surface_3, which returns a fresh mesh; collect_garbage anyway).
    m_surface.collect_garbage();
    for(auto v : m_surface.vertices())
      m_surface_points.push_back(m_surface.point(v));
    for(auto f : m_surface.faces())
    {
      auto h = m_surface.halfedge(f);
      m_facets.push_back({Index(m_surface.source(h)), Index(m_surface.target(h)),
                          Index(m_surface.target(m_surface.next(h)))});
    }
    m_oracle.reset(new Oracle(m_surface));
    return true;
  }

  // The surface optimization is CGAL's remeshing and our butterfly on
  // `Surface_mesh_3` (EPICK); with other traits the surface is kept as
  // given (`none`) or converted there and back for the other modes.
  Surface optimized_surface(const Surface_optimization_options& so, Surface_optimization_report& sr) const
  {
    if constexpr(std::is_same<Surface, Surface_mesh_3>::value)
      return optimize_surface_3(m_input, so, &sr);
    else
    {
      if(so.mode == Surface_mode::none)
      {
        sr = Surface_optimization_report();
        sr.output_vertices = sr.input_vertices = m_input.number_of_vertices();
        sr.output_faces = sr.input_faces = m_input.number_of_faces();
        return m_input;
      }
      Surface_mesh_3 epick;
      CGAL::copy_face_graph(m_input, epick);
      const Surface_mesh_3 optimized = optimize_surface_3(epick, so, &sr);
      Surface out;
      CGAL::copy_face_graph(optimized, out);
      sr.notices.push_back("the surface optimization ran in EPICK (converted there and back)");
      return out;
    }
  }

  // §3.4 - §3.6
  bool preset()
  {
    const std::vector<Point_3> lattice =
        preset_points<Point_3>(CGAL::Polygon_mesh_processing::bbox(m_input), m_options.granularity, m_options.lattice);
    Radial_filter_counts counts;
    m_interior = radial_filter(*m_oracle, m_surface, lattice, m_options.surface_margin * m_h,
                               m_options.facet_protection, counts);
    m_report.points_preset = counts.preset;
    m_report.points_inside = counts.inside;
    m_report.points_dropped_margin = counts.margin;
    m_report.points_dropped_protection = counts.protection;
    if(m_options.graded_layers)
    {
      const std::vector<Point_3> layers =
          graded_layer_points(*m_oracle, m_surface, m_h, m_interior, m_options.facet_protection);
      m_report.points_layers = layers.size();
      m_interior.insert(m_interior.end(), layers.begin(), layers.end());
    }
    return !m_visitor.should_stop();
  }

  // §3.7: surface points (never moved) then interior points, into a fresh core;
  // the working mesh gets the whole cube, vertices numbered as in the core.
  template <class D>
  void build()
  {
    CGAL::Bbox_3 box = D::bbox_of(m_surface_points);
    D dt(box);
    dt.set_reinsert_lost(false);
    const Insert_report rs = dt.insert(m_surface_points);
    // §3.5: the interior points only; the surface points never move.
    const Disarrangement disarrange(m_options.jitter ? m_options.jitter_magnitude : 0.0, m_options.seed);
    const std::vector<Point_3> interior = disarrange(m_interior, nullptr);
    const Index first_interior = static_cast<Index>(dt.number_of_vertices());
    const Insert_report ri = dt.insert(interior);
    m_report.lost_vertices = dt.statistics().vertices_lost;
    m_report.lost_reinserted = dt.reinsert_lost_vertices();
    m_report.interior_points_offered = interior.size();
    m_report.surface_points_inserted = rs.inserted;
    m_report.interior_points_inserted = ri.inserted;
    m_report.points_failed = rs.failed + ri.failed + rs.duplicates + ri.duplicates;
    m_report.lost_remaining = 0;
    std::vector<char> lost(dt.number_of_vertices(), 0);
    for(Index v : dt.lost_vertices())
    {
      lost[v] = 1;
      m_report.lost_remaining += (v < first_interior);
    }

    m_work = Working_mesh<Point_3>();
    const std::size_t nv = dt.number_of_vertices();
    m_work.points.resize(nv);
    m_vertex_kind.assign(nv, no_index);
    for(Index v = 0; v < nv; ++v)
    {
      m_work.points[v] = dt.point(v);
      if(dt.is_corner(v) || lost[v])
        continue;
      if(v < first_interior)
        m_vertex_kind[v] = dt.input_index(v); // surface vertex index
    }
    // Surface vertex -> core vertex, to state facets in core indices.
    m_surface_vertex.assign(m_surface_points.size(), no_index);
    for(Index v = 0; v < nv; ++v)
      if(m_vertex_kind[v] != no_index)
        m_surface_vertex[m_vertex_kind[v]] = v;
    std::vector<Index> cell_id(dt.cell_capacity(), no_index);
    for(Index c = 0; c < dt.cell_capacity(); ++c)
      if(dt.is_cell(c))
      {
        cell_id[c] = static_cast<Index>(m_work.cells.size());
        m_work.cells.push_back({dt.vertex(c, 0), dt.vertex(c, 1), dt.vertex(c, 2), dt.vertex(c, 3)});
      }
    m_work.neighbors.resize(m_work.cells.size());
    m_work.alive.assign(m_work.cells.size(), 1);
    for(Index c = 0; c < dt.cell_capacity(); ++c)
      if(dt.is_cell(c))
        for(int i = 0; i < 4; ++i)
        {
          const Index nb = dt.neighbor(c, i);
          m_work.neighbors[cell_id[c]][i] = nb == no_index ? no_index : cell_id[nb];
        }
    m_corners = D::number_of_corners;
  }

  void state_facets()
  {
    m_core_facets.clear();
    m_surface_faces.clear();
    for(const auto& f : m_facets)
    {
      const Index a = m_surface_vertex[f[0]], b = m_surface_vertex[f[1]], c = m_surface_vertex[f[2]];
      m_core_facets.push_back(a == no_index || b == no_index || c == no_index ? Triple{no_index, no_index, no_index}
                                                                               : sorted_triple(a, b, c));
      m_surface_faces.insert(m_core_facets.back());
    }
  }

  bool insert()
  {
    build<Core>();
    state_facets();
    return !m_visitor.should_stop();
  }

  bool recover_stage()
  {
    std::vector<Index> missing = missing_facets(m_work, m_core_facets);
    m_report.missing_facets_found = missing.size();
    if(m_options.recover_boundary && !missing.empty())
      missing = recover(missing);
    // Once, after the repair: the core's own output is checked by its tests,
    // and an error it made would still be here.
    m_report.adjacency_errors = adjacency_errors(m_work);
    m_report.facets_still_missing = missing.size();
    m_report.facets_recovered = m_report.missing_facets_found - std::min(m_report.missing_facets_found, missing.size());
    return !m_visitor.should_stop();
  }

  // Edges, then facets: flips, cavities, free Steiner points (recover_boundary.h).
  std::vector<Index> recover(const std::vector<Index>& missing)
  {
    // Facets whose vertices are all in the core, outward, in core indices.
    std::vector<Triple> oriented;
    std::vector<Index> facet_of;
    for(Index f = 0; f < m_facets.size(); ++f)
    {
      const auto& t = m_facets[f];
      const Index a = m_surface_vertex[t[0]], b = m_surface_vertex[t[1]], c = m_surface_vertex[t[2]];
      if(a == no_index || b == no_index || c == no_index)
        continue;
      oriented.push_back({a, b, c});
      facet_of.push_back(f);
    }
    Boundary_recovery_report br;
    const std::vector<Index> left =
        recover_boundary<GT>(m_work, oriented, m_surface_faces, m_vertex_kind, m_corners, br,
                             m_options.surface_steiner_points, m_options.conforming_recovery);
    m_report.missing_edges_found = br.edges_missing;
    m_report.edges_still_missing = br.edges_still_missing;
    m_report.recovery_rounds = br.rounds;
    m_report.steiner_points = br.counts.steiner_points;
    m_report.surface_points_put = br.surface_points;
    m_report.surface_points_left = br.surface_points_left;
    m_report.flips = br.counts.flips23 + br.counts.edge_removals;
    m_report.patches_refilled = br.counts.cavities;
    m_report.outer_regions_left_empty = br.counts.outer_regions_left_empty;
    m_report.points_dropped_recovery = br.counts.free_points_dropped;
    m_report.first_pass_missing = br.first_pass_missing;
    m_report.second_pass_missing = br.second_pass_missing;
    m_report.third_pass_missing = br.third_pass_missing;
    m_report.kept_pass = br.kept_pass;
    // Facets whose vertices were lost are missing too.
    std::vector<Index> out;
    for(Index k : left)
      out.push_back(facet_of[k]);
    for(Index f : missing)
    {
      const auto& t = m_facets[f];
      if(m_surface_vertex[t[0]] == no_index || m_surface_vertex[t[1]] == no_index ||
         m_surface_vertex[t[2]] == no_index)
        out.push_back(f);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // §3.8: the cut. Across the surface facets when all are faces, else the
  // paper's centroid test cell by cell.
  bool cut()
  {
    const std::size_t n = m_work.cells.size();
    std::vector<char> seed(n, 0);
    for(Index c = 0; c < n; ++c)
      if(m_work.alive[c])
        for(Index v : m_work.cells[c])
          seed[c] = seed[c] || v < m_corners;
    auto centroid_inside = [&](Index c) {
      if(seed[c])
        return false;
      double s[3] = {0, 0, 0};
      for(Index v : m_work.cells[c])
      {
        s[0] += CGAL::to_double(m_work.points[v].x());
        s[1] += CGAL::to_double(m_work.points[v].y());
        s[2] += CGAL::to_double(m_work.points[v].z());
      }
      return (*m_oracle)(Point_3(s[0] / 4, s[1] / 4, s[2] / 4)) == CGAL::ON_BOUNDED_SIDE;
    };
    auto volume = [&](Index c) {
      const auto& t = m_work.cells[c];
      return std::abs(internal::orientation_det(m_work.points[t[0]], m_work.points[t[1]], m_work.points[t[2]],
                                                m_work.points[t[3]]));
    };
    std::vector<char> inside;
    m_report.boundary_is_surface = m_options.recover_boundary && m_report.facets_still_missing == 0 &&
                                   m_report.lost_remaining == 0;
    if(m_report.boundary_is_surface)
    {
      // The surface facets split the cells exactly: sample each piece.
      std::size_t components = 0;
      inside = classify_cells(m_work, m_surface_faces, seed, centroid_inside, volume, 64, components,
                              m_report.centroid_tests, m_report.centroid_disagreements);
    }
    else
    {
      inside.assign(n, 0); // the paper's test, cell by cell
      for(Index c = 0; c < n; ++c)
        if(m_work.alive[c])
        {
          inside[c] = centroid_inside(c) ? 1 : 0;
          ++m_report.centroid_tests;
        }
    }
    extract(inside);
    return !m_visitor.should_stop();
  }

  void extract(const std::vector<char>& inside)
  {
    const std::size_t n = m_work.cells.size();
    // Extract the inside cells; keep vertex order (deterministic), drop unused.
    m_mesh.clear();
    std::vector<Index> new_id(m_work.points.size(), no_index);
    std::size_t alive = 0, kept = 0;
    for(Index c = 0; c < n; ++c)
    {
      if(!m_work.alive[c])
        continue;
      ++alive;
      if(!inside[c])
        continue;
      ++kept;
      for(Index v : m_work.cells[c])
        new_id[v] = 0;
    }
    m_report.tets_before_cut = alive;
    m_report.tets_removed_outside = alive - kept;
    for(Index v = 0; v < m_work.points.size(); ++v)
      if(new_id[v] == 0)
      {
        new_id[v] = static_cast<Index>(m_mesh.points.size());
        m_mesh.points.push_back(m_work.points[v]);
        m_mesh.input_vertex.push_back(m_vertex_kind[v]);
      }
    std::vector<Index> cell_id(n, no_index);
    for(Index c = 0; c < n; ++c)
      if(m_work.alive[c] && inside[c])
      {
        cell_id[c] = static_cast<Index>(m_mesh.cells.size());
        const auto& t = m_work.cells[c];
        m_mesh.cells.push_back({new_id[t[0]], new_id[t[1]], new_id[t[2]], new_id[t[3]]});
      }
    if(m_report.adjacency_errors == 0)
    {
      // The working mesh's links are sound (checked): renumber them, a link
      // to a cell left out becoming boundary, rather than hash every facet
      // again. Same neighbours and boundary order as update_adjacency().
      m_mesh.neighbors.assign(m_mesh.cells.size(), {no_index, no_index, no_index, no_index});
      for(Index c = 0; c < n; ++c)
        if(cell_id[c] != no_index)
          for(int i = 0; i < 4; ++i)
          {
            const Index nb = m_work.neighbors[c][i];
            m_mesh.neighbors[cell_id[c]][i] = nb == no_index ? no_index : cell_id[nb];
          }
      m_mesh.rebuild_boundary();
    }
    else
      m_mesh.update_adjacency();
    tag_boundary();
  }

  /// Sets each boundary facet's input_facet to the surface facet it is.
  void tag_boundary()
  {
    auto& facet_of = m_facet_of; // built once: this runs after the cut and after the sliver step
    if(facet_of.empty())
      for(Index f = 0; f < m_facets.size(); ++f)
      {
        const auto& t = m_facets[f];
        facet_of.emplace(sorted_triple(t[0], t[1], t[2]), f);
      }
    for(Boundary_facet& b : m_mesh.boundary)
    {
      const Index a = m_mesh.input_vertex[b.vertices[0]], c = m_mesh.input_vertex[b.vertices[1]],
                  d = m_mesh.input_vertex[b.vertices[2]];
      b.input_facet = no_index;
      if(a == no_index || c == no_index || d == no_index)
        continue;
      auto it = facet_of.find(sorted_triple(a, c, d));
      if(it != facet_of.end())
        b.input_facet = it->second;
    }
  }

  // §3.9
  bool slivers(Mesh_result_3<GT>& result)
  {
    dihedral_summary(m_mesh, m_report.min_dihedral_before, m_report.below_5_before, m_report.below_10_before);
    m_report.min_dihedral_after = m_report.min_dihedral_before;
    m_report.below_5_after = m_report.below_5_before;
    m_report.below_10_after = m_report.below_10_before;
    if(!m_options.eliminate_slivers)
      return true;
    // A facet the recovery could not make, a lost surface vertex or an
    // adjacency error fails the run (check_promise()): no sliver step can
    // mend them.
    if(m_options.recover_boundary && !m_options.eliminate_slivers_after_failed_recovery &&
       (m_report.facets_still_missing > 0 || m_report.lost_remaining > 0 || m_report.adjacency_errors > 0))
    {
      std::string why;
      auto add = [&](std::size_t n, const char* what) {
        if(n > 0)
          why += (why.empty() ? "" : ", ") + std::to_string(n) + what;
      };
      add(m_report.facets_still_missing, " facets missing");
      add(m_report.lost_remaining, " surface vertices lost");
      add(m_report.adjacency_errors, " adjacency errors");
      m_report.slivers_skipped = "the boundary recovery left " + why +
                                 ", so the run fails "
                                 "(Revised_delaunay_options::eliminate_slivers_after_failed_recovery runs it anyway)";
      return true;
    }
#ifdef REVISED_DELAUNAY_HAS_SLIVER_ELIMINATION
    std::vector<bool> protect(m_mesh.points.size(), false);
    for(const Boundary_facet& b : m_mesh.boundary)
      for(Index v : b.vertices)
        protect[v] = true;
    Sliver_options so;
    so.secure_boundary_pushes = m_options.secure_boundary_pushes;
    // The fourth pass's free points crowd the surface: collapses first
    // (anchor rotated by rd_corpus's rotate3 at g = 20: 37 tets under 5
    // degrees instead of 2,428, the worst 2.0 degrees instead of 5e-10).
    so.collapses_first = m_report.kept_pass == 4;
    const Sliver_elimination_report sr = eliminate_slivers_3(m_mesh, so, &protect, m_visitor);
    m_report.sliver_flips = sr.flips_23 + sr.flips_32 + sr.flips_44;
    m_report.sliver_edge_removals = sr.edge_removals;
    m_report.sliver_moves = sr.vertex_moves;
    m_report.sliver_collapses = sr.collapses;
    m_report.sliver_steiner_points = sr.steiner_points;
    m_report.anchored_vertices = sr.anchored_vertices;
    m_report.unanchored_vertices = sr.unanchored_vertices;
    m_report.thickened_ears = sr.thickened_ears;
    m_report.thin_ears_left = sr.thin_ears_left;
    m_report.secured_pushes = sr.secured_pushes;
    m_report.unsecured_pushes = sr.unsecured_pushes;
    m_report.sliver_seconds_passes = sr.seconds_passes;
    m_report.sliver_seconds_anchoring = sr.seconds_anchoring;
    m_report.sliver_seconds_ears = sr.seconds_ears;
    m_report.sliver_seconds_pushes = sr.seconds_pushes;
    tag_boundary();
    m_report.slivers_eliminated = true;
    dihedral_summary(m_mesh, m_report.min_dihedral_after, m_report.below_5_after, m_report.below_10_after);
    if(sr.status == Mesh_status::cancelled)
      return false; // the run is cancelled, not a success with a half-done step
#else
    result.notices.push_back("slivers: eliminate_slivers_3.h is not available, step skipped");
#endif
    (void)result;
    return true;
  }

  const Surface& m_input;
  Revised_delaunay_options m_options;
  Visitor& m_visitor;
  Revised_delaunay_report m_report;
  double m_h = 0;
  Surface m_surface;
  std::vector<Point_3> m_surface_points;
  std::vector<std::array<Index, 3>> m_facets; // surface vertex indices, outward
  std::unique_ptr<Oracle> m_oracle;
  std::vector<Point_3> m_interior;
  Working_mesh<Point_3> m_work;
  std::vector<Index> m_vertex_kind;     // core vertex -> surface vertex or no_index
  std::vector<Index> m_surface_vertex;  // surface vertex -> core vertex
  std::vector<Triple> m_core_facets;
  std::unordered_set<Triple, Triple_hash> m_surface_faces;
  std::unordered_map<Triple, Index, Triple_hash> m_facet_of; // sorted surface facet -> its index (tag_boundary)
  Index m_corners = 8;
  Mesh m_mesh;
};

} // namespace internal

/*!
 * \ingroup PkgRevisedDelaunay
 * \brief The revised Delaunay mesh of the volume bounded by `surface`
 * (paper §3), a closed, outward-oriented triangle mesh (check it first with
 * `prepare_surface()`).
 *
 * \tparam GT the geometric traits, a model of `RevisedDelaunayTraits_3`
 *         (doc/concepts.md); by default the kernel of the surface's points
 *         (`CGAL::Default`). Every geometric decision goes through its
 *         functors, and the result holds its points.
 * \tparam Policies `Core_policies<PredicatePolicy, LocationPolicy,
 *         CavityPolicy, DisarrangementPolicy>`: how the Delaunay core of
 *         §3.7 evaluates its predicates, locates points and checks its
 *         cavities, and how §3.5 moves the interior points (with the
 *         amplitude `options.jitter_magnitude` when `options.jitter`).
 * \tparam TriangleMesh a `FaceListGraph` whose points are `GT::Point_3`;
 *         any other mesh is copied into a `CGAL::Surface_mesh` first.
 *
 * The mesh's boundary facets carry the index of the (optimized) surface
 * facet they are in `input_facet`, its vertices the surface vertex they are
 * in `input_vertex`. The step-by-step report is in `report` (if not null) and,
 * as lines, in the result's notices.
 * \throws Input_error for options out of range.
 */
template <class GT = CGAL::Default, class Policies = Core_policies<>, class TriangleMesh, class Visitor>
Mesh_result_3<internal::Traits_of_mesh<GT, TriangleMesh>>
revised_delaunay_mesh_3(const TriangleMesh& surface, const Revised_delaunay_options& options, Visitor& visitor,
                        Revised_delaunay_report* report = nullptr)
{
  using Traits = internal::Traits_of_mesh<GT, TriangleMesh>;
  using Surface = CGAL::Surface_mesh<typename Traits::Point_3>;
  Revised_delaunay_report local;
  if constexpr(std::is_same<TriangleMesh, Surface>::value)
    return internal::Revised_mesher_3<Traits, Policies, Visitor>(surface, options, visitor).run(report ? *report : local);
  else
  {
    Surface copy;
    CGAL::copy_face_graph(surface, copy);
    return internal::Revised_mesher_3<Traits, Policies, Visitor>(copy, options, visitor).run(report ? *report : local);
  }
}

template <class GT = CGAL::Default, class Policies = Core_policies<>, class TriangleMesh>
Mesh_result_3<internal::Traits_of_mesh<GT, TriangleMesh>>
revised_delaunay_mesh_3(const TriangleMesh& surface, const Revised_delaunay_options& options = {},
                        Revised_delaunay_report* report = nullptr)
{
  Default_mesher_visitor visitor;
  return revised_delaunay_mesh_3<GT, Policies>(surface, options, visitor, report);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_REVISED_DELAUNAY_MESH_3_H
