// Tests of the Delaunay insertion core: exact Delaunay property (EPICK exact
// predicates) on random and degenerate inputs, agreement with CGAL's
// Delaunay_triangulation_3, robustness of inexact predicates, the visibility
// check, determinism, the API.
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/delaunay/delaunay_validation.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Timer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <cstdlib>
#include <vector>

namespace RD = RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using RD::Index;
using RD::internal::validate_delaunay;

namespace {

std::vector<Point> uniform_points(std::size_t n, std::uint64_t seed)
{
  RD::internal::Portable_random rng(seed);
  std::vector<Point> pts;
  pts.reserve(n);
  for(std::size_t i = 0; i < n; ++i)
  {
    const double x = rng.uniform01(), y = rng.uniform01(), z = rng.uniform01();
    pts.emplace_back(x, y, z);
  }
  return pts;
}

std::vector<Point> grid_points(int n)
{
  std::vector<Point> pts;
  for(int k = 0; k < n; ++k)
    for(int j = 0; j < n; ++j)
      for(int i = 0; i < n; ++i)
        pts.emplace_back(i, j, k);
  return pts;
}

// Integer points with x^2 + y^2 + z^2 = 50001 (3072 of them): exactly
// co-spherical in double. Every third-ish point is kept to get `count`.
std::vector<Point> sphere_points(std::size_t count)
{
  const long n = 50001;
  std::vector<Point> all;
  for(long x = -224; x <= 224; ++x)
    for(long y = -224; y <= 224; ++y)
    {
      const long r = n - x * x - y * y;
      if(r < 0)
        continue;
      const long z = std::lround(std::sqrt(static_cast<double>(r)));
      if(z * z != r)
        continue;
      all.emplace_back(x, y, z);
      if(z != 0)
        all.emplace_back(x, y, -z);
    }
  EXPECT_EQ(all.size(), 3072u);
  std::vector<Point> pts;
  for(std::size_t i = 0; i < count && i < all.size(); ++i)
    pts.push_back(all[(i * all.size()) / count]);
  return pts;
}

// Random points on four planes (x = 0.25, y = 0.5, z = 0.75, x + y = 1).
std::vector<Point> plane_points(std::size_t per_plane, std::uint64_t seed)
{
  RD::internal::Portable_random rng(seed);
  std::vector<Point> pts;
  for(std::size_t i = 0; i < per_plane; ++i)
  {
    // coordinates on a 1/1024 lattice keep x + y = 1 exact
    auto u = [&] { return std::floor(rng.uniform01() * 1024.0) / 1024.0; };
    const double a = u(), b = u();
    pts.emplace_back(0.25, a, b);
    pts.emplace_back(a, 0.5, b);
    pts.emplace_back(a, b, 0.75);
    pts.emplace_back(a, 1.0 - a, b);
  }
  return pts;
}

std::vector<Point> with_duplicates(std::vector<Point> pts)
{
  const std::size_t n = pts.size();
  for(std::size_t i = 0; i < n; i += 3)
    pts.push_back(pts[i]);
  return pts;
}

template <class DT>
void expect_delaunay(const DT& dt, std::size_t max_faces = 0)
{
  const auto v = validate_delaunay(dt, max_faces);
  EXPECT_EQ(v.inverted, 0u);
  EXPECT_EQ(v.flat, 0u);
  EXPECT_EQ(v.non_conforming, 0u);
  EXPECT_EQ(v.hull_facets, 12u);
  EXPECT_EQ(v.bad_hull_facets, 0u);
  EXPECT_EQ(v.non_delaunay, 0u);
  EXPECT_GT(v.faces_checked, 0u);
  EXPECT_EQ(v.unreferenced_vertices, 0u);
  EXPECT_NEAR(v.overlap(), 0.0, 1e-9);
}

std::size_t cgal_cells_with_corners(const RD::Delaunay_3<K>& ours, const std::vector<Point>& pts)
{
  std::vector<Point> all;
  for(Index v = 0; v < 8; ++v)
    all.push_back(ours.point(v));
  all.insert(all.end(), pts.begin(), pts.end());
  CGAL::Delaunay_triangulation_3<K> dt(all.begin(), all.end());
  return dt.number_of_finite_cells();
}

} // namespace

// --- the filters of the exact policy ------------------------------------------------

