// Tests of the revised Delaunay mesher (paper §3) and of the traditional
// Delaunay baseline, at library level.
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/internal/quality/validation.h>
#include <RevisedDelaunay/optimize_surface_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/surface_from_image.h>
#include <RevisedDelaunay/traditional_delaunay_mesh_3.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <CGAL/IO/OFF.h>
#include <CGAL/convex_hull_3.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace RevisedDelaunay;

namespace {

const Surface_mesh_3& surface(const std::string& name) { return rd_test::sample_surface(name + ".off"); }

Quality_report quality(const Mesh_result_3<>& r, const Surface_mesh_3& s)
{
  Quality_options qo;
  qo.compute_hausdorff = false;
  return compute_quality_3(r.mesh, &s, qo);
}

} // namespace

TEST(PresetPoints, LatticesHaveTheGridCounts)
{
  const CGAL::Bbox_3 box(0, 0, 0, 2, 1, 1);
  double h = 0;
  const auto cubic = internal::preset_points<Surface_kernel::Point_3>(box, 4, Lattice::cubic, &h);
  const internal::Cube_grid grid(box, 4);
  EXPECT_DOUBLE_EQ(h, 0.5);
  EXPECT_EQ(cubic.size(), grid.number_of_nodes());
  const auto bcc = internal::preset_points<Surface_kernel::Point_3>(box, 4, Lattice::bcc);
  EXPECT_EQ(bcc.size(), grid.number_of_nodes() + grid.number_of_cubes());
  // The centres are half a cube off the nodes.
  const auto& c = bcc[grid.number_of_nodes()];
  EXPECT_DOUBLE_EQ(CGAL::to_double(c.x()) - CGAL::to_double(cubic[0].x()), 0.25);
}

TEST(RadialFilter, DiametralBallOfAcuteAndObtuseTriangles)
{
  using P = Surface_kernel::Point_3;
  std::array<double, 3> c;
  double r2;
  internal::diametral_ball(P(0, 0, 0), P(2, 0, 0), P(1, 1.5, 0), c, r2); // acute: circumcentre
  const double R2 = (1 - c[0]) * (1 - c[0]) + (1.5 - c[1]) * (1.5 - c[1]);
  EXPECT_NEAR(r2, R2, 1e-12);
  EXPECT_NEAR(r2, c[0] * c[0] + c[1] * c[1], 1e-12);
  internal::diametral_ball(P(0, 0, 0), P(4, 0, 0), P(1, 0.1, 0), c, r2); // obtuse: longest edge
  EXPECT_NEAR(c[0], 2, 1e-12);
  EXPECT_NEAR(r2, 4, 1e-12);
}

TEST(RadialFilter, KeepsInsidePointsBeyondTheMargin)
{
  const Surface_mesh_3& s = surface("sphere");
  const AABB_inside_oracle_3<Surface_mesh_3> oracle(s);
  double h = 0;
  const auto pts = internal::preset_points<Surface_kernel::Point_3>(oracle.bbox(), 10, Lattice::bcc, &h);
  internal::Radial_filter_counts counts;
  const auto kept = internal::radial_filter(oracle, s, pts, 0.3 * h, 0.0, counts);
  EXPECT_EQ(counts.preset, pts.size());
  EXPECT_EQ(counts.inside + counts.outside, pts.size());
  EXPECT_EQ(counts.kept, counts.inside - counts.margin);
  EXPECT_GT(counts.margin, 0u);
  for(const auto& p : kept)
  {
    EXPECT_EQ(oracle(p), CGAL::ON_BOUNDED_SIDE);
    EXPECT_GE(CGAL::to_double(oracle.squared_distance(p)), 0.09 * h * h);
  }
}

// The unjittered cubic lattice with exact predicates: every point that passes
// the radial test is inserted, and jitter does not change the point count.
TEST(RevisedDelaunay, ExactCubicLatticeInsertsEveryKeptPoint)
{
  const Surface_mesh_3& s = surface("sphere");
  Revised_delaunay_options o;
  o.granularity = 12;
  o.surface_mode = Surface_mode::none;
  o.lattice = Lattice::cubic;
  o.eliminate_slivers = false;
  Revised_delaunay_report plain, jittered;
  const auto r0 = revised_delaunay_mesh_3(s, o, &plain);
  o.jitter = true;
  const auto r1 = revised_delaunay_mesh_3(s, o, &jittered);
  EXPECT_GT(plain.interior_points_offered, 100u);
  EXPECT_EQ(plain.interior_points_inserted, plain.interior_points_offered);
  EXPECT_EQ(plain.points_failed, 0u);
  EXPECT_EQ(plain.lost_vertices, 0u);
  EXPECT_EQ(jittered.interior_points_inserted, plain.interior_points_inserted);
  EXPECT_EQ(r0.mesh.points.size(), r1.mesh.points.size());
}

// Done-when properties on a closed surface with well shaped triangles.
void expect_conforming_boundary(const std::string& name, const Surface_mesh_3& s, int g, double min_dihedral,
                                std::size_t max_below_5 = std::size_t(-1), Tetrahedral_mesh_3<>* mesh = nullptr)
{
  SCOPED_TRACE(name + " g=" + std::to_string(g));
  Revised_delaunay_options o;
  o.granularity = g;
  o.surface_mode = Surface_mode::none;
  Revised_delaunay_report rep;
  const auto r = revised_delaunay_mesh_3(s, o, &rep);
  ASSERT_EQ(r.status, Mesh_status::success);
  const Quality_report q = quality(r, s);
  EXPECT_EQ(q.validity.inverted_cells, 0u);
  EXPECT_EQ(q.validity.flat_cells, 0u);
  EXPECT_EQ(q.validity.non_conforming_facets, 0u);
  EXPECT_TRUE(q.validity.boundary_is_closed_manifold());
  EXPECT_EQ(q.input_vertices_preserved, q.input_vertices);
  EXPECT_EQ(q.input_facets_preserved, q.input_facets);
  EXPECT_EQ(q.validity.boundary_facets, q.input_facets); // facet for facet, nothing else
  EXPECT_TRUE(rep.boundary_is_surface);
  EXPECT_EQ(rep.facets_still_missing, 0u);
  EXPECT_LT(q.volume_error, 0.005);
  EXPECT_GE(q.min_dihedral, min_dihedral);
  EXPECT_LE(q.slivers_min_dihedral_below_5, max_below_5);
  // Every boundary facet is tagged with the input facet it is, and no
  // Steiner point is on the surface: the boundary vertices are input vertices.
  std::size_t untagged = 0, steiner_on_surface = 0;
  for(const Boundary_facet& b : r.mesh.boundary)
  {
    untagged += b.input_facet == no_index;
    for(Index v : b.vertices)
      steiner_on_surface += r.mesh.input_vertex[v] == no_index;
  }
  EXPECT_EQ(untagged, 0u);
  EXPECT_EQ(steiner_on_surface, 0u);
  if(mesh)
    *mesh = r.mesh;
}

void expect_conforming_boundary(const std::string& name, int g, double min_dihedral,
                                std::size_t max_below_5 = std::size_t(-1))
{
  expect_conforming_boundary(name, surface(name), g, min_dihedral, max_below_5);
}

