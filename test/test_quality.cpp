// Tests of the quality report: per-tet measures, exact validity checks,
// boundary manifoldness, Hausdorff sampling, preservation, volume, printing.
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/internal/space_disassembling/cube_split.h>
#include <RevisedDelaunay/internal/quality/hausdorff.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>
#include <RevisedDelaunay/internal/quality/validation.h>

#include "../examples/cli_report.h"

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <ctime>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = Tetrahedral_mesh_3<K>;
using P = K::Point_3;

const double pi = 3.14159265358979323846;
double deg(double rad) { return rad * 180 / pi; }

Mesh make_mesh(std::vector<P> points, std::vector<Mesh::Cell> cells)
{
  Mesh m;
  m.points = std::move(points);
  m.cells = std::move(cells);
  m.input_vertex.assign(m.points.size(), no_index);
  m.update_adjacency();
  return m;
}

// Unit cubes at the given integer positions, split into five tets with the
// parity alternation of the library, sharing vertices (and an offset).
Mesh cubes(const std::vector<std::array<int, 3>>& at)
{
  Mesh m;
  std::map<std::array<int, 3>, Index> index;
  for(const auto& c : at)
  {
    const bool odd = ((c[0] + c[1] + c[2]) & 1) != 0;
    std::array<Index, 8> corner;
    for(int k = 0; k < 8; ++k)
    {
      const std::array<int, 3> g{c[0] + internal::cube_corner_offset(k, 0), c[1] + internal::cube_corner_offset(k, 1),
                                 c[2] + internal::cube_corner_offset(k, 2)};
      auto it = index.find(g);
      if(it == index.end())
      {
        it = index.emplace(g, Index(m.points.size())).first;
        m.points.emplace_back(g[0], g[1], g[2]);
      }
      corner[k] = it->second;
    }
    for(const auto& t : internal::cube_five_tets(odd))
      m.cells.push_back({corner[t[0]], corner[t[1]], corner[t[2]], corner[t[3]]});
  }
  m.input_vertex.assign(m.points.size(), no_index);
  m.update_adjacency();
  return m;
}

Mesh block(int nx, int ny, int nz)
{
  std::vector<std::array<int, 3>> at;
  for(int i = 0; i < nx; ++i)
    for(int j = 0; j < ny; ++j)
      for(int k = 0; k < nz; ++k)
        at.push_back({i, j, k});
  return cubes(at);
}

// The boundary of a mesh as a Surface_mesh (vertices in mesh order).
Surface_mesh_3 boundary_surface(const Mesh& m)
{
  Surface_mesh_3 s;
  std::vector<Surface_mesh_3::Vertex_index> v(m.points.size());
  for(std::size_t i = 0; i < m.points.size(); ++i)
    v[i] = s.add_vertex(m.points[i]);
  for(const Boundary_facet& f : m.boundary)
    s.add_face(v[f.vertices[0]], v[f.vertices[1]], v[f.vertices[2]]);
  return s;
}

std::array<P, 4> regular_tet()
{
  return {P(1, 1, 1), P(1, -1, -1), P(-1, 1, -1), P(-1, -1, 1)};
}

// ---------------------------------------------------------------------------
// Per-tet measures
// ---------------------------------------------------------------------------

TEST(QualityMeasures, RegularTet)
{
  const auto t = regular_tet();
  ASSERT_EQ(CGAL::orientation(t[0], t[1], t[2], t[3]), CGAL::NEGATIVE); // so measures must be unsigned
  const internal::Tet_measures m = internal::tet_measures(t[0], t[1], t[2], t[3]);
  EXPECT_NEAR(m.radius_ratio, 1.0, 1e-12);
  EXPECT_NEAR(m.radius_edge_ratio, std::sqrt(6.0) / 4, 1e-12);
  EXPECT_NEAR(m.edge_sd_ratio, 0.0, 1e-12);
  for(double a : m.dihedral)
    EXPECT_NEAR(a, std::acos(1.0 / 3), 1e-12);
  EXPECT_NEAR(std::abs(m.volume), 8.0 / 3, 1e-12); // the cube [-1,1]^3 minus four corners of 4/3
}

TEST(QualityMeasures, CubeSplitTets)
{
  // Corner tets: three right angles along the axis edges, acos(1/sqrt3) along
  // the face diagonals; central tet: regular.
  const P c[8] = {P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(1, 1, 0), P(0, 0, 1), P(1, 0, 1), P(0, 1, 1), P(1, 1, 1)};
  for(bool odd : {false, true})
  {
    const auto tets = internal::cube_five_tets(odd);
    const auto central = internal::tet_measures(c[tets[0][0]], c[tets[0][1]], c[tets[0][2]], c[tets[0][3]]);
    EXPECT_NEAR(central.radius_ratio, 1.0, 1e-12);
    EXPECT_NEAR(central.volume, 1.0 / 3, 1e-15);
    for(int t = 1; t < 5; ++t)
    {
      const auto m = internal::tet_measures(c[tets[t][0]], c[tets[t][1]], c[tets[t][2]], c[tets[t][3]]);
      EXPECT_NEAR(m.volume, 1.0 / 6, 1e-15);
      int right = 0, diag = 0;
      for(double a : m.dihedral)
      {
        right += std::abs(a - pi / 2) < 1e-12;
        diag += std::abs(a - std::acos(1 / std::sqrt(3.0))) < 1e-12;
      }
      EXPECT_EQ(right, 3);
      EXPECT_EQ(diag, 3);
      EXPECT_NEAR(m.edge_sd_ratio, 3 - 2 * std::sqrt(2.0), 1e-12);
      EXPECT_FALSE(internal::is_edge_sd_sliver(m, Quality_options().sliver_edge_sd_threshold));
    }
  }
}

