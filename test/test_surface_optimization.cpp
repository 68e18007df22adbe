// Butterfly subdivision (uniform and adaptive) and the §3.2 surface
// optimization to the granularity.
#include <RevisedDelaunay/butterfly_subdivision.h>
#include <RevisedDelaunay/optimize_surface_3.h>
#include <RevisedDelaunay/read_surface.h>

#include "test_support.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/generators.h>
#include <CGAL/boost/graph/helpers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace RevisedDelaunay;
namespace PMP = CGAL::Polygon_mesh_processing;
using Mesh = Surface_mesh_3;
using Point = Surface_kernel::Point_3;
using Vertex = Mesh::Vertex_index;

std::string data(const char* name) { return std::string(RD_DATA_DIR) + "/meshes/" + name; }

std::vector<Point> points_of(const Mesh& m)
{
  std::vector<Point> p;
  for(Vertex v : m.vertices())
    p.push_back(m.point(v));
  return p;
}

/// Closed, valid, outward, no self-intersection (exact predicates).
void expect_sound(const Mesh& m)
{
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m));
  EXPECT_TRUE(CGAL::is_triangle_mesh(m));
  EXPECT_TRUE(CGAL::is_closed(m));
  EXPECT_FALSE(PMP::does_self_intersect(m));
  EXPECT_TRUE(PMP::is_outward_oriented(m));
}

/// The first `old.size()` vertices keep their positions bit for bit.
void expect_input_vertices_kept(const std::vector<Point>& old, const Mesh& m)
{
  ASSERT_GE(m.number_of_vertices(), old.size());
  for(std::size_t i = 0; i < old.size(); ++i)
  {
    const Point& p = m.point(Vertex(Mesh::size_type(i)));
    ASSERT_TRUE(p.x() == old[i].x() && p.y() == old[i].y() && p.z() == old[i].z()) << "vertex " << i;
  }
}

/// The vertex inserted on old edge (a, b): the new vertex adjacent to both.
Point new_point_on(const Mesh& m, std::size_t old_vertices, Vertex a, Vertex b)
{
  std::set<Vertex> na;
  for(Vertex v : CGAL::vertices_around_target(m.halfedge(a), m))
    if(std::size_t(v) >= old_vertices)
      na.insert(v);
  std::vector<Vertex> common;
  for(Vertex v : CGAL::vertices_around_target(m.halfedge(b), m))
    if(na.count(v))
      common.push_back(v);
  EXPECT_EQ(common.size(), 1u);
  return common.empty() ? Point(CGAL::ORIGIN) : m.point(common.front());
}

Mesh octahedron()
{
  Mesh m;
  const Vertex px = m.add_vertex(Point(1, 0, 0)), nx = m.add_vertex(Point(-1, 0, 0)),
               py = m.add_vertex(Point(0, 1, 0)), ny = m.add_vertex(Point(0, -1, 0)),
               pz = m.add_vertex(Point(0, 0, 1)), nz = m.add_vertex(Point(0, 0, -1));
  // Counterclockwise seen from outside.
  m.add_face(px, py, pz);
  m.add_face(py, nx, pz);
  m.add_face(nx, ny, pz);
  m.add_face(ny, px, pz);
  m.add_face(py, px, nz);
  m.add_face(nx, py, nz);
  m.add_face(ny, nx, nz);
  m.add_face(px, ny, nz);
  return m;
}

/*!
 * A closed box whose top (z = 0) is the regular grid of integer points
 * (i, j), 0 <= i, j <= n, cut along the (1, 1) diagonals: every inner top
 * vertex has valence 6. The bottom is at z = -depth. `grid[i][j]` is the top vertex.
 */