// A hollow ball (test/data/hollow_sphere.off: icospheres of radius 1 and 0.5,
// both stored outward): the inner shell is turned to face its cavity, both
// shells are kept facet for facet, and no tet is in the cavity.
TEST(RevisedDelaunay, HollowSphereKeepsBothShellsAndAnEmptyCavity)
{
  Surface_input_report in;
  const Surface_mesh_3 s = rd_test::read_surface(RD_TEST_DATA_DIR "/hollow_sphere.off", {}, &in);
  EXPECT_EQ(in.nested_components, 1u);
  EXPECT_TRUE(in.orientation_flipped);
  Tetrahedral_mesh_3<> revised;
  expect_conforming_boundary("hollow_sphere", s, 10, 5.0, 0, &revised);
  const auto no_tet_in_the_cavity = [](const Tetrahedral_mesh_3<>& m) {
    std::size_t inside = 0;
    for(const auto& t : m.cells)
    {
      const auto c = CGAL::centroid(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
      inside += (c - CGAL::ORIGIN).squared_length() < 0.45 * 0.45;
    }
    return inside == 0;
  };
  EXPECT_TRUE(no_tet_in_the_cavity(revised));
  Traditional_delaunay_options to;
  to.drop_outside_tets = true;
  const auto t = traditional_delaunay_mesh_3(s, to);
  EXPECT_TRUE(check_validity(t.mesh).is_valid());
  EXPECT_TRUE(no_tet_in_the_cavity(t.mesh));
}

// The skull of issue 17 (CGAL's skull_2.9.inr at 2.9): the iso-surface of a
// genus-3 bone, meshed at g = 20 facet for facet with no tet under 5 degrees,
// and its volume within 2% of the one inside the trilinear iso-surface.
TEST(RevisedDelaunay, SkullFromTheImageKeepsTheIsoSurface)
{
  const std::string path = RD_DATA_DIR "/images/skull_2.9.inr";
  if(!std::filesystem::exists(path))
    GTEST_SKIP() << path << " is missing (install libcgal-demo)";
  const Voxel_image_3 im = read_image(path);
  Image_segmentation_options so;
  so.threshold = 2.9;
  so.method = "auto";
  const Surface_mesh_3 s = rd_test::segment_image(im, so);
  EXPECT_EQ(long(num_vertices(s)) - long(num_edges(s)) + long(num_faces(s)), -4); // one shell of genus 3
  Tetrahedral_mesh_3<> mesh;
  expect_conforming_boundary("skull", s, 20, 5.0, 0, &mesh);
  double volume = 0;
  for(const auto& t : mesh.cells)
    volume += CGAL::volume(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
  const Segmentation_measures m = measure_segmentation(s, im, so, 0);
  Image_segmentation_options marching = so;
  marching.method = "marching";
  Image_segmentation_report rr;
  const double reference = internal::trilinear_inside_volume(internal::prepare_organ(im, marching, rr).volume);
  EXPECT_NEAR(volume, reference, 0.02 * reference) << "surface volume " << m.volume;
}

TEST(RevisedDelaunay, SphereKeepsTheSurfaceFacetForFacet) { expect_conforming_boundary("sphere", 10, 10.0); }
TEST(RevisedDelaunay, SphereG20) { expect_conforming_boundary("sphere", 20, 10.0); }
// Elephant's triangles are well shaped (all angles over 30°): min dihedral >= 10°.
TEST(RevisedDelaunay, ElephantKeepsTheSurface) { expect_conforming_boundary("elephant", 10, 10.0, 0); }
TEST(RevisedDelaunay, ElephantG20) { expect_conforming_boundary("elephant", 20, 10.0, 0); }
TEST(RevisedDelaunay, EllipsoidKeepsTheSurface) { expect_conforming_boundary("ellipsoid", 10, 0.0, 0); }
TEST(RevisedDelaunay, BlobbyKeepsTheSurface) { expect_conforming_boundary("blobby", 10, 0.0, 0); }
// Femur's thin parts leave about 1,000 facets out of the Delaunay
// tetrahedralization of its points; flips and the patch cavities
// (cones from a vertex or a kernel point) must recover all of them. Tets
// under 5°: at most 8, 10x fewer than Gmsh's 85 and tetgen -pY's 1,455.
TEST(RevisedDelaunay, FemurKeepsTheSurface) { expect_conforming_boundary("femur", 10, 0.0, 8); }
TEST(RevisedDelaunay, FemurG20KeepsTheSurface) { expect_conforming_boundary("femur", 20, 0.0, 8); }
// Femur simplified to h = 0.05 (1,708 faces): a patch of 3 missing facets
// whose cavity holds every cell around one of the patch's border edges, so
// the present surface facet beyond it has the cavity on both sides. It was
// left missing (non-manifold cut) until such facets joined the patch.
TEST(RevisedDelaunay, SimplifiedFemurPatchesAroundABorderEdge)
{
  Surface_optimization_options so;
  so.mode = Surface_mode::simplify;
  so.target_edge_length = 0.05;
  const Surface_mesh_3 simplified = optimize_surface_3(surface("femur"), so);
  ASSERT_LT(simplified.number_of_faces(), 2000u);
  for(int g : {10, 20, 30})
    expect_conforming_boundary("simplified femur", simplified, g, 0.0);
}

// Graded layers under the surface: the elephant keeps every facet and
// vertex, with a min dihedral of at least 14 degrees (11.3 without them).
TEST(RevisedDelaunay, GradedLayersRaiseTheElephantsMinDihedral)
{
  Revised_delaunay_options o;
  o.granularity = 10;
  o.graded_layers = true;
  Revised_delaunay_report rep;
  const auto r = revised_delaunay_mesh_3(surface("elephant"), o, &rep);
  ASSERT_EQ(r.status, Mesh_status::success);
  EXPECT_GT(rep.points_layers, 0u);
  const Quality_report q = quality(r, surface("elephant"));
  EXPECT_TRUE(q.validity.is_valid());
  EXPECT_EQ(q.input_facets_preserved, q.input_facets);
  EXPECT_EQ(q.input_vertices_preserved, q.input_vertices);
  EXPECT_LT(q.volume_error, 1e-9);
  EXPECT_GE(q.min_dihedral, 14.0);
}

// The surface remeshed to the granularity (as Mesh_3 resamples it) and the
// graded layers: femur at g = 10 with no tet under 12 degrees, a closed
// boundary within 2% of the input's volume and 2% of its diagonal.
TEST(RevisedDelaunay, RemeshedFemurWithGradedLayers)
{
  Revised_delaunay_options o;
  o.granularity = 10;
  o.surface_mode = Surface_mode::remesh;
  o.graded_layers = true;
  Revised_delaunay_report rep;
  const auto r = revised_delaunay_mesh_3(surface("femur"), o, &rep);
  ASSERT_EQ(r.status, Mesh_status::success);
  EXPECT_EQ(rep.surface_applied.rfind("remesh (7798 -> ", 0), 0u) << rep.surface_applied;
  const Quality_report q = compute_quality_3(r.mesh, &surface("femur")); // with the Hausdorff distance
  EXPECT_TRUE(q.validity.is_valid());
  EXPECT_TRUE(q.validity.boundary_is_closed_manifold());
  EXPECT_EQ(q.validity.boundary_facets, rep.surface_facets); // the remeshed surface, facet for facet
  EXPECT_TRUE(rep.boundary_is_surface);
  EXPECT_LT(q.volume_error, 0.02);
  EXPECT_LT(q.hausdorff_over_diagonal, 0.02);
  EXPECT_GE(q.min_dihedral, 12.0);
  EXPECT_EQ(q.slivers_min_dihedral_below_10, 0u);
}

TEST(RevisedDelaunay, DeterministicAndReportsInNotices)
{
  const Surface_mesh_3& s = surface("sphere");
  Revised_delaunay_options o;
  o.jitter = true;
  o.seed = 7;
  const auto a = revised_delaunay_mesh_3(s, o);
  const auto b = revised_delaunay_mesh_3(s, o);
  ASSERT_EQ(a.mesh.cells.size(), b.mesh.cells.size());
  EXPECT_EQ(a.mesh.cells, b.mesh.cells);
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  for(std::size_t i = 0; i < a.mesh.points.size(); ++i)
    EXPECT_EQ(a.mesh.points[i], b.mesh.points[i]);
  bool found = false;
  for(const std::string& n : a.notices)
    found = found || n.rfind("boundary:", 0) == 0;
  EXPECT_TRUE(found);
}

#ifdef CGAL_LINKED_WITH_TBB
TEST(RevisedDelaunay, SameMeshOnOneThreadAndAll)
{
  // Femur at g = 20: the sliver step screens its boundary vertices' pushes
  // on all cores, and 9 of them get a new star.
  const Surface_mesh_3& s = surface("femur");
  Revised_delaunay_options o;
  o.granularity = 20;
  Revised_delaunay_report all_rep, one_rep;
  const auto all = revised_delaunay_mesh_3(s, o, &all_rep);
  Mesh_result_3<> one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = revised_delaunay_mesh_3(s, o, &one_rep);
  }
  ASSERT_EQ(all.status, Mesh_status::success);
  EXPECT_GT(all_rep.secured_pushes, 0u);
  EXPECT_EQ(all_rep.unsecured_pushes, 0u);
  EXPECT_EQ(one_rep.secured_pushes, all_rep.secured_pushes);
  EXPECT_EQ(all.mesh.cells, one.mesh.cells);
  ASSERT_EQ(all.mesh.points.size(), one.mesh.points.size());
  for(std::size_t i = 0; i < all.mesh.points.size(); ++i)
    EXPECT_EQ(all.mesh.points[i], one.mesh.points[i]);
}
#endif

template <class Policies>
void expect_valid_with(const Surface_mesh_3& s, bool jitter, const char* name)
{
  SCOPED_TRACE(name);
  Revised_delaunay_options o;
  o.jitter = jitter;
  o.eliminate_slivers = false;
  const auto r = revised_delaunay_mesh_3<CGAL::Default, Policies>(s, o);
  EXPECT_EQ(r.status, Mesh_status::success) << r.failure;
  const auto val = check_validity(r.mesh);
  EXPECT_EQ(val.inverted_cells + val.flat_cells + val.non_conforming_facets, 0u);
  EXPECT_TRUE(val.boundary_is_closed_manifold());
}

TEST(RevisedDelaunay, EveryPolicyInstantiationGivesAValidMesh)
{
  const Surface_mesh_3& s = surface("sphere");
  expect_valid_with<Core_policies<>>(s, false, "default");
  expect_valid_with<Core_policies<Exact_predicates, Walk_location, Visibility_check>>(s, false, "exact/walk/on");
  expect_valid_with<Core_policies<Exact_predicates, Grid_location>>(s, false, "exact/grid/auto");
  expect_valid_with<Core_policies<Exact_predicates, Grid_location, Visibility_check>>(s, false, "exact/grid/on");
  expect_valid_with<Core_policies<Inexact_predicates>>(s, true, "inexact/walk/auto");
  expect_valid_with<Core_policies<Inexact_predicates, Walk_location, Visibility_check>>(s, true, "inexact/walk/on");
  expect_valid_with<Core_policies<Inexact_predicates, Grid_location>>(s, true, "inexact/grid/auto");
  expect_valid_with<Core_policies<Inexact_predicates, Grid_location, Visibility_check>>(s, true, "inexact/grid/on");
}

// The disarrangement is a policy: No_disarrangement ignores the jitter
// option (the mesh is the unjittered one, bit for bit); the default,
// Uniform_disarrangement, moves the interior points when it is set.
TEST(RevisedDelaunay, DisarrangementPolicies)
{
  const Surface_mesh_3& s = surface("sphere");
  Revised_delaunay_options jittered;
  jittered.jitter = true;
  jittered.eliminate_slivers = false;
  Revised_delaunay_options still = jittered;
  still.jitter = false;
  using None = Core_policies<CGAL::Default, CGAL::Default, CGAL::Default, No_disarrangement>;
  const auto none = revised_delaunay_mesh_3<CGAL::Default, None>(s, jittered);
  const auto plain = revised_delaunay_mesh_3(s, still);
  const auto moved = revised_delaunay_mesh_3(s, jittered);
  EXPECT_TRUE(none.mesh.points == plain.mesh.points);
  EXPECT_TRUE(none.mesh.cells == plain.mesh.cells);
  EXPECT_FALSE(moved.mesh.points == plain.mesh.points);
  for(const auto* r : {&none, &moved})
  {
    EXPECT_EQ(r->status, Mesh_status::success) << r->failure;
    EXPECT_TRUE(r->missing_facets.empty());
    const auto val = check_validity(r->mesh);
    EXPECT_EQ(val.inverted_cells + val.flat_cells + val.non_conforming_facets, 0u);
    EXPECT_TRUE(val.boundary_is_closed_manifold());
  }
}

TEST(RevisedDelaunay, RejectsBadOptions)
{
  const Surface_mesh_3& s = surface("sphere");
  Revised_delaunay_options o;
  o.granularity = 0;
  EXPECT_THROW(revised_delaunay_mesh_3(s, o), Input_error);
  o = Revised_delaunay_options();
  o.surface_margin = 1.5;
  EXPECT_THROW(revised_delaunay_mesh_3(s, o), Input_error);
}

// The recovery's self-checks on hand-made tetrahedralizations: a
// bipyramid (two tets on face 0 1 2), then broken on purpose.
namespace {

internal::Working_mesh<Surface_kernel::Point_3> bipyramid()
{
  internal::Working_mesh<Surface_kernel::Point_3> m;
  m.points = {Surface_kernel::Point_3(0, 0, 0), Surface_kernel::Point_3(1, 0, 0), Surface_kernel::Point_3(0, 1, 0), Surface_kernel::Point_3(0, 0, 1), Surface_kernel::Point_3(0.3, 0.3, -1)};
  m.cells = {{{0, 1, 2, 3}}, {{1, 0, 2, 4}}};
  // Neighbour i is across from vertex i; face 0 1 2 is opposite 3 and 4.
  m.neighbors = {{{no_index, no_index, no_index, 1}},
                 {{no_index, no_index, no_index, 0}}};
  m.alive = {1, 1};
  return m;
}

// The volume of the alive cells, each expected positive (exact).
double alive_volume(const internal::Working_mesh<Surface_kernel::Point_3>& m)
{
  double v = 0;
  for(std::size_t c = 0; c < m.cells.size(); ++c)
    if(m.alive[c])
    {
      const auto& t = m.cells[c];
      EXPECT_EQ(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), CGAL::POSITIVE);
      v += CGAL::to_double(CGAL::volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]));
    }
  return v;
}