TEST(Delaunay3Predicates, FilteredSignsAgreeWithTheKernel)
{
  // random points, and near-degenerate ones (grid points moved by 1e-15) where
  // the filter must either be right or give up
  RD::internal::Portable_random rng(4);
  RD::Exact_predicates pred;
  RD::Predicate_counters c;
  for(int it = 0; it < 200000; ++it)
  {
    const bool near = it % 2 == 1;
    Point p[5];
    for(Point& q : p)
    {
      if(near)
        q = Point(std::floor(rng.uniform01() * 3) + 1e-15 * rng.uniform_symmetric(),
                  std::floor(rng.uniform01() * 3) + 1e-15 * rng.uniform_symmetric(),
                  std::floor(rng.uniform01() * 3));
      else
        q = Point(rng.uniform01(), rng.uniform01(), rng.uniform01());
    }
    ASSERT_EQ(pred.orientation(K(), p[0], p[1], p[2], p[3], c), CGAL::orientation(p[0], p[1], p[2], p[3]));
    ASSERT_EQ(pred.side_of_oriented_sphere(K(), p[0], p[1], p[2], p[3], p[4], c),
              CGAL::side_of_oriented_sphere(p[0], p[1], p[2], p[3], p[4]));
  }
  EXPECT_EQ(c.orientation_calls, 200000u);
  EXPECT_GT(c.filter_failures, 1000u); // the near-degenerate half
}

// `exact_evaluations` counts the filter failures that interval arithmetic
// cannot decide either. A zero computed without rounding (points of an
// axis-aligned plane) is decided by intervals; a zero that rounding blurs
// (a tilted plane, a large sphere) needs exact numbers; well separated
// points need neither.
TEST(Delaunay3Predicates, ExactEvaluationsAreTheUndecidedFilterFailures)
{
  RD::internal::Portable_random rng(6);
  RD::Exact_predicates pred;
  auto dyadic = [&] { return std::floor(rng.uniform01() * 524288) / 1048576; }; // k / 2^20 in [0, 0.5)
  RD::Predicate_counters flat;
  for(int it = 0; it < 500; ++it)
  {
    Point p[4];
    for(Point& q : p)
      q = Point(dyadic(), dyadic(), 2.0);
    ASSERT_EQ(pred.orientation(K(), p[0], p[1], p[2], p[3], flat), CGAL::ZERO);
  }
  EXPECT_EQ(flat.filter_failures, 500u);
  EXPECT_EQ(flat.exact_evaluations, 0u);

  RD::Predicate_counters blurred;
  for(int it = 0; it < 500; ++it)
  {
    Point p[4];
    for(Point& q : p)
    {
      const double x = dyadic(), y = dyadic();
      q = Point(x, y, 1.0 - x - y); // exact: the plane x + y + z = 1
    }
    ASSERT_EQ(pred.orientation(K(), p[0], p[1], p[2], p[3], blurred), CGAL::ZERO);
    // signed permutations of (a, b, c), shifted: five integer points of one sphere
    const double a = std::floor(1e4 + 9e4 * rng.uniform01()), b = std::floor(1e4 + 9e4 * rng.uniform01()),
                 c = std::floor(1e4 + 9e4 * rng.uniform01()), o = 1e5;
    const Point s[5] = {Point(o + a, o + b, c), Point(o + b, o + a, c), Point(o + c, o + a, b), Point(o - a, o + b, c),
                        Point(o + a, o - b, c)};
    if(CGAL::orientation(s[0], s[1], s[2], s[3]) == CGAL::ZERO)
      continue;
    ASSERT_EQ(pred.side_of_oriented_sphere(K(), s[0], s[1], s[2], s[3], s[4], blurred), CGAL::ON_ORIENTED_BOUNDARY);
  }
  EXPECT_LE(blurred.exact_evaluations, blurred.filter_failures);
  EXPECT_GT(blurred.exact_evaluations, 500u);

  RD::Predicate_counters separated;
  for(int it = 0; it < 1000; ++it)
  {
    const Point p[4] = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0.25, 0.25, 0.5 + rng.uniform01())};
    ASSERT_EQ(pred.orientation(K(), p[0], p[1], p[2], p[3], separated), CGAL::POSITIVE);
  }
  EXPECT_EQ(separated.filter_failures, 0u);
  EXPECT_EQ(separated.exact_evaluations, 0u);
}