Mesh grid_box(int n, std::vector<std::vector<Vertex>>& grid, int depth)
{
  Mesh m;
  grid.assign(n + 1, std::vector<Vertex>(n + 1));
  std::vector<std::vector<Vertex>> low(n + 1, std::vector<Vertex>(n + 1));
  for(int i = 0; i <= n; ++i)
    for(int j = 0; j <= n; ++j)
    {
      grid[i][j] = m.add_vertex(Point(i, j, 0));
      low[i][j] = m.add_vertex(Point(i, j, -depth));
    }
  for(int i = 0; i < n; ++i)
    for(int j = 0; j < n; ++j)
    {
      m.add_face(grid[i][j], grid[i + 1][j], grid[i + 1][j + 1]);
      m.add_face(grid[i][j], grid[i + 1][j + 1], grid[i][j + 1]);
      m.add_face(low[i][j], low[i + 1][j + 1], low[i + 1][j]);
      m.add_face(low[i][j], low[i][j + 1], low[i + 1][j + 1]);
    }
  // Walls: the top's border ring counterclockwise, each step a quad down.
  std::vector<std::pair<int, int>> ring;
  for(int i = 0; i < n; ++i) ring.push_back({i, 0});
  for(int j = 0; j < n; ++j) ring.push_back({n, j});
  for(int i = n; i > 0; --i) ring.push_back({i, n});
  for(int j = n; j > 0; --j) ring.push_back({0, j});
  for(std::size_t k = 0; k < ring.size(); ++k)
  {
    const auto [i0, j0] = ring[k];
    const auto [i1, j1] = ring[(k + 1) % ring.size()];
    m.add_face(grid[i1][j1], grid[i0][j0], low[i0][j0]);
    m.add_face(grid[i1][j1], low[i0][j0], low[i1][j1]);
  }
  return m;
}

// ---------------------------------------------------------------------------
// butterfly_subdivision

TEST(Butterfly, OctahedronValence4Stencil)
{
  Mesh m = octahedron();
  const std::vector<Point> old = points_of(m);
  butterfly_subdivision(m);
  EXPECT_EQ(m.number_of_faces(), 32u);
  EXPECT_EQ(m.number_of_vertices(), 18u);
  expect_input_vertices_kept(old, m);
  expect_sound(m);
  // Both endpoints have valence 4: each stencil is 3/4 v + 3/8 w - 1/8 (the
  // neighbour of v opposite to w) = 3/4 v + 1/2 w here; the average is
  // 5/8 (e_x + e_y). Dyadic, so exact.
  const Point p = new_point_on(m, 6, Vertex(0), Vertex(2));
  EXPECT_EQ(p, Point(0.625, 0.625, 0));
}

TEST(Butterfly, IcosahedronValence5Stencil)
{
  Mesh m;
  CGAL::make_icosahedron(m, Point(0, 0, 0), 1.0);
  ASSERT_TRUE(PMP::is_outward_oriented(m));
  const std::vector<Point> old = points_of(m);
  // Hand-computed expectation for every edge: average of the two valence-5
  // stencils; around v, the other endpoint w has s0, the two common
  // neighbours of v and w have s1 = s4, the two others s2 = s3.
  const double pi = std::acos(-1.0);
  auto s = [&](int j) { return (0.25 + std::cos(2 * pi * j / 5) + 0.5 * std::cos(4 * pi * j / 5)) / 5; };
  // (Surface_mesh: halfedge(v) points to v, so its source is a neighbour.)
  const double edge2 = CGAL::squared_distance(old[0], old[m.source(m.halfedge(Vertex(0)))]);
  ASSERT_GT(edge2, 0.5);
  auto adjacent = [&](std::size_t a, std::size_t b) {
    return std::abs(CGAL::squared_distance(old[a], old[b]) - edge2) < 1e-9;
  };
  std::map<std::pair<std::size_t, std::size_t>, std::array<double, 3>> expected;
  for(auto e : m.edges())
  {
    const std::size_t a = m.vertex(e, 0), b = m.vertex(e, 1);
    std::array<double, 3> q = {0, 0, 0};
    for(auto [v, w] : {std::pair(a, b), std::pair(b, a)})
      for(std::size_t u = 0; u < old.size(); ++u)
      {
        double weight = 0;
        if(u == v) weight = 0.75;
        else if(u == w) weight = s(0);
        else if(adjacent(v, u)) weight = adjacent(w, u) ? s(1) : s(2);
        for(int c = 0; c < 3; ++c)
          q[c] += 0.5 * weight * old[u][c];
      }
    expected[{a, b}] = q;
  }
  butterfly_subdivision(m);
  EXPECT_EQ(m.number_of_faces(), 80u);
  expect_input_vertices_kept(old, m);
  expect_sound(m);
  for(const auto& [ab, q] : expected)
  {
    const Point p = new_point_on(m, old.size(), Vertex(Mesh::size_type(ab.first)), Vertex(Mesh::size_type(ab.second)));
    for(int c = 0; c < 3; ++c)
      EXPECT_NEAR(p[c], q[c], 1e-12) << "edge " << ab.first << "-" << ab.second;
  }
  // Two more rounds: x4 each.
  butterfly_subdivision(m, CGAL::parameters::number_of_iterations(2));
  EXPECT_EQ(m.number_of_faces(), 80u * 16u);
  expect_input_vertices_kept(old, m);
  expect_sound(m);
}

