// Simulation fitness (issue #16): the critical step against a hand formula
// and a dense eigensolver, CG on a bar with a known solution, the
// mass-spring push on a planted sliver and on a fair mesh, and the mesh
// readers against the writers. The library's own meshes are checked through
// rd_simulate (test/simulate_cli.cmake), so this stays a light translation unit.
#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <RevisedDelaunay/read_mesh.h>
#include <RevisedDelaunay/write_mesh.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using namespace RevisedDelaunay;
namespace sim = RevisedDelaunay::internal::simulation;
using Mesh = Tetrahedral_mesh_3<>;
using Point = Mesh::Point_3;
using rd_test::kuhn_block;

namespace {

Simulation_fitness_options no_push()
{
  Simulation_fitness_options o;
  o.mass_spring.run = false;
  return o;
}

Mesh regular_tet(double a)
{
  Mesh m;
  m.points = {Point(0, 0, 0), Point(a, 0, 0), Point(a / 2, a * std::sqrt(3.0) / 2, 0),
              Point(a / 2, a * std::sqrt(3.0) / 6, a * std::sqrt(2.0 / 3.0))};
  m.cells = {{0, 1, 2, 3}};
  m.update_adjacency();
  return m;
}

// Every point moved by up to `amplitude` per coordinate (seeded).
Mesh jittered(Mesh m, unsigned seed, double amplitude)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-amplitude, amplitude);
  for(auto& p : m.points)
    p = Point(p.x() + jitter(rng), p.y() + jitter(rng), p.z() + jitter(rng));
  return m;
}

} // namespace

TEST(SimulationFitness, RegularTetMatchesTheHandFormula)
{
  // The dilatation (every node along its centroid ray) is the top mode of a
  // regular tet with nu = 0.45: lambda_max(M^-1 K) = 8 (3 lambda + 2 mu) / (rho a^2).
  const double a = 0.01;
  const Soft_tissue_material mat;
  const auto lame = sim::lame_parameters(mat.young_modulus, mat.poisson_ratio);
  const double expected = a * std::sqrt(mat.density / (2 * (3 * lame.lambda + 2 * lame.mu)));
  const Simulation_fitness f = compute_simulation_fitness_3(regular_tet(a), mat, no_push());
  ASSERT_EQ(f.status, Mesh_status::success) << f.message;
  EXPECT_NEAR(f.critical_time_step / expected, 1, 1e-8);
  EXPECT_NEAR(f.min_element_time_step / expected, 1, 1e-8);
  EXPECT_EQ(f.min_element, 0u);
  ASSERT_EQ(f.limiting_elements.size(), 1u);
  EXPECT_NEAR(f.limiting_energy_share[0], 1, 1e-12);
  // The kept-surface bound: smallest triangle altitude over the P-wave speed.
  const double bound = (a * std::sqrt(3.0) / 2) / std::sqrt((lame.lambda + 2 * lame.mu) / mat.density);
  EXPECT_NEAR(f.surface_time_step_bound / bound, 1, 1e-12);
  EXPECT_LE(f.min_element_time_step, f.surface_time_step_bound);
}

TEST(SimulationFitness, UnitsScaleTheStep)
{
  const Simulation_fitness m = compute_simulation_fitness_3(regular_tet(10), {}, no_push());
  Simulation_fitness_options mm = no_push();
  mm.unit = Length_unit::millimetre;
  const Simulation_fitness f = compute_simulation_fitness_3(regular_tet(10), {}, mm);
  EXPECT_NEAR(f.critical_time_step * 1000 / m.critical_time_step, 1, 1e-10);
}