TEST(Delaunay3Predicates, StaticFilterAgreesWithTheKernel)
{
  // the same kind of inputs, all in [0, 3]^3, with the static stage enabled
  // for that extent (as Delaunay_3 does for its cube); the reordered static
  // determinant must equal the semi-static one bit for bit
  RD::internal::Portable_random rng(5);
  RD::Exact_predicates pred;
  pred.set_coordinate_extent(3.0);
  RD::Predicate_counters c;
  for(int it = 0; it < 100000; ++it)
  {
    const bool near = it % 2 == 1;
    Point p[5];
    for(Point& q : p)
    {
      if(near)
        q = Point(std::floor(rng.uniform01() * 3) + 1e-15 * rng.uniform01(),
                  std::floor(rng.uniform01() * 3) + 1e-15 * rng.uniform01(),
                  std::floor(rng.uniform01() * 3));
      else
        q = Point(3 * rng.uniform01(), 3 * rng.uniform01(), 3 * rng.uniform01());
    }
    ASSERT_EQ(pred.orientation(K(), p[0], p[1], p[2], p[3], c), CGAL::orientation(p[0], p[1], p[2], p[3]));
    ASSERT_EQ(pred.side_of_oriented_sphere(K(), p[0], p[1], p[2], p[3], p[4], c),
              CGAL::side_of_oriented_sphere(p[0], p[1], p[2], p[3], p[4]));
    const double fast = RD::internal::in_sphere_det_fast(p[0], p[1], p[2], p[3], p[4]);
    const double full = RD::internal::in_sphere_det(p[0], p[1], p[2], p[3], p[4], nullptr);
    ASSERT_TRUE(fast == full || (std::isnan(fast) && std::isnan(full)));
  }
  EXPECT_GT(c.filter_failures, 1000u);
  // an extent outside the safe range disables the static stage: still exact
  RD::Exact_predicates off;
  off.set_coordinate_extent(1e40);
  const Point a(0, 0, 0), b(1, 0, 0), d(0, 1, 0), e(0, 0, 1), f(1e-20, 1e-20, 1e-20);
  EXPECT_EQ(off.orientation(K(), a, b, d, e, c), CGAL::POSITIVE);
  EXPECT_EQ(off.side_of_oriented_sphere(K(), a, b, d, e, f, c), CGAL::side_of_oriented_sphere(a, b, d, e, f));
}

// --- the background grid (§3.7) ----------------------------------------------------

// After every insertion, each living cell is in the bucket of its centroid,
// once, and no bucket holds anything else; the grid locates every point.
TEST(Delaunay3Grid, BucketsFollowEveryCavity)
{
  RD::internal::Portable_random rng(11);
  std::vector<Point> pts;
  for(int i = 0; i < 400; ++i)
    pts.emplace_back(rng.uniform01(), rng.uniform01(), rng.uniform01());
  for(int i = 0; i < 4; ++i)
    for(int j = 0; j < 4; ++j)
      for(int k = 0; k < 4; ++k)
        pts.emplace_back(i / 3.0, j / 3.0, k / 3.0); // degenerate: co-spherical
  RD::Delaunay_3<K, RD::Exact_predicates, RD::Grid_location> dt(pts);
  dt.set_spatial_sort(false);
  // The grid's size is set by the first batch: announce them all first.
  dt.insert(std::vector<Point>(pts.begin(), pts.begin() + 1));
  ASSERT_TRUE(dt.locator().is_consistent(dt));
  for(std::size_t i = 1; i < pts.size(); ++i)
  {
    const RD::Insert_report r = dt.insert(std::vector<Point>(1, pts[i]));
    ASSERT_EQ(r.inserted, 1u) << i;
    ASSERT_TRUE(dt.locator().is_consistent(dt)) << "after point " << i;
  }
  const auto v = validate_delaunay(dt);
  EXPECT_EQ(v.inverted + v.flat + v.non_conforming + v.non_delaunay, 0u);

  // One batch in scan order: the buckets decide most locations.
  RD::Delaunay_3<K, RD::Exact_predicates, RD::Grid_location> batch(pts);
  batch.set_spatial_sort(false);
  batch.insert(pts);
  EXPECT_TRUE(batch.locator().is_consistent(batch));
  EXPECT_GT(batch.locator().resolution(), 1);
  EXPECT_GT(batch.statistics().location_tests, 0u);
  const auto w = validate_delaunay(batch);
  EXPECT_EQ(w.inverted + w.flat + w.non_conforming + w.non_delaunay, 0u);
}

