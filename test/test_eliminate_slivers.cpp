// Sliver elimination (paper §3.9): hand-built 2-3, 3-2 and 4-4 cases, and on
// Space-Disassembling and Delaunay meshes: validity, the boundary kept facet
// for facet and vertex for vertex, the volume, fewer tets under 5°,
// determinism, protection and cancellation.
#include <algorithm>
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/eliminate_slivers_3.h>
#include <RevisedDelaunay/internal/simulation/mass_spring_push.h>
#include <RevisedDelaunay/internal/quality/validation.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = Tetrahedral_mesh_3<K>;
using Point = K::Point_3;

namespace {

const Surface_mesh_3& surface(const std::string& name) { return rd_test::sample_surface(name); }

Mesh sd_mesh(const std::string& name, int g)
{
  Space_disassembling_options o;
  o.granularity = g;
  return space_disassembling_mesh_3(surface(name), o).mesh;
}

/// Delaunay tetrahedralization (with the 8 box corners) of an n^3 grid whose
/// points are moved by up to `jitter` spacings: nearly co-spherical groups
/// of 8 points make the classic slivers.
Mesh jittered_grid_mesh(int n, double jitter, unsigned seed)
{
  std::mt19937 rng(seed);
  auto unit = [&] { return double(rng()) / 4294967296.0 - 0.5; };
  std::vector<Point> pts;
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < n; ++j)
      for(int k = 0; k < n; ++k)
        pts.emplace_back(i + jitter * unit(), j + jitter * unit(), k + jitter * unit());
  Delaunay_3<K> dt(pts);
  dt.insert(pts);
  return dt.to_mesh(false);
}

Mesh random_points_mesh(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<Point> pts;
  for(std::size_t i = 0; i < n; ++i)
    pts.emplace_back(double(rng()) / 4294967296.0, double(rng()) / 4294967296.0, double(rng()) / 4294967296.0);
  Delaunay_3<K> dt(pts);
  dt.insert(pts);
  return dt.to_mesh(false);
}

/// Boundary facets as cyclic triples of points rotated to start at their
/// smallest point (keeps the orientation), with their input facet tags.
/// Points, not indices: a collapse renumbers the vertices after it.
using Point_triple = std::array<std::array<double, 3>, 3>;
std::map<Point_triple, Index> boundary_set(const Mesh& m)
{
  std::map<Point_triple, Index> s;
  for(const Boundary_facet& f : m.boundary)
  {
    Point_triple t;
    for(int j = 0; j < 3; ++j)
    {
      const Point& p = m.points[f.vertices[j]];
      t[j] = {p.x(), p.y(), p.z()};
    }
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    s.emplace(t, f.input_facet);
  }
  return s;
}

double total_volume(const Mesh& m)
{
  double v = 0;
  for(Index c = 0; c < m.cells.size(); ++c)
    v += CGAL::to_double(m.volume(c));
  return v;
}

std::size_t count_below(const Mesh& m, double deg)
{
  std::size_t n = 0;
  for(const auto& t : m.cells)
    n += internal::qm::to_degrees(
             internal::tet_measures(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]).min_dihedral) <
         deg;
  return n;
}

/// Runs the elimination and checks everything it guarantees.
Sliver_elimination_report check_elimination(Mesh& m, const Sliver_options& o = {})
{
  EXPECT_TRUE(check_validity(m).is_valid());
  const Mesh before = m;
  const auto bset = boundary_set(before);
  const double volume = total_volume(before);

  const Sliver_elimination_report r = eliminate_slivers_3(m, o);
  EXPECT_EQ(r.status, Mesh_status::success);

  const Mesh_validity v = check_validity(m);
  EXPECT_TRUE(v.is_valid()) << "inverted " << v.inverted_cells << " flat " << v.flat_cells << " stale "
                            << v.stale_adjacency << " nonconforming " << v.non_conforming_facets;
  EXPECT_EQ(boundary_set(m), bset); // same oriented triples of the same points, same tags
  // Steiner points are appended, one per reported insertion, never on the
  // boundary (its triples are unchanged, above); collapsed vertices are
  // dropped, the others keep their order.
  EXPECT_EQ(m.points.size() + r.collapses, before.points.size() + r.steiner_points);
  EXPECT_EQ(check_validity(m).unused_vertices, 0u);
  EXPECT_NEAR(total_volume(m), volume, 1e-12 * std::abs(volume));
  EXPECT_EQ(m.input_vertex.size(), m.points.size());
  auto input_ids = [](const Mesh& x) {
    std::vector<Index> ids;
    for(Index t : x.input_vertex)
      if(t != no_index)
        ids.push_back(t);
    return ids;
  };
  EXPECT_EQ(input_ids(m), input_ids(before)); // input vertices are boundary ones: all kept, in order

  // The report agrees with a direct count.
  EXPECT_EQ(r.below_5_before, count_below(before, 5));
  EXPECT_EQ(r.below_10_before, count_below(before, 10));
  EXPECT_EQ(r.below_5_after, count_below(m, 5));
  EXPECT_EQ(r.below_10_after, count_below(m, 10));
  EXPECT_GE(r.min_dihedral_after, r.min_dihedral_before);
  return r;
}