TEST(QualityMeasures, SliverCriteria)
{
  // Four nearly co-circular points: a sliver by its angles...
  const double eps = 1e-3;
  const auto s = internal::tet_measures(P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(1, 1, eps));
  EXPECT_LT(deg(s.min_dihedral), 1.0);
  EXPECT_GT(deg(s.max_dihedral), 179.0);
  EXPECT_LT(s.radius_ratio, 1e-2);
  // ...but not by the paper's edge-length SD: its edges are 1,1,1,1,~sqrt2,~sqrt2
  // and score ~3-2sqrt2, exactly like the harmless cube-split corner tet.
  EXPECT_NEAR(s.edge_sd_ratio, 3 - 2 * std::sqrt(2.0), 1e-5);
  // A wedge and a needle are flagged by the default A0.
  const double A0 = Quality_options().sliver_edge_sd_threshold;
  const auto wedge = internal::tet_measures(P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0, 1, 0.1));
  EXPECT_GT(wedge.edge_sd_ratio, A0);
  const auto needle = internal::tet_measures(P(0, 0, 0), P(0.1, 0, 0), P(0.05, 0.0866, 0), P(0.05, 0.0289, 1));
  EXPECT_GT(needle.edge_sd_ratio, A0);
  EXPECT_TRUE(internal::is_edge_sd_sliver(needle, A0));
  // Flat: ratio 0, radius-edge infinite.
  const auto flat = internal::tet_measures(P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(1, 1, 0));
  EXPECT_EQ(flat.radius_ratio, 0.0);
  EXPECT_TRUE(std::isinf(flat.radius_edge_ratio));
}

TEST(Quality, SliverCountedInReport)
{
  const double eps = 1e-3;
  Mesh m = make_mesh({P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(1, 1, eps)}, {{0, 1, 2, 3}});
  if(CGAL::orientation(m.points[0], m.points[1], m.points[2], m.points[3]) != CGAL::POSITIVE)
  {
    std::swap(m.cells[0][0], m.cells[0][1]);
    m.update_adjacency();
  }
  const Quality_report r = compute_quality_3(m, nullptr);
  EXPECT_TRUE(r.validity.is_valid());
  EXPECT_EQ(r.output_tets, 1u);
  EXPECT_EQ(r.boundary_tets, 1u);
  EXPECT_EQ(r.interior_tets, 0u);
  EXPECT_EQ(r.slivers_min_dihedral_below_5, 1u);
  EXPECT_EQ(r.slivers_min_dihedral_below_10, 1u);
  EXPECT_EQ(r.slivers_edge_sd, 0u);
  EXPECT_EQ(r.dihedral_angles, 6u);
  EXPECT_GE(r.dihedral_below_5, 2u); // the two edges whose faces nearly fold flat
  EXPECT_GE(r.dihedral_above_170, 2u);
  EXPECT_LT(r.min_dihedral, 1.0);
  EXPECT_FALSE(r.input_available);
  EXPECT_TRUE(std::isnan(r.hausdorff_distance));
  EXPECT_TRUE(std::isnan(r.volume_error));
  EXPECT_NEAR(r.mesh_volume, eps / 6, 1e-15);
  // Lowering A0 below 3-2sqrt2 flags it.
  Quality_options strict;
  strict.sliver_edge_sd_threshold = 0.15;
  EXPECT_EQ(compute_quality_3(m, nullptr, strict).slivers_edge_sd, 1u);
}

// ---------------------------------------------------------------------------
// Validity
// ---------------------------------------------------------------------------

