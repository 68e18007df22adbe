// Checked surface input: every format reads, every bad input gets its own
// error kind and a message naming the problem and the element, and the fixes
// (triangulation, orientation, hole filling) give closed outward surfaces.
#include <RevisedDelaunay/read_surface.h>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Simple_cartesian.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace RD = RevisedDelaunay;
namespace PMP = CGAL::Polygon_mesh_processing;
using Point = RD::Surface_kernel::Point_3;

namespace {

std::string test_file(const std::string& name) { return std::string(RD_TEST_DATA_DIR) + "/" + name; }
std::string data_file(const std::string& name) { return std::string(RD_DATA_DIR) + "/meshes/" + name; }

/// Captures std::cerr and std::cout of a scope: the library must print nothing.
struct Silence_check
{
  std::ostringstream err, out;
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  ~Silence_check() { restore(); }
  void restore()
  {
    if(old_err) std::cerr.rdbuf(old_err);
    if(old_out) std::cout.rdbuf(old_out);
    old_err = old_out = nullptr;
  }
  std::string printed() { restore(); return err.str() + out.str(); }
};

/// Properties every accepted surface has.
void expect_ready_for_meshing(const RD::Surface_mesh_3& sm)
{
  EXPECT_TRUE(sm.is_valid(false));
  EXPECT_TRUE(CGAL::is_triangle_mesh(sm));
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_FALSE(sm.has_garbage());
  EXPECT_FALSE(PMP::does_self_intersect(sm));
  for(auto v : vertices(sm))
    EXPECT_FALSE(sm.is_isolated(v));
  EXPECT_GT(PMP::volume(sm), 0.0);
}

/// Each face of the unit cube is outward: the cube's centre is on its negative side.
void expect_outward_unit_cube(const RD::Surface_mesh_3& sm)
{
  EXPECT_EQ(num_vertices(sm), 8u);
  EXPECT_EQ(num_faces(sm), 12u);
  const Point centre(0.5, 0.5, 0.5);
  for(auto f : faces(sm))
  {
    auto h = halfedge(f, sm);
    EXPECT_EQ(CGAL::orientation(sm.point(source(h, sm)), sm.point(target(h, sm)),
                                sm.point(target(next(h, sm), sm)), centre),
              CGAL::NEGATIVE);
  }
  EXPECT_NEAR(PMP::volume(sm), 1.0, 1e-12);
}

/// Vertex and face counts from an OFF header.
std::pair<std::size_t, std::size_t> off_counts(const std::string& path)
{
  std::ifstream in(path);
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  return {nv, nf};
}

} // namespace

// --- valid input in every format ---------------------------------------------

struct Format_case { const char* file; std::size_t polygons; };

class Surface_formats : public ::testing::TestWithParam<Format_case> {};

TEST_P(Surface_formats, reads_the_unit_cube)
{
  const Format_case c = GetParam();
  RD::Surface_input_report report;
  Silence_check silence;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file(c.file), {}, &report);
  EXPECT_EQ(silence.printed(), "");
  expect_ready_for_meshing(sm);
  expect_outward_unit_cube(sm);
  EXPECT_EQ(report.polygons_triangulated, c.polygons);
  EXPECT_EQ(report.notices.size(), c.polygons == 0 ? 0u : 1u);
  EXPECT_FALSE(report.orientation_flipped);
  EXPECT_EQ(report.holes_filled, 0u);
}

INSTANTIATE_TEST_SUITE_P(all, Surface_formats,
  ::testing::Values(Format_case{"cube.off", 0}, Format_case{"quad_cube.off", 6},
                    Format_case{"cube.obj", 6}, Format_case{"cube_ascii.stl", 0},
                    Format_case{"cube_binary.stl", 0}, Format_case{"cube_ascii.ply", 0},
                    Format_case{"cube_binary.ply", 6}),
  [](const auto& info) {
    std::string n = info.param.file;
    std::replace(n.begin(), n.end(), '.', '_');
    return n;
  });