double min_dihedral_deg(const Mesh& m)
{
  double d = 180;
  for(const auto& t : m.cells)
    d = std::min(d, internal::qm::to_degrees(
                        internal::tet_measures(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]])
                            .min_dihedral));
  return d;
}

/// The smallest altitude of any tet (3V over its largest face area).
double min_altitude(const Mesh& x)
{
  double h = 1e300;
  for(const auto& c : x.cells)
  {
    const auto& a = x.points[c[0]];
    const double six_v = CGAL::determinant(x.points[c[1]] - a, x.points[c[2]] - a, x.points[c[3]] - a);
    double largest = 0;
    for(int i = 0; i < 4; ++i)
      largest = std::max(largest, std::sqrt(CGAL::cross_product(x.points[c[(i + 2) % 4]] - x.points[c[(i + 1) % 4]],
                                                                x.points[c[(i + 3) % 4]] - x.points[c[(i + 1) % 4]])
                                                .squared_length()));
    h = std::min(h, six_v / largest);
  }
  return h;
}

/// Every operation off: a test turns on the one it checks.
Sliver_options operations_off()
{
  Sliver_options o;
  o.smoothing = o.perturbation = o.gradient_moves = o.steiner_points = o.collapses = false;
  o.flips = o.anchor_boundary_vertices = o.thicken_boundary_ears = o.secure_boundary_pushes = false;
  return o;
}

/// A mesh from points and cells (oriented positively here).
Mesh make_mesh(const std::vector<Point>& pts, std::vector<Mesh::Cell> cells)
{
  Mesh m;
  m.points = pts;
  for(auto& c : cells)
    if(CGAL::orientation(pts[c[0]], pts[c[1]], pts[c[2]], pts[c[3]]) == CGAL::NEGATIVE)
      std::swap(c[0], c[1]);
  m.cells = cells;
  m.input_vertex.assign(pts.size(), no_index);
  m.update_adjacency();
  for(std::size_t f = 0; f < m.boundary.size(); ++f)
    m.boundary[f].input_facet = static_cast<Index>(100 + f); // tags must survive
  return m;
}

} // namespace

// --- hand-built configurations -------------------------------------------------

TEST(SliverOptions, DefaultA0IsTheQualityReportOne)
{
  EXPECT_EQ(Sliver_options().edge_sd_threshold, Quality_options().sliver_edge_sd_threshold);
}

TEST(SliverOptions, FastQualityAgreesWithTetMeasures)
{
  std::mt19937 rng(1);
  for(int k = 0; k < 1000; ++k)
  {
    std::array<Point, 4> p;
    for(auto& q : p)
      q = Point(double(rng()) / 4294967296.0, double(rng()) / 4294967296.0, double(rng()) / 4294967296.0);
    const auto m = internal::tet_measures(p[0], p[1], p[2], p[3]);
    const auto q = internal::tet_quality(p[0], p[1], p[2], p[3]);
    EXPECT_NEAR(q.min_dihedral, m.min_dihedral, 1e-12);
    EXPECT_NEAR(q.edge_sd, m.edge_sd_ratio, 1e-12);
  }
}