// The star of edge (u, w) with the given ring: cell k is (u, w, ring[k],
// ring[k + 1]) or its mirror, whichever is positive (the same for all of
// them); cells k and k + 1 share (u, w, ring[k + 1]), the other faces open.
void make_edge_star(internal::Working_mesh<Surface_kernel::Point_3>& m, Index u, Index w,
                    const std::vector<Index>& ring)
{
  const std::size_t n = ring.size();
  const bool mirror = CGAL::orientation(m.points[u], m.points[w], m.points[ring[0]], m.points[ring[1]]) != CGAL::POSITIVE;
  m.cells.clear();
  for(std::size_t k = 0; k < n; ++k)
  {
    std::array<Index, 4> t{u, w, ring[k], ring[(k + 1) % n]};
    if(mirror)
      std::swap(t[0], t[1]);
    m.cells.push_back(t);
  }
  m.neighbors.assign(n, {{no_index, no_index, no_index, no_index}});
  for(std::size_t k = 0; k < n; ++k)
  {
    const std::size_t next = (k + 1) % n;
    m.neighbors[k][std::size_t(m.index_of(Index(k), ring[k]))] = Index(next);
    m.neighbors[next][std::size_t(m.index_of(Index(next), ring[(next + 1) % n]))] = Index(k);
  }
  m.alive.assign(n, 1);
}

// Records the stages of a run; stops it once the sliver step has begun.
struct Stop_at_slivers : Default_mesher_visitor
{
  std::vector<std::string> stages;
  void on_stage_begin(const char* stage) { stages.push_back(stage); }
  bool should_stop() const { return !stages.empty() && stages.back() == "sliver elimination"; }
  bool reached() const { return std::find(stages.begin(), stages.end(), "sliver elimination") != stages.end(); }
};

} // namespace

TEST(BoundaryRecovery, AdjacencySelfCheckFindsBrokenLinksAndThirdCells)
{
  internal::Working_mesh<Surface_kernel::Point_3> m = bipyramid();
  EXPECT_EQ(internal::adjacency_errors(m), 0u);

  internal::Working_mesh<Surface_kernel::Point_3> one_way = m;
  one_way.neighbors[1][3] = no_index; // 0 points at 1, 1 not back
  EXPECT_GT(internal::adjacency_errors(one_way), 0u);

  internal::Working_mesh<Surface_kernel::Point_3> dead = m;
  dead.alive[1] = 0; // 0 points at a dead cell
  EXPECT_GT(internal::adjacency_errors(dead), 0u);

  // A third cell on face 0 1 2, paired with a fourth: two pairs, one face.
  internal::Working_mesh<Surface_kernel::Point_3> third = m;
  third.points.push_back(Surface_kernel::Point_3(0.2, 0.2, 2));
  third.points.push_back(Surface_kernel::Point_3(0.2, 0.2, -2));
  third.cells.push_back({{0, 1, 2, 5}});
  third.cells.push_back({{1, 0, 2, 6}});
  third.neighbors.push_back({{no_index, no_index, no_index, 3}});
  third.neighbors.push_back({{no_index, no_index, no_index, 2}});
  third.alive = {1, 1, 1, 1};
  EXPECT_EQ(internal::adjacency_errors(third), 1u);
  // The same with the third cell alone, open on that face.
  third.cells.pop_back();
  third.neighbors.pop_back();
  third.alive.pop_back();
  third.neighbors[2][3] = no_index;
  EXPECT_EQ(internal::adjacency_errors(third), 1u);
  // Two cells on one face with no link between them.
  internal::Working_mesh<Surface_kernel::Point_3> unlinked = m;
  unlinked.neighbors[0][3] = unlinked.neighbors[1][3] = no_index;
  EXPECT_EQ(internal::adjacency_errors(unlinked), 1u);
  // A face of five cells (a pair and three open ones) is one error.
  third.points.push_back(Surface_kernel::Point_3(0.1, 0.2, 3));
  third.points.push_back(Surface_kernel::Point_3(0.2, 0.1, -3));
  third.cells.push_back({{1, 0, 2, 7}});
  third.cells.push_back({{0, 1, 2, 8}});
  third.neighbors.push_back({{no_index, no_index, no_index, no_index}});
  third.neighbors.push_back({{no_index, no_index, no_index, no_index}});
  third.alive = {1, 1, 1, 1, 1};
  EXPECT_EQ(internal::adjacency_errors(third), 1u);
}

