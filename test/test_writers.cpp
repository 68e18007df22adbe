// Writers (Medit, VTU, Gmsh 4.1, TetGen) checked by an independent reader
// (Debian's python3-meshio), atomic output, and the conversions to Eigen and
// to CGAL triangulations (including a run of tetrahedral_isotropic_remeshing).
#include <RevisedDelaunay/convert_mesh_3.h>
#include <RevisedDelaunay/internal/io/atomic_file.h>
#include <RevisedDelaunay/internal/space_disassembling/cube_split.h>
#include <RevisedDelaunay/write_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/File_medit.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <CGAL/tetrahedral_remeshing.h>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace RD = RevisedDelaunay;
namespace fs = std::filesystem;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = RD::Tetrahedral_mesh_3<K>;
using Point = K::Point_3;

namespace {

const std::string meshio_check = RD_TEST_DATA_DIR "/../meshio_check.py";

// ---- meshes -----------------------------------------------------------------

Mesh single_tet()
{
  Mesh m;
  m.points = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1)};
  m.cells = {{0, 1, 2, 3}};
  m.input_vertex = {0, 1, 2, 3};
  m.update_adjacency();
  return m;
}

// A k x k x k block of unit cubes, each split into 5 tets (alternating
// parity, so the split is conforming). Boundary vertices get an input index.
// With `notch`, the last cube is left out: a non-convex block.
Mesh block(int k, bool notch = false)
{
  Mesh m;
  const int n = k + 1;
  auto id = [n](int i, int j, int l) { return RD::Index((l * n + j) * n + i); };
  for(int l = 0; l < n; ++l)
    for(int j = 0; j < n; ++j)
      for(int i = 0; i < n; ++i)
        m.points.emplace_back(i, j, l);
  for(int l = 0; l < k; ++l)
    for(int j = 0; j < k; ++j)
      for(int i = 0; i < k; ++i)
      {
        if(notch && i == k - 1 && j == k - 1 && l == k - 1)
          continue;
        for(const auto& t : RD::internal::cube_five_tets(((i + j + l) & 1) != 0))
        {
          Mesh::Cell c;
          for(int v = 0; v < 4; ++v)
            c[v] = id(i + (t[v] & 1), j + ((t[v] >> 1) & 1), l + ((t[v] >> 2) & 1));
          m.cells.push_back(c);
        }
      }
  EXPECT_EQ(m.update_adjacency(), 0u);
  m.input_vertex.assign(m.points.size(), RD::no_index);
  RD::Index next = 0;
  for(const auto& f : m.boundary)
    for(RD::Index v : f.vertices)
      if(m.input_vertex[v] == RD::no_index)
        m.input_vertex[v] = next++;
  return m;
}

// Exact checks of the container's invariants the writers rely on.
void expect_oriented(const Mesh& m)
{
  for(const auto& c : m.cells)
    ASSERT_EQ(CGAL::orientation(m.points[c[0]], m.points[c[1]], m.points[c[2]], m.points[c[3]]),
              CGAL::POSITIVE);
  for(const auto& f : m.boundary)
  {
    const Point& apex = m.points[m.cells[f.cell][f.local_facet]];
    // outward: the cell's fourth vertex is behind the facet
    ASSERT_EQ(CGAL::orientation(m.points[f.vertices[0]], m.points[f.vertices[1]],
                                m.points[f.vertices[2]], apex),
              CGAL::NEGATIVE);
  }
}

// ---- file system helpers ----------------------------------------------------