TEST(SliverFlips, TwoFlatTetsBecomeThree)
{
  // Two flat tets on a wide triangle: the 2-3 flip makes three tets around
  // the short edge pq, with much larger angles.
  const std::vector<Point> pts = {{1, 0, 0}, {-0.5, 0.875, 0}, {-0.5, -0.875, 0}, {0, 0, 0.125}, {0, 0, -0.125}};
  Mesh m = make_mesh(pts, {{0, 1, 2, 3}, {0, 1, 2, 4}});
  const double before = min_dihedral_deg(m);
  Sliver_options o;
  o.smoothing = o.perturbation = false;
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.flips_23, 1u);
  EXPECT_EQ(m.cells.size(), 3u);
  EXPECT_GT(min_dihedral_deg(m), before);
  EXPECT_NEAR(r.min_dihedral_before, before, 1e-9);
}

TEST(SliverFlips, ThreeTetsAroundALongEdgeBecomeTwo)
{
  // Three needles around a long edge pq: the 3-2 flip leaves two fat tets.
  const std::vector<Point> pts = {{1, 0, 0}, {-0.5, 0.875, 0}, {-0.5, -0.875, 0}, {0, 0, 4}, {0, 0, -4}};
  Mesh m = make_mesh(pts, {{3, 4, 0, 1}, {3, 4, 1, 2}, {3, 4, 2, 0}});
  const double before = min_dihedral_deg(m);
  Sliver_options o = operations_off();
  o.flips = true; // the flip alone
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.flips_32, 1u);
  EXPECT_EQ(m.cells.size(), 2u);
  EXPECT_GT(min_dihedral_deg(m), before);
}

TEST(SliverFlips, FourFourFlipPicksTheShortDiagonal)
{
  // A flattened octahedron cut along pq: bd is the short diagonal.
  const std::vector<Point> pts = {{1, 0, 0}, {0, 0.25, 0}, {-1, 0, 0}, {0, -0.25, 0}, {0, 0, 1}, {0, 0, -1}};
  Mesh m = make_mesh(pts, {{4, 5, 0, 1}, {4, 5, 1, 2}, {4, 5, 2, 3}, {4, 5, 3, 0}});
  const double before = min_dihedral_deg(m);
  Sliver_options o = operations_off();
  o.flips = true; // the flip alone
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.flips_44, 1u);
  EXPECT_EQ(m.cells.size(), 4u);
  EXPECT_GT(min_dihedral_deg(m), before);
  // Every new cell holds the new edge bd (vertices 1 and 3), none holds pq.
  for(const auto& c : m.cells)
  {
    EXPECT_TRUE(std::count(c.begin(), c.end(), 1u) && std::count(c.begin(), c.end(), 3u));
    EXPECT_FALSE(std::count(c.begin(), c.end(), 4u) && std::count(c.begin(), c.end(), 5u));
  }
}

