// Space-Disassembling (paper §2): validity on real inputs at every granularity,
// the mirrored split, the boundary re-mesh's accuracy, determinism, errors,
// progress and cancellation.
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/internal/quality/validation.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

using namespace RevisedDelaunay;

namespace {

const Surface_mesh_3& surface(const std::string& name) { return rd_test::sample_surface(name); }

double cube_edge(const Surface_mesh_3& s, int g)
{
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(s);
  return std::max({b.xmax() - b.xmin(), b.ymax() - b.ymin(), b.zmax() - b.zmin()}) / g;
}

Mesh_result_3<> mesh(const std::string& name, int g)
{
  Space_disassembling_options o;
  o.granularity = g;
  return space_disassembling_mesh_3(surface(name), o);
}

} // namespace

// --- the split ----------------------------------------------------------------

TEST(CubeSplit, FiveTetsFillTheCubePositively)
{
  for(bool odd : {false, true})
  {
    int six_volume = 0; // integer determinants: exact
    for(const auto& t : internal::cube_five_tets(odd))
    {
      std::array<std::array<int, 3>, 4> p;
      for(int j = 0; j < 4; ++j)
        p[j] = {t[j] & 1, (t[j] >> 1) & 1, (t[j] >> 2) & 1};
      int e[3][3];
      for(int r = 0; r < 3; ++r)
        for(int a = 0; a < 3; ++a)
          e[r][a] = p[r + 1][a] - p[0][a];
      const int det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                      e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
      EXPECT_GT(det, 0);
      six_volume += det;
    }
    EXPECT_EQ(six_volume, 6); // four corner tets of 1/6 and a central one of 1/3
  }
}

TEST(CubeSplit, MirroredNeighboursConform)
{
  // A 3x3x3 block with alternating splits: every interior facet matched, so
  // the boundary is exactly the block's 6 faces * 9 squares * 2 triangles.
  Tetrahedral_mesh_3<> m;
  const int n = 3;
  auto node = [&](int i, int j, int k) { return Index(i + (n + 1) * (j + (n + 1) * k)); };
  for(int k = 0; k <= n; ++k)
    for(int j = 0; j <= n; ++j)
      for(int i = 0; i <= n; ++i)
        m.points.emplace_back(i, j, k);
  for(int k = 0; k < n; ++k)
    for(int j = 0; j < n; ++j)
      for(int i = 0; i < n; ++i)
        for(const auto& t : internal::cube_five_tets(((i + j + k) & 1) != 0))
        {
          Tetrahedral_mesh_3<>::Cell c;
          for(int v = 0; v < 4; ++v)
            c[v] = node(i + (t[v] & 1), j + ((t[v] >> 1) & 1), k + ((t[v] >> 2) & 1));
          m.cells.push_back(c);
        }
  EXPECT_EQ(m.update_adjacency(), 0u);
  EXPECT_EQ(m.boundary.size(), 6u * n * n * 2);
  const Mesh_validity v = check_validity(m);
  EXPECT_TRUE(v.is_valid());
  EXPECT_EQ(v.unused_vertices, 0u);
}

// --- real inputs at g in {5, 10, 20, 40} -------------------------------------------

class SpaceDisassemblingValidity : public ::testing::TestWithParam<std::tuple<std::string, int>>
{};

TEST_P(SpaceDisassemblingValidity, ValidConformingClosedManifold)
{
  const auto [name, g] = GetParam();
  const Mesh_result_3<> r = mesh(name, g);
  ASSERT_EQ(r.status, Mesh_status::success);
  ASSERT_FALSE(r.mesh.cells.empty());
  const Mesh_validity v = check_validity(r.mesh);
  EXPECT_EQ(v.inverted_cells, 0u);
  EXPECT_EQ(v.flat_cells, 0u);
  EXPECT_EQ(v.non_conforming_facets, 0u);
  EXPECT_EQ(v.folded_facets, 0u);
  EXPECT_TRUE(v.boundary_is_closed_manifold())
      << v.non_manifold_edges << " non-manifold edges, " << v.non_manifold_vertices << " non-manifold vertices";
  EXPECT_EQ(v.unused_vertices, 0u);
  EXPECT_TRUE(v.is_valid());
  // The container's own boundary agrees with a fresh adjacency pass.
  Tetrahedral_mesh_3<> copy = r.mesh;
  EXPECT_EQ(copy.update_adjacency(), 0u);
  EXPECT_EQ(copy.boundary.size(), r.mesh.boundary.size());
}