// --- the core over another kernel: Epeck ---------------------------------------------

// Both predicate models over Epeck: the exact one on a degenerate grid (every
// sign from Epeck's own predicates) must give a Delaunay tetrahedralization,
// the inexact one (the same formulas in double) a valid one on random points.
TEST(Delaunay3Traits, EpeckCoreWithBothPredicateModels)
{
  using EK = CGAL::Epeck;
  std::vector<EK::Point_3> grid, random;
  for(int i = 0; i < 6; ++i)
    for(int j = 0; j < 6; ++j)
      for(int k = 0; k < 6; ++k)
        grid.emplace_back(i, j, k); // co-spherical and co-planar everywhere
  RD::internal::Portable_random rng(7);
  for(int i = 0; i < 300; ++i)
    random.emplace_back(rng.uniform01(), rng.uniform01(), rng.uniform01());

  RD::Delaunay_3<EK> exact(grid);
  EXPECT_EQ(exact.insert(grid).inserted, grid.size());
  const auto v = validate_delaunay(exact);
  EXPECT_EQ(v.inverted + v.flat + v.non_conforming + v.non_delaunay, 0u);
  EXPECT_GT(v.faces_checked, 0u);
  EXPECT_GT(exact.statistics().predicates.in_sphere_calls, 0u);

  RD::Delaunay_3<EK, RD::Inexact_predicates> inexact(random);
  EXPECT_EQ(inexact.insert(random).inserted, random.size());
  const auto w = validate_delaunay(inexact);
  EXPECT_EQ(w.inverted + w.flat + w.non_conforming, 0u);
}

// --- exact predicates, no jitter ------------------------------------------------

TEST(Delaunay3Exact, InitialMeshIsFiveTetsOfTheCube)
{
  RD::Delaunay_3<K> dt(CGAL::Bbox_3(0, 0, 0, 2, 1, 1));
  EXPECT_EQ(dt.number_of_vertices(), 8u);
  EXPECT_EQ(dt.number_of_cells(), 5u);
  for(Index v = 0; v < 8; ++v)
    EXPECT_TRUE(dt.is_corner(v));
  // cube of the circumsphere: side = box diagonal (plus the margin)
  const CGAL::Bbox_3 c = dt.cube();
  const double side = c.xmax() - c.xmin();
  EXPECT_NEAR(side, std::sqrt(6.0) * (1 + 1e-3), 1e-12);
  EXPECT_NEAR(0.5 * (c.xmin() + c.xmax()), 1.0, 1e-12);
  const auto v = validate_delaunay(dt);
  EXPECT_TRUE(v.is_valid_triangulation());
  EXPECT_NEAR(v.volume_abs_sum, side * side * side, 1e-9 * side * side * side);
}

TEST(Delaunay3Exact, UniformRandomMatchesCGAL)
{
  for(std::size_t n : {1000u, 10000u, 100000u})
  {
    const auto pts = uniform_points(n, 42 + n);
    RD::Delaunay_3<K> dt(pts);
    const auto rep = dt.insert(pts);
    EXPECT_EQ(rep.inserted, n);
    EXPECT_EQ(dt.statistics().points_inserted, n);
    EXPECT_EQ(dt.number_of_vertices(), n + 8);
    expect_delaunay(dt);
    EXPECT_EQ(dt.number_of_cells(), cgal_cells_with_corners(dt, pts)) << "n = " << n;
    EXPECT_GT(dt.statistics().predicates.in_sphere_calls, n);
  }
}

TEST(Delaunay3Exact, LargeUniformRandomSampledFaces)
{
  // 1e6 points: insertion about 5 s in Release with assertions on an idle
  // core; the empty-sphere test runs on a random sample of 2e5 faces.
  const std::size_t n = 1000000;
  const auto pts = uniform_points(n, 7);
  RD::Delaunay_3<K> dt(pts);
  CGAL::Timer t; // CPU time: robust to a loaded machine
  t.start();
  const auto rep = dt.insert(pts);
  t.stop();
  EXPECT_EQ(rep.inserted, n);
  expect_delaunay(dt, 200000);
  EXPECT_LT(t.time(), 60.0);
}