TEST(SliverFlips, EdgeRemovalReplacesADegreeSixEdge)
{
  // Six cells around the axis pq of a squashed hexagonal bipyramid (ring
  // squashed to 0.2 in y, apexes at z = +-0.5): no 3-2 or 4-4 flip removes
  // a degree-6 edge. The best re-triangulation of the ring (8 cells without
  // pq) has a worst min dihedral of 26.77 degrees (all 14 triangulations
  // enumerated by hand), against 19.11 for the six cells.
  std::vector<Point> pts = {{0, 0, 0.5}, {0, 0, -0.5}};
  for(int k = 0; k < 6; ++k)
    pts.emplace_back(std::cos(k * CGAL_PI / 3), 0.2 * std::sin(k * CGAL_PI / 3), 0);
  std::vector<std::array<Index, 4>> cells;
  for(Index k = 0; k < 6; ++k)
    cells.push_back({0, 1, 2 + k, 2 + (k + 1) % 6});
  Mesh m = make_mesh(pts, cells);
  EXPECT_NEAR(min_dihedral_deg(m), 19.11, 0.01);
  {
    internal::Sliver_workspace_3<K> ws(m);
    std::vector<Index> ring_cells, ring;
    ASSERT_TRUE(internal::edge_ring(ws, 0, 0, 1, internal::max_edge_removal_ring, ring_cells, ring));
    ASSERT_EQ(ring.size(), 6u);
    // Both turning directions of the ring (the parity of the stored cells).
    internal::Flip_candidate mirrored;
    std::vector<Index> cells_vu, ring_vu;
    ASSERT_TRUE(internal::edge_ring(ws, 0, 1, 0, internal::max_edge_removal_ring, cells_vu, ring_vu));
    ASSERT_TRUE(internal::best_edge_removal(ws, 1, 0, cells_vu, ring_vu, -1, mirrored));
    EXPECT_NEAR(internal::qm::to_degrees(mirrored.min_dihedral), 26.77, 0.01);
    // best_flip with only the edge removal allowed finds it from a cell of
    // the ring (here two 2-3 flips reach the same optimum, so the full
    // elimination below need not pick it).
    std::vector<Index> scratch_cells, scratch_ring;
    const internal::Flip_candidate via_best_flip =
        internal::best_flip(ws, 0, false, false, false, scratch_cells, scratch_ring, true);
    EXPECT_EQ(via_best_flip.kind, internal::Flip_kind::edge_removal);
    EXPECT_NEAR(internal::qm::to_degrees(via_best_flip.min_dihedral), 26.77, 0.01);
    internal::Flip_candidate f;
    ASSERT_TRUE(internal::best_edge_removal(ws, 0, 1, ring_cells, ring, -1, f));
    EXPECT_EQ(f.kind, internal::Flip_kind::edge_removal);
    EXPECT_EQ(f.n_old, 6);
    EXPECT_EQ(f.n_new, 8);
    EXPECT_NEAR(internal::qm::to_degrees(f.min_dihedral), 26.77, 0.01);
    // Above the bar it cannot reach: no candidate.
    internal::Flip_candidate g;
    EXPECT_FALSE(internal::best_edge_removal(ws, 0, 1, ring_cells, ring, f.min_dihedral, g));
    // Applied, it is a valid mesh of the same volume without the edge pq.
    const double volume = total_volume(m);
    std::vector<Index> slots;
    ws.replace(f.old_cells.data(), f.n_old, f.new_cells.data(), f.n_new, slots);
    ws.finish();
    EXPECT_TRUE(check_validity(m).is_valid());
    EXPECT_NEAR(total_volume(m), volume, 1e-12);
    EXPECT_EQ(m.cells.size(), 8u);
    for(const auto& c : m.cells)
      EXPECT_FALSE(std::count(c.begin(), c.end(), 0u) && std::count(c.begin(), c.end(), 1u));
    EXPECT_NEAR(min_dihedral_deg(m), 26.77, 0.01);
  }
  // Through eliminate_slivers_3, with and without it.
  Sliver_options o;
  o.smoothing = o.perturbation = o.steiner_points = o.collapses = false;
  o.min_dihedral_deg = 40;
  Mesh with = make_mesh(pts, cells), without = make_mesh(pts, cells);
  o.edge_removal = true;
  const auto rw = check_elimination(with, o);
  EXPECT_GT(rw.flips_23 + rw.edge_removals, 0u);
  EXPECT_GT(min_dihedral_deg(with), 19.11);
  o.edge_removal = false;
  const auto r = check_elimination(without, o);
  EXPECT_EQ(r.edge_removals, 0u);
}

TEST(SliverFlips, NoFlipWhenNothingImproves)
{
  // Two good tets: a 2-3 flip is possible but would make them worse.
  const std::vector<Point> pts = {{1, 0, 0}, {-0.5, 0.875, 0}, {-0.5, -0.875, 0}, {0, 0, 1.5}, {0, 0, -1.5}};
  Mesh m = make_mesh(pts, {{0, 1, 2, 3}, {0, 1, 2, 4}});
  Sliver_options o;
  o.min_dihedral_deg = 60; // mark them anyway
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.flips_23 + r.flips_32 + r.flips_44 + r.vertex_moves, 0u);
  EXPECT_EQ(m.cells.size(), 2u);
}