TEST(SimulationFitness, CriticalStepAgreesWithADenseEigensolver)
{
  // A perturbed Kuhn block: no symmetry helps either side.
  const Mesh m = jittered(kuhn_block(3, 2, 2, 0.01), 7, 0.0015);
  for(const auto& c : m.cells)
    ASSERT_EQ(CGAL::orientation(m.points[c[0]], m.points[c[1]], m.points[c[2]], m.points[c[3]]), CGAL::POSITIVE);
  const Soft_tissue_material mat;
  const Simulation_fitness f = compute_simulation_fitness_3(m, mat, no_push());
  ASSERT_EQ(f.status, Mesh_status::success) << f.message;

  const auto lame = sim::lame_parameters(mat.young_modulus, mat.poisson_ratio);
  const std::size_t n = m.points.size();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(3 * n);
  double worst_element = std::numeric_limits<double>::infinity();
  for(const auto& c : m.cells)
  {
    std::array<Eigen::Vector3d, 4> p;
    for(int a = 0; a < 4; ++a)
      p[a] = Eigen::Vector3d(m.points[c[a]].x(), m.points[c[a]].y(), m.points[c[a]].z());
    sim::Linear_tet t;
    ASSERT_TRUE(sim::make_linear_tet(p, t));
    const sim::Matrix12d ke = sim::element_stiffness(t, lame);
    for(int a = 0; a < 4; ++a)
    {
      for(int b = 0; b < 4; ++b)
        k.block<3, 3>(3 * c[a], 3 * c[b]) += ke.block<3, 3>(3 * a, 3 * b);
      mass.segment<3>(3 * c[a]).array() += mat.density * t.volume / 4;
    }
    // The element's own 12x12 problem, densely.
    Eigen::SelfAdjointEigenSolver<sim::Matrix12d> es(ke / (mat.density * t.volume / 4), Eigen::EigenvaluesOnly);
    worst_element = std::min(worst_element, 2 / std::sqrt(es.eigenvalues()(11)));
  }
  const Eigen::VectorXd s = mass.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd a = s.asDiagonal() * k * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  const double lambda = es.eigenvalues()(es.eigenvalues().size() - 1);
  EXPECT_NEAR(f.lambda_max / lambda, 1, 1e-8);
  EXPECT_NEAR(f.critical_time_step / (2 / std::sqrt(lambda)), 1, 1e-8);
  EXPECT_NEAR(f.min_element_time_step / worst_element, 1, 1e-8);
  // The element eigenvalue theorem: each element's step bounds the global one from below.
  EXPECT_LE(f.min_element_time_step, f.critical_time_step * (1 + 1e-12));
  // Energy shares are sorted and sum to at most 1.
  double sum = 0;
  for(std::size_t i = 0; i < f.limiting_energy_share.size(); ++i)
  {
    sum += f.limiting_energy_share[i];
    if(i)
    {
      EXPECT_LE(f.limiting_energy_share[i], f.limiting_energy_share[i - 1]);
    }
  }
  EXPECT_LE(sum, 1 + 1e-9);
  EXPECT_GT(sum, 0);
}

TEST(SimulationFitness, ConjugateGradientsOnABarUnderItsWeight)
{
  // A bar of length 0.08 m clamped at z = 0, nu = 0: the exact solution is
  // uniaxial, u_z(z) = -(rho g / E)(L z - z^2 / 2), so the top sinks by
  // rho g L^2 / (2E). P1 tets converge to it: 4.3% off on 2 x 2 x 16 cubes,
  // 1.5% on 4 x 4 x 32.
  const double length = 0.08;
  Soft_tissue_material mat;
  mat.poisson_ratio = 0;
  const double exact = mat.density * 9.81 * length * length / (2 * mat.young_modulus);
  double error[2];
  for(int r = 1; r <= 2; ++r)
  {
    const Mesh bar = kuhn_block(2 * r, 2 * r, 16 * r, length / (16 * r));
    Simulation_fitness_options o = no_push();
    o.clamp_fraction = 0.5 / (16 * r); // the z = 0 layer only
    const Simulation_fitness f = compute_simulation_fitness_3(bar, mat, o);
    ASSERT_EQ(f.status, Mesh_status::success) << f.message;
    EXPECT_EQ(f.clamped_vertices, std::size_t((2 * r + 1) * (2 * r + 1)));
    EXPECT_TRUE(f.cg_converged);
    EXPECT_LE(f.cg_relative_residual, 1e-8);
    EXPECT_GT(f.cg_iterations, 10u);
    error[r - 1] = std::abs(f.max_displacement / exact - 1);
    // The condition number of the clamped stiffness: finite, above 1.
    EXPECT_GT(f.condition_number, 1);
    EXPECT_TRUE(std::isfinite(f.condition_number));
    EXPECT_LE(f.stiffness_lambda_min, f.stiffness_lambda_max);
  }
  EXPECT_LT(error[1], 0.02);
  EXPECT_LT(error[1], error[0] / 2);
}