INSTANTIATE_TEST_SUITE_P(Inputs, SpaceDisassemblingValidity,
                         ::testing::Combine(::testing::Values("femur.off", "sphere.off", "elephant.off",
                                                              "ellipsoid.off", "blobby.off"),
                                            ::testing::Values(5, 10, 20, 40)),
                         [](const auto& info) {
                           std::string n = std::get<0>(info.param);
                           return n.substr(0, n.find('.')) + "_g" + std::to_string(std::get<1>(info.param));
                         });

// --- accuracy at g = 20 -------------------------------------------------------------

class SpaceDisassemblingAccuracy : public ::testing::TestWithParam<std::string>
{};

// Organ-like (blobby) inputs: volume within 3%, boundary within half a cube edge.
TEST_P(SpaceDisassemblingAccuracy, VolumeAndHausdorffAtG20)
{
  const std::string name = GetParam();
  const Mesh_result_3<> r = mesh(name, 20);
  const Quality_report q = compute_quality_3(r.mesh, &surface(name));
  EXPECT_LT(q.volume_error, 0.03);
  const double h = cube_edge(surface(name), 20);
  EXPECT_LT(q.hausdorff_distance, 0.5 * h) << "Hausdorff " << q.hausdorff_distance / h << " cube edges";
}

INSTANTIATE_TEST_SUITE_P(OrganLike, SpaceDisassemblingAccuracy,
                         ::testing::Values("sphere.off", "ellipsoid.off", "blobby.off"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

// Thin parts (the femur's shaft, the elephant's legs and trunk) are a few
// cubes across at g = 20: the volume still holds, the Hausdorff distance is
// bounded by one cube edge there (see doc/space_disassembling.md).
TEST(SpaceDisassembling, ThinInputsAtG20)
{
  for(const std::string name : {"femur.off", "elephant.off"})
  {
    const Mesh_result_3<> r = mesh(name, 20);
    const Quality_report q = compute_quality_3(r.mesh, &surface(name));
    EXPECT_LT(q.volume_error, 0.03) << name;
    EXPECT_LT(q.hausdorff_distance, 1.0 * cube_edge(surface(name), 20)) << name;
  }
}

TEST(SpaceDisassembling, SnapBringsTheBoundaryOntoTheSurface)
{
  // Without the re-mesh the boundary is a staircase of cube faces.
  Space_disassembling_options raw;
  raw.granularity = 20;
  raw.snap_boundary = false;
  const Mesh_result_3<> stair = space_disassembling_mesh_3(surface("sphere.off"), raw);
  const Mesh_result_3<> snapped = mesh("sphere.off", 20);
  const Quality_report qs = compute_quality_3(stair.mesh, &surface("sphere.off"));
  const Quality_report qn = compute_quality_3(snapped.mesh, &surface("sphere.off"));
  EXPECT_TRUE(qs.validity.is_valid());
  EXPECT_LT(qn.hausdorff_distance, 0.6 * qs.hausdorff_distance);
  EXPECT_LT(qn.volume_error, qs.volume_error);
}

TEST(SpaceDisassembling, GranularitySetsTheCubeCount)
{
  // Without snapping, vertices are grid nodes h apart along the longest side.
  Space_disassembling_options o;
  o.granularity = 10;
  o.snap_boundary = false;
  const Mesh_result_3<> r = space_disassembling_mesh_3(surface("sphere.off"), o);
  const double h = cube_edge(surface("sphere.off"), 10);
  const auto& p = r.mesh.points;
  for(const auto& c : r.mesh.cells)
    for(int a = 0; a < 4; ++a)
      for(int b = a + 1; b < 4; ++b)
      {
        const double l = std::sqrt(CGAL::squared_distance(p[c[a]], p[c[b]]));
        EXPECT_TRUE(std::abs(l - h) < 1e-9 * h || std::abs(l - h * std::sqrt(2.)) < 1e-9 * h) << l / h;
      }
}

TEST(SpaceDisassembling, Deterministic)
{
  const Mesh_result_3<> a = mesh("elephant.off", 20), b = mesh("elephant.off", 20);
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  EXPECT_TRUE(a.mesh.points == b.mesh.points); // bit for bit
  EXPECT_TRUE(a.mesh.cells == b.mesh.cells);
}

TEST(SpaceDisassembling, GranularityOutOfRange)
{
  for(int g : {0, -3, max_granularity + 1})
  {
    Space_disassembling_options o;
    o.granularity = g;
    try
    {
      space_disassembling_mesh_3(surface("sphere.off"), o);
      FAIL() << "granularity " << g << " accepted";
    }
    catch(const Input_error& e)
    {
      EXPECT_EQ(e.kind(), Input_error_kind::invalid_parameter);
      EXPECT_NE(std::string(e.what()).find("granularity"), std::string::npos);
    }
  }
}

namespace {
struct Recording_visitor : Default_mesher_visitor
{
  std::vector<std::string> begun, ended;
  int stop_after = -1; // stop once this many stages have ended
  void on_stage_begin(const char* s) { begun.push_back(s); }
  void on_stage_end(const char* s, double) { ended.push_back(s); }
  bool should_stop() const { return stop_after >= 0 && int(ended.size()) >= stop_after; }
};
} // namespace

TEST(SpaceDisassembling, VisitorSeesEveryStage)
{
  Recording_visitor v;
  Space_disassembling_options o;
  const Mesh_result_3<> r = space_disassembling_mesh_3(surface("sphere.off"), o, v);
  EXPECT_EQ(r.status, Mesh_status::success);
  EXPECT_EQ(v.begun, v.ended);
  EXPECT_EQ(v.begun.size(), r.stage_times.size());
  EXPECT_GE(v.begun.size(), 5u);
}

TEST(SpaceDisassembling, Cancellation)
{
  Recording_visitor v;
  v.stop_after = 2;
  Space_disassembling_options o;
  const Mesh_result_3<> r = space_disassembling_mesh_3(surface("sphere.off"), o, v);
  EXPECT_EQ(r.status, Mesh_status::cancelled);
  EXPECT_TRUE(r.mesh.cells.empty());
  EXPECT_EQ(v.ended.size(), 2u);
}

TEST(InsideOracle, AnalyticSphere)
{
  // sphere.off is a unit-radius icosphere: points well inside/outside it are
  // classified as the analytic sphere says, in one batch.
  const AABB_inside_oracle_3<Surface_mesh_3> oracle(surface("sphere.off"));
  std::vector<CGAL::Epick::Point_3> pts;
  std::vector<bool> inside;
  CGAL::Random rng(7);
  const CGAL::Bbox_3 b = oracle.bbox();
  const double R = (b.xmax() - b.xmin()) / 2;
  const CGAL::Epick::Point_3 c((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2);
  while(pts.size() < 2000)
  {
    const CGAL::Epick::Point_3 p(c.x() + rng.get_double(-1.5, 1.5) * R, c.y() + rng.get_double(-1.5, 1.5) * R,
                                 c.z() + rng.get_double(-1.5, 1.5) * R);
    const double r = std::sqrt(CGAL::squared_distance(p, c)) / R;
    if(r > 0.95 && r < 1.01)
      continue; // between the inscribed polyhedron and the sphere
    pts.push_back(p);
    inside.push_back(r <= 0.95);
  }
  const std::vector<CGAL::Bounded_side> sides = oracle.classify(pts);
  for(std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_EQ(sides[i], inside[i] ? CGAL::ON_BOUNDED_SIDE : CGAL::ON_UNBOUNDED_SIDE) << pts[i];
}

TEST(InsideOracle, PointsExactlyOnTheSurface)
{
  // On the unit cube's faces, edges and corners: exactly on the surface.
  const Surface_mesh_3 cube = rd_test::read_surface(std::string(RD_TEST_DATA_DIR) + "/cube.off");
  const AABB_inside_oracle_3<Surface_mesh_3> on_cube(cube);
  using P = CGAL::Epick::Point_3;
  for(const P& p : {P(0.5, 0.5, 0), P(0.25, 1, 0.75), P(0, 0.3, 0.3), P(1, 0.5, 1), P(0, 0, 0), P(1, 1, 1)})
    EXPECT_EQ(on_cube(p), CGAL::ON_BOUNDARY) << p;
  EXPECT_EQ(on_cube(P(0.5, 0.5, 0.5)), CGAL::ON_BOUNDED_SIDE);
  EXPECT_EQ(on_cube(P(0.5, 0.5, 1.0 + 1e-12)), CGAL::ON_UNBOUNDED_SIDE);
  EXPECT_EQ(on_cube(P(0.5, 0.5, 1.0 - 1e-12)), CGAL::ON_BOUNDED_SIDE);

  const Surface_mesh_3& s = surface("sphere.off");
  const AABB_inside_oracle_3<Surface_mesh_3> oracle(s);
  for(auto v : vertices(s))
    EXPECT_EQ(oracle(s.point(v)), CGAL::ON_BOUNDARY);
  EXPECT_NEAR(oracle.volume(), CGAL::Polygon_mesh_processing::volume(s), 1e-12);
}