// replace() must refuse new cells that pair up face for face yet fold: the
// cone over the bipyramid's six faces from a point outside it, each cell
// written positive, matches every face as a vertex set. It takes the same
// cone from a point inside.
TEST(BoundaryRecovery, ReplaceRefusesCellsThatPairUpButFold)
{
  using K = Surface_kernel;
  for(const bool inside : {false, true})
  {
    internal::Working_mesh<K::Point_3> m = bipyramid();
    const internal::Face_set hard_faces;
    const internal::Edge_set hard_edges;
    std::vector<Index> kind = {0, 1, 2, 3, 4}; // every vertex fixed
    internal::Recovery_workspace<K> ws(m, hard_faces, hard_edges, kind, 0);
    const Index p = ws.add_point(inside ? K::Point_3(0.2, 0.2, 0.05) : K::Point_3(2, 2, 2));
    std::vector<std::array<Index, 4>> fresh;
    const std::array<std::array<Index, 3>, 6> faces = {{{0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {1, 0, 4}, {2, 1, 4}, {0, 2, 4}}};
    for(const auto& f : faces)
    {
      std::array<Index, 4> t{f[0], f[1], f[2], p};
      if(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) != CGAL::POSITIVE)
        std::swap(t[0], t[1]);
      ASSERT_EQ(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), CGAL::POSITIVE);
      fresh.push_back(t);
    }
    EXPECT_EQ(ws.replace({0, 1}, fresh), inside) << (inside ? "inside" : "outside");
    EXPECT_EQ(internal::adjacency_errors(m), 0u);
    EXPECT_EQ(std::count(m.alive.begin(), m.alive.end(), 1), inside ? 6 : 2); // refused: untouched
  }
}

namespace {

// The four facets of tetrahedron `tet` of `m`'s points, outward.
std::vector<internal::Triple> outward_facets(const internal::Working_mesh<Surface_kernel::Point_3>& m,
                                             const std::array<Index, 4>& tet)
{
  std::vector<internal::Triple> facets;
  for(int k = 0; k < 4; ++k)
  {
    internal::Triple f{tet[(k + 1) % 4], tet[(k + 2) % 4], tet[(k + 3) % 4]};
    if(CGAL::orientation(m.points[f[0]], m.points[f[1]], m.points[f[2]], m.points[tet[k]]) != CGAL::NEGATIVE)
      std::swap(f[0], f[1]);
    facets.push_back(f);
  }
  return facets;
}

// Two cells a b c d and b a c e, whose edge d e (not in the mesh) crosses
// face a b c.
internal::Working_mesh<Surface_kernel::Point_3> crossed_bipyramid()
{
  using P = Surface_kernel::Point_3;
  internal::Working_mesh<P> m;
  m.points = {P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0.3, 0.3, 1), P(0.3, 0.3, -1)};
  m.cells = {{{0, 1, 2, 3}}, {{1, 0, 2, 4}}};
  m.neighbors = {{{no_index, no_index, no_index, 1}}, {{no_index, no_index, no_index, 0}}};
  m.alive = {1, 1};
  return m;
}

} // namespace

// The last resort of the recovery, on the smallest case: surface edge d e
// crosses face a b c of the two cells of a bipyramid, so the facets a d e
// and b d e of the tetrahedron a b d e are missing. A point put on d e
// (it lies on face a b c) makes every piece a face; taking it off again
// re-fills its star as two cones from points pushed off the surface, which
// makes both facets faces, tiles the same bipyramid, and leaves no point on
// the surface.
TEST(BoundaryRecovery, SurfacePointIsPutOnAMissingEdgeThenTakenOff)
{
  using K = Surface_kernel;
  internal::Working_mesh<K::Point_3> m = crossed_bipyramid();
  auto volume = [&]() { return alive_volume(m); };
  const double before = volume();
  // The outward facets of tetrahedron a b d e (0 1 3 4).
  const std::vector<internal::Triple> facets = outward_facets(m, {0, 1, 3, 4});
  internal::Face_set hard_faces;
  internal::Edge_set hard_edges;
  for(const auto& f : facets)
  {
    hard_faces.insert(internal::sorted_triple(f[0], f[1], f[2]));
    for(int k = 0; k < 3; ++k)
      hard_edges.insert(internal::edge_key(f[k], f[(k + 1) % 3]));
  }
  std::vector<Index> kind = {0, 1, 2, 3, 4}; // every vertex fixed
  internal::Recovery_workspace<K> ws(m, hard_faces, hard_edges, kind, 0);
  internal::Edge_recovery<K> edges(ws);
  ASSERT_FALSE(ws.has_edge(3, 4));
  EXPECT_FALSE(ws.has_face(0, 3, 4));
  internal::Surface_steiner_points<K> surface(ws, edges, facets);
  ASSERT_TRUE(surface.split_edge(3, 4));
  const Index p = Index(m.points.size() - 1);
  EXPECT_TRUE(ws.is_surface_steiner(p));
  EXPECT_TRUE(ws.has_edge(3, p));
  EXPECT_TRUE(ws.has_edge(p, 4));
  EXPECT_TRUE(ws.has_face(0, 3, p));
  EXPECT_TRUE(ws.has_face(1, p, 4));
  EXPECT_EQ(surface.suppress_all(), 0u);
  EXPECT_EQ(surface.suppressed(), 1u);
  surface.release(hard_faces, hard_edges);
  EXPECT_TRUE(ws.has_face(0, 3, 4));
  EXPECT_TRUE(ws.has_face(1, 3, 4));
  EXPECT_FALSE(ws.is_surface_steiner(p));
  for(std::size_t c = 0; c < m.cells.size(); ++c)
  {
    if(m.alive[c])
    {
      EXPECT_EQ(std::count(m.cells[c].begin(), m.cells[c].end(), p), 0) << "the point is still in cell " << c;
    }
  }
  EXPECT_EQ(internal::adjacency_errors(m), 0u);
  EXPECT_EQ(internal::missing_facets(m, std::vector<internal::Triple>(hard_faces.begin(), hard_faces.end())).size(),
            0u);
  EXPECT_NEAR(volume(), before, 1e-12 * before);
}

// The recovery's fourth pass on the same case, from the Delaunay mesh as
// given: the conforming refinement splits segment d e at its midpoint
// (both ends are input vertices), then takes every point it put on the
// surface off again, keeping all four facets
// and the bipyramid's volume, with no point left on the surface.
TEST(BoundaryRecovery, ConformingRefinementKeepsEveryFacetAndLeavesNoPointOnTheSurface)
{
  using K = Surface_kernel;
  internal::Working_mesh<K::Point_3> m = crossed_bipyramid();
  const double before = alive_volume(m);
  const std::vector<internal::Triple> facets = outward_facets(m, {0, 1, 3, 4});
  internal::Face_set hard_faces;
  internal::Edge_set hard_edges;
  std::vector<internal::Triple> keys;
  for(const auto& f : facets)
  {
    keys.push_back(internal::sorted_triple(f[0], f[1], f[2]));
    hard_faces.insert(keys.back());
    for(int k = 0; k < 3; ++k)
      hard_edges.insert(internal::edge_key(f[k], f[(k + 1) % 3]));
  }
  const std::size_t missing = internal::missing_facets(m, keys).size();
  ASSERT_EQ(missing, 2u); // a d e and b d e
  std::vector<Index> kind = {0, 1, 2, 3, 4};
  internal::Recovery_workspace<K> ws(m, hard_faces, hard_edges, kind, 0);
  internal::Edge_recovery<K> edges(ws);
  internal::Boundary_recovery_report report;
  internal::conforming_refinement(ws, edges, facets, hard_faces, hard_edges, missing, report);
  EXPECT_GE(report.surface_points, 1u);
  EXPECT_EQ(report.surface_points_left, 0u);
  EXPECT_TRUE(internal::missing_facets(m, keys).empty());
  for(Index v = 0; v < m.points.size(); ++v)
    EXPECT_FALSE(ws.is_surface_steiner(v)) << v;
  EXPECT_EQ(internal::adjacency_errors(m), 0u);
  EXPECT_NEAR(alive_volume(m), before, 1e-12 * before);
}