TEST(Validity, FlatAndInvertedExactly)
{
  // Exactly coplanar points of the plane z = x + y (dyadic coordinates).
  std::vector<P> pts = {P(0.5, 0.25, 0.75), P(0.125, 0.5, 0.625), P(1, 2, 3), P(3, 1, 4)};
  Mesh flat = make_mesh(pts, {{0, 1, 2, 3}});
  Mesh_validity v = check_validity(flat);
  EXPECT_EQ(v.flat_cells, 1u);
  EXPECT_EQ(v.inverted_cells, 0u);
  EXPECT_FALSE(v.is_valid());

  // Lifted by one ulp-ish amount: no longer flat, and orientation is decided.
  pts[3] = P(3, 1, 4 + std::ldexp(1.0, -40));
  Mesh lifted = make_mesh(pts, {{0, 1, 2, 3}});
  const CGAL::Orientation o = CGAL::orientation(pts[0], pts[1], pts[2], pts[3]);
  ASSERT_NE(o, CGAL::COPLANAR);
  v = check_validity(lifted);
  EXPECT_EQ(v.flat_cells, 0u);
  EXPECT_EQ(v.inverted_cells, o == CGAL::NEGATIVE ? 1u : 0u);

  // A regular tet in negative order, and the same fixed.
  const auto t = regular_tet();
  Mesh inv = make_mesh({t[0], t[1], t[2], t[3]}, {{0, 1, 2, 3}});
  v = check_validity(inv);
  EXPECT_EQ(v.inverted_cells, 1u);
  EXPECT_FALSE(v.is_valid());
  Mesh ok = make_mesh({t[0], t[1], t[2], t[3]}, {{1, 0, 2, 3}});
  v = check_validity(ok);
  EXPECT_EQ(v.inverted_cells, 0u);
  EXPECT_TRUE(v.is_valid());
  EXPECT_TRUE(v.boundary_is_closed_manifold());
  EXPECT_EQ(v.boundary_facets, 4u);
  EXPECT_EQ(v.boundary_edges, 6u);
  EXPECT_EQ(v.boundary_vertices, 4u);
}

TEST(Validity, NonConformingAndFoldedFacets)
{
  // Base triangle 0,1,2 in z=0; apexes above (3, 5) and below (4).
  std::vector<P> pts = {P(0, 0, 0), P(4, 0, 0), P(0, 4, 0), P(1, 1, 1), P(1, 1, -1), P(1, 1, 2)};
  auto positive = [&](Mesh::Cell c) {
    if(CGAL::orientation(pts[c[0]], pts[c[1]], pts[c[2]], pts[c[3]]) == CGAL::NEGATIVE)
      std::swap(c[0], c[1]);
    return c;
  };
  // Above and below: a valid two-tet mesh.
  Mesh two = make_mesh(pts, {positive({0, 1, 2, 3}), positive({0, 1, 2, 4})});
  Mesh_validity v = check_validity(two);
  EXPECT_TRUE(v.is_valid());
  EXPECT_EQ(v.unused_vertices, 1u); // vertex 5
  EXPECT_FALSE(v.is_clean());
  EXPECT_EQ(v.boundary_facets, 6u);

  // Above and below, the lower one inverted: the facet looks folded to the
  // combinatorial check, and the boundary is inconsistently oriented along
  // the three base edges (the lower side facets face inward).
  Mesh::Cell lower = positive({0, 1, 2, 4});
  std::swap(lower[0], lower[1]);
  Mesh twisted = make_mesh(pts, {positive({0, 1, 2, 3}), lower});
  v = check_validity(twisted);
  EXPECT_EQ(v.inverted_cells, 1u);
  EXPECT_EQ(v.folded_facets, 1u);
  EXPECT_EQ(v.inconsistent_edges, 3u);
  EXPECT_EQ(v.non_manifold_edges, 0u);
  EXPECT_FALSE(v.boundary_is_closed_manifold());

  // Both above: the shared facet is folded (the cells overlap).
  Mesh folded = make_mesh(pts, {positive({0, 1, 2, 3}), positive({0, 1, 2, 5})});
  v = check_validity(folded);
  EXPECT_EQ(v.folded_facets, 1u);
  EXPECT_EQ(v.non_conforming_facets, 0u);
  EXPECT_FALSE(v.is_valid());

  // Three cells on one facet.
  Mesh three = make_mesh(pts, {positive({0, 1, 2, 3}), positive({0, 1, 2, 4}), positive({0, 1, 2, 5})});
  v = check_validity(three);
  EXPECT_EQ(v.non_conforming_facets, 1u);
  EXPECT_FALSE(v.is_valid());
  // The report sees the same.
  EXPECT_EQ(compute_quality_3(three, nullptr).validity.non_conforming_facets, 1u);
}

TEST(Validity, BadCellsAndStaleAdjacency)
{
  Mesh m = block(1, 1, 1);
  ASSERT_TRUE(check_validity(m).is_clean());
  // Drop a corner tet without updating the adjacency.
  Mesh stale = m;
  stale.cells.pop_back();
  Mesh_validity v = check_validity(stale);
  EXPECT_GT(v.stale_adjacency, 0u);
  EXPECT_FALSE(v.is_valid());
  stale.update_adjacency();
  v = check_validity(stale);
  EXPECT_EQ(v.stale_adjacency, 0u);
  EXPECT_TRUE(v.is_valid()); // a cube minus a corner is still a ball
  EXPECT_EQ(v.unused_vertices, 1u);

  Mesh bad = m;
  bad.cells.push_back({0, 1, 1, 2});
  bad.cells.push_back({0, 1, 2, 99});
  bad.update_adjacency();
  v = check_validity(bad);
  EXPECT_EQ(v.bad_cells, 2u);
  EXPECT_FALSE(v.is_valid());
}