TEST(Delaunay3Exact, RegularGridWithoutJitter)
{
  const auto pts = grid_points(30);
  RD::Delaunay_3<K> dt(pts);
  const auto rep = dt.insert(pts);
  EXPECT_EQ(rep.inserted, pts.size());
  EXPECT_EQ(rep.failed, 0u);
  expect_delaunay(dt);
  // the grid is full of co-spherical sets: the filter must have failed often
  EXPECT_GT(dt.statistics().predicates.filter_failures, 1000u);
}

TEST(Delaunay3Exact, CoSphericalPoints)
{
  const auto pts = sphere_points(2000);
  ASSERT_EQ(pts.size(), 2000u);
  for(const Point& p : pts)
    ASSERT_EQ(p.x() * p.x() + p.y() * p.y() + p.z() * p.z(), 50001.0);
  RD::Delaunay_3<K> dt(pts);
  const auto rep = dt.insert(pts);
  EXPECT_EQ(rep.inserted, 2000u);
  expect_delaunay(dt);
}

TEST(Delaunay3Exact, CoPlanarPoints)
{
  const auto pts = plane_points(1500, 3);
  RD::Delaunay_3<K> dt(pts);
  const auto rep = dt.insert(pts);
  // the lattice makes a few points coincide: they are duplicates, nothing else
  EXPECT_EQ(rep.inserted + rep.duplicates, pts.size());
  EXPECT_EQ(rep.failed, 0u);
  expect_delaunay(dt);
}

TEST(Delaunay3Exact, DuplicatesAreReportedNotInserted)
{
  const auto base = uniform_points(3000, 11);
  const auto pts = with_duplicates(base);
  RD::Delaunay_3<K> dt(pts);
  const auto rep = dt.insert(pts);
  EXPECT_EQ(rep.inserted, base.size());
  EXPECT_EQ(rep.duplicates, pts.size() - base.size());
  EXPECT_EQ(dt.number_of_vertices(), base.size() + 8);
  for(const auto& d : rep.duplicate_of)
  {
    // which copy comes first depends on the insertion order
    EXPECT_EQ(dt.point(d.second), pts[d.first]);
    EXPECT_NE(dt.input_index(d.second), d.first);
    EXPECT_EQ(pts[dt.input_index(d.second)], pts[d.first]);
  }
  expect_delaunay(dt);
  // the grid duplicates too
  const auto g = with_duplicates(grid_points(8));
  RD::Delaunay_3<K> dg(g);
  const auto rg = dg.insert(g);
  EXPECT_EQ(rg.inserted, 512u);
  EXPECT_EQ(rg.duplicates, g.size() - 512u);
  expect_delaunay(dg);
}

TEST(Delaunay3Exact, GridLocationGivesTheSameTriangulationProperties)
{
  const auto pts = uniform_points(20000, 5);
  RD::Delaunay_3<K, RD::Exact_predicates, RD::Grid_location> dt(pts);
  const auto rep = dt.insert(pts);
  EXPECT_EQ(rep.inserted, pts.size());
  expect_delaunay(dt);
  RD::Delaunay_3<K> walk(pts);
  walk.insert(pts);
  EXPECT_EQ(dt.number_of_cells(), walk.number_of_cells());
  // and on the exact grid, with the visibility check on (it must never fire)
  const auto g = grid_points(12);
  RD::Delaunay_3<K, RD::Exact_predicates, RD::Grid_location, RD::Visibility_check> dg(g);
  EXPECT_EQ(dg.insert(g).inserted, g.size());
  EXPECT_EQ(dg.statistics().visibility_repairs, 0u);
  EXPECT_TRUE(dg.lost_vertices().empty());
  expect_delaunay(dg);
}

TEST(Delaunay3Exact, InputOrderAndSinglePointInsertion)
{
  const auto pts = uniform_points(2000, 9);
  RD::Delaunay_3<K> dt(pts);
  dt.set_spatial_sort(false);
  dt.insert(pts);
  expect_delaunay(dt);
  // later single insertions keep the triangulation Delaunay
  const auto more = uniform_points(500, 10);
  for(std::size_t i = 0; i < more.size(); ++i)
  {
    const auto r = dt.insert_point(more[i], static_cast<Index>(10000 + i));
    ASSERT_EQ(r.status, RD::Insert_status::inserted);
    EXPECT_EQ(dt.input_index(r.vertex), 10000 + i);
  }
  EXPECT_EQ(dt.insert_point(more[3]).status, RD::Insert_status::duplicate);
  EXPECT_EQ(dt.insert_point(Point(50, 0, 0)).status, RD::Insert_status::outside);
  expect_delaunay(dt);
  EXPECT_EQ(dt.number_of_cells(), cgal_cells_with_corners(dt, [&] {
              std::vector<Point> all = pts;
              all.insert(all.end(), more.begin(), more.end());
              return all;
            }()));
}