TEST(Butterfly, RegularStencilOnFlatGrid)
{
  const int n = 8;
  std::vector<std::vector<Vertex>> g;
  Mesh flat = grid_box(n, g, n);
  ASSERT_TRUE(CGAL::is_closed(flat));
  ASSERT_TRUE(PMP::is_outward_oriented(flat));
  const std::size_t nv = flat.number_of_vertices();
  Mesh m = flat;
  butterfly_subdivision(m);
  // Deep inside the top (all stencil points on the plane z = 0) the
  // 10-point stencil reproduces the plane and, on a regular grid, the midpoint.
  std::size_t checked = 0;
  for(auto e : flat.edges())
  {
    const Vertex a = flat.vertex(e, 0), b = flat.vertex(e, 1);
    const Point& pa = flat.point(a);
    const Point& pb = flat.point(b);
    auto deep = [&](const Point& p) { return p.z() == 0 && p.x() >= 2 && p.x() <= n - 2 && p.y() >= 2 && p.y() <= n - 2; };
    if(!deep(pa) || !deep(pb))
      continue;
    EXPECT_EQ(new_point_on(m, nv, a, b), CGAL::midpoint(pa, pb));
    ++checked;
  }
  EXPECT_GT(checked, 20u);

  expect_sound(m);

  // Lift the top vertex (4, 4) by 1: weights 1/2 (endpoint), 1/8 (opposite
  // vertex) and -1/16 (wing) show up exactly in the z of the new points.
  Mesh lifted = flat;
  lifted.point(g[4][4]) = Point(4, 4, 1);
  butterfly_subdivision(lifted);
  EXPECT_EQ(new_point_on(lifted, nv, g[4][4], g[5][4]), Point(4.5, 4, 0.5));      // endpoint
  EXPECT_EQ(new_point_on(lifted, nv, g[3][3], g[4][3]), Point(3.5, 3, 0.125));    // opposite vertex of (3,3)-(4,3)
  EXPECT_EQ(new_point_on(lifted, nv, g[2][3], g[3][3]), Point(2.5, 3, -0.0625));  // wing of (2,3)-(3,3)
  EXPECT_EQ(new_point_on(lifted, nv, g[6][2], g[6][3]), Point(6, 2.5, 0));        // outside the stencil
  expect_sound(lifted);
}

TEST(Butterfly, SphereIsApproximatedBetterThanMidpoints)
{
  Mesh m = rd_test::read_surface(data("sphere.off"));
  const std::vector<Point> old = points_of(m);
  ASSERT_EQ(old.size(), 162u);
  // Centre and radius of the input's vertices (all on one sphere).
  double c[3] = {0, 0, 0};
  for(const Point& p : old)
    for(int k = 0; k < 3; ++k)
      c[k] += p[k] / double(old.size());
  const Point centre(c[0], c[1], c[2]);
  double radius = 0;
  for(const Point& p : old)
    radius += std::sqrt(CGAL::squared_distance(p, centre)) / double(old.size());
  auto deviation = [&](const Point& p) { return std::abs(std::sqrt(CGAL::squared_distance(p, centre)) - radius) / radius; };
  double input_dev = 0, midpoint_dev = 0;
  for(const Point& p : old)
    input_dev = std::max(input_dev, deviation(p));
  for(auto e : m.edges())
    midpoint_dev = std::max(midpoint_dev, deviation(CGAL::midpoint(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1)))));

  butterfly_subdivision(m);
  EXPECT_EQ(m.number_of_faces(), 1280u);
  expect_input_vertices_kept(old, m);
  expect_sound(m);
  double butterfly_dev = 0;
  for(Vertex v : m.vertices())
    if(std::size_t(v) >= old.size())
      butterfly_dev = std::max(butterfly_dev, deviation(m.point(v)));
  // Measured: input 5.0e-5 (rounded OFF coordinates), midpoints 1.34e-2, butterfly 2.3e-3.
  EXPECT_LT(input_dev, 1e-4);
  EXPECT_GT(midpoint_dev, 5e-3);
  EXPECT_LT(butterfly_dev, 0.2 * midpoint_dev) << "butterfly " << butterfly_dev << " midpoint " << midpoint_dev;
  std::cout << "sphere.off max radial deviation: input " << input_dev << ", midpoints " << midpoint_dev
            << ", butterfly " << butterfly_dev << "\n";
  RecordProperty("midpoint_max_radial_deviation", std::to_string(midpoint_dev));
  RecordProperty("butterfly_max_radial_deviation", std::to_string(butterfly_dev));
}