TEST(Validity, BlockOfCubes)
{
  const Mesh m = block(2, 2, 2);
  ASSERT_EQ(m.cells.size(), 40u);
  ASSERT_EQ(m.points.size(), 27u);
  const Mesh_validity v = check_validity(m);
  EXPECT_TRUE(v.is_clean());
  EXPECT_TRUE(v.boundary_is_closed_manifold());
  EXPECT_EQ(v.boundary_facets, 48u); // 6 sides x 4 squares x 2 triangles
  EXPECT_EQ(v.boundary_vertices, 26u);
  EXPECT_EQ(v.boundary_edges, 72u); // Euler: 26 - 72 + 48 = 2

  const Quality_report r = compute_quality_3(m, nullptr);
  EXPECT_EQ(r.mesh_volume, 8.0); // exact: six-volumes are integers
  EXPECT_EQ(r.output_points, 27u);
  EXPECT_EQ(r.output_tets, 40u);
  // The 8 central tets, and the 8 corner tets cut at the block centre (odd
  // global parity), have no boundary facet.
  EXPECT_EQ(r.interior_tets, 16u);
  EXPECT_EQ(r.boundary_tets, 24u);
  // Only the block centre is off the boundary; the 8 tets at it are the rest.
  EXPECT_EQ(r.tets_all_vertices_on_boundary, 32u);
  EXPECT_NEAR(r.min_dihedral, deg(std::acos(1 / std::sqrt(3.0))), 1e-9);
  EXPECT_NEAR(r.max_dihedral, 90.0, 1e-9);
  EXPECT_EQ(r.dihedral_below_20 + r.dihedral_above_160, 0u);
  EXPECT_EQ(r.slivers_edge_sd, 0u);
  EXPECT_EQ(r.slivers_min_dihedral_below_10, 0u);
  EXPECT_NEAR(r.max_edge_sd_ratio, 3 - 2 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.max_radius_edge_ratio, std::sqrt(3.0) / 2, 1e-12); // corner tet: R = sqrt3/2, shortest edge 1
  const double corner_rr = 3 * (3 - std::sqrt(3.0)) / 6 / (std::sqrt(3.0) / 2); // 3r/R, r = 1/(3+sqrt3)
  EXPECT_NEAR(r.min_radius_ratio, corner_rr, 1e-12);
  EXPECT_NEAR(r.mean_radius_ratio, (8 * 1.0 + 32 * corner_rr) / 40, 1e-12);
}

TEST(Validity, NonManifoldBoundary)
{
  // Two cubes sharing only an edge: that edge is in four boundary facets.
  const Mesh edge = cubes({{0, 0, 0}, {1, 1, 0}});
  Mesh_validity v = check_validity(edge);
  EXPECT_EQ(v.non_conforming_facets, 0u);
  EXPECT_EQ(v.inverted_cells + v.flat_cells + v.folded_facets, 0u);
  EXPECT_GE(v.non_manifold_edges, 1u);
  EXPECT_FALSE(v.boundary_is_closed_manifold());
  EXPECT_FALSE(v.is_valid());

  // Two cubes sharing only a vertex: every edge is fine, the vertex is not.
  const Mesh vertex = cubes({{0, 0, 0}, {1, 1, 1}});
  v = check_validity(vertex);
  EXPECT_EQ(v.non_manifold_edges, 0u);
  EXPECT_EQ(v.inconsistent_edges, 0u);
  EXPECT_EQ(v.non_manifold_vertices, 1u);
  EXPECT_FALSE(v.boundary_is_closed_manifold());
  EXPECT_FALSE(v.is_valid());

  // Sharing a face: one valid block.
  EXPECT_TRUE(check_validity(cubes({{0, 0, 0}, {1, 0, 0}})).is_clean());
}

// ---------------------------------------------------------------------------
// Hausdorff distance
// ---------------------------------------------------------------------------

std::vector<internal::Hausdorff_triangle> cube_soup(double lo, double hi)
{
  const Mesh m = block(1, 1, 1);
  std::vector<internal::Hausdorff_triangle> soup;
  auto map = [&](const P& p) { return P(lo + (hi - lo) * p.x(), lo + (hi - lo) * p.y(), lo + (hi - lo) * p.z()); };
  for(const Boundary_facet& f : m.boundary)
    soup.emplace_back(map(m.points[f.vertices[0]]), map(m.points[f.vertices[1]]), map(m.points[f.vertices[2]]));
  return soup;
}