TEST(Delaunay3Exact, ToMeshDropsCornersAndKeepsOrientation)
{
  const auto pts = uniform_points(3000, 13);
  RD::Delaunay_3<K> dt(pts);
  dt.insert(pts);
  const auto full = dt.to_mesh(false);
  EXPECT_EQ(full.cells.size(), dt.number_of_cells());
  EXPECT_EQ(full.points.size(), pts.size() + 8);
  EXPECT_EQ(full.boundary.size(), 12u);
  const auto inner = dt.to_mesh(true);
  EXPECT_LT(inner.cells.size(), full.cells.size());
  // A cell without corners has an empty sphere among the points alone, so it
  // is a cell of CGAL's triangulation of the points (the corners only remove
  // some cells near the hull).
  CGAL::Delaunay_triangulation_3<K> cgal(pts.begin(), pts.end());
  std::set<std::array<Point, 4>> cgal_cells;
  auto sorted4 = [](std::array<Point, 4> a) {
    std::sort(a.begin(), a.end());
    return a;
  };
  for(auto c : cgal.finite_cell_handles())
    cgal_cells.insert(sorted4({c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                               c->vertex(3)->point()}));
  EXPECT_LT(inner.cells.size(), cgal.number_of_finite_cells());
  EXPECT_GT(inner.cells.size(), cgal.number_of_finite_cells() * 9 / 10);
  for(const auto& t : inner.cells)
    EXPECT_EQ(cgal_cells.count(sorted4({inner.points[t[0]], inner.points[t[1]], inner.points[t[2]],
                                        inner.points[t[3]]})),
              1u);
  EXPECT_EQ(inner.points.size(), pts.size());
  for(std::size_t c = 0; c < inner.cells.size(); ++c)
  {
    const auto& t = inner.cells[c];
    ASSERT_EQ(CGAL::orientation(inner.points[t[0]], inner.points[t[1]], inner.points[t[2]],
                                inner.points[t[3]]),
              CGAL::POSITIVE);
  }
  for(std::size_t v = 0; v < inner.points.size(); ++v)
    EXPECT_EQ(inner.points[v], pts[inner.input_vertex[v]]);
}

TEST(Delaunay3Exact, RejectsBadInput)
{
  EXPECT_THROW(RD::Delaunay_3<K>(CGAL::Bbox_3()), RD::Input_error);
  RD::Delaunay_3<K> dt(CGAL::Bbox_3(0, 0, 0, 1, 1, 1));
  std::vector<Point> bad{Point(0.5, 0.5, std::nan(""))};
  EXPECT_THROW(dt.insert(bad), RD::Input_error);
  std::vector<Point> ok{Point(0.5, 0.5, 0.5)};
  std::vector<bool> flags(2, true);
  EXPECT_THROW(dt.insert(ok, &flags), RD::Input_error);
  // a single point: the degenerate box still gives a cube around it
  RD::Delaunay_3<K> one(ok);
  EXPECT_EQ(one.insert(ok).inserted, 1u);
  expect_delaunay(one);
}

// --- disarrangement and determinism -------------------------------------------------

TEST(Delaunay3Jitter, MovesOnlyMovablePointsByTheRelativeMagnitude)
{
  const auto pts = grid_points(10);
  std::vector<bool> movable(pts.size());
  for(std::size_t i = 0; i < pts.size(); ++i)
    movable[i] = (i % 2 == 0);
  RD::Delaunay_3<K> dt(pts);
  RD::Disarrangement_options jitter;
  jitter.magnitude = 1e-4;
  jitter.seed = 17;
  const auto rep = dt.insert(pts, &movable, jitter);
  EXPECT_EQ(rep.inserted, pts.size());
  const double a = 1e-4 * std::sqrt(3.0) * 9.0;
  std::size_t moved = 0;
  for(Index v = 8; v < dt.number_of_vertices(); ++v)
  {
    const Index i = dt.input_index(v);
    const Point& p = dt.point(v);
    const double d = std::max({std::fabs(p.x() - pts[i].x()), std::fabs(p.y() - pts[i].y()),
                               std::fabs(p.z() - pts[i].z())});
    if(movable[i])
    {
      EXPECT_LE(d, a);
      moved += d > 0;
    }
    else
      EXPECT_EQ(p, pts[i]);
  }
  EXPECT_EQ(moved, pts.size() / 2);
  expect_delaunay(dt);
}