TEST(Butterfly, Deterministic)
{
  const Mesh input = rd_test::read_surface(data("sphere.off"));
  Mesh a = input, b = input;
  butterfly_subdivision(a, CGAL::parameters::number_of_iterations(2));
  butterfly_subdivision(b, CGAL::parameters::number_of_iterations(2));
  ASSERT_EQ(points_of(a), points_of(b));
  auto faces_of = [](const Mesh& m) {
    std::vector<std::size_t> f;
    for(auto face : m.faces())
      for(Vertex v : CGAL::vertices_around_face(m.halfedge(face), m))
        f.push_back(v);
    return f;
  };
  EXPECT_EQ(faces_of(a), faces_of(b));
}

TEST(Butterfly, AdaptiveIsConformingWithButterflyPoints)
{
  const Mesh input = rd_test::read_surface(data("sphere.off"));
  Mesh uniform = input;
  butterfly_subdivision(uniform);
  std::set<std::tuple<double, double, double>> butterfly_points;
  for(Vertex v : uniform.vertices())
    butterfly_points.insert({uniform.point(v).x(), uniform.point(v).y(), uniform.point(v).z()});

  // Select faces in one half-space: a band of green/red faces forms at its border.
  Mesh m = input;
  std::vector<Mesh::Face_index> selected;
  for(auto f : m.faces())
    if(m.point(m.target(m.halfedge(f))).z() > 0.3)
      selected.push_back(f);
  ASSERT_FALSE(selected.empty());
  ASSERT_LT(selected.size(), m.number_of_faces() / 2);
  const std::size_t split = butterfly_subdivision_selected(m, selected);
  EXPECT_EQ(m.number_of_vertices(), input.number_of_vertices() + split);
  // Euler on a sphere: F = 2V - 4.
  EXPECT_EQ(m.number_of_faces(), 2 * m.number_of_vertices() - 4);
  EXPECT_GT(m.number_of_faces(), input.number_of_faces() + 3 * selected.size() - 1);
  EXPECT_LT(m.number_of_faces(), uniform.number_of_faces());
  expect_input_vertices_kept(points_of(input), m);
  expect_sound(m);
  for(Vertex v : m.vertices())
    EXPECT_TRUE(butterfly_points.count({m.point(v).x(), m.point(v).y(), m.point(v).z()})) << "vertex " << v;
}

TEST(Butterfly, RefusesOpenMeshes)
{
  Mesh m = octahedron();
  CGAL::Euler::remove_face(m.halfedge(*m.faces().begin()), m);
  try
  {
    butterfly_subdivision(m);
    FAIL() << "an open mesh was accepted";
  }
  catch(const Input_error& e)
  {
    EXPECT_EQ(e.kind(), Input_error_kind::not_closed);
  }
}

// ---------------------------------------------------------------------------
// optimize_surface_3

TEST(OptimizeSurface, ModeStringsAndSpacing)
{
  for(const char* s : {"none", "refine", "simplify", "auto", "remesh"})
    EXPECT_EQ(to_string(surface_mode_from_string(s)), s);
  EXPECT_THROW(surface_mode_from_string("smooth"), Input_error);
  const Mesh sphere = rd_test::read_surface(data("sphere.off"));
  const CGAL::Bbox_3 bb = PMP::bbox(sphere);
  const double longest = std::max({bb.xmax() - bb.xmin(), bb.ymax() - bb.ymin(), bb.zmax() - bb.zmin()});
  EXPECT_DOUBLE_EQ(granularity_spacing(sphere, 20), longest / 20);
  EXPECT_THROW(granularity_spacing(sphere, 0), Input_error);
  Surface_optimization_options o;
  o.mode = Surface_mode::refine;
  EXPECT_THROW(optimize_surface_3(sphere, o), Input_error); // no target
}