TEST(SliverMoves, InteriorVertexOfAFlatStarIsMoved)
{
  // An octahedron split around a centre vertex pushed almost onto a facet:
  // flips cannot help much, moving the free centre does.
  std::vector<Point> pts = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0.3, 0.3, 0.35}};
  std::vector<Mesh::Cell> cells;
  const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for(const auto& f : faces)
    cells.push_back({Index(f[0]), Index(f[1]), Index(f[2]), 6});
  Mesh m = make_mesh(pts, cells);
  Sliver_options o;
  o.flips = false;
  const double before = min_dihedral_deg(m);
  const auto r = check_elimination(m, o);
  EXPECT_GT(r.vertex_moves, 0u);
  EXPECT_GT(min_dihedral_deg(m), before + 5);

  // Protecting the centre forbids the move.
  Mesh p = make_mesh(pts, cells);
  const std::vector<bool> all(p.points.size(), true);
  const auto rp = eliminate_slivers_3(p, o, &all);
  EXPECT_EQ(rp.vertex_moves, 0u);
  EXPECT_TRUE(p.points[6] == pts[6]);
  const std::vector<bool> wrong(3, false);
  EXPECT_THROW(eliminate_slivers_3(p, o, &wrong), Input_error);
}

TEST(SliverCollapses, FreeVertexNextToAFaceIsCollapsed)
{
  // A tet split at a free vertex almost on one of its faces: three of the
  // four cells are flat. With moves and Steiner points off, only a collapse
  // of the free vertex onto a corner can help; it gives the tet back.
  std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3, 0.3, 0.002}};
  std::vector<Mesh::Cell> cells = {{1, 2, 3, 4}, {0, 3, 2, 4}, {0, 1, 3, 4}, {0, 2, 1, 4}};
  Mesh m = make_mesh(pts, cells);
  Sliver_options o = operations_off();
  o.collapses = true; // the collapse alone
  const double before = min_dihedral_deg(m);
  ASSERT_LT(before, 1.0);
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.collapses, 1u);
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.cells.size(), 1u);
  EXPECT_GT(min_dihedral_deg(m), 50.0);

  // Off, or the vertex protected: nothing changes.
  Mesh p = make_mesh(pts, cells);
  o.collapses = false;
  EXPECT_EQ(eliminate_slivers_3(p, o).collapses, 0u);
  EXPECT_EQ(p.points.size(), 5u);
  o.collapses = true;
  const std::vector<bool> all(p.points.size(), true);
  EXPECT_EQ(eliminate_slivers_3(p, o, &all).collapses, 0u);
  EXPECT_EQ(p.cells.size(), 4u);
}

// --- Delaunay meshes -------------------------------------------------------------

TEST(SliverDelaunay, JitteredGridLosesItsSlivers)
{
  Mesh m = jittered_grid_mesh(12, 1e-3, 7);
  const auto r = check_elimination(m);
  ASSERT_GT(r.below_5_before, 0u);
  EXPECT_LT(r.below_5_after, r.below_5_before);
  EXPECT_LT(r.below_10_after, r.below_10_before);
  EXPECT_GT(r.flips_23 + r.flips_32 + r.flips_44, 0u);
  EXPECT_GT(r.vertex_moves, 0u);
}

TEST(SliverDelaunay, RandomPointsStayValid)
{
  Mesh m = random_points_mesh(3000, 5);
  const auto r = check_elimination(m);
  EXPECT_LT(r.below_5_after, r.below_5_before);
}

TEST(SliverDelaunay, Deterministic)
{
  Mesh a = jittered_grid_mesh(8, 1e-3, 3), b = jittered_grid_mesh(8, 1e-3, 3);
  Sliver_options o;
  o.seed = 11;
  const auto ra = eliminate_slivers_3(a, o), rb = eliminate_slivers_3(b, o);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_TRUE(a.points == b.points);
  EXPECT_EQ(ra.vertex_moves, rb.vertex_moves);
  EXPECT_EQ(ra.flips_23, rb.flips_23);
}

// --- Space-Disassembling meshes ---------------------------------------------------

class SliverSpaceDisassembling : public ::testing::TestWithParam<std::pair<const char*, int>>
{
};

TEST_P(SliverSpaceDisassembling, ValidBoundaryKeptFewerSlivers)
{
  Mesh m = sd_mesh(GetParam().first, GetParam().second);
  const auto r = check_elimination(m);
  if(r.below_5_before > 0)
  {
    EXPECT_LT(r.below_5_after, r.below_5_before);
  }
  EXPECT_LE(r.below_10_after, r.below_10_before);
}