TEST(SimulationFitness, PushInvertsAPlantedSliverAndNoFairTet)
{
  // A planted sliver: its apex 2% of the base edge over the base. Pushed in
  // by half its shortest edge, it goes through; the mirrored tet has every
  // spring at rest, so the spring model keeps it inverted.
  Mesh sliver;
  sliver.points = {Point(0, 0, 0), Point(0.01, 0, 0), Point(0.005, 0.00866, 0), Point(0.005, 0.0029, 0.0002)};
  sliver.cells = {{0, 1, 2, 3}};
  sliver.update_adjacency();
  const Simulation_fitness bad = compute_simulation_fitness_3(sliver);
  ASSERT_EQ(bad.status, Mesh_status::success) << bad.message;
  EXPECT_EQ(bad.pushes, 4u); // every boundary vertex, there are fewer than 1000
  EXPECT_EQ(bad.inverted_tets, std::vector<Index>{0});
  EXPECT_GE(bad.pushes_inverting, 1u);
  EXPECT_EQ(bad.pushes_not_at_rest, 0u);
  // Which pushes did it: as many as counted, sorted, each a vertex of the mesh.
  EXPECT_EQ(bad.inverting_vertices.size(), bad.pushes_inverting);
  EXPECT_TRUE(std::is_sorted(bad.inverting_vertices.begin(), bad.inverting_vertices.end()));
  for(Index v : bad.inverting_vertices)
    EXPECT_LT(v, 4u);
  // In the mesh's numbering, not the solver's (which skips unused points):
  // the same sliver after an unused point names vertices of its tet.
  Mesh shifted;
  shifted.points = {Point(1, 1, 1)};
  shifted.points.insert(shifted.points.end(), sliver.points.begin(), sliver.points.end());
  shifted.cells = {{1, 2, 3, 4}};
  shifted.update_adjacency();
  const Simulation_fitness moved = compute_simulation_fitness_3(shifted);
  ASSERT_EQ(moved.inverting_vertices.size(), bad.inverting_vertices.size());
  for(std::size_t k = 0; k < moved.inverting_vertices.size(); ++k)
    EXPECT_EQ(moved.inverting_vertices[k], bad.inverting_vertices[k] + 1);

  // Kuhn tets (min dihedral 45 degrees) all come back.
  const Simulation_fitness fair = compute_simulation_fitness_3(kuhn_block(4, 4, 4, 0.01));
  ASSERT_EQ(fair.status, Mesh_status::success) << fair.message;
  EXPECT_EQ(fair.pushes, 98u); // 5^3 - 3^3 boundary vertices
  EXPECT_TRUE(fair.inverted_tets.empty());
  EXPECT_TRUE(fair.inverting_vertices.empty());
  EXPECT_EQ(fair.pushes_not_at_rest, 0u);
}

TEST(SimulationFitness, SameFiguresEveryRun)
{
  const Mesh m = kuhn_block(3, 3, 3, 0.01);
  const Simulation_fitness a = compute_simulation_fitness_3(m), b = compute_simulation_fitness_3(m);
  EXPECT_EQ(a.critical_time_step, b.critical_time_step);
  EXPECT_EQ(a.cg_iterations, b.cg_iterations);
  EXPECT_EQ(a.element_time_step, b.element_time_step);
  EXPECT_EQ(a.inverted_tets, b.inverted_tets);
}

#ifdef CGAL_LINKED_WITH_TBB
TEST(SimulationFitness, SameFiguresOnOneThreadAndAll)
{
  const Mesh m = jittered(kuhn_block(3, 3, 2, 0.01), 3, 0.002);
  const Simulation_fitness all = compute_simulation_fitness_3(m);
  Simulation_fitness one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_simulation_fitness_3(m);
  }
  EXPECT_EQ(one.critical_time_step, all.critical_time_step);
  EXPECT_EQ(one.element_time_step, all.element_time_step);
  EXPECT_EQ(one.cg_iterations, all.cg_iterations);
  EXPECT_EQ(one.pushes, all.pushes);
  EXPECT_EQ(one.pushes_inverting, all.pushes_inverting);
  EXPECT_EQ(one.inverted_tets, all.inverted_tets);
  EXPECT_EQ(one.inverting_vertices, all.inverting_vertices);
}
#endif