TEST(OptimizeSurface, NoneIsIdentity)
{
  const Mesh input = rd_test::read_surface(data("femur.off"));
  Surface_optimization_options o;
  o.mode = Surface_mode::none;
  Surface_optimization_report r;
  const Mesh out = optimize_surface_3(input, o, &r);
  EXPECT_EQ(r.applied, "none");
  EXPECT_EQ(points_of(out), points_of(input));
  EXPECT_EQ(out.number_of_faces(), input.number_of_faces());
  EXPECT_EQ(r.input_faces, r.output_faces);
  EXPECT_EQ(r.input_mean_edge, r.output_mean_edge);
}

TEST(OptimizeSurface, RefineSphereBelowTarget)
{
  const Mesh input = rd_test::read_surface(data("sphere.off"));
  Surface_optimization_options o;
  o.mode = Surface_mode::refine;
  o.target_edge_length = 0.04; // input mean edge 0.15
  Surface_optimization_report r;
  const Mesh out = optimize_surface_3(input, o, &r);
  EXPECT_EQ(r.applied.rfind("refine (", 0), 0u) << r.applied;
  EXPECT_LT(r.output_mean_edge, o.target_edge_length);
  EXPECT_GT(r.input_mean_edge, o.target_edge_length);
  EXPECT_EQ(r.output_faces, out.number_of_faces());
  expect_input_vertices_kept(points_of(input), out);
  expect_sound(out);
  double longest = 0;
  for(auto e : out.edges())
    longest = std::max(longest, std::sqrt(CGAL::squared_distance(out.point(out.vertex(e, 0)), out.point(out.vertex(e, 1)))));
  EXPECT_LE(longest, o.target_edge_length);
}

TEST(OptimizeSurface, RefineRepairsButterflyOvershoot)
{
  // A thin slab with a spike: one plain butterfly round folds the surface.
  std::vector<std::vector<Vertex>> g;
  Mesh input = grid_box(8, g, 1);
  input.point(g[4][4]) = Point(4, 4, 16);
  ASSERT_FALSE(PMP::does_self_intersect(input));
  Mesh plain = input;
  butterfly_subdivision(plain);
  ASSERT_TRUE(PMP::does_self_intersect(plain));

  Surface_optimization_options o;
  o.mode = Surface_mode::refine;
  o.target_edge_length = 0.5;
  o.max_refine_rounds = 1;
  Surface_optimization_report r;
  const Mesh out = optimize_surface_3(input, o, &r);
  EXPECT_EQ(r.applied, "refine (1 butterfly round)");
  EXPECT_EQ(out.number_of_faces(), plain.number_of_faces());
  expect_input_vertices_kept(points_of(input), out);
  expect_sound(out);
  const bool told = std::any_of(r.notices.begin(), r.notices.end(), [](const std::string& n) {
    return n.find("moved toward their edge midpoints") != std::string::npos;
  });
  EXPECT_TRUE(told);
}

TEST(OptimizeSurface, SimplifyFemurKeepsItSound)
{
  const Mesh input = rd_test::read_surface(data("femur.off"));
  Surface_optimization_options o;
  o.mode = Surface_mode::simplify;
  o.target_edge_length = granularity_spacing(input, 10);
  Surface_optimization_report r;
  const Mesh out = optimize_surface_3(input, o, &r);
  EXPECT_EQ(r.applied.rfind("simplify (7798 -> ", 0), 0u) << r.applied;
  EXPECT_LT(out.number_of_faces(), input.number_of_faces() / 4);
  EXPECT_EQ(r.output_faces, out.number_of_faces());
  EXPECT_GT(r.output_mean_edge, 2 * r.input_mean_edge);
  expect_sound(out);
  const double v0 = PMP::volume(input), v1 = PMP::volume(out);
  EXPECT_NEAR(v1 / v0, 1.0, 0.02);
}