template <class DT>
std::vector<double> fingerprint(const DT& dt)
{
  std::vector<double> f;
  for(Index v = 0; v < dt.number_of_vertices(); ++v)
  {
    f.push_back(dt.point(v).x());
    f.push_back(dt.point(v).y());
    f.push_back(dt.point(v).z());
    f.push_back(dt.input_index(v));
  }
  for(Index c = 0; c < dt.cell_capacity(); ++c)
    for(int i = 0; i < 4; ++i)
    {
      f.push_back(dt.is_cell(c) ? dt.vertex(c, i) : -1.0);
      f.push_back(dt.is_cell(c) ? dt.neighbor(c, i) : -1.0);
    }
  return f;
}

TEST(Delaunay3Jitter, SameSeedSameOutput)
{
  const auto pts = grid_points(12);
  RD::Disarrangement_options jitter;
  jitter.magnitude = 1e-4;
  jitter.seed = 99;
  auto run_exact = [&](std::uint64_t seed) {
    RD::Disarrangement_options j = jitter;
    j.seed = seed;
    RD::Delaunay_3<K> dt(pts);
    dt.insert(pts, nullptr, j);
    return fingerprint(dt);
  };
  auto run_inexact = [&] {
    RD::Delaunay_3<K, RD::Inexact_predicates> dt(pts);
    dt.insert(pts, nullptr, jitter);
    return fingerprint(dt);
  };
  const auto a = run_exact(99);
  EXPECT_EQ(a, run_exact(99));
  EXPECT_NE(a, run_exact(100));
  EXPECT_EQ(run_inexact(), run_inexact());
  // the generator itself is pinned: std::mt19937_64's 10000th output
  RD::internal::Portable_random r(5489u);
  std::uint64_t x = 0;
  for(int i = 0; i < 10000; ++i)
    x = r.next();
  EXPECT_EQ(x, 9981545732273789042ull);
}

// --- inexact predicates ----------------------------------------------------------

template <class DT>
void expect_accounted(const DT& dt, const RD::Insert_report& rep, std::size_t n)
{
  EXPECT_EQ(rep.inserted + rep.duplicates + rep.failed + rep.outside, n);
  const auto& s = dt.statistics();
  EXPECT_EQ(s.points_failed, s.location_failures + s.invalid_cavities + s.empty_cavities);
  // the mesh stays conforming: every change was checked before it was made
  const auto v = validate_delaunay(dt, 1);
  EXPECT_EQ(v.non_conforming, 0u);
  EXPECT_EQ(v.hull_facets, 12u);
  EXPECT_EQ(v.unreferenced_vertices, dt.lost_vertices().size());
}

template <class Cavity>
void run_inexact_suite(const char* name, double magnitude)
{
  SCOPED_TRACE(name);
  const std::vector<std::vector<Point>> inputs{grid_points(30), sphere_points(2000), plane_points(1500, 3),
                                               with_duplicates(grid_points(10))};
  for(const auto& pts : inputs)
  {
    for(bool grid : {false, true})
    {
      RD::Disarrangement_options j;
      j.magnitude = magnitude;
      j.seed = 1;
      if(grid)
      {
        RD::Delaunay_3<K, RD::Inexact_predicates, RD::Grid_location, Cavity> dt(pts);
        expect_accounted(dt, dt.insert(pts, nullptr, j), pts.size());
      }
      else
      {
        RD::Delaunay_3<K, RD::Inexact_predicates, RD::Walk_location, Cavity> dt(pts);
        const auto rep = dt.insert(pts, nullptr, j);
        expect_accounted(dt, rep, pts.size());
        if(Cavity::enabled)
        {
          // with the check, no tet is created flat or inverted unless double
          // arithmetic misjudged it; every failure is counted, never hidden
          const auto v = validate_delaunay(dt, 1);
          EXPECT_LE(v.inverted + v.flat, dt.statistics().flat_or_inverted_created);
        }
      }
    }
  }
}

TEST(Delaunay3Inexact, DegenerateInputsAlwaysEndWithVisibility)
{
  run_inexact_suite<RD::Visibility_check>("visibility, no jitter", 0.0);
  run_inexact_suite<RD::Visibility_check>("visibility, jitter", 1e-4);
}