TEST(BoundaryRecovery, MissingFacetsAndTheCutAcrossTheSurface)
{
  const internal::Working_mesh<Surface_kernel::Point_3> m = bipyramid();
  // Face 0 1 2 is there, 0 3 4 is not, and 0 1 3 is (a hull face).
  const std::vector<internal::Triple> facets = {internal::sorted_triple(2, 1, 0), internal::sorted_triple(0, 3, 4),
                                                internal::sorted_triple(3, 1, 0)};
  EXPECT_EQ(internal::missing_facets(m, facets), std::vector<Index>{1});
  // A facet listed twice is found or missed under both indices; a facet with
  // an unmatched vertex (the no_index triple) is never found.
  const std::vector<internal::Triple> repeated = {facets[1], facets[0], facets[1], facets[0],
                                                  {{no_index, no_index, no_index}}};
  EXPECT_EQ(internal::missing_facets(m, repeated), (std::vector<Index>{0, 2, 4}));

  // With face 0 1 2 a surface facet the two cells are two pieces: the seeded
  // one is outside whatever its test says, and the other, across the facet,
  // inside whatever its test says (the parity).
  const std::unordered_set<internal::Triple, internal::Triple_hash> surface = {facets[0]};
  for(const bool test_says_inside : {true, false})
  {
    std::size_t components = 0, tested = 0, disagreements = 0;
    const std::vector<char> inside = internal::classify_cells(
        m, surface, std::vector<char>{0, 1}, [&](Index) { return test_says_inside; },
        [](Index) { return 1.0; }, 64, components, tested, disagreements);
    EXPECT_EQ(components, 2u);
    EXPECT_EQ(inside, (std::vector<char>{1, 0}));
    EXPECT_EQ(tested, 2u);
    // Both pieces are sampled for the count: one of them disagrees.
    EXPECT_EQ(disagreements, 1u);
  }
  // Both pieces seeded: the parity contradicts itself (the facet has the
  // outside on both sides), so each piece takes the vote, seeded ones
  // staying outside.
  {
    std::size_t components = 0, tested = 0, disagreements = 0;
    const std::vector<char> inside = internal::classify_cells(
        m, surface, std::vector<char>{1, 1}, [](Index) { return true; }, [](Index) { return 1.0; }, 64,
        components, tested, disagreements);
    EXPECT_EQ(inside, (std::vector<char>{0, 0}));
    EXPECT_EQ(disagreements, 2u);
  }
  // One unseeded piece of two cells that the test splits: the volume decides,
  // and one sample (every other cell) sees only the first cell.
  const auto first_in = [](Index c) { return c == 0; };
  for(const double second_volume : {0.5, 3.0})
  {
    std::size_t components = 0, tested = 0, disagreements = 0;
    const auto vol = [&](Index c) { return c == 0 ? 1.0 : second_volume; };
    const std::vector<char> by_volume = internal::classify_cells(m, {}, std::vector<char>{0, 0}, first_in, vol, 64,
                                                                 components, tested, disagreements);
    const char in = second_volume < 1.0 ? 1 : 0;
    EXPECT_EQ(by_volume, (std::vector<char>{in, in}));
    EXPECT_EQ(tested, 2u);
    EXPECT_EQ(disagreements, 1u);
    const std::vector<char> one_sample = internal::classify_cells(m, {}, std::vector<char>{0, 0}, first_in, vol, 1,
                                                                  components, tested, disagreements);
    EXPECT_EQ(one_sample, (std::vector<char>{1, 1}));
    EXPECT_EQ(tested, 1u);
    EXPECT_EQ(disagreements, 0u);
  }
  // Without the facet they are one piece, seeded, so outside.
  std::size_t components = 0, tested = 0, disagreements = 0;
  const std::vector<char> inside =
      internal::classify_cells(m, {}, std::vector<char>{0, 1}, [](Index) { return true; },
                               [](Index) { return 1.0; }, 64, components, tested, disagreements);
  EXPECT_EQ(components, 1u);
  EXPECT_EQ(inside, (std::vector<char>{0, 0}));
}

TEST(TraditionalDelaunay, ConvexHullOfTheSurfacePoints)
{
  const Surface_mesh_3& s = surface("elephant");
  const auto r = traditional_delaunay_mesh_3(s);
  const auto v = check_validity(r.mesh);
  EXPECT_EQ(v.inverted_cells + v.flat_cells + v.non_conforming_facets, 0u);
  EXPECT_EQ(r.mesh.points.size(), s.number_of_vertices()); // no point added, none lost
  // The hull holds the volume and more: a non-convex surface is overfilled.
  double vol = 0;
  for(Index c = 0; c < r.mesh.cells.size(); ++c)
    vol += CGAL::to_double(r.mesh.volume(c));
  const AABB_inside_oracle_3<Surface_mesh_3> oracle(s);
  EXPECT_GT(vol, 1.05 * CGAL::to_double(oracle.volume()));

  Traditional_delaunay_options o;
  o.drop_outside_tets = true;
  const auto cut = traditional_delaunay_mesh_3(s, o);
  EXPECT_LT(cut.mesh.cells.size(), r.mesh.cells.size());
  double vcut = 0;
  for(Index c = 0; c < cut.mesh.cells.size(); ++c)
    vcut += CGAL::to_double(cut.mesh.volume(c));
  EXPECT_LT(std::abs(vcut - CGAL::to_double(oracle.volume())), 0.1 * CGAL::to_double(oracle.volume()));
}

// With a tight bounding cube, flat hull tets reach a corner and are cut with
// it, which pinched elephant's hull at an edge; the hull must be whole.
TEST(TraditionalDelaunay, ElephantHullIsAClosedManifold)
{
  const Surface_mesh_3& s = surface("elephant");
  const auto r = traditional_delaunay_mesh_3(s);
  const Mesh_validity v = check_validity(r.mesh);
  EXPECT_TRUE(v.is_valid());
  EXPECT_TRUE(v.boundary_is_closed_manifold());
  EXPECT_EQ(r.mesh.points.size(), s.number_of_vertices());
}


// The Schönhardt polyhedron (test/data/schoenhardt.off, a twisted triangular
// prism whose three side diagonals are reflex) cannot be tetrahedralized
// without a Steiner point: the recovery must add one inside, none on the
// surface, and keep all 8 facets.
TEST(BoundaryRecovery, SchoenhardtPolyhedronKeepsEveryFacet)
{
  const Surface_mesh_3 s = rd_test::read_surface(std::string(RD_TEST_DATA_DIR) + "/schoenhardt.off");
  for(int g : {1, 2, 5, 10})
  {
    Revised_delaunay_options o;
    o.granularity = g;
    Revised_delaunay_report rep;
    const Mesh_result_3<> r = revised_delaunay_mesh_3(s, o, &rep);
    EXPECT_EQ(r.status, Mesh_status::success) << g << ": " << r.failure;
    EXPECT_TRUE(r.missing_facets.empty()) << g;
    EXPECT_TRUE(r.missing_vertices.empty()) << g;
    const Quality_report q = quality(r, s);
    EXPECT_TRUE(q.validity.is_valid()) << g;
    EXPECT_EQ(q.input_facets_preserved, 8u) << g;
    EXPECT_NEAR(q.volume_error, 0, 1e-12) << g;
    if(rep.points_inside == 0) // nothing but the six vertices: a Steiner point is a must
    {
      EXPECT_GE(rep.steiner_points, 1u) << g;
    }
  }
}

// The flip in a plane (recover_edges.h): edge u w of the convex quad
// u p w q in z = 0 becomes p q. The ring above the plane (p, x1, x2, q) is
// twisted so that no ring triangulation with p q is valid (remove_edge()
// refuses), so the side above is re-filled as a cone from a free point.
TEST(BoundaryRecovery, FlipInAPlaneMakesTheOtherDiagonal)
{
  using K = Surface_kernel;
  internal::Working_mesh<K::Point_3> m;
  const Index u = 0, w = 1, p = 2, q = 3, x1 = 4, x2 = 5, y = 6;
  m.points = {K::Point_3(-1, 0, 0),       K::Point_3(1, 0, 0),         K::Point_3(0, -1, 0), K::Point_3(0, 1, 0),
              K::Point_3(2, -0.22, 0.24), K::Point_3(-1.6, 0.09, 0.74), K::Point_3(0, 0, -1)};
  // The star of u w, ring p x1 x2 q y.
  make_edge_star(m, u, w, {p, x1, x2, q, y});
  for(const auto& t : m.cells)
    ASSERT_EQ(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), CGAL::POSITIVE);
  ASSERT_EQ(internal::adjacency_errors(m), 0u);
  auto volume = [&]() { return alive_volume(m); };
  const double before = volume();
  const internal::Face_set hard_faces;
  const internal::Edge_set hard_edges;
  std::vector<Index> kind = {0, 1, 2, 3, 4, 5, 6}; // every vertex fixed
  internal::Recovery_workspace<K> ws(m, hard_faces, hard_edges, kind, 0);
  {
    internal::Working_mesh<K::Point_3> copy = m;
    std::vector<Index> kind_copy = kind;
    internal::Recovery_workspace<K> other(copy, hard_faces, hard_edges, kind_copy, 0);
    const std::array<Index, 2> want{p, q};
    ASSERT_FALSE(other.remove_edge(u, w, &want)) << "the ring admits p q: not the case this test is about";
  }
  internal::Edge_recovery<K> edges(ws);
  ASSERT_TRUE(ws.has_edge(u, w));
  ASSERT_TRUE(edges.flip_in_plane(u, w, p, q));
  EXPECT_FALSE(ws.has_edge(u, w));
  EXPECT_TRUE(ws.has_edge(p, q));
  EXPECT_TRUE(ws.has_face(p, q, u));
  EXPECT_TRUE(ws.has_face(p, q, w));
  EXPECT_EQ(ws.counts().steiner_points, 1u); // the side above: a free point, off the plane
  EXPECT_EQ(m.points.size(), 8u);
  EXPECT_GT(CGAL::to_double(m.points[7].z()), 0);
  EXPECT_EQ(internal::adjacency_errors(m), 0u);
  EXPECT_NEAR(volume(), before, 1e-12 * before);
}