TEST(Hausdorff, ScaledCubes)
{
  // Cube [0,1]^3 inside [-0.5,1.5]^3: every inner point is 0.5 from the outer
  // surface at most (face centres and corners alike); the outer corners are
  // sqrt(3)/2 from the inner cube.
  const auto inner = cube_soup(0, 1), outer = cube_soup(-0.5, 1.5);
  const internal::Hausdorff_result h = internal::approximate_hausdorff_distance(inner, outer);
  EXPECT_NEAR(h.a_to_b, 0.5, 1e-12);
  EXPECT_NEAR(h.b_to_a, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(h.distance, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_LE(h.samples_a, internal::Hausdorff_options().max_samples);
  EXPECT_GT(h.samples_a, 1000u); // the budget is used, not just the vertices
  EXPECT_LE(internal::approximate_hausdorff_distance(inner, inner).distance, 1e-12);
  EXPECT_TRUE(std::isnan(internal::approximate_hausdorff_distance(inner, {}).distance));
}

TEST(Hausdorff, MaximumInsideATriangle)
{
  // Triangle (0,0,0),(1,0,0),(0,1,0) against three vertical walls through its
  // edges: the farthest point is the incentre, at the inradius (2-sqrt2)/2,
  // which is not a sample point. The sampled value may fall short of it by
  // at most the sample spacing, and never exceed it.
  const std::vector<internal::Hausdorff_triangle> tri = {{P(0, 0, 0), P(1, 0, 0), P(0, 1, 0)}};
  const std::vector<internal::Hausdorff_triangle> walls = {
      {P(0, -5, -5), P(0, 5, -5), P(0, 0, 5)},
      {P(-5, 0, -5), P(5, 0, -5), P(0, 0, 5)},
      {P(6, -5, -5), P(-4, 5, -5), P(1, 0, 5)},
  };
  const double r = (2 - std::sqrt(2.0)) / 2;
  for(std::size_t budget : {100u, 5000u})
  {
    internal::Hausdorff_options o;
    o.max_samples = budget;
    const auto h = internal::approximate_hausdorff_distance(tri, walls, o);
    EXPECT_LE(h.samples_a, budget);
    EXPECT_LE(h.a_to_b, r + 1e-12);
    EXPECT_GE(h.a_to_b, r - h.spacing_a);
    EXPECT_GT(h.a_to_b, 0.2); // vertices and edge midpoints alone would give 0
  }
}

// ---------------------------------------------------------------------------
// Preservation and volume
// ---------------------------------------------------------------------------

TEST(Preservation, BlockAgainstItsBoundary)
{
  const Mesh m = block(2, 2, 2);
  const Surface_mesh_3 s = boundary_surface(m);
  // Tags are all no_index: preservation must come from positions alone.
  const Quality_report r = compute_quality_3(m, &s);
  EXPECT_TRUE(r.input_available);
  EXPECT_EQ(r.input_vertices, 27u); // the block centre is an isolated vertex of s
  EXPECT_EQ(r.input_vertices_preserved, 27u);
  EXPECT_EQ(r.input_facets, 48u);
  EXPECT_EQ(r.input_facets_preserved, 48u);
  EXPECT_EQ(r.vertex_preservation, 1.0);
  EXPECT_EQ(r.facet_preservation, 1.0);
  EXPECT_NEAR(r.input_volume, 8.0, 1e-12);
  EXPECT_NEAR(r.volume_error, 0.0, 1e-15);
  EXPECT_LE(r.hausdorff_distance, 1e-12);
  EXPECT_NEAR(r.input_bbox_diagonal, std::sqrt(12.0), 1e-12);
}

TEST(Preservation, CoarseInputAndTags)
{
  // Input: the cube [0,2]^3 with 12 triangles; the mesh is finer. All 8
  // corners are mesh vertices, but no input facet is a mesh facet.
  const Mesh coarse = block(1, 1, 1);
  Surface_mesh_3 s;
  std::vector<Surface_mesh_3::Vertex_index> v;
  for(const P& p : coarse.points)
    v.push_back(s.add_vertex(P(2 * p.x(), 2 * p.y(), 2 * p.z())));
  for(const Boundary_facet& f : coarse.boundary)
    s.add_face(v[f.vertices[0]], v[f.vertices[1]], v[f.vertices[2]]);

  Mesh m = block(2, 2, 2);
  Quality_report r = compute_quality_3(m, &s);
  EXPECT_EQ(r.input_vertices_preserved, 8u);
  EXPECT_EQ(r.input_facets, 12u);
  EXPECT_EQ(r.input_facets_preserved, 0u);
  EXPECT_NEAR(r.volume_error, 0.0, 1e-15);
  EXPECT_LE(r.hausdorff_distance, 1e-12); // same surface, other triangulation

  // Move the mesh's corner (0,0,0) inward: it is no longer found by position,
  // unless tagged; the surface moves by the displacement.
  Index origin = 0;
  while(!(m.points[origin] == P(0, 0, 0)))
    ++origin;
  m.points[origin] = P(0.25, 0.25, 0.25);
  r = compute_quality_3(m, &s);
  EXPECT_EQ(r.input_vertices_preserved, 7u);
  // The moved vertex (a sample) is 0.25 from the input; no input point is
  // farther from the dented boundary than the corner is from the moved vertex.
  EXPECT_GE(r.hausdorff_distance, 0.25 - 1e-12);
  EXPECT_LE(r.hausdorff_distance, std::sqrt(3 * 0.0625) + 1e-12);
  EXPECT_NEAR(r.hausdorff_over_diagonal, r.hausdorff_distance / std::sqrt(12.0), 1e-15);
  EXPECT_GT(r.volume_error, 0.0);
  m.input_vertex[origin] = 0; // input vertex 0 is (0,0,0) too
  ASSERT_TRUE(s.point(Surface_mesh_3::Vertex_index(0)) == P(0, 0, 0));
  r = compute_quality_3(m, &s);
  EXPECT_EQ(r.input_vertices_preserved, 8u);
}

// A tet mesh of a star-shaped surface: one tet per face, coned to a centre.
Mesh cone(const Surface_mesh_3& s, const P& centre)
{
  Mesh m;
  for(auto v : s.vertices())
    m.points.push_back(s.point(v));
  m.points.push_back(centre);
  const Index c = Index(m.points.size() - 1);
  for(auto f : s.faces())
  {
    std::vector<Index> t;
    for(auto v : CGAL::vertices_around_face(s.halfedge(f), s))
      t.push_back(Index(v.idx()));
    // outward_facet[3] = {0,2,1}: the face (a,b,c) is facet 3 of (a,c,b,centre).
    m.cells.push_back({t[0], t[2], t[1], c});
  }
  m.input_vertex.assign(m.points.size(), no_index);
  for(Index i = 0; i < c; ++i)
    m.input_vertex[i] = i;
  m.update_adjacency();
  return m;
}

TEST(Preservation, SphereSurface)
{
  Surface_mesh_3 s;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(RD_DATA_DIR "/meshes/sphere.off", s));
  ASSERT_TRUE(CGAL::is_triangle_mesh(s) && CGAL::is_closed(s));
  CGAL::Bbox_3 b;
  for(auto v : s.vertices())
    b += s.point(v).bbox();
  const Mesh m = cone(s, P((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2));
  const Quality_report r = compute_quality_3(m, &s);
  EXPECT_TRUE(r.validity.is_clean());
  EXPECT_EQ(r.output_tets, s.number_of_faces());
  EXPECT_EQ(r.interior_tets, 0u);
  EXPECT_EQ(r.vertex_preservation, 1.0);
  EXPECT_EQ(r.facet_preservation, 1.0);
  EXPECT_LE(r.hausdorff_over_diagonal, 1e-12);
  EXPECT_LT(r.volume_error, 1e-12);
  EXPECT_GT(r.input_volume, 0.0);
}

// ---------------------------------------------------------------------------
// Cost
// ---------------------------------------------------------------------------

TEST(Cost, HundredThousandTetsAndFemur)
{
  const Mesh m = block(20, 20, 50); // 100,000 tets
  ASSERT_EQ(m.cells.size(), 100000u);
  // CPU time, not wall time: the budget must hold on a loaded machine too.
  std::clock_t c0 = std::clock();
  const Quality_report r = compute_quality_3(m, nullptr);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  EXPECT_TRUE(r.validity.is_clean());
  EXPECT_EQ(r.mesh_volume, 20000.0);
  std::cout << "[ measure  ] quality of 100k tets: " << cpu << " s CPU, " << r.quality_seconds << " s wall"
            << std::endl;
  EXPECT_LT(cpu, 1.0);

  // The femur coned to its bbox centre is not a valid mesh (not star-shaped),
  // but it exercises the Hausdorff distance at full sample budget.
  Surface_mesh_3 femur;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(RD_DATA_DIR "/meshes/femur.off", femur));
  CGAL::Bbox_3 b;
  for(auto v : femur.vertices())
    b += femur.point(v).bbox();
  const Mesh f = cone(femur, P((b.xmin() + b.xmax()) / 2, (b.ymin() + b.ymax()) / 2, (b.zmin() + b.zmax()) / 2));
  c0 = std::clock();
  const Quality_report q = compute_quality_3(f, &femur);
  const double femur_cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  std::cout << "[ measure  ] quality of femur cone with Hausdorff: " << femur_cpu << " s CPU, " << q.quality_seconds
            << " s wall, sample spacing / diagonal " << q.hausdorff_sample_spacing / q.input_bbox_diagonal
            << std::endl;
  EXPECT_LT(femur_cpu, 1.0);
  EXPECT_LT(q.hausdorff_sample_spacing / q.input_bbox_diagonal, 0.01);
  EXPECT_EQ(q.facet_preservation, 1.0);
  EXPECT_LE(q.hausdorff_distance, 1e-9);
}

// The parallel parts (Hausdorff sampling, the boundary's crossing pairs)
// give the same figures on one thread as on all of them.
TEST(Threads, SameFiguresOnOneThreadAndAll)
{
  Surface_mesh_3 femur;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(RD_DATA_DIR "/meshes/femur.off", femur));
  const Mesh f = cone(femur, P(0.0, 0.0, 0.0));
  Surface_mesh_3 bigger = femur; // a Hausdorff distance to measure
  for(auto v : bigger.vertices())
    bigger.point(v) = P(1.01 * femur.point(v).x(), 1.01 * femur.point(v).y(), 1.01 * femur.point(v).z());
  // Small random triangles in a cube: hundreds of crossing pairs.
  std::mt19937 rng(3);
  auto coordinate = [&] { return double(rng()) / 4294967296.0; };
  std::vector<P> points;
  std::vector<std::array<Index, 3>> triangles;
  for(Index t = 0; t < 20000; ++t)
  {
    const double x = coordinate(), y = coordinate(), z = coordinate();
    for(int k = 0; k < 3; ++k)
      points.emplace_back(x + 0.03 * coordinate(), y + 0.03 * coordinate(), z + 0.03 * coordinate());
    triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  const Quality_report all = compute_quality_3(f, &bigger);
  const auto pairs_all = internal::crossing_triangle_pairs<K>(points, triangles);
  Quality_report one;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_one;
  {
#ifdef CGAL_LINKED_WITH_TBB
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
#endif
    one = compute_quality_3(f, &bigger);
    pairs_one = internal::crossing_triangle_pairs<K>(points, triangles);
  }
  EXPECT_GT(pairs_all.size(), 500u);
  EXPECT_EQ(pairs_all, pairs_one);
  EXPECT_TRUE(std::is_sorted(pairs_all.begin(), pairs_all.end()));
  EXPECT_GT(all.hausdorff_distance, 0);
  EXPECT_EQ(all.hausdorff_distance, one.hausdorff_distance); // bit for bit
  EXPECT_EQ(all.validity.boundary_self_intersections, one.validity.boundary_self_intersections);
}

// ---------------------------------------------------------------------------
// Printing
// ---------------------------------------------------------------------------

// A minimal JSON reader: enough to check syntax and read values back.
struct Json
{
  enum Type { null, boolean, number, string, array, object } type = null;
  double num = 0;
  bool b = false;
  std::string str;
  std::vector<Json> items;
  std::map<std::string, Json> members;

  const Json& operator[](const std::string& k) const
  {
    static const Json none;
    auto it = members.find(k);
    return it == members.end() ? none : it->second;
  }
};

struct Json_parser
{
  const std::string& s;
  std::size_t i = 0;
  bool ok = true;

  void ws()
  {
    while(i < s.size() && std::isspace(static_cast<unsigned char>(s[i])))
      ++i;
  }
  bool eat(char c)
  {
    ws();
    if(i < s.size() && s[i] == c)
    {
      ++i;
      return true;
    }
    return false;
  }
  std::string parse_string()
  {
    std::string out;
    if(!eat('"'))
      return ok = false, out;
    while(i < s.size() && s[i] != '"')
    {
      if(static_cast<unsigned char>(s[i]) < 0x20)
        return ok = false, out;
      if(s[i] == '\\')
      {
        ++i;
        if(i >= s.size())
          return ok = false, out;
        const char e = s[i++];
        if(e == 'n')
          out += '\n';
        else if(e == 't')
          out += '\t';
        else if(e == 'r')
          out += '\r';
        else if(e == 'u' && i + 4 <= s.size())
        {
          out += char(std::stoi(s.substr(i, 4), nullptr, 16));
          i += 4;
        }
        else if(e == '"' || e == '\\' || e == '/')
          out += e;
        else
          return ok = false, out;
      }
      else
        out += s[i++];
    }
    if(i >= s.size())
      return ok = false, out;
    ++i;
    return out;
  }
  Json parse()
  {
    Json j;
    ws();
    if(i >= s.size())
      return ok = false, j;
    if(s[i] == '{')
    {
      ++i;
      j.type = Json::object;
      if(eat('}'))
        return j;
      do
      {
        ws();
        const std::string k = parse_string();
        if(!eat(':'))
          return ok = false, j;
        j.members[k] = parse();
      } while(ok && eat(','));
      if(!eat('}'))
        ok = false;
    }
    else if(s[i] == '[')
    {
      ++i;
      j.type = Json::array;
      if(eat(']'))
        return j;
      do
        j.items.push_back(parse());
      while(ok && eat(','));
      if(!eat(']'))
        ok = false;
    }
    else if(s[i] == '"')
    {
      j.type = Json::string;
      j.str = parse_string();
    }
    else if(s.compare(i, 4, "null") == 0)
      i += 4;
    else if(s.compare(i, 4, "true") == 0)
      j.type = Json::boolean, j.b = true, i += 4;
    else if(s.compare(i, 5, "false") == 0)
      j.type = Json::boolean, i += 5;
    else
    {
      std::size_t used = 0;
      try
      {
        j.num = std::stod(s.substr(i, 40), &used);
      }
      catch(...)
      {
        used = 0;
      }
      if(used == 0 || !std::isfinite(j.num))
        return ok = false, j;
      j.type = Json::number;
      i += used;
    }
    return j;
  }
};

cli::Quality_columns sample_columns()
{
  const Mesh m = block(2, 2, 2);
  static const Surface_mesh_3 s = boundary_surface(m);
  Quality_report with = compute_quality_3(m, &s);
  with.stage_times = {{"disassemble", 0.25}, {"carve", 0.5}};
  Quality_report without = compute_quality_3(m, nullptr);
  without.stage_times = {{"delaunay", 1.0}, {"carve", 0.125}};
  return {{"sda", with}, {"odd \"name\"\\\n", without}};
}

TEST(Printing, Json)
{
  std::ostringstream os;
  print_quality_json(os, sample_columns());
  const std::string text = os.str();
  Json_parser parser{text};
  const Json j = parser.parse();
  parser.ws();
  ASSERT_TRUE(parser.ok) << "invalid JSON at " << parser.i << ":\n" << text;
  ASSERT_EQ(parser.i, text.size()) << "trailing characters";
  ASSERT_EQ(j.type, Json::object);
  const Json& reports = j["reports"];
  ASSERT_EQ(reports.type, Json::array);
  ASSERT_EQ(reports.items.size(), 2u);
  const Json &a = reports.items[0], &b = reports.items[1];
  EXPECT_EQ(a["name"].str, "sda");
  EXPECT_EQ(b["name"].str, "odd \"name\"\\\n");
  EXPECT_EQ(a["mesh"]["output_tets"].num, 40);
  EXPECT_EQ(a["mesh"]["interior_tets"].num, 16);
  EXPECT_EQ(a["volume"]["mesh_volume"].num, 8);
  EXPECT_EQ(a["boundary"]["facet_preservation"].num, 1);
  EXPECT_EQ(a["validity"]["valid"].type, Json::boolean);
  EXPECT_TRUE(a["validity"]["valid"].b);
  EXPECT_NEAR(a["dihedral"]["min_deg"].num, deg(std::acos(1 / std::sqrt(3.0))), 1e-12);
  EXPECT_EQ(a["slivers"]["edge_sd_threshold"].num, Quality_options().sliver_edge_sd_threshold);
  // Unavailable without an input: null, not 0.
  EXPECT_EQ(b["boundary"]["input_vertices"].type, Json::null);
  EXPECT_EQ(b["boundary"]["hausdorff_distance"].type, Json::null);
  EXPECT_EQ(b["volume"]["volume_error"].type, Json::null);
  EXPECT_EQ(b["volume"]["mesh_volume"].num, 8);
  const Json& stages = a["time"]["stages"];
  ASSERT_EQ(stages.items.size(), 2u);
  EXPECT_EQ(stages.items[1]["stage"].str, "carve");
  EXPECT_EQ(stages.items[1]["seconds"].num, 0.5);
  EXPECT_EQ(a["time"]["total_seconds"].num, 0.75);
  // No stage recorded: no total either.
  std::ostringstream empty;
  print_quality_json(empty, {{"bare", compute_quality_3(block(1, 1, 1), nullptr)}});
  Json_parser p2{empty.str()};
  const Json e = p2.parse();
  ASSERT_TRUE(p2.ok) << empty.str();
  EXPECT_EQ(e["reports"].items.at(0)["time"]["total_seconds"].type, Json::null);
  EXPECT_EQ(e["reports"].items.at(0)["time"]["stages"].type, Json::array);
  EXPECT_EQ(e["reports"].items.at(0)["mesh"]["output_tets"].num, 5);
  // Every field of the list is present in every report.
  for(const Json* r : {&a, &b})
    for(const cli::Quality_field& f : cli::quality_fields())
      EXPECT_EQ((*r)[f.group].members.count(f.key), 1u) << f.group << "." << f.key;
}

TEST(Printing, Table)
{
  std::ostringstream os;
  print_quality_table(os, sample_columns());
  const std::string text = os.str();
  std::istringstream is(text);
  std::vector<std::string> lines;
  for(std::string l; std::getline(is, l);)
    lines.push_back(l);
  ASSERT_GT(lines.size(), cli::quality_fields().size());
  // Aligned: every line has the same width.
  for(const std::string& l : lines)
    EXPECT_EQ(l.size(), lines[0].size()) << l;
  EXPECT_NE(lines[0].find("sda"), std::string::npos);
  auto row = [&](const std::string& label) {
    for(const std::string& l : lines)
      if(l.compare(0, label.size(), label) == 0)
        return l;
    return std::string();
  };
  // Values in column order: "output tets  40  40".
  std::istringstream tets(row("output tets").substr(std::string("output tets").size()));
  int x = 0, y = 0;
  tets >> x >> y;
  EXPECT_EQ(x, 40);
  EXPECT_EQ(y, 40);
  EXPECT_NE(row("input vertices preserved [%]").find("100"), std::string::npos);
  EXPECT_NE(row("input vertices preserved [%]").find("n/a"), std::string::npos);
  EXPECT_NE(row("valid mesh").find("yes"), std::string::npos);
  // Stages of both columns, n/a where missing, summed totals.
  const std::string carve = row("time: carve [s]"), delaunay = row("time: delaunay [s]");
  EXPECT_NE(carve.find("0.5"), std::string::npos);
  EXPECT_NE(carve.find("0.125"), std::string::npos);
  EXPECT_NE(delaunay.find("n/a"), std::string::npos);
  EXPECT_NE(row("time: total [s]").find("1.125"), std::string::npos);
  EXPECT_NE(row("time: disassemble [s]").find("0.25"), std::string::npos);
}

} // namespace