INSTANTIATE_TEST_SUITE_P(Inputs, SliverSpaceDisassembling,
                         ::testing::Values(std::make_pair("sphere.off", 10), std::make_pair("sphere.off", 20),
                                           std::make_pair("femur.off", 10), std::make_pair("femur.off", 20)));

// --- cancellation -------------------------------------------------------------------

namespace {
struct Stop_after : Default_mesher_visitor
{
  int polls_left;
  mutable int polls = 0;
  explicit Stop_after(int n) : polls_left(n) {}
  bool should_stop() const { return polls++ >= polls_left; }
};
} // namespace

TEST(SliverCancel, ShouldStopCancelsAndLeavesAValidMesh)
{
  Mesh m = jittered_grid_mesh(8, 1e-3, 3);
  const Mesh before = m;
  Stop_after stop(0);
  const auto r = eliminate_slivers_3(m, Sliver_options{}, nullptr, stop);
  EXPECT_EQ(r.status, Mesh_status::cancelled);
  EXPECT_GE(stop.polls, 1);
  EXPECT_EQ(r.flips_23 + r.flips_32 + r.flips_44 + r.vertex_moves, 0u);
  EXPECT_EQ(m.cells, before.cells);
  EXPECT_TRUE(check_validity(m).is_valid());

  // Stopped later, the mesh is changed and still valid.
  Mesh l = jittered_grid_mesh(12, 1e-3, 7);
  Stop_after late(1);
  const auto rl = eliminate_slivers_3(l, Sliver_options{}, nullptr, late);
  EXPECT_EQ(rl.status, Mesh_status::cancelled);
  EXPECT_GT(rl.flips_23 + rl.flips_32 + rl.flips_44 + rl.vertex_moves, 0u);
  EXPECT_TRUE(check_validity(l).is_valid());
}

// --- measurements for doc/sliver_elimination.md (run with
// --gtest_also_run_disabled_tests --gtest_filter='*Table*') ---------------------------

TEST(SliverMeasure, DISABLED_Table)
{
  auto row = [](const std::string& name, Mesh m) {
    const auto r = eliminate_slivers_3(m);
    std::printf("| %-22s | %7zu | %6.2f | %6.2f | %5zu | %5zu | %5zu | %5zu | %5zu/%5zu/%5zu | %6zu | %d | %.3f |\n",
                name.c_str(), m.cells.size(), r.min_dihedral_before, r.min_dihedral_after, r.below_5_before,
                r.below_5_after, r.below_10_before, r.below_10_after, r.flips_23, r.flips_32, r.flips_44,
                r.vertex_moves, int(r.passes), r.seconds);
    EXPECT_TRUE(check_validity(m).is_valid());
  };
  std::printf("| mesh | tets after | min before | min after | <5 before | <5 after | <10 before | <10 after | "
              "flips 2-3/3-2/4-4 | moves | passes | s |\n");
  for(const char* name : {"sphere.off", "femur.off", "elephant.off"})
    for(int g : {10, 20})
      row(std::string(name) + " g=" + std::to_string(g), sd_mesh(name, g));
  row("jittered grid 20^3", jittered_grid_mesh(20, 1e-3, 7));
  row("jittered grid 40^3", jittered_grid_mesh(40, 1e-3, 7));
  row("random 20000", random_points_mesh(20000, 5));
}