// TetGen's point in a Schönhardt polyhedron (recover_edges.h): the segment
// a b leaves a through the star of u w, whose ring (a r1 r2 b q1 q2) holds
// both ends, but the arc a r1 r2 b the segment passes is twisted, so no
// ring triangulation with a b is valid (remove_edge() refuses). A free
// point in that arc's kernel, beyond the segment, makes the ring a s b q1
// q2, whose removal with a b is valid.
TEST(BoundaryRecovery, SchoenhardtPointMakesTheEdge)
{
  using K = Surface_kernel;
  internal::Working_mesh<K::Point_3> m;
  const Index u = 0, w = 1, a = 2, r1 = 3, r2 = 4, b = 5, q1 = 6, q2 = 7;
  m.points = {K::Point_3(0, 0, -1),         K::Point_3(0, 0, 1),           K::Point_3(0.65, -0.76, 0.52),
              K::Point_3(1.46, -0.3, 0.49), K::Point_3(1.43, 0.24, -0.28), K::Point_3(0.38, 0.92, 0.36),
              K::Point_3(-1.44, 0.5, 0.59), K::Point_3(-1.38, -0.54, 0.63)};
  make_edge_star(m, u, w, {a, r1, r2, b, q1, q2});
  for(const auto& t : m.cells)
  {
    ASSERT_EQ(t[0], u); // not mirrored: the ring turns positively around u w
    ASSERT_EQ(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), CGAL::POSITIVE);
  }
  ASSERT_EQ(internal::adjacency_errors(m), 0u);
  // The segment crosses the arc's inner faces (u, w, r1) and (u, w, r2).
  const K::Segment_3 ab(m.points[a], m.points[b]);
  ASSERT_TRUE(CGAL::do_intersect(ab, K::Triangle_3(m.points[u], m.points[w], m.points[r1])));
  ASSERT_TRUE(CGAL::do_intersect(ab, K::Triangle_3(m.points[u], m.points[w], m.points[r2])));
  const double before = alive_volume(m);
  const internal::Face_set hard_faces;
  const internal::Edge_set hard_edges;
  std::vector<Index> kind = {0, 1, 2, 3, 4, 5, 6, 7}; // every vertex fixed
  {
    internal::Working_mesh<K::Point_3> copy = m;
    std::vector<Index> kind_copy = kind;
    internal::Recovery_workspace<K> other(copy, hard_faces, hard_edges, kind_copy, 0);
    const std::array<Index, 2> want{a, b};
    ASSERT_FALSE(other.remove_edge(u, w, &want)) << "the ring admits a b: not the case this test is about";
  }
  internal::Recovery_workspace<K> ws(m, hard_faces, hard_edges, kind, 0);
  internal::Edge_recovery<K> edges(ws);
  ASSERT_FALSE(ws.has_edge(a, b));
  ASSERT_TRUE(edges.by_schoenhardt_point(a, b));
  EXPECT_TRUE(ws.has_edge(a, b));
  EXPECT_FALSE(ws.has_edge(u, w));
  EXPECT_EQ(ws.counts().steiner_points, 1u);
  ASSERT_EQ(m.points.size(), 9u);
  EXPECT_TRUE(ws.has_face(a, b, 8)); // the ear a s b
  // s is inside the arc's wedge, between the planes (u, w, a) and (u, w, b).
  EXPECT_EQ(CGAL::orientation(m.points[u], m.points[w], m.points[a], m.points[8]), CGAL::POSITIVE);
  EXPECT_EQ(CGAL::orientation(m.points[u], m.points[w], m.points[8], m.points[b]), CGAL::POSITIVE);
  for(Index c = 0; c < m.cells.size(); ++c)
    if(m.alive[c])
    {
      const auto& t = m.cells[c];
      EXPECT_EQ(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), CGAL::POSITIVE);
    }
  EXPECT_EQ(internal::adjacency_errors(m), 0u);
  EXPECT_NEAR(alive_volume(m), before, 1e-12 * before);
}

// kernel_point() (kernel_point.h): the centre of the largest ball inside
// the faces' inner half-spaces, by either solver, checked here exactly.
class KernelPoint : public ::testing::TestWithParam<internal::Kernel_solver>
{
};

TEST_P(KernelPoint, IsTheDeepestPoint)
{
  const internal::Kernel_solver solver = GetParam();
  using P = Surface_kernel::Point_3;
  // The cube [0, 2]^3, outward triangles: the ball of radius 1 at (1, 1, 1).
  std::vector<P> cube;
  for(int k = 0; k < 8; ++k)
    cube.push_back(P(2 * (k & 1), (k & 2), (k & 4) / 2));
  const std::vector<std::array<Index, 3>> faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for(const auto& f : faces) // outward: the centre is on the inner side
    ASSERT_EQ(CGAL::orientation(cube[f[0]], cube[f[1]], cube[f[2]], P(1, 1, 1)), CGAL::NEGATIVE);
  P p;
  ASSERT_TRUE(internal::kernel_point(cube, faces, p, solver));
  EXPECT_NEAR(p.x(), 1, 1e-12);
  EXPECT_NEAR(p.y(), 1, 1e-12);
  EXPECT_NEAR(p.z(), 1, 1e-12);
  // Two faces turned over (x <= 0 and x >= 2 inside): the kernel is empty.
  std::vector<std::array<Index, 3>> turned = faces;
  for(int k : {8, 9, 10, 11})
    std::swap(turned[std::size_t(k)][0], turned[std::size_t(k)][1]);
  EXPECT_FALSE(internal::kernel_point(cube, turned, p, solver));
  // The hull of 300 points on the unit sphere: a point strictly inside
  // every face (exact), at least 0.8 from each face's plane (the hull's
  // inscribed ball is nearly the unit ball).
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0, 1);
  std::vector<P> sphere;
  for(int k = 0; k < 300; ++k)
  {
    const double x = normal(rng), y = normal(rng), z = normal(rng), r = std::sqrt(x * x + y * y + z * z);
    sphere.push_back(P(x / r, y / r, z / r));
  }
  Surface_mesh_3 hull;
  CGAL::convex_hull_3(sphere.begin(), sphere.end(), hull);
  std::vector<P> points;
  std::vector<std::array<Index, 3>> hull_faces;
  for(auto v : hull.vertices())
    points.push_back(hull.point(v));
  for(auto f : hull.faces())
  {
    std::array<Index, 3> t;
    int k = 0;
    for(auto v : CGAL::vertices_around_face(hull.halfedge(f), hull))
      t[std::size_t(k++)] = Index(v.idx());
    hull_faces.push_back(t);
  }
  ASSERT_TRUE(internal::kernel_point(points, hull_faces, p, solver));
  for(const auto& f : hull_faces)
  {
    EXPECT_EQ(CGAL::orientation(points[f[0]], points[f[1]], points[f[2]], p), CGAL::NEGATIVE);
    const Surface_kernel::Plane_3 h(points[f[0]], points[f[1]], points[f[2]]);
    EXPECT_GT(std::sqrt(CGAL::squared_distance(h, p)), 0.8);
  }
}

INSTANTIATE_TEST_SUITE_P(BoundaryRecovery, KernelPoint,
                         ::testing::Values(internal::Kernel_solver::exact, internal::Kernel_solver::bounded));