class Temp_dir
{
public:
  Temp_dir()
  {
    static int counter = 0;
    m_path = fs::temp_directory_path() /
             ("rd_test_writers_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(m_path);
    fs::create_directories(m_path);
  }
  ~Temp_dir() { fs::remove_all(m_path); }
  std::string file(const std::string& name) const { return (m_path / name).string(); }
  const fs::path& path() const { return m_path; }

  /// Names of the entries in the directory, sorted.
  std::set<std::string> entries() const
  {
    std::set<std::string> names;
    for(const auto& e : fs::directory_iterator(m_path))
      names.insert(e.path().filename().string());
    return names;
  }

private:
  fs::path m_path;
};

std::string read_all(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs the independent reader; returns its exit status (0 = all checks hold).
int run_meshio_check(const std::string& file, std::size_t points, std::size_t tets,
                     std::size_t triangles)
{
  const std::string cmd = "/usr/bin/python3 '" + meshio_check + "' '" + file + "' " +
                          std::to_string(points) + " " + std::to_string(tets) + " " +
                          std::to_string(triangles);
  const int status = std::system(cmd.c_str());
  if(status == -1 || !WIFEXITED(status))
    return -1;
  return WEXITSTATUS(status);
}

struct Format_case
{
  const char* file;
  bool stores_triangles;
  std::set<std::string> files_written;
};

const std::vector<Format_case> format_cases = {
    {"out.mesh", true, {"out.mesh"}},
    {"out.vtu", false, {"out.vtu"}},
    {"out.msh", true, {"out.msh"}},
    {"out.node", true, {"out.node", "out.ele", "out.face"}},
};

} // namespace

// ---- the test meshes themselves -------------------------------------------

TEST(Writers, test_meshes_are_valid)
{
  const Mesh tet = single_tet();
  EXPECT_EQ(tet.boundary.size(), 4u);
  expect_oriented(tet);

  const Mesh b = block(2);
  EXPECT_EQ(b.points.size(), 27u);
  EXPECT_EQ(b.cells.size(), 40u);
  EXPECT_EQ(b.boundary.size(), 48u); // 6 sides x 4 squares x 2 triangles
  expect_oriented(b);
  K::FT volume = 0;
  for(RD::Index c = 0; c < b.cells.size(); ++c)
    volume += b.volume(c);
  EXPECT_NEAR(volume, 8.0, 1e-12);
}

// ---- every format, read back by meshio --------------------------------------

TEST(Writers, meshio_reads_every_format_with_the_right_counts)
{
  ASSERT_TRUE(fs::exists(meshio_check)) << meshio_check;
  for(const Mesh& mesh : {single_tet(), block(2)})
    for(const Format_case& fc : format_cases)
    {
      Temp_dir dir;
      const std::string path = dir.file(fc.file);
      ASSERT_NO_THROW(RD::write_mesh(path, mesh)) << fc.file;
      // complete files only: no temporary file survives
      EXPECT_EQ(dir.entries(), fc.files_written) << fc.file;
      EXPECT_EQ(run_meshio_check(path, mesh.points.size(), mesh.cells.size(),
                                 fc.stores_triangles ? mesh.boundary.size() : 0),
                0)
          << fc.file << " with " << mesh.cells.size() << " tets";
    }
}

TEST(Writers, meshio_check_detects_wrong_counts)
{
  // The check must be able to fail, or the test above proves nothing.
  Temp_dir dir;
  const Mesh mesh = block(2);
  RD::write_mesh(dir.file("out.mesh"), mesh);
  EXPECT_NE(run_meshio_check(dir.file("out.mesh"), 27, 41, 48), 0);
  EXPECT_NE(run_meshio_check(dir.file("out.mesh"), 27, 40, 47), 0);
  EXPECT_NE(run_meshio_check(dir.file("out.mesh"), 26, 40, 48), 0);

  // an inverted tet and an inward triangle are caught as well
  Mesh bad = mesh;
  std::swap(bad.cells[0][0], bad.cells[0][1]);
  RD::write_medit(dir.file("inverted.mesh"), bad);
  EXPECT_NE(run_meshio_check(dir.file("inverted.mesh"), 27, 40, 48), 0);
  bad = mesh;
  std::swap(bad.boundary[0].vertices[0], bad.boundary[0].vertices[1]);
  RD::write_medit(dir.file("inward.mesh"), bad);
  EXPECT_NE(run_meshio_check(dir.file("inward.mesh"), 27, 40, 48), 0);
}

TEST(Writers, tetgen_accepts_a_base_name_and_uses_index_base_one)
{
  Temp_dir dir;
  const Mesh mesh = block(2);
  RD::write_tetgen(dir.file("base"), mesh);
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"base.node", "base.ele", "base.face"}));
  EXPECT_EQ(run_meshio_check(dir.file("base.node"), 27, 40, 48), 0);

  std::istringstream node(read_all(dir.file("base.node")));
  std::string line;
  std::getline(node, line); // comment
  ASSERT_EQ(line[0], '#');
  int n = 0, dim = 0, attributes = 0, markers = 0, first = -1;
  node >> n >> dim >> attributes >> markers >> first;
  EXPECT_EQ(n, 27);
  EXPECT_EQ(dim, 3);
  EXPECT_EQ(attributes, 0);
  EXPECT_EQ(markers, 1);
  EXPECT_EQ(first, 1);
}