TEST(SliverAnchoring, BoundaryVerticesGetAnInteriorNeighbour)
{
  // A tet split at its centroid d, and an ear: a flat tet on its slanted
  // face whose apex v sees only boundary vertices. Pushed in, v would go
  // through that face and stay there in a spring model; the step links it
  // to d by a 2-3 flip, with no worse angle and no smaller altitude.
  const double lift = 0.15 / std::sqrt(3.0);
  const std::vector<Point> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.25, 0.25, 0.25},
                                  {1 / 3.0 + lift, 1 / 3.0 + lift, 1 / 3.0 + lift}};
  std::vector<Mesh::Cell> cells = {{4, 1, 2, 3}, {0, 4, 2, 3}, {0, 1, 4, 3}, {0, 1, 2, 4}, {5, 1, 3, 2}};
  for(auto& t : cells)
    if(CGAL::orientation(pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]) == CGAL::NEGATIVE)
      std::swap(t[2], t[3]);
  Mesh m = make_mesh(pts, cells);
  auto neighbours_inside = [](const Mesh& x, Index v) {
    for(const auto& c : x.cells)
      if(std::count(c.begin(), c.end(), v) && std::count(c.begin(), c.end(), 4u))
        return true;
    return false;
  };
  ASSERT_FALSE(neighbours_inside(m, 5));
  const double altitude_before = min_altitude(m), angle_before = min_dihedral_deg(m);
  Sliver_options o = operations_off();
  o.anchor_boundary_vertices = true; // the anchoring alone
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.anchored_vertices, 1u);
  EXPECT_EQ(r.unanchored_vertices, 0u);
  EXPECT_EQ(r.flips_23, 1u);
  EXPECT_TRUE(neighbours_inside(m, 5));
  EXPECT_EQ(m.cells.size(), 6u);
  EXPECT_GE(min_altitude(m), altitude_before);
  EXPECT_GE(min_dihedral_deg(m), angle_before);

  // Off, nothing changes.
  Mesh same = make_mesh(pts, cells);
  o.anchor_boundary_vertices = false;
  const auto off = check_elimination(same, o);
  EXPECT_EQ(off.anchored_vertices, 0u);
  EXPECT_FALSE(neighbours_inside(same, 5));
}

/// The boundary vertices whose mass-spring push (the fitness check's, two
/// rings free, with its own graph of the whole mesh) leaves a tet inverted.
std::vector<Index> inverting_pushes(const Mesh& m)
{
  namespace sim = internal::simulation;
  std::vector<Eigen::Vector3d> x;
  for(const auto& p : m.points)
    x.emplace_back(p.x(), p.y(), p.z());
  const std::vector<double> mass = sim::volume_masses(x, m.cells);
  std::vector<Eigen::Vector3d> normal(x.size(), Eigen::Vector3d::Zero());
  for(const auto& f : m.boundary)
  {
    const auto& v = f.vertices;
    const Eigen::Vector3d w = (x[v[1]] - x[v[0]]).cross(x[v[2]] - x[v[0]]);
    for(Index u : v)
      normal[u] += w;
  }
  const auto graph = sim::make_spring_graph(x, m.cells);
  std::vector<Index> failing;
  for(Index v = 0; v < x.size(); ++v)
    if(normal[v].norm() > 0 &&
       !sim::push_vertex(v, -normal[v].normalized(), x, mass, graph, m.cells, sim::Push_parameters{}).inverted.empty())
      failing.push_back(v);
  return failing;
}

TEST(SliverPushes, APushThatStaysInIsBroughtBack)
{
  // A Kuhn block (every push comes back) with an ear planted on its top: a
  // tet over a boundary facet, its apex e a tenth of the cube's side above
  // the facet's centroid. Pushed in by half its shortest edge, e goes
  // through the facet, and its three springs hold it folded; the step gives
  // e (and the others that fold the ear) a new star, and the fitness
  // check's own push, on the whole mesh, then finds no fold.
  Mesh block = rd_test::kuhn_block(4, 4, 4, 1.0);
  std::vector<Point> pts = block.points;
  std::vector<Mesh::Cell> cells = block.cells;
  const auto top = std::find_if(block.boundary.begin(), block.boundary.end(), [&](const Boundary_facet& f) {
    for(Index v : f.vertices)
      if(pts[v].z() != 4 || pts[v].x() == 0 || pts[v].y() == 0)
        return false; // on the top, off the sides: the tet below has an interior vertex
    return true;
  });
  ASSERT_NE(top, block.boundary.end());
  const auto& f = top->vertices;
  const Index e = Index(pts.size());
  pts.emplace_back((pts[f[0]].x() + pts[f[1]].x() + pts[f[2]].x()) / 3,
                   (pts[f[0]].y() + pts[f[1]].y() + pts[f[2]].y()) / 3, 4.1);
  cells.push_back({f[0], f[1], f[2], e});
  Mesh m = make_mesh(pts, cells);
  // e's push, and those of facet vertices that fold the ear.
  const std::vector<Index> failing = inverting_pushes(m);
  ASSERT_EQ(std::count(failing.begin(), failing.end(), e), 1);
  const double altitude_before = min_altitude(m);
  Sliver_options o = operations_off();
  o.secure_boundary_pushes = true; // that step alone
  const auto r = check_elimination(m, o);
  EXPECT_GE(r.secured_pushes, 1u);
  EXPECT_EQ(r.unsecured_pushes, 0u);
  EXPECT_TRUE(inverting_pushes(m).empty()); // the fitness check's push, two rings free
  EXPECT_GE(min_altitude(m), altitude_before);

  // Off, nothing changes, and the push still stays in.
  Mesh same = make_mesh(pts, cells);
  o.secure_boundary_pushes = false;
  const auto off = check_elimination(same, o);
  EXPECT_EQ(off.secured_pushes, 0u);
  EXPECT_EQ(same.cells.size(), cells.size());
  EXPECT_EQ(inverting_pushes(same), failing);
}