// A trial (recovery_workspace.h) that is undone leaves the cells as they
// were: the same vertex tuples, conforming, the edge back, the counts too.
TEST(BoundaryRecovery, UndoneTrialRestoresTheCells)
{
  using K = Surface_kernel;
  internal::Working_mesh<K::Point_3> m;
  const Index u = 0, w = 1;
  m.points = {K::Point_3(0, 0, -1), K::Point_3(0, 0, 1)};
  for(int k = 0; k < 6; ++k)
    m.points.push_back(K::Point_3(std::cos(k * CGAL_PI / 3), std::sin(k * CGAL_PI / 3), 0.1 * (k % 2)));
  make_edge_star(m, u, w, {2, 3, 4, 5, 6, 7});
  ASSERT_EQ(internal::adjacency_errors(m), 0u);
  auto tuples = [&]() {
    std::vector<std::array<Index, 4>> out;
    for(Index c = 0; c < m.cells.size(); ++c)
      if(m.alive[c])
        out.push_back(m.cells[c]);
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto before = tuples();
  const double volume = alive_volume(m);
  const internal::Face_set hard_faces;
  const internal::Edge_set hard_edges;
  std::vector<Index> kind = {0, 1, 2, 3, 4, 5, 6, 7};
  internal::Recovery_workspace<K> ws(m, hard_faces, hard_edges, kind, 0);
  ws.begin_trial();
  ASSERT_TRUE(ws.remove_edge(u, w));
  ASSERT_FALSE(ws.has_edge(u, w));
  // Then a 2-3 flip of some inner face, to undo two changes in turn.
  bool flipped = false;
  for(Index c = 0; c < m.cells.size() && !flipped; ++c)
    for(int i = 0; i < 4 && !flipped && m.alive[c]; ++i)
      flipped = ws.flip23(c, i);
  EXPECT_TRUE(flipped);
  EXPECT_NE(tuples(), before);
  EXPECT_TRUE(ws.undo_trial());
  EXPECT_EQ(tuples(), before);
  EXPECT_TRUE(ws.has_edge(u, w));
  EXPECT_EQ(ws.counts().edge_removals, 0u);
  EXPECT_EQ(ws.counts().flips23, 0u);
  EXPECT_EQ(internal::adjacency_errors(m), 0u);
  EXPECT_NEAR(alive_volume(m), volume, 1e-12 * volume);
  // A kept trial stays.
  ws.begin_trial();
  ASSERT_TRUE(ws.remove_edge(u, w));
  ws.keep_trial();
  EXPECT_FALSE(ws.has_edge(u, w));
  EXPECT_EQ(internal::adjacency_errors(m), 0u);
}

// A run whose boundary recovery leaves a facet missing fails whatever the
// sliver step does, so the step is skipped and the report says why, unless
// the caller asks for it (rd_mesh --allow-missing-facets). No clean input
// of the corpus fails any more that quickly (doc/corpus.md), so the input is
// one the input check refuses, given to the library unchecked: two tets
// through each other (test/data/intersecting_tets.off), whose crossing
// facets no tetrahedralization has together. All four passes run and fail
// (the fourth stops when its refinement makes no progress), and the run
// fails loudly.
TEST(BoundaryRecovery, FailedRecoverySkipsTheSliverStep)
{
  const Surface_mesh_3 s = [] {
    Surface_mesh_3 m;
    std::ifstream in(std::string(RD_TEST_DATA_DIR) + "/intersecting_tets.off");
    EXPECT_TRUE(CGAL::IO::read_OFF(in, m));
    return m;
  }();
  ASSERT_EQ(s.number_of_faces(), 8u);
  Stop_at_slivers first, second;
  Revised_delaunay_options o;
  o.granularity = 2;
  Revised_delaunay_report skipped, ran;
  const Mesh_result_3<> a = revised_delaunay_mesh_3(s, o, first, &skipped);
  ASSERT_GT(skipped.facets_still_missing, 0u);
  EXPECT_EQ(a.status, Mesh_status::failed);
  EXPECT_FALSE(a.missing_facets.empty());
  // All four recovery passes ran (recover_boundary.h); the one kept has the fewest left.
  EXPECT_GT(skipped.first_pass_missing, 0u);
  EXPECT_GT(skipped.second_pass_missing, 0u);
  EXPECT_GT(skipped.third_pass_missing, 0u);
  EXPECT_LE(skipped.facets_still_missing,
            std::min({skipped.first_pass_missing, skipped.second_pass_missing, skipped.third_pass_missing}));
  EXPECT_GE(skipped.kept_pass, 1);
  EXPECT_LE(skipped.kept_pass, 4);
  EXPECT_FALSE(first.reached());
  EXPECT_FALSE(skipped.slivers_eliminated);
  EXPECT_NE(skipped.slivers_skipped.find("facets missing"), std::string::npos) << skipped.slivers_skipped;
  EXPECT_TRUE(std::any_of(a.notices.begin(), a.notices.end(),
                          [](const std::string& n) { return n.rfind("slivers: skipped: ", 0) == 0; }));
  const Mesh_validity va = check_validity(a.mesh); // positive and conforming, the boundary not a manifold
  EXPECT_EQ(va.inverted_cells + va.flat_cells + va.non_conforming_facets + va.folded_facets, 0u);
  // Asked for, the step runs.
  o.eliminate_slivers_after_failed_recovery = true;
  const Mesh_result_3<> b = revised_delaunay_mesh_3(s, o, second, &ran);
  EXPECT_EQ(b.status, Mesh_status::cancelled); // the visitor stopped it there
  EXPECT_TRUE(second.reached());
  EXPECT_TRUE(ran.slivers_skipped.empty());
  EXPECT_EQ(ran.facets_still_missing, skipped.facets_still_missing);
}

// CGAL sample `name` rotated by r, row by row in doubles as rd_corpus and
// scripts/profile/rotate_off.py compute their copies (the same bits), then
// checked as rd_corpus checks them.
static Surface_mesh_3 rotated_sample(const char* name, const double r[3][3])
{
  Surface_mesh_3 s = rd_test::sample_surface(name);
  for(auto v : s.vertices())
  {
    const auto& p = s.point(v);
    const double x[3] = {p.x(), p.y(), p.z()};
    double y[3];
    for(int i = 0; i < 3; ++i)
      y[i] = r[i][0] * x[0] + r[i][1] * x[1] + r[i][2] * x[2];
    s.point(v) = Surface_mesh_3::Point(y[0], y[1], y[2]);
  }
  Surface_input_report input;
  return rd_test::prepare_surface(s, Surface_input_options(), &input);
}

// The OFF file `name` of CGAL's samples rotated by r as
// scripts/profile/rotate_off.py writes it (the rotation of the file's
// vertices in its order, to 17 digits), read back as rd_mesh reads it.
static Surface_mesh_3 rotated_off_file(const char* name, const double r[3][3])
{
  std::ifstream in(std::string(RD_DATA_DIR) + "/meshes/" + name);
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  EXPECT_EQ(magic, "OFF");
  const std::filesystem::path copy =
    std::filesystem::temp_directory_path() / ("rd_rotated_" + std::to_string(::getpid()) + "_" + std::string(name));
  struct Remove // the copy goes however the read ends
  {
    const std::filesystem::path& path;
    ~Remove() { std::filesystem::remove(path); }
  } remove{copy};
  {
    std::ofstream out(copy);
    out << "OFF\n" << nv << ' ' << nf << " 0\n";
    char line[128];
    for(std::size_t k = 0; k < nv; ++k)
    {
      double x[3];
      in >> x[0] >> x[1] >> x[2];
      double y[3];
      for(int i = 0; i < 3; ++i)
        y[i] = r[i][0] * x[0] + r[i][1] * x[1] + r[i][2] * x[2];
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", y[0], y[1], y[2]);
      out << line;
    }
    for(std::size_t k = 0; k < nf; ++k)
    {
      std::size_t n = 0;
      in >> n;
      out << n;
      for(std::size_t j = 0, v = 0; j < n && in >> v; ++j)
        out << ' ' << v;
      out << '\n';
    }
  }
  return rd_test::read_surface(copy.string());
}

// The recovery's fourth pass alone at g = 20, without the sliver step
// unless asked.
static Mesh_result_3<> conforming_pass_alone(const Surface_mesh_3& s, Revised_delaunay_report& rep,
                                             bool slivers = false)
{
  Revised_delaunay_options o;
  o.granularity = 20;
  o.conforming_recovery = true;
  o.eliminate_slivers = slivers;
  return revised_delaunay_mesh_3(s, o, &rep);
}

// anchor.off as rd_corpus's rotate3 copy.
static Surface_mesh_3 anchor_rotate3()
{
  const double r[3][3] = {{0.79575749720781463, 0.60482819699272428, -0.030868394193500695},
                          {0.57654874563309533, -0.7409790800620093, 0.34429863028970059},
                          {0.18536868545269247, -0.29177535028338158, -0.93835259653317538}};
  return rotated_sample("anchor.off", r);
}

// The recovery's fourth pass alone (Revised_delaunay_options::
// conforming_recovery) on a CAD copy the first two passes do not finish:
// anchor.off rotated as rd_corpus's rotate1 copy (its rotation(1), to 17
// digits, so the same bits). From the Delaunay mesh, 564 of its 1,050
// facets are missing; the conforming refinement puts thousands of points
// on the surface and takes every one off again, by a collapse where one
// works, else by a push (doc/boundary_recovery.md, "Four passes"). Without
// the sliver step, which takes minutes here.
TEST(BoundaryRecovery, ConformingPassKeepsARotatedCadPart)
{
  const double r[3][3] = {{-0.22618093187698474, -0.95265981452521387, 0.20317840398045178},
                          {-0.56098024826145898, -0.043127223640922363, -0.82670502819417857},
                          {0.79633117929399844, -0.30096398517066913, -0.52466878362869895}};
  const Surface_mesh_3 s = rotated_sample("anchor.off", r);
  Revised_delaunay_report rep;
  const Mesh_result_3<> res = conforming_pass_alone(s, rep);
  EXPECT_EQ(res.status, Mesh_status::success) << res.failure;
  EXPECT_TRUE(res.missing_facets.empty());
  EXPECT_TRUE(res.missing_vertices.empty());
  EXPECT_GT(rep.missing_facets_found, 100u); // the Delaunay mesh misses many
  EXPECT_GT(rep.surface_points_put, 0u);
  EXPECT_EQ(rep.surface_points_left, 0u);
  EXPECT_EQ(rep.facets_still_missing, 0u);
  // A pushed point leaves two free points, a collapsed one none; the pass
  // collapses first (9,733 points put, 11,148 free points left, session 24).
  EXPECT_LT(rep.steiner_points, 2 * rep.surface_points_put);
  const Quality_report q = quality(res, s);
  EXPECT_TRUE(q.validity.is_valid());
  EXPECT_EQ(q.input_facets_preserved, s.number_of_faces());
  EXPECT_NEAR(q.volume_error, 0, 1e-9);
}

// The fourth pass's collapses never make a flat piece. anchor.off as
// rd_corpus's rotate3 copy: a point split off the edge (u, w) of a flat
// face collapsed a neighbour onto w and made the piece (w, u, p), flat but
// for rounding; p's polygon in that facet was then the edge (u, w) alone,
// and no collapse or push could take p off (1 point left, 3 facets
// missing, session 25). Only the fourth pass, without the sliver step.
TEST(BoundaryRecovery, ConformingPassMakesNoFlatPiece)
{
  const Surface_mesh_3 s = anchor_rotate3();
  Revised_delaunay_report rep;
  const Mesh_result_3<> res = conforming_pass_alone(s, rep);
  EXPECT_EQ(res.status, Mesh_status::success) << res.failure;
  EXPECT_GT(rep.surface_points_put, 1000u);
  EXPECT_EQ(rep.surface_points_left, 0u);
  EXPECT_EQ(rep.facets_still_missing, 0u);
  const Quality_report q = quality(res, s);
  EXPECT_TRUE(q.validity.is_valid());
  EXPECT_EQ(q.input_facets_preserved, s.number_of_faces());
}

// The sliver step collapses the fourth pass's crowd of free points before
// it moves them (Sliver_options::collapses_first): on anchor rotate3 the
// moves first left 2,428 tets under 5 degrees and a worst angle of 5e-10
// degrees; collapses first leave 37 and 2.0 degrees (session 25).
TEST(BoundaryRecovery, FourthPassMeshLosesItsCrowdOfFreePoints)
{
  const Surface_mesh_3 s = anchor_rotate3();
  Revised_delaunay_report rep;
  const Mesh_result_3<> res = conforming_pass_alone(s, rep, true);
  ASSERT_EQ(res.status, Mesh_status::success) << res.failure;
  EXPECT_GT(rep.sliver_collapses, 1000u);
  const Quality_report q = quality(res, s);
  EXPECT_TRUE(q.validity.is_valid());
  EXPECT_EQ(q.input_facets_preserved, s.number_of_faces());
  EXPECT_LT(q.slivers_min_dihedral_below_5, 200u);
  EXPECT_GT(q.min_dihedral, 0.5);
}

// The fourth pass's refinement outlasts a cascade at a small angle.
// rotor_small.off rotated by scripts/profile/rotate_off.py seed 4: the
// first three passes leave 2 facets; in the fourth, one or two pieces next
// to one input vertex took a point a round for more than 32 rounds
// without a new low, where the refinement gave up and left some 10,000
// points on the surface; it ends within 256 (session 25). All four
// passes, as a user runs them, without the sliver step.
TEST(BoundaryRecovery, ConformingPassOutlastsACascade)
{
  const double r[3][3] = {{-0.14525037474583202, 0.9632077148557634, -0.22612657225220956},
                          {0.5075449811029697, 0.26872618510437274, 0.8186478666657824},
                          {0.8492940720347585, 0.004139502577453713, -0.527903820525131}};
  const Surface_mesh_3 s = rotated_off_file("rotor_small.off", r);
  Revised_delaunay_options o;
  o.granularity = 20;
  o.eliminate_slivers = false;
  Revised_delaunay_report rep;
  const Mesh_result_3<> res = revised_delaunay_mesh_3(s, o, &rep);
  EXPECT_EQ(res.status, Mesh_status::success) << res.failure;
  EXPECT_EQ(rep.kept_pass, 4);
  EXPECT_GT(rep.first_pass_missing, 0u);
  EXPECT_EQ(rep.surface_points_left, 0u);
  EXPECT_EQ(rep.facets_still_missing, 0u);
  EXPECT_TRUE(res.missing_facets.empty());
  const Quality_report q = quality(res, s);
  EXPECT_TRUE(q.validity.is_valid());
  EXPECT_EQ(q.input_facets_preserved, s.number_of_faces());
  EXPECT_NEAR(q.volume_error, 0, 1e-9);
}

// A run the visitor stops during the sliver step is cancelled, not a
// success with the step half done.
TEST(RevisedDelaunay, StoppedInTheSliverStepIsCancelled)
{
  Stop_at_slivers visitor;
  Revised_delaunay_options o;
  o.granularity = 10;
  const Mesh_result_3<> r = revised_delaunay_mesh_3(rd_test::sample_surface("sphere.off"), o, visitor);
  EXPECT_TRUE(visitor.reached());
  EXPECT_EQ(r.status, Mesh_status::cancelled);
}

// A run that loses facets must say so: with the recovery off, the centroid
// cut alone loses some of femur's, and the status, the lists and the message
// tell which.
TEST(BoundaryRecovery, LostFacetsFailTheRun)
{
  Revised_delaunay_options o;
  o.granularity = 20;
  o.recover_boundary = false;
  const Mesh_result_3<> r = revised_delaunay_mesh_3(surface("homer"), o);
  EXPECT_EQ(r.status, Mesh_status::failed);
  ASSERT_FALSE(r.missing_facets.empty());
  EXPECT_TRUE(std::is_sorted(r.missing_facets.begin(), r.missing_facets.end()));
  EXPECT_NE(r.failure.find("facets missing (first: facet " + std::to_string(r.missing_facets.front())),
            std::string::npos)
      << r.failure;
  // The same input with the recovery keeps everything.
  o.recover_boundary = true;
  const Mesh_result_3<> kept = revised_delaunay_mesh_3(surface("homer"), o);
  EXPECT_EQ(kept.status, Mesh_status::success) << kept.failure;
  EXPECT_TRUE(kept.missing_facets.empty());
}

// The validity check sees a mesh that is not embedded: two tets, each valid
// on its own and sharing nothing, that overlap in space.
TEST(Validity, OverlappingTetsAreNotEmbedded)
{
  using P = Tetrahedral_mesh_3<>::Point_3;
  Tetrahedral_mesh_3<> m;
  m.points = {P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0, 0, 1),
              P(0.2, 0.2, 0.2), P(1.2, 0.2, 0.2), P(0.2, 1.2, 0.2), P(0.2, 0.2, 1.2)};
  m.cells = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  m.input_vertex.assign(m.points.size(), no_index);
  m.update_adjacency();
  const Mesh_validity v = check_validity(m);
  EXPECT_EQ(v.inverted_cells, 0u);
  EXPECT_TRUE(v.boundary_is_closed_manifold());
  EXPECT_GT(v.boundary_self_intersections, 0u);
  EXPECT_FALSE(v.is_valid());
  // Moved apart, the same two tets are a valid (two-component) mesh.
  for(Index i = 4; i < 8; ++i)
    m.points[i] = P(m.points[i].x() + 5, m.points[i].y(), m.points[i].z());
  const Mesh_validity apart = check_validity(m);
  EXPECT_EQ(apart.boundary_self_intersections, 0u);
  EXPECT_TRUE(apart.is_valid());
}