TEST(Surface_input, quad_notice_says_what_was_triangulated)
{
  RD::Surface_input_report report;
  RD::read_surface(test_file("quad_cube.off"), {}, &report);
  ASSERT_EQ(report.notices.size(), 1u);
  EXPECT_NE(report.notices[0].find("triangulated 6 polygons"), std::string::npos) << report.notices[0];
}

// --- every bad input has its own error ------------------------------------------

struct Error_case
{
  const char* file;
  RD::Input_error_kind kind;
  std::vector<std::string> message_parts;
};

class Surface_errors : public ::testing::TestWithParam<Error_case> {};

TEST_P(Surface_errors, names_the_problem)
{
  const Error_case& c = GetParam();
  const std::string path = test_file(c.file);
  Silence_check silence;
  bool thrown = false;
  RD::Input_error_kind kind{};
  std::string what;
  try
  {
    RD::read_surface(path);
  }
  catch(const RD::Input_error& e)
  {
    thrown = true;
    kind = e.kind();
    what = e.what();
  }
  EXPECT_EQ(silence.printed(), "");
  ASSERT_TRUE(thrown) << c.file << " was accepted";
  std::cout << "  message: " << what << '\n';
  EXPECT_EQ(int(kind), int(c.kind)) << what;
  EXPECT_NE(what.find("'" + path + "'"), std::string::npos) << "message does not name the file: " << what;
  for(const std::string& part : c.message_parts)
    EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
}

using K = RD::Input_error_kind;
INSTANTIATE_TEST_SUITE_P(all, Surface_errors,
  ::testing::Values(
    Error_case{"does_not_exist.off", K::missing_file, {"does not exist"}},
    Error_case{"cube.xyz", K::unknown_format, {"unknown format '.xyz' (expected .off, .obj, .stl or .ply)"}},
    Error_case{"empty.off", K::empty_input, {"is empty", "no content"}},
    Error_case{"no_faces.off", K::empty_input, {"is empty", "no faces"}},
    Error_case{"garbage.off", K::unreadable_file, {"unreadable", "OFF"}},
    Error_case{"garbage.obj", K::unreadable_file, {"unreadable", "OBJ", "unrecognized line"}},
    Error_case{"garbage.stl", K::unreadable_file, {"unreadable", "neither ASCII STL", "binary STL"}},
    Error_case{"garbage.ply", K::unreadable_file, {"unreadable", "PLY"}},
    Error_case{"truncated.stl", K::unreadable_file, {"unreadable", "announces 12 facets (684 bytes) but has 334 bytes"}},
    Error_case{"bad_index.off", K::unreadable_file, {"on line 10: face 3 refers to vertex 9 but there are only 4 vertices"}},
    Error_case{"nan_coordinate.off", K::non_finite_coordinates, {"non-finite", "'nan' on line 5"}},
    Error_case{"inf_coordinate.obj", K::non_finite_coordinates, {"non-finite", "'-inf' on line 4"}},
    Error_case{"nan_coordinate.stl", K::non_finite_coordinates, {"non-finite coordinate at vertex"}},
    Error_case{"degenerate_face.off", K::degenerate_faces,
               {"has a degenerate (zero-area) face 5 (vertices 0, 1, 4)"}},
    Error_case{"repeated_vertex_face.off", K::degenerate_faces,
               {"has a degenerate face 12 (vertices 0, 0, 1): it uses vertex 0 twice"}},
    Error_case{"open_cube.off", K::not_closed,
               {"is not closed: 8 border edges in 2 holes (first border edge between vertices"}},
    Error_case{"nonmanifold_edge.off", K::non_manifold, {"non-manifold", "edge (0,1) is shared by 4 faces"}},
    Error_case{"nonmanifold_vertex.off", K::non_manifold, {"vertex 0 is non-manifold", "2 separate fans"}},
    Error_case{"self_intersecting.off", K::self_intersecting, {"self-intersecting", "pairs of faces intersect (e.g. faces"}},
    Error_case{"intersecting_tets.off", K::overlapping_components, {"overlapping components", "components 0 and 1 intersect"}}),
  [](const auto& info) {
    std::string n = info.param.file;
    std::replace(n.begin(), n.end(), '.', '_');
    return n;
  });