TEST(SliverEars, ThinEarsAreReFilledThicker)
{
  // A roof: the ear (a, b, c, d) under the ridge ab has its two faces abc
  // and abd on the boundary and is a fifth as thick as they are; two tets
  // under it reach down to e. The ear's thickness is what an explicit time
  // step would see; the step re-fills the three as a cone from an interior
  // point, keeping the six boundary facets.
  const std::vector<Point> pts = {{0, 0, 0.05}, {1, 0, 0.05}, {0.5, 0.5, 0}, {0.5, -0.5, 0}, {0.5, 0, -0.5}};
  const std::vector<Mesh::Cell> cells = {{0, 1, 2, 3}, {0, 2, 3, 4}, {1, 2, 3, 4}};
  Mesh m = make_mesh(pts, cells);
  ASSERT_EQ(m.boundary.size(), 6u);
  const double altitude_before = min_altitude(m);
  ASSERT_LT(altitude_before, 0.2 * 0.5025); // the faces' smallest altitude: 0.5025
  Sliver_options o = operations_off();
  o.thicken_boundary_ears = true; // the ears alone
  const auto r = check_elimination(m, o);
  EXPECT_EQ(r.thickened_ears, 1u);
  EXPECT_EQ(r.thin_ears_left, 0u);
  EXPECT_EQ(r.steiner_points, 1u);
  EXPECT_EQ(m.cells.size(), 6u); // one tet per boundary facet
  EXPECT_GT(min_altitude(m), 1.2 * altitude_before); // 0.0995 -> 0.121

  // Off, nothing changes.
  Mesh same = make_mesh(pts, cells);
  o.thicken_boundary_ears = false;
  const auto off = check_elimination(same, o);
  EXPECT_EQ(off.thickened_ears, 0u);
  EXPECT_EQ(same.cells.size(), 3u);
  EXPECT_EQ(min_altitude(same), altitude_before);
}

TEST(SliverEars, AFlipAcrossTheInnerFaceWhenItIsThicker)
{
  // A bipyramid over the unit triangle bcd: the ear (a, b, c, d) is 0.1
  // high, a third of its faces' altitude; x is 1 below. The 2-3 flip across
  // bcd joins a to x: three tets 0.3 thick around ax, none under 15 deg.
  const double r = 1 / std::sqrt(3.0);
  const std::vector<Point> pts = {
      {0, 0, 0.1}, {r, 0, 0}, {-r / 2, 0.5, 0}, {-r / 2, -0.5, 0}, {0, 0, -1}};
  const std::vector<Mesh::Cell> cells = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  Mesh m = make_mesh(pts, cells);
  const double altitude_before = min_altitude(m);
  ASSERT_NEAR(altitude_before, 0.1, 1e-9);
  Sliver_options o = operations_off();
  o.thicken_boundary_ears = true;
  const auto r2 = check_elimination(m, o);
  EXPECT_EQ(r2.thickened_ears, 1u);
  EXPECT_EQ(r2.flips_23, 1u);
  EXPECT_EQ(r2.steiner_points, 0u);
  EXPECT_EQ(m.cells.size(), 3u);
  EXPECT_GT(min_altitude(m), 3 * altitude_before);
  EXPECT_GE(min_dihedral_deg(m), 15.0);
}