TEST(SimulationFitness, BadInputIsRefused)
{
  Mesh flat;
  flat.points = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(1, 1, 0)};
  flat.cells = {{0, 1, 2, 3}};
  try
  {
    compute_simulation_fitness_3(flat);
    FAIL() << "a flat tet was accepted";
  }
  catch(const Input_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("tet 0 is flat"), std::string::npos) << e.what();
  }
  Soft_tissue_material incompressible;
  incompressible.poisson_ratio = 0.5;
  EXPECT_THROW(compute_simulation_fitness_3(regular_tet(1), incompressible), Input_error);
  EXPECT_THROW(compute_simulation_fitness_3(Mesh()), Input_error);
}

TEST(SimulationFitness, CancelledByTheVisitor)
{
  struct Stop_at_push : Default_mesher_visitor
  {
    bool pushing = false;
    void on_stage_begin(const char* s) { pushing = std::string(s) == "mass-spring push"; }
    bool should_stop() const { return pushing; }
  } visitor;
  const Simulation_fitness f = compute_simulation_fitness_3(kuhn_block(2, 2, 2, 0.01), {}, {}, visitor);
  EXPECT_EQ(f.status, Mesh_status::cancelled);
  EXPECT_TRUE(std::isfinite(f.critical_time_step)); // what was measured before stays
}

TEST(ReadMesh, EveryFormatReadsBackWhatWasWritten)
{
  Mesh m = kuhn_block(2, 3, 2, 0.25);
  m.input_vertex.assign(m.points.size(), no_index);
  // The writers may renumber the points (.msh writes the boundary's first):
  // compare the tets as sets of coordinates.
  auto as_coordinates = [](const Mesh& mesh) {
    std::vector<std::array<std::array<double, 3>, 4>> tets;
    for(const auto& c : mesh.cells)
    {
      std::array<std::array<double, 3>, 4> t;
      for(int k = 0; k < 4; ++k)
        t[k] = {mesh.points[c[k]].x(), mesh.points[c[k]].y(), mesh.points[c[k]].z()};
      std::sort(t.begin(), t.end());
      tets.push_back(t);
    }
    std::sort(tets.begin(), tets.end());
    return tets;
  };
  const std::string dir = ::testing::TempDir();
  for(const char* ext : {".mesh", ".vtu", ".msh"})
  {
    const std::string path = dir + "/read_back" + ext;
    write_mesh(path, m);
    Read_mesh_report report;
    const Mesh back = read_mesh(path, &report);
    ASSERT_EQ(back.points.size(), m.points.size()) << ext;
    ASSERT_EQ(back.cells.size(), m.cells.size()) << ext;
    EXPECT_EQ(report.flipped_tets, 0u) << ext;
    EXPECT_EQ(report.unused_points, 0u) << ext;
    EXPECT_EQ(back.boundary.size(), m.boundary.size()) << ext;
    std::vector<std::array<double, 3>> a, b;
    for(const auto& p : m.points)
      a.push_back({p.x(), p.y(), p.z()});
    for(const auto& p : back.points)
      b.push_back({p.x(), p.y(), p.z()});
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << ext;
    for(const auto& c : back.cells)
      EXPECT_EQ(CGAL::orientation(back.points[c[0]], back.points[c[1]], back.points[c[2]], back.points[c[3]]),
                CGAL::POSITIVE);
    // The same tets (orientation checked above).
    EXPECT_EQ(as_coordinates(m), as_coordinates(back)) << ext;
    std::filesystem::remove(path);
  }
}

TEST(ReadMesh, ReordersNegativeTetsAndRefusesBadFiles)
{
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream os(dir + "/negative.mesh");
    os << "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
          "Tetrahedra\n1\n1 3 2 4 1\nEnd\n";
  }
  Read_mesh_report report;
  const Mesh m = read_mesh(dir + "/negative.mesh", &report);
  EXPECT_EQ(report.flipped_tets, 1u);
  EXPECT_EQ(CGAL::orientation(m.points[m.cells[0][0]], m.points[m.cells[0][1]], m.points[m.cells[0][2]],
                              m.points[m.cells[0][3]]),
            CGAL::POSITIVE);
  EXPECT_EQ(m.boundary.size(), 4u);
  {
    std::ofstream os(dir + "/range.mesh");
    os << "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
          "Tetrahedra\n1\n1 2 3 9 1\nEnd\n";
  }
  try
  {
    read_mesh(dir + "/range.mesh");
    FAIL() << "an index out of range was accepted";
  }
  catch(const Input_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("names point 8, out of range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh(dir + "/absent.vtu"), Input_error);
  EXPECT_THROW(read_mesh(dir + "/negative.xyz"), Input_error);
}