TEST(Writers, gmsh_classifies_boundary_nodes_on_the_surface)
{
  Temp_dir dir;
  const Mesh mesh = block(2);
  RD::write_gmsh(dir.file("out.msh"), mesh);
  const std::string text = read_all(dir.file("out.msh"));
  EXPECT_EQ(text.rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", 0), 0u);
  // 26 boundary nodes on surface 1, the centre of the block on volume 1
  EXPECT_NE(text.find("\n2 1 0 26\n"), std::string::npos);
  EXPECT_NE(text.find("\n3 1 0 1\n14\n1 1 1\n"), std::string::npos);
  EXPECT_NE(text.find("\n2 1 2 48\n"), std::string::npos);
  EXPECT_NE(text.find("\n3 1 4 40\n"), std::string::npos);
}

// ---- precision, locale, determinism ---------------------------------------

namespace {
// A locale that would spoil numbers: decimal comma, grouped thousands.
struct Spoiling_numpunct : std::numpunct<char>
{
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};
} // namespace

TEST(Writers, full_precision_classic_locale_and_deterministic)
{
  Temp_dir dir;
  Mesh mesh = block(10); // 1331 vertices: grouping would show in the counts
  mesh.points[0] = Point(1.0 / 3.0, 0.1, -1e-300);
  mesh.points[1] = Point(std::nextafter(1.0, 2.0), 1e-7 / 3.0, 0.0);
  expect_oriented(mesh);

  const std::locale previous = std::locale::global(std::locale(std::locale::classic(),
                                                               new Spoiling_numpunct));
  for(const Format_case& fc : format_cases)
    RD::write_mesh(dir.file(fc.file), mesh);
  RD::write_mesh(dir.file("again.mesh"), mesh);
  std::locale::global(previous);

  EXPECT_EQ(read_all(dir.file("out.mesh")), read_all(dir.file("again.mesh")));
  for(const Format_case& fc : format_cases)
    EXPECT_EQ(run_meshio_check(dir.file(fc.file), mesh.points.size(), mesh.cells.size(),
                               fc.stores_triangles ? mesh.boundary.size() : 0),
              0)
        << fc.file;

  // Medit vertices read back bit for bit, with their boundary references.
  std::istringstream in(read_all(dir.file("out.mesh")));
  in.imbue(std::locale::classic());
  std::string word;
  while(in >> word && word != "Vertices")
  {
  }
  std::size_t n = 0;
  in >> n;
  ASSERT_EQ(n, mesh.points.size());
  const std::vector<unsigned char> on_boundary = RD::internal::boundary_vertex_flags(mesh);
  for(std::size_t v = 0; v < n; ++v)
  {
    double x, y, z;
    int ref;
    ASSERT_TRUE(in >> x >> y >> z >> ref);
    EXPECT_EQ(Point(x, y, z), mesh.points[v]) << "vertex " << v;
    EXPECT_EQ(ref, on_boundary[v] ? 1 : 0);
  }
}

// ---- errors and atomicity -------------------------------------------------

TEST(Writers, unknown_extension_is_an_input_error)
{
  try
  {
    RD::output_format_from_path("dir/out.xyz");
    FAIL() << "no exception";
  }
  catch(const RD::Input_error& e)
  {
    EXPECT_EQ(e.kind(), RD::Input_error_kind::invalid_parameter);
    EXPECT_STREQ(e.what(), "unknown output format '.xyz' (expected .mesh, .vtu, .msh or .node)");
  }
  EXPECT_THROW(RD::output_format_from_path("out"), RD::Input_error);
  EXPECT_EQ(RD::output_format_from_path("a/b.MESH"), RD::Output_format::medit);
  EXPECT_EQ(RD::output_format_from_path("b.vtu"), RD::Output_format::vtu);
  EXPECT_EQ(RD::output_format_from_path("b.msh"), RD::Output_format::gmsh);
  EXPECT_EQ(RD::output_format_from_path("b.node"), RD::Output_format::tetgen);

  Temp_dir dir;
  EXPECT_THROW(RD::write_mesh(dir.file("out.xyz"), single_tet()), RD::Input_error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Writers, missing_directory_is_an_output_error_and_leaves_no_file)
{
  Temp_dir dir;
  const Mesh mesh = single_tet();
  for(const Format_case& fc : format_cases)
  {
    const std::string path = dir.file(std::string("missing/") + fc.file);
    try
    {
      RD::write_mesh(path, mesh);
      ADD_FAILURE() << "no exception for " << path;
    }
    catch(const RD::Output_error& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("missing"), std::string::npos) << what;
      EXPECT_NE(what.find("does not exist"), std::string::npos) << what;
    }
  }
  EXPECT_FALSE(fs::exists(dir.file("missing")));
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Writers, failed_rename_removes_the_temporary_file)
{
  Temp_dir dir;
  // The target is a directory: the temporary file is written, then the
  // rename fails.
  fs::create_directory(dir.file("taken.mesh"));
  EXPECT_THROW(RD::write_mesh(dir.file("taken.mesh"), single_tet()), RD::Output_error);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"taken.mesh"});
  EXPECT_TRUE(fs::is_directory(dir.file("taken.mesh")));

  fs::create_directory(dir.file("t.face"));
  EXPECT_THROW(RD::write_mesh(dir.file("t.node"), single_tet()), RD::Output_error);
  for(const std::string& name : dir.entries())
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
}