TEST(OptimizeSurface, RemeshFemurRemovesItsCapsAndStaysSound)
{
  // Femur has 115 triangles with an angle over 150 degrees, up to 178.6;
  // after the isotropic remeshing and the cap flips at most 2 are left, none
  // over 160, and the surface is sound with nearly the same volume (shorter
  // edges are retried where the thin parts fold).
  const Mesh input = rd_test::read_surface(data("femur.off"));
  Surface_optimization_options o;
  o.mode = Surface_mode::remesh;
  o.target_edge_length = granularity_spacing(input, 20);
  Surface_optimization_report r;
  const Mesh out = optimize_surface_3(input, o, &r);
  EXPECT_EQ(r.applied.rfind("remesh (7798 -> ", 0), 0u) << r.applied;
  expect_sound(out);
  const double v0 = PMP::volume(input), v1 = PMP::volume(out);
  EXPECT_NEAR(v1 / v0, 1.0, o.max_volume_change);
  auto caps = [](const Mesh& tm, double& largest) {
    std::size_t n = 0;
    largest = 0;
    for(auto f : tm.faces())
    {
      const double a = internal::largest_angle(tm, f);
      n += a > 150;
      largest = std::max(largest, a);
    }
    return n;
  };
  double largest_in = 0, largest_out = 0;
  EXPECT_EQ(caps(input, largest_in), 115u);
  EXPECT_NEAR(largest_in, 178.6, 0.1);
  EXPECT_LE(caps(out, largest_out), 2u);
  EXPECT_LT(largest_out, 160.0);
  o.remesh_ratio = 0;
  EXPECT_THROW(optimize_surface_3(input, o), Input_error);
}

TEST(OptimizeSurface, AutoFollowsTheDocumentedRule)
{
  // doc/surface_optimization.md: median edge / h, refine above 1.25,
  // simplify below 0.25. This test prints the table quoted there.
  struct Case
  {
    const char* file;
    std::array<const char*, 3> applied; // at g = 10, 20, 40
  };
  const Case cases[] = {{"sphere.off", {"refine", "refine", "refine"}},
                        {"ellipsoid.off", {"none", "refine", "refine"}},
                        {"blobby.off", {"simplify", "none", "none"}},
                        {"elephant.off", {"simplify", "none", "none"}},
                        {"femur.off", {"simplify", "simplify", "none"}}};
  const int granularities[] = {10, 20, 40};
  for(const Case& c : cases)
  {
    const Mesh input = rd_test::read_surface(data(c.file));
    const double v0 = PMP::volume(input);
    for(int k = 0; k < 3; ++k)
    {
      const int g = granularities[k];
      const std::string expected = c.applied[k];
      Surface_optimization_options o;
      o.target_edge_length = granularity_spacing(input, g);
      Surface_optimization_report r;
      const Mesh out = optimize_surface_3(input, o, &r);
      const double h = o.target_edge_length;
      std::cout << c.file << " g=" << g << " h=" << h << " median/h " << r.input_median_edge / h << " -> "
                << r.applied << ", faces " << r.input_faces << " -> " << r.output_faces << ", median/h "
                << r.output_median_edge / h << ", volume change " << 100 * (PMP::volume(out) / v0 - 1) << "%, "
                << r.seconds << " s\n";
      for(const std::string& n : r.notices)
        if(n.rfind("auto:", 0) != 0)
          std::cout << "    " << n << "\n";
      EXPECT_EQ(r.applied.substr(0, expected.size()), expected) << c.file << " g=" << g << ": " << r.applied;
      EXPECT_EQ(r.requested, Surface_mode::automatic);
      ASSERT_FALSE(r.notices.empty());
      EXPECT_EQ(r.notices.front().rfind("auto:", 0), 0u);
      expect_sound(out);
      if(expected != "none")
      {
        // The result's median edge lands inside the band [0.25 h, 1.25 h].
        EXPECT_GT(r.output_median_edge, o.dense_ratio * h) << c.file << " g=" << g;
        EXPECT_LT(r.output_median_edge, o.sparse_ratio * h) << c.file << " g=" << g;
      }
      if(expected == "simplify")
      {
        EXPECT_NEAR(PMP::volume(out) / v0, 1.0, o.max_volume_change) << c.file << " g=" << g;
      }
    }
  }
}

} // namespace