TEST(Surface_input, a_directory_is_unreadable)
{
  try
  {
    RD::read_surface(RD_TEST_DATA_DIR);
    ADD_FAILURE() << "a directory was accepted";
  }
  catch(const RD::Input_error& e)
  {
    EXPECT_EQ(int(e.kind()), int(K::unreadable_file)) << e.what();
  }
}

// --- fixes with notices -------------------------------------------------------

TEST(Surface_input, inward_tetrahedron_is_flipped_with_a_notice)
{
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("inward_tet.off"), {}, &report);
  expect_ready_for_meshing(sm);
  EXPECT_TRUE(report.orientation_flipped);
  ASSERT_EQ(report.notices.size(), 1u);
  EXPECT_NE(report.notices[0].find("inward"), std::string::npos) << report.notices[0];
  EXPECT_TRUE(PMP::is_outward_oriented(sm));
  EXPECT_NEAR(PMP::volume(sm), 1.0 / 6.0, 1e-15);
}

TEST(Surface_input, only_the_inward_component_is_flipped)
{
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("two_cubes_one_inward.off"), {}, &report);
  expect_ready_for_meshing(sm);
  EXPECT_TRUE(report.orientation_flipped);
  ASSERT_EQ(report.notices.size(), 1u);
  EXPECT_NE(report.notices[0].find("1 component was oriented inward; reversed 12 faces"), std::string::npos)
    << report.notices[0];
  EXPECT_NEAR(PMP::volume(sm), 2.0, 1e-12); // both unit cubes count positively
}

// A cavity: the inner shell is turned to face into it (by its nesting
// depth), so that the volume is the solid between the shells.
TEST(Surface_input, a_nested_shell_is_a_cavity_oriented_by_its_depth)
{
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("nested_cubes.off"), {}, &report);
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_EQ(report.nested_components, 1u);
  EXPECT_TRUE(report.orientation_flipped);
  ASSERT_EQ(report.notices.size(), 2u);
  EXPECT_NE(report.notices[0].find("1 component lies inside another"), std::string::npos) << report.notices[0];
  EXPECT_NE(report.notices[1].find("1 inner shell faces into its cavity"), std::string::npos) << report.notices[1];
  const double big = std::abs(PMP::volume(sm)); // before: big plus small; after: big minus small
  RD::Surface_input_report again;
  const RD::Surface_mesh_3 twice = [&] { RD::Surface_mesh_3 c = sm; RD::check_and_prepare_surface(c, {}, &again); return c; }();
  EXPECT_FALSE(again.orientation_flipped); // already oriented by depth
  EXPECT_NEAR(PMP::volume(twice), big, 1e-12);
  EXPECT_NEAR(PMP::volume(sm), 27.0 - 1.0, 1e-12); // cubes of edge 3 and 1
}

TEST(Surface_input, inconsistently_oriented_face_is_reversed)
{
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("inconsistent_orientation.off"), {}, &report);
  expect_ready_for_meshing(sm);
  expect_outward_unit_cube(sm);
  ASSERT_FALSE(report.notices.empty());
  EXPECT_NE(report.notices[0].find("reversed 1 face"), std::string::npos) << report.notices[0];
}

TEST(Surface_input, duplicate_vertices_are_merged_with_a_notice)
{
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("cube_duplicate_vertex.off"), {}, &report);
  expect_ready_for_meshing(sm);
  expect_outward_unit_cube(sm);
  ASSERT_EQ(report.notices.size(), 1u);
  EXPECT_NE(report.notices[0].find("merged 1 duplicate vertex"), std::string::npos) << report.notices[0];
}

TEST(Surface_input, isolated_vertices_are_dropped_with_a_notice)
{
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("cube_isolated_vertex.off"), {}, &report);
  expect_ready_for_meshing(sm);
  expect_outward_unit_cube(sm);
  ASSERT_EQ(report.notices.size(), 1u);
  EXPECT_NE(report.notices[0].find("removed 1 vertex used by no face"), std::string::npos) << report.notices[0];
}