TEST(Writers, exception_while_writing_leaves_the_old_file)
{
  Temp_dir dir;
  const std::string path = dir.file("out.mesh");
  RD::write_mesh(path, single_tet());
  const std::string before = read_all(path);
  try
  {
    RD::internal::write_file_atomically(path, [](std::ostream& os) {
      os << "half a file";
      throw std::runtime_error("boom");
    });
    FAIL() << "no exception";
  }
  catch(const RD::Output_error& e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("boom"), std::string::npos) << what;
  }
  EXPECT_EQ(read_all(path), before);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"out.mesh"});

  // a successful write replaces the file as a whole
  RD::write_mesh(path, block(2));
  EXPECT_EQ(run_meshio_check(path, 27, 40, 48), 0);
  EXPECT_EQ(dir.entries(), std::set<std::string>{"out.mesh"});
}

TEST(Writers, broken_mesh_is_refused_before_writing)
{
  Temp_dir dir;
  Mesh mesh = single_tet();
  mesh.cells[0][3] = 7;
  EXPECT_THROW(RD::write_mesh(dir.file("out.vtu"), mesh), RD::Output_error);
  mesh = single_tet();
  mesh.points[2] = Point(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_THROW(RD::write_mesh(dir.file("out.msh"), mesh), RD::Output_error);
  EXPECT_TRUE(dir.entries().empty());
}

// ---- Eigen -------------------------------------------------------------------

TEST(Convert, eigen_round_trip)
{
  const Mesh mesh = block(2);
  Eigen::MatrixXd V;
  Eigen::MatrixXi T, F;
  RD::to_eigen(mesh, V, T, F);
  ASSERT_EQ(V.rows(), 27);
  ASSERT_EQ(V.cols(), 3);
  ASSERT_EQ(T.rows(), 40);
  ASSERT_EQ(T.cols(), 4);
  ASSERT_EQ(F.rows(), 48);
  for(Eigen::Index v = 0; v < V.rows(); ++v)
    EXPECT_EQ(Point(V(v, 0), V(v, 1), V(v, 2)), mesh.points[std::size_t(v)]);

  Mesh back;
  RD::from_eigen(V, T, back);
  EXPECT_EQ(back.points, mesh.points);
  EXPECT_EQ(back.cells, mesh.cells);
  EXPECT_EQ(back.neighbors, mesh.neighbors);
  ASSERT_EQ(back.boundary.size(), mesh.boundary.size());
  for(std::size_t f = 0; f < mesh.boundary.size(); ++f)
  {
    EXPECT_EQ(back.boundary[f].vertices, mesh.boundary[f].vertices);
    EXPECT_EQ(back.boundary[f].vertices[0], F(Eigen::Index(f), 0));
  }
  EXPECT_EQ(back.input_vertex, std::vector<RD::Index>(27, RD::no_index));

  // float / long matrices work too
  Eigen::Matrix<float, Eigen::Dynamic, 3> Vf;
  Eigen::Matrix<long, Eigen::Dynamic, 4> Tl;
  RD::to_eigen(mesh, Vf, Tl);
  EXPECT_EQ(Tl.cast<int>(), T);
}

TEST(Convert, from_eigen_orients_and_validates)
{
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  Eigen::MatrixXi T(2, 4);
  T << 1, 0, 2, 3, // negative: stored with the first two swapped
      1, 2, 3, 4;   // positive
  Mesh mesh;
  RD::from_eigen(V, T, mesh);
  ASSERT_EQ(mesh.cells.size(), 2u);
  EXPECT_EQ(mesh.cells[0], (Mesh::Cell{0, 1, 2, 3}));
  expect_oriented(mesh);
  EXPECT_EQ(mesh.boundary.size(), 6u);

  auto expect_refused = [&](const Eigen::MatrixXi& bad) {
    Mesh m = mesh;
    try
    {
      RD::from_eigen(V, bad, m);
      ADD_FAILURE() << "accepted\n" << bad;
    }
    catch(const RD::Input_error& e)
    {
      EXPECT_EQ(e.kind(), RD::Input_error_kind::invalid_parameter);
    }
    EXPECT_EQ(m.cells, mesh.cells); // unchanged
  };
  Eigen::MatrixXi bad(1, 4);
  bad << 0, 1, 2, 5;
  expect_refused(bad); // index out of range
  bad << 0, 1, 2, 2;
  expect_refused(bad); // repeated vertex
  Eigen::MatrixXd Vflat = V;
  Vflat.row(3) << 1, 1, 0;
  {
    Mesh m;
    Eigen::MatrixXi one(1, 4);
    one << 0, 1, 2, 3;
    EXPECT_THROW(RD::from_eigen(Vflat, one, m), RD::Input_error);
  }
  Eigen::MatrixXi three(3, 4);
  three << 0, 1, 2, 3, 1, 0, 2, 4, 0, 1, 2, 4; // facet {0,1,2} in three tets
  expect_refused(three);
}

// ---- CGAL triangulations -------------------------------------------------

namespace {
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Mesh3_tr = CGAL::Mesh_triangulation_3<Domain>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Mesh3_tr>;
using Remeshing_tr = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>;

template <class Tr>
void expect_finite_cells_positive(const Tr& tr)
{
  auto cp = tr.geom_traits().construct_point_3_object();
  for(auto c : tr.finite_cell_handles())
    ASSERT_EQ(CGAL::orientation(cp(c->vertex(0)->point()), cp(c->vertex(1)->point()),
                                cp(c->vertex(2)->point()), cp(c->vertex(3)->point())),
              CGAL::POSITIVE);
}

double complex_volume(const C3t3& c3t3)
{
  auto cp = c3t3.triangulation().geom_traits().construct_point_3_object();
  double volume = 0;
  for(auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    volume += CGAL::volume(cp(c->vertex(0)->point()), cp(c->vertex(1)->point()),
                           cp(c->vertex(2)->point()), cp(c->vertex(3)->point()));
  return volume;
}
} // namespace

TEST(Convert, to_c3t3_builds_a_valid_complex)
{
  const Mesh mesh = block(2);
  C3t3 c3t3;
  std::vector<C3t3::Vertex_handle> handles;
  RD::to_c3t3(mesh, c3t3, C3t3::Surface_patch_index(0, 1), &handles);
  const Mesh3_tr& tr = c3t3.triangulation();

  EXPECT_TRUE(tr.is_valid()); // the block is Delaunay, so also regular
  EXPECT_EQ(tr.number_of_vertices(), 27u);
  EXPECT_EQ(tr.number_of_finite_cells(), 40u);
  EXPECT_EQ(c3t3.number_of_cells_in_complex(), 40u);
  EXPECT_EQ(c3t3.number_of_facets_in_complex(), mesh.boundary.size());
  expect_finite_cells_positive(tr);
  ASSERT_EQ(handles.size(), 27u);
  for(std::size_t v = 0; v < 27; ++v)
    EXPECT_EQ(tr.geom_traits().construct_point_3_object()(handles[v]->point()), mesh.points[v]);
  // facets in the complex are exactly those facing an infinite cell, and
  // their vertices are surface vertices
  for(auto it = c3t3.facets_in_complex_begin(); it != c3t3.facets_in_complex_end(); ++it)
  {
    const auto& f = *it;
    EXPECT_TRUE(tr.is_infinite(f.first) || tr.is_infinite(f.first->neighbor(f.second)));
    EXPECT_NE(c3t3.is_in_complex(f.first), c3t3.is_in_complex(f.first->neighbor(f.second)));
    for(int j = 0; j < 3; ++j)
      EXPECT_EQ(f.first->vertex(Mesh3_tr::vertex_triple_index(f.second, j))->in_dimension(), 2);
  }
  EXPECT_EQ(handles[13]->in_dimension(), 3); // the centre
  EXPECT_DOUBLE_EQ(complex_volume(c3t3), 8.0);

  // CGAL's own Medit writer accepts it
  std::ostringstream medit;
  c3t3.output_to_medit(medit, /*rebind*/ false, /*show_patches*/ true); // each facet once
  EXPECT_NE(medit.str().find("Tetrahedra\n40\n"), std::string::npos);
  EXPECT_NE(medit.str().find("Triangles\n48\n"), std::string::npos);
}

TEST(Convert, to_c3t3_refuses_empty_and_non_manifold_meshes_silently)
{
  C3t3 c3t3;
  Mesh empty;
  empty.points = {Point(0, 0, 0)};
  testing::internal::CaptureStdout();
  try
  {
    RD::to_c3t3(empty, c3t3);
    ADD_FAILURE() << "accepted an empty mesh";
  }
  catch(const RD::Input_error& e)
  {
    EXPECT_EQ(e.kind(), RD::Input_error_kind::empty_input);
  }
  // two tets sharing only an edge: the boundary is not a manifold
  Eigen::MatrixXd V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, -1, 1, -1, 0;
  Eigen::MatrixXi T(2, 4);
  T << 0, 1, 2, 3, 0, 1, 4, 5;
  Mesh pinched;
  RD::from_eigen(V, T, pinched);
  EXPECT_THROW(RD::to_c3t3(pinched, c3t3), RD::Input_error);
  EXPECT_EQ(c3t3.number_of_cells_in_complex(), 0u);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

TEST(Convert, tetrahedral_remeshing_runs_on_to_c3t3)
{
  C3t3 c3t3;
  RD::to_c3t3(block(2), c3t3);
  // Boundary remeshed too. CGAL 5.5.1 then rounds the block's unprotected
  // edges and corners (the volume drops to about 5.1), so the checks are on
  // validity and consistency, not on the shape.
  CGAL::tetrahedral_isotropic_remeshing(c3t3, 0.6, CGAL::parameters::number_of_iterations(2));
  const Mesh3_tr& tr = c3t3.triangulation();
  EXPECT_TRUE(tr.tds().is_valid());
  expect_finite_cells_positive(tr);
  EXPECT_GT(c3t3.number_of_cells_in_complex(), 40u); // edges of length 1 > 4/3 * 0.6 were split
  EXPECT_GT(c3t3.number_of_facets_in_complex(), 48u);
  EXPECT_GT(complex_volume(c3t3), 0.5 * 8.0); // not collapsed
}

TEST(Convert, tetrahedral_remeshing_runs_on_to_remeshing_triangulation)
{
  // Non-convex (a notched block), the usual case for an organ. The boundary
  // is protected, so the volume and the surface facets must be unchanged.
  const Mesh mesh = block(2, /*notch*/ true);
  ASSERT_EQ(mesh.cells.size(), 35u);
  ASSERT_EQ(mesh.boundary.size(), 48u); // the notch's 3 faces replace 3 outer faces
  expect_oriented(mesh);
  Remeshing_tr tr;
  RD::to_remeshing_triangulation(mesh, tr);
  EXPECT_TRUE(tr.is_valid()); // finite cells only, so it holds for non-convex meshes
  EXPECT_EQ(tr.number_of_finite_cells(), 35u);

  // cells of the domain and surface facets (between domain and outside)
  auto count = [&tr](std::size_t& cells, std::size_t& surface, double& volume) {
    cells = surface = 0;
    volume = 0;
    for(auto c : tr.finite_cell_handles())
      if(c->subdomain_index() == 1)
      {
        ++cells;
        volume += tr.tetrahedron(c).volume();
        for(int i = 0; i < 4; ++i)
          if(c->neighbor(i)->subdomain_index() != 1)
          {
            ++surface;
            EXPECT_EQ(c->surface_patch_index(i), 1);
          }
      }
  };
  std::size_t cells, surface;
  double volume;
  count(cells, surface, volume);
  EXPECT_EQ(cells, 35u);
  EXPECT_EQ(surface, 48u);
  EXPECT_NEAR(volume, 7.0, 1e-12);

  CGAL::tetrahedral_isotropic_remeshing(
      tr, 0.6, CGAL::parameters::number_of_iterations(2).remesh_boundaries(false));
  EXPECT_TRUE(tr.is_valid());
  expect_finite_cells_positive(tr);
  count(cells, surface, volume);
  EXPECT_GT(cells, 35u);
  EXPECT_EQ(surface, 48u);
  EXPECT_NEAR(volume, 7.0, 1e-9);

  std::ostringstream medit;
  CGAL::IO::write_MEDIT(medit, tr);
  EXPECT_NE(medit.str().find("Tetrahedra\n" + std::to_string(cells) + "\n"), std::string::npos);
}