TEST(Delaunay3Inexact, DegenerateInputsAlwaysEndWithoutVisibility)
{
  run_inexact_suite<RD::No_visibility_check>("no check, no jitter", 0.0);
  run_inexact_suite<RD::No_visibility_check>("no check, jitter", 1e-4);
}

TEST(Delaunay3Inexact, JitteredGridIsDelaunayEvenInDouble)
{
  // with the paper's 1e-4 disarrangement, doubles decide every sign right
  const auto pts = grid_points(20);
  RD::Disarrangement_options j;
  j.magnitude = 1e-4;
  j.seed = 3;
  RD::Delaunay_3<K, RD::Inexact_predicates> dt(pts);
  const auto rep = dt.insert(pts, nullptr, j);
  EXPECT_EQ(rep.inserted, pts.size());
  expect_delaunay(dt);
  RD::Delaunay_3<K> exact(pts);
  exact.insert(pts, nullptr, j);
  EXPECT_EQ(dt.number_of_cells(), exact.number_of_cells());
}

// --- the visibility check ---------------------------------------------------------

// A predicate policy that reproduces the paper's faulty cores (Fig. 6): its
// in-sphere test compares with the circumradius times `inflation`, so cores
// take in tets that P does not see. Orientation stays exact.
double inflation = 1.0;
struct Inflated_sphere_predicates
{
  static constexpr bool is_exact = false;
  template <class GT, class P>
  CGAL::Orientation orientation(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                RD::Predicate_counters& c) const
  {
    ++c.orientation_calls;
    return gt.orientation_3_object()(p, q, r, s);
  }
  template <class GT, class P>
  CGAL::Oriented_side side_of_oriented_sphere(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                              const P& t, RD::Predicate_counters& c) const
  {
    ++c.in_sphere_calls;
    if(inflation == 1.0)
      return gt.side_of_oriented_sphere_3_object()(p, q, r, s, t);
    const P o = CGAL::circumcenter(p, q, r, s);
    const double r2 = CGAL::squared_distance(o, p);
    return CGAL::squared_distance(o, t) < inflation * inflation * r2 ? CGAL::ON_POSITIVE_SIDE
                                                                      : CGAL::ON_NEGATIVE_SIDE;
  }
};

template <class Cavity>
RD::internal::Delaunay_validation faulty_cores(std::size_t& lost_reported, std::size_t& repairs,
                                               std::size_t& created_bad)
{
  // a correct triangulation first, then points inserted with faulty cores
  const auto pts = uniform_points(3000, 21);
  const auto late = uniform_points(40, 22);
  RD::Delaunay_3<K, Inflated_sphere_predicates, RD::Walk_location, Cavity> dt(pts);
  inflation = 1.0;
  dt.insert(pts);
  EXPECT_TRUE(validate_delaunay(dt).is_delaunay());
  inflation = 1.3;
  for(std::size_t i = 0; i < late.size(); ++i)
    dt.insert_point(late[i], static_cast<Index>(pts.size() + i));
  inflation = 1.0;
  lost_reported = dt.lost_vertices().size();
  repairs = dt.statistics().visibility_repairs;
  created_bad = dt.statistics().flat_or_inverted_created;
  return validate_delaunay(dt, 1);
}

TEST(Delaunay3Visibility, CheckRemovesTheOverlapsOfFaultyCores)
{
  std::size_t lost = 0, repairs = 0, created_bad = 0;
  const auto vb = faulty_cores<RD::No_visibility_check>(lost, repairs, created_bad);
  // without the check the faulty cores leave inverted tets: overlaps
  EXPECT_GT(created_bad, 0u);
  EXPECT_GT(vb.inverted + vb.flat, 0u);
  EXPECT_GT(vb.overlap(), 1e-6);
  EXPECT_EQ(repairs, 0u);

  const auto vg = faulty_cores<RD::Visibility_check>(lost, repairs, created_bad);
  EXPECT_GT(repairs, 0u);
  EXPECT_EQ(created_bad, 0u);
  EXPECT_TRUE(vg.is_valid_triangulation());
  EXPECT_NEAR(vg.overlap(), 0.0, 1e-9);
  // vertices the reduced cores swallowed are reported (§3.8)
  EXPECT_EQ(vg.unreferenced_vertices, lost);
}