TEST(Surface_input, report_is_reset_on_each_call)
{
  RD::Surface_input_report report;
  RD::read_surface(test_file("inward_tet.off"), {}, &report);
  RD::read_surface(test_file("cube.off"), {}, &report);
  EXPECT_TRUE(report.notices.empty());
  EXPECT_FALSE(report.orientation_flipped);
}

TEST(Surface_input, repair_closes_the_open_cube)
{
  RD::Surface_input_options options;
  options.repair = true;
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(test_file("open_cube.off"), options, &report);
  expect_ready_for_meshing(sm);
  EXPECT_TRUE(PMP::is_outward_oriented(sm));
  EXPECT_EQ(report.holes_filled, 2u);
  EXPECT_EQ(report.faces_added, num_faces(sm) - 8);
  EXPECT_EQ(report.vertices_added, num_vertices(sm) - 8);
  EXPECT_EQ(report.notices.size(), 2u);
  for(const std::string& n : report.notices)
    EXPECT_NE(n.find("repair filled hole"), std::string::npos) << n;
}

// --- real inputs -----------------------------------------------------------------

TEST(Surface_input, head_is_rejected_without_repair_and_closed_with_it)
{
  const std::string path = data_file("head.off");
  try
  {
    RD::read_surface(path);
    ADD_FAILURE() << "open head.off was accepted";
  }
  catch(const RD::Input_error& e)
  {
    EXPECT_EQ(int(e.kind()), int(K::not_closed)) << e.what();
    EXPECT_NE(std::string(e.what()).find("in 3 holes"), std::string::npos) << e.what();
  }

  RD::Surface_input_options options;
  options.repair = true;
  RD::Surface_input_report report;
  Silence_check silence;
  const RD::Surface_mesh_3 sm = RD::read_surface(path, options, &report);
  EXPECT_EQ(silence.printed(), "");
  expect_ready_for_meshing(sm);
  EXPECT_TRUE(PMP::is_outward_oriented(sm));
  EXPECT_EQ(report.holes_filled, 3u);
  // head.off is stored inward; the repaired surface is turned outward
  EXPECT_TRUE(report.orientation_flipped);
  const auto counts = off_counts(path);
  EXPECT_EQ(report.vertices_added, num_vertices(sm) - counts.first);
  EXPECT_EQ(report.faces_added, num_faces(sm) - counts.second);
  EXPECT_GT(report.faces_added, 0u);
  EXPECT_EQ(report.notices.size(), 4u);
  for(const std::string& n : report.notices)
    std::cout << "  notice: " << n << '\n';
  std::cout << "  head.off repaired: " << num_vertices(sm) << " vertices, " << num_faces(sm)
            << " faces, volume " << PMP::volume(sm) << '\n';

  // deterministic: a second run gives the same points
  const RD::Surface_mesh_3 again = RD::read_surface(path, options);
  ASSERT_EQ(num_vertices(again), num_vertices(sm));
  auto a = again.points().begin();
  for(const Point& p : sm.points())
    EXPECT_EQ(p, *a++);
}

class Sample_meshes : public ::testing::TestWithParam<const char*> {};

TEST_P(Sample_meshes, load_unchanged)
{
  const std::string path = data_file(GetParam());
  RD::Surface_input_report report;
  const RD::Surface_mesh_3 sm = RD::read_surface(path, {}, &report);
  expect_ready_for_meshing(sm);
  EXPECT_TRUE(report.notices.empty()) << report.notices.front();
  EXPECT_FALSE(report.orientation_flipped);
  const auto counts = off_counts(path);
  EXPECT_EQ(num_vertices(sm), counts.first);
  EXPECT_EQ(num_faces(sm), counts.second);
  std::cout << "  " << GetParam() << ": volume " << PMP::volume(sm) << '\n';
}

INSTANTIATE_TEST_SUITE_P(cgal_data, Sample_meshes,
  ::testing::Values("femur.off", "sphere.off", "elephant.off"),
  [](const auto& info) {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

// --- face graphs from code ---------------------------------------------------------

template <class Polyhedron>
Polyhedron tetrahedron(bool outward)
{
  using P = typename Polyhedron::Point_3;
  Polyhedron poly;
  const P o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  // make_tetrahedron(p,q,r,s) is outward when (p,q,r,s) is negatively oriented
  if(outward)
    poly.make_tetrahedron(o, y, x, z);
  else
    poly.make_tetrahedron(o, x, y, z);
  return poly;
}

TEST(Surface_input, prepare_surface_accepts_a_polyhedron)
{
  using Polyhedron = CGAL::Polyhedron_3<RD::Surface_kernel>;
  for(bool outward : {true, false})
  {
    const Polyhedron poly = tetrahedron<Polyhedron>(outward);
    ASSERT_EQ(PMP::is_outward_oriented(poly), outward);
    RD::Surface_input_report report;
    const RD::Surface_mesh_3 sm = RD::prepare_surface(poly, {}, &report);
    expect_ready_for_meshing(sm);
    EXPECT_EQ(num_faces(sm), 4u);
    EXPECT_EQ(report.orientation_flipped, !outward);
    EXPECT_NEAR(PMP::volume(sm), 1.0 / 6.0, 1e-15);
  }
}

TEST(Surface_input, prepare_surface_converts_another_kernel)
{
  using Polyhedron = CGAL::Polyhedron_3<CGAL::Simple_cartesian<double>>;
  const RD::Surface_mesh_3 sm = RD::prepare_surface(tetrahedron<Polyhedron>(true));
  expect_ready_for_meshing(sm);
  EXPECT_NEAR(PMP::volume(sm), 1.0 / 6.0, 1e-15);
}

TEST(Surface_input, prepare_surface_rejects_an_open_face_graph)
{
  CGAL::Polyhedron_3<RD::Surface_kernel> poly;
  poly.make_triangle(Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0));
  try
  {
    RD::prepare_surface(poly);
    ADD_FAILURE() << "a single triangle was accepted";
  }
  catch(const RD::Input_error& e)
  {
    EXPECT_EQ(int(e.kind()), int(K::not_closed)) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 border edges in 1 hole"), std::string::npos) << e.what();
  }
}

TEST(Surface_input, check_and_prepare_surface_rejects_a_nan_vertex)
{
  RD::Surface_mesh_3 sm;
  const auto a = sm.add_vertex(Point(0, 0, 0)), b = sm.add_vertex(Point(1, 0, 0)),
             c = sm.add_vertex(Point(0, 1, 0)), d = sm.add_vertex(Point(0, 0, std::nan("")));
  sm.add_face(a, c, b);
  sm.add_face(a, b, d);
  sm.add_face(a, d, c);
  sm.add_face(b, c, d);
  ASSERT_TRUE(CGAL::is_closed(sm));
  try
  {
    RD::check_and_prepare_surface(sm);
    ADD_FAILURE() << "a NaN vertex was accepted";
  }
  catch(const RD::Input_error& e)
  {
    EXPECT_EQ(int(e.kind()), int(K::non_finite_coordinates)) << e.what();
    EXPECT_NE(std::string(e.what()).find("non-finite coordinate at vertex 3"), std::string::npos) << e.what();
  }
}

TEST(Surface_input, check_and_prepare_surface_works_in_place)
{
  RD::Surface_mesh_3 sm;
  std::vector<RD::Surface_mesh_3::Vertex_index> v;
  for(int c = 0; c < 8; ++c)
    v.push_back(sm.add_vertex(Point(c & 1, (c >> 1) & 1, (c >> 2) & 1)));
  // the outward quads of the unit cube, as in test/data/make_test_data.py
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for(const auto& q : quads)
    ASSERT_NE(sm.add_face(v[q[0]], v[q[1]], v[q[2]], v[q[3]]), RD::Surface_mesh_3::null_face());
  sm.remove_vertex(sm.add_vertex(Point(5, 5, 5))); // garbage must not confuse the indices
  RD::Surface_input_report report;
  RD::check_and_prepare_surface(sm, {}, &report);
  expect_ready_for_meshing(sm);
  expect_outward_unit_cube(sm);
  EXPECT_EQ(report.polygons_triangulated, 6u);
}
