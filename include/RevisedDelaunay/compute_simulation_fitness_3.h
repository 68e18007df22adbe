// Fitness of a tetrahedral mesh for soft-tissue simulation (the paper's §4,
// Fig. 11), in the numbers a simulation team asks for: the explicit time
// step the mesh allows and which elements limit it, the iterations an
// implicit solve takes, and whether a mass-spring model of it inverts under
// a push.
#ifndef REVISED_DELAUNAY_COMPUTE_SIMULATION_FITNESS_3_H
#define REVISED_DELAUNAY_COMPUTE_SIMULATION_FITNESS_3_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesher_visitor.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/simulation/linear_elasticity.h>
#include <RevisedDelaunay/internal/simulation/mass_spring_push.h>

#include <CGAL/Real_timer.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace RevisedDelaunay {

/// The unit of the mesh's coordinates.
enum class Length_unit
{
  metre,
  centimetre,
  millimetre
};

inline double metres_per_unit(Length_unit u)
{
  switch(u)
  {
  case Length_unit::centimetre: return 1e-2;
  case Length_unit::millimetre: return 1e-3;
  default: return 1;
  }
}

/// A linear isotropic material, SI units. The default is soft tissue.
struct Soft_tissue_material
{
  double young_modulus = 3000;  ///< E, Pa
  double poisson_ratio = 0.45;  ///< nu, in (-1, 0.5)
  double density = 1000;        ///< rho, kg/m^3
};

/*!
 * \brief The mass-spring push of `compute_simulation_fitness_3()`.
 *
 * Springs on every edge (rest length = the edge's length, stiffness
 * E x rest length), lumped masses (a quarter of each incident tet's mass),
 * semi-implicit Euler with velocity damping: v <- (1 - damping) v + dt F/m,
 * then x <- x + dt v, dt half of Gershgorin's bound on the stable step. For
 * `pushes` boundary vertices drawn with `seed` (all of them if there are
 * fewer), one at a time from rest: the vertex moves inward along its normal
 * by `depth_fraction` of its shortest edge and is held there while the rest
 * relaxes, then released and relaxed again. A push is local: the vertices
 * within `rings` edge rings move, the next ring stays at rest. The damping
 * makes the fastest modes nearly critical, so the relaxation is quasi-static
 * (tissue does not ring) and a released vertex settles in the nearest rest
 * state: with 0.02, a flattened sliver may swing back through its plane by
 * inertia alone. A phase ends
 * when every move and acceleration of a step is below `rest_tolerance`
 * times the region's shortest spring, or after `max_steps` steps.
 */
struct Mass_spring_options
{
  bool run = true;
  std::size_t pushes = 1000;
  std::uint32_t seed = 0;
  double depth_fraction = internal::simulation::Push_parameters{}.depth_fraction;
  int rings = internal::simulation::Push_parameters{}.rings;
  double damping = internal::simulation::Push_parameters{}.damping;
  std::size_t max_steps = internal::simulation::Push_parameters{}.max_steps;
  double rest_tolerance = internal::simulation::Push_parameters{}.rest_tolerance;
};

/// Options of `compute_simulation_fitness_3()`.
struct Simulation_fitness_options
{
  Length_unit unit = Length_unit::metre;
  /// The implicit solve clamps the vertices in this lowest fraction of the z extent.
  double clamp_fraction = 0.05;
  double gravity = 9.81; ///< m/s^2, along -z
  /// Relative residual at which CG stops.
  double cg_tolerance = 1e-8;
  /// CG's iteration cap; 0: ten times the number of unknowns.
  std::size_t cg_max_iterations = 0;
  /// The clamped stiffness's extreme eigenvalues (a sparse Cholesky factorization).
  bool condition_number = true;
  /// How many of the elements that set the global step to report.
  std::size_t limiting_elements = 10;
  Mass_spring_options mass_spring;
};

/*!
 * \brief What `compute_simulation_fitness_3()` measures. Seconds, SI.
 *
 * - `critical_time_step` = 2 / sqrt(lambda_max(M^-1 K)), K the stiffness of
 *   the free body, M the lumped mass: the largest stable step of explicit
 *   central differences. `limiting_elements` are the tets holding most of the
 *   energy of the eigenvector (share in `limiting_energy_share`).
 * - `element_time_step[e]` = 2 / sqrt(lambda_max) of tet e's own 12x12
 *   stiffness with its own lumped mass: by the element eigenvalue theorem,
 *   their minimum is a lower bound of the global step.
 * - `surface_time_step_bound`: no mesh with this boundary can have a
 *   smallest element step above it (min over boundary triangles of its
 *   smallest altitude over the P-wave speed; doc/simulation.md).
 * - The implicit solve: gravity on the body clamped at the vertices in the
 *   lowest `clamp_fraction` of its z extent, Jacobi-preconditioned CG.
 * - `condition_number` = lambda_max / lambda_min of the clamped stiffness.
 */
struct Simulation_fitness
{
  static constexpr double unavailable = std::numeric_limits<double>::quiet_NaN();

  Mesh_status status = Mesh_status::success;
  std::string message; ///< why, when not a success

  std::size_t vertices = 0, tets = 0;

  // Explicit dynamics.
  double lambda_max = unavailable;
  double critical_time_step = unavailable;
  bool eigen_converged = false;
  std::vector<Index> limiting_elements;
  std::vector<double> limiting_energy_share;

  // Each element on its own.
  std::vector<double> element_time_step;
  double min_element_time_step = unavailable;
  Index min_element = no_index;
  double median_element_time_step = unavailable;
  double surface_time_step_bound = unavailable;

  // The implicit solve.
  std::size_t clamped_vertices = 0;
  std::size_t cg_iterations = 0;
  double cg_relative_residual = unavailable;
  bool cg_converged = false;
  double max_displacement = unavailable; ///< metres
  double stiffness_lambda_min = unavailable, stiffness_lambda_max = unavailable;
  double condition_number = unavailable;

  // The mass-spring push.
  std::size_t pushes = 0;
  std::size_t pushes_not_at_rest = 0;  ///< a phase hit max_steps
  std::size_t pushes_inverting = 0;    ///< pushes that left a tet inverted
  std::vector<Index> inverted_tets;    ///< every tet some push left inverted, sorted
  /// The pushed vertices whose push left a tet inverted, sorted: where to
  /// look (the push of one vertex may invert a neighbour's tets).
  std::vector<Index> inverting_vertices;

  std::vector<std::pair<std::string, double>> stage_times;
};

namespace internal {
namespace simulation {

// y = S K S x with S = M^-1/2: the symmetric form of M^-1 K for Spectra.
// (This class and the next are templates only so that including the header
// instantiates nothing: doc/index.md, "What including a header costs".)
template <class SparseMatrix>
class Mass_scaled_product
{
public:
  using Scalar = double;
  Mass_scaled_product(const SparseMatrix& k, const Eigen::VectorXd& s) : m_k(k), m_s(s) {}
  Eigen::Index rows() const { return m_k.rows(); }
  Eigen::Index cols() const { return m_k.cols(); }
  void perform_op(const double* in, double* out) const
  {
    const Eigen::Map<const Eigen::VectorXd> x(in, rows());
    Eigen::Map<Eigen::VectorXd> y(out, rows());
    y.noalias() = m_s.cwiseProduct(m_k * m_s.cwiseProduct(x));
  }

private:
  const SparseMatrix& m_k;
  const Eigen::VectorXd& m_s;
};

// y = (K - sigma I)^-1 x by a sparse LDL^T factorization (K is SPD once clamped).
template <class SparseMatrix>
class Cholesky_shift_solve
{
public:
  using Scalar = double;
  explicit Cholesky_shift_solve(const SparseMatrix& k) : m_k(k) {}
  Eigen::Index rows() const { return m_k.rows(); }
  Eigen::Index cols() const { return m_k.cols(); }
  void set_shift(double sigma)
  {
    SparseMatrix a = m_k;
    if(sigma != 0)
      for(Eigen::Index i = 0; i < a.rows(); ++i)
        a.coeffRef(i, i) -= sigma;
    m_solver.compute(a);
    m_ok = m_solver.info() == Eigen::Success;
  }
  void perform_op(const double* in, double* out) const
  {
    const Eigen::Map<const Eigen::VectorXd> x(in, rows());
    Eigen::Map<Eigen::VectorXd> y(out, rows());
    y = m_solver.solve(x);
  }
  bool ok() const { return m_ok; }

private:
  const SparseMatrix& m_k;
  Eigen::SimplicialLDLT<SparseMatrix> m_solver;
  bool m_ok = false;
};

template <class Op>
bool largest_eigenpair(Op& op, double& value, Eigen::VectorXd* vector)
{
  const Eigen::Index n = op.rows();
  if(n == 1)
  {
    double one = 1, y = 0;
    op.perform_op(&one, &y);
    value = y;
    if(vector)
      *vector = Eigen::VectorXd::Ones(1);
    return true;
  }
  Spectra::SymEigsSolver<Op> eigs(op, 1, std::min<Eigen::Index>(n, 20));
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 10000, 1e-12);
  if(eigs.info() != Spectra::CompInfo::Successful)
    return false;
  value = eigs.eigenvalues()(0);
  if(vector)
    *vector = eigs.eigenvectors().col(0);
  return true;
}

// Boundary faces (oriented outward) of the cells: the faces of one cell.
inline std::vector<std::array<Index, 3>> boundary_faces(const std::vector<std::array<Index, 4>>& cells)
{
  std::unordered_map<std::array<Index, 3>, std::pair<std::array<Index, 3>, int>, Vertex_triple_hash> faces;
  faces.reserve(cells.size() * 2);
  for(const auto& c : cells)
    for(int i = 0; i < 4; ++i)
    {
      const std::array<Index, 3> f{c[outward_facet[i][0]], c[outward_facet[i][1]], c[outward_facet[i][2]]};
      std::array<Index, 3> key = f;
      std::sort(key.begin(), key.end());
      auto it = faces.try_emplace(key, f, 0).first;
      ++it->second.second;
    }
  std::vector<std::array<Index, 3>> out;
  for(const auto& kv : faces)
    if(kv.second.second == 1)
      out.push_back(kv.second.first);
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace simulation
} // namespace internal

/*!
 * \brief The smallest element step any tet mesh with these boundary
 * triangles can have, at most: a tet on triangle T has an altitude no
 * larger than T's smallest altitude h_T, so its own step is at most
 * h_T / c_p, c_p = sqrt((lambda + 2 mu) / rho) (doc/simulation.md derives
 * it). `triangles` index `points`, which are in the mesh's unit.
 */
template <class Point_3>
double surface_forced_time_step(const std::vector<Point_3>& points,
                                const std::vector<std::array<Index, 3>>& triangles,
                                const Soft_tissue_material& material, Length_unit unit)
{
  const auto lame = internal::simulation::lame_parameters(material.young_modulus, material.poisson_ratio);
  const double wave_speed = std::sqrt((lame.lambda + 2 * lame.mu) / material.density);
  const double s = metres_per_unit(unit);
  double smallest = std::numeric_limits<double>::infinity();
  for(const auto& t : triangles)
  {
    Eigen::Vector3d p[3];
    for(int k = 0; k < 3; ++k)
      p[k] = s * Eigen::Vector3d(CGAL::to_double(points[t[k]].x()), CGAL::to_double(points[t[k]].y()),
                                 CGAL::to_double(points[t[k]].z()));
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    double longest = 0;
    for(int k = 0; k < 3; ++k)
      longest = std::max(longest, (p[(k + 1) % 3] - p[k]).norm());
    if(longest > 0)
      smallest = std::min(smallest, twice_area / longest);
  }
  return smallest / wave_speed;
}

/*!
 * \brief Measures how fit `mesh` is for soft-tissue simulation with linear
 * P1 tets of `material` (see `Simulation_fitness`). Throws `Input_error`
 * for an empty mesh, a flat or inverted tet (naming it) or a bad option.
 * The visitor sees the stages and may cancel (status `cancelled`). The
 * figures do not depend on the thread count.
 */
template <class GT, class Visitor = Default_mesher_visitor>
Simulation_fitness compute_simulation_fitness_3(const Tetrahedral_mesh_3<GT>& mesh,
                                                const Soft_tissue_material& material,
                                                const Simulation_fitness_options& options, Visitor& visitor)
{
  namespace sim = internal::simulation;
  using Cell = std::array<Index, 4>;
  auto bad = [](const std::string& what) { throw Input_error(Input_error_kind::invalid_parameter, what); };
  if(!(material.young_modulus > 0) || !std::isfinite(material.young_modulus))
    bad("Young's modulus must be > 0, got " + std::to_string(material.young_modulus));
  if(!(material.poisson_ratio > -1 && material.poisson_ratio < 0.5))
    bad("Poisson's ratio must be in (-1, 0.5), got " + std::to_string(material.poisson_ratio));
  if(!(material.density > 0) || !std::isfinite(material.density))
    bad("the density must be > 0, got " + std::to_string(material.density));
  if(!(options.clamp_fraction >= 0 && options.clamp_fraction < 1))
    bad("the clamp fraction must be in [0, 1), got " + std::to_string(options.clamp_fraction));
  if(!(options.cg_tolerance > 0))
    bad("the CG tolerance must be > 0");
  const Mass_spring_options& ms = options.mass_spring;
  if(ms.run && (!(ms.depth_fraction > 0) || !(ms.damping > 0 && ms.damping < 1) || ms.rings < 1 || ms.max_steps == 0 ||
                !(ms.rest_tolerance > 0)))
    bad("mass-spring options: depth_fraction > 0, damping in (0, 1), rings >= 1, max_steps >= 1 and "
        "rest_tolerance > 0 are required");
  if(mesh.cells.empty())
    throw Input_error(Input_error_kind::empty_input, "the mesh has no tets");

  Simulation_fitness r;
  auto stage = [&](const char* name, auto&& f) {
    if(visitor.should_stop())
    {
      r.status = Mesh_status::cancelled;
      r.message = std::string("cancelled before ") + name;
      return false;
    }
    visitor.on_stage_begin(name);
    CGAL::Real_timer timer;
    timer.start();
    f();
    timer.stop();
    visitor.on_stage_end(name, timer.time());
    r.stage_times.emplace_back(name, timer.time());
    return true;
  };

  // Only the vertices of some tet carry a mass: number them 0..n-1.
  std::vector<Index> dof_of(mesh.points.size(), no_index);
  std::vector<Index> vertex_of;
  std::vector<Cell> cells(mesh.cells.size());
  for(std::size_t e = 0; e < cells.size(); ++e)
    for(int a = 0; a < 4; ++a)
    {
      const Index v = mesh.cells[e][a];
      if(v >= mesh.points.size())
        throw Input_error(Input_error_kind::invalid_parameter,
                          "tet " + std::to_string(e) + " has vertex " + std::to_string(v) + " out of range");
      if(dof_of[v] == no_index)
      {
        dof_of[v] = Index(vertex_of.size());
        vertex_of.push_back(v);
      }
      cells[e][a] = dof_of[v];
    }
  const double unit = metres_per_unit(options.unit);
  std::vector<Eigen::Vector3d> x(vertex_of.size());
  {
    const std::vector<Eigen::Vector3d> all = sim::points_in_metres(mesh, unit);
    for(std::size_t i = 0; i < x.size(); ++i)
      x[i] = all[vertex_of[i]];
  }
  const std::size_t n = x.size();
  r.vertices = n;
  r.tets = cells.size();
  std::vector<sim::Linear_tet> tets(cells.size());
  for(std::size_t e = 0; e < cells.size(); ++e)
    if(!sim::make_linear_tet(sim::corners(x, cells[e]), tets[e]))
      throw Input_error(Input_error_kind::degenerate_faces,
                        "tet " + std::to_string(e) + " is flat or inverted (signed volume " +
                            std::to_string(tets[e].volume) + " m^3)");
  const sim::Lame_parameters lame = sim::lame_parameters(material.young_modulus, material.poisson_ratio);
  const std::vector<double> mass = sim::lumped_masses(n, cells, tets, material.density);
  const std::vector<std::array<Index, 3>> faces = sim::boundary_faces(cells);
  sim::Sparse_matrix k;

  const bool done =
      stage("element steps",
            [&] {
              const sim::Matrix6d root = sim::elasticity_root(lame);
              r.element_time_step.resize(cells.size());
              for(std::size_t e = 0; e < cells.size(); ++e)
              {
                const double lambda =
                    sim::element_stiffness_max_eigenvalue(tets[e], root) / (material.density * tets[e].volume / 4);
                r.element_time_step[e] = 2 / std::sqrt(lambda);
              }
              const auto it = std::min_element(r.element_time_step.begin(), r.element_time_step.end());
              r.min_element_time_step = *it;
              r.min_element = Index(it - r.element_time_step.begin());
              std::vector<double> sorted = r.element_time_step;
              std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
              r.median_element_time_step = sorted[sorted.size() / 2];
              r.surface_time_step_bound = surface_forced_time_step(mesh.points, [&] {
                std::vector<std::array<Index, 3>> original = faces;
                for(auto& f : original)
                  for(Index& v : f)
                    v = vertex_of[v];
                return original;
              }(), material, options.unit);
            }) &&
      stage("critical time step",
            [&] {
              k = sim::assemble_stiffness(n, cells, tets, lame);
              Eigen::VectorXd s(Eigen::Index(3 * n));
              for(std::size_t v = 0; v < n; ++v)
                s.segment<3>(Eigen::Index(3 * v)).setConstant(1 / std::sqrt(mass[v]));
              sim::Mass_scaled_product<sim::Sparse_matrix> op(k, s);
              Eigen::VectorXd mode;
              r.eigen_converged = sim::largest_eigenpair(op, r.lambda_max, &mode);
              if(!r.eigen_converged)
                return;
              r.critical_time_step = 2 / std::sqrt(r.lambda_max);
              // Which elements hold the mode's energy.
              const Eigen::VectorXd u = s.cwiseProduct(mode);
              std::vector<std::pair<double, Index>> share(cells.size());
              double total = 0;
              for(std::size_t e = 0; e < cells.size(); ++e)
              {
                double energy = 0;
                for(int a = 0; a < 4; ++a)
                  for(int b = 0; b < 4; ++b)
                    energy += u.segment<3>(3 * Eigen::Index(cells[e][a])).dot(
                        sim::stiffness_block(tets[e], lame, a, b) * u.segment<3>(3 * Eigen::Index(cells[e][b])));
                share[e] = {energy, Index(e)};
                total += energy;
              }
              const std::size_t keep = std::min(options.limiting_elements, share.size());
              std::partial_sort(share.begin(), share.begin() + std::ptrdiff_t(keep), share.end(),
                                [](const auto& a, const auto& b) {
                                  return a.first > b.first || (a.first == b.first && a.second < b.second);
                                });
              for(std::size_t i = 0; i < keep; ++i)
              {
                r.limiting_elements.push_back(share[i].second);
                r.limiting_energy_share.push_back(total > 0 ? share[i].first / total : 0);
              }
            }) &&
      stage("implicit solve", [&] {
        double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
        for(const auto& p : x)
        {
          zmin = std::min(zmin, p.z());
          zmax = std::max(zmax, p.z());
        }
        const double clamp_below = zmin + options.clamp_fraction * (zmax - zmin);
        std::vector<Eigen::Index> free_dof(3 * n, -1);
        Eigen::Index m = 0;
        for(std::size_t v = 0; v < n; ++v)
        {
          if(x[v].z() <= clamp_below)
          {
            ++r.clamped_vertices;
            continue;
          }
          for(int a = 0; a < 3; ++a)
            free_dof[3 * v + a] = m++;
        }
        if(m == 0)
          return;
        std::vector<Eigen::Triplet<double>> entries;
        entries.reserve(std::size_t(k.nonZeros()));
        for(Eigen::Index col = 0; col < k.outerSize(); ++col)
        {
          if(free_dof[std::size_t(col)] < 0)
            continue;
          for(sim::Sparse_matrix::InnerIterator it(k, col); it; ++it)
            if(free_dof[std::size_t(it.row())] >= 0)
              entries.emplace_back(free_dof[std::size_t(it.row())], free_dof[std::size_t(col)], it.value());
        }
        sim::Sparse_matrix kc(m, m);
        kc.setFromTriplets(entries.begin(), entries.end());
        entries.clear();
        entries.shrink_to_fit();
        Eigen::VectorXd f = Eigen::VectorXd::Zero(m);
        for(std::size_t v = 0; v < n; ++v)
          if(free_dof[3 * v + 2] >= 0)
            f(free_dof[3 * v + 2]) = -options.gravity * mass[v];
        Eigen::ConjugateGradient<sim::Sparse_matrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>>
            cg;
        cg.setTolerance(options.cg_tolerance);
        cg.setMaxIterations(Eigen::Index(options.cg_max_iterations ? options.cg_max_iterations : 10 * std::size_t(m)));
        cg.compute(kc);
        const Eigen::VectorXd u = cg.solve(f);
        r.cg_iterations = std::size_t(cg.iterations());
        r.cg_relative_residual = cg.error();
        r.cg_converged = cg.info() == Eigen::Success;
        double largest = 0;
        for(Eigen::Index i = 0; i + 2 < m; i += 3)
          largest = std::max(largest, u.segment<3>(i).norm());
        r.max_displacement = largest;
        if(!options.condition_number)
          return;
        Spectra::SparseSymMatProd<double> product(kc);
        double top = 0;
        if(sim::largest_eigenpair(product, top, nullptr))
          r.stiffness_lambda_max = top;
        if(m < 2)
          return;
        sim::Cholesky_shift_solve<sim::Sparse_matrix> inverse(kc);
        Spectra::SymEigsShiftSolver<sim::Cholesky_shift_solve<sim::Sparse_matrix>> eigs(inverse, 1, std::min<Eigen::Index>(m, 20), 0.0);
        if(!inverse.ok())
          return;
        eigs.init();
        eigs.compute(Spectra::SortRule::LargestMagn, 10000, 1e-10);
        if(eigs.info() == Spectra::CompInfo::Successful)
        {
          r.stiffness_lambda_min = eigs.eigenvalues()(0);
          r.condition_number = r.stiffness_lambda_max / r.stiffness_lambda_min;
        }
      });
  if(!done)
    return r;
  k.resize(0, 0);
  k.data().squeeze();

  if(ms.run)
  {
    // Boundary vertices and their area-weighted outward normals.
    std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
    std::vector<Index> surface;
    for(const auto& f : faces)
    {
      const Eigen::Vector3d w = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
      for(Index v : f)
      {
        normal[v] += w;
        surface.push_back(v);
      }
    }
    std::sort(surface.begin(), surface.end());
    surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
    const std::vector<std::size_t> drawn = sim::draw_indices(surface.size(), ms.pushes, ms.seed);
    const sim::Spring_graph graph = sim::make_spring_graph(x, cells);
    const sim::Push_parameters prm{material.young_modulus, ms.depth_fraction, ms.rings,
                                   ms.damping,             ms.max_steps,      ms.rest_tolerance};
    std::vector<Index> inverted;
    const bool pushed = stage("mass-spring push", [&] {
      // In batches, so that progress and cancellation are seen.
      const std::size_t batch = 64;
      for(std::size_t first = 0; first < drawn.size(); first += batch)
      {
        if(visitor.should_stop())
          return;
        const std::size_t count = std::min(batch, drawn.size() - first);
        const auto outcomes = sim::run_pushes(count, [&](std::size_t i) {
          const Index v = surface[drawn[first + i]];
          const double len = normal[v].norm();
          const Eigen::Vector3d inward = len > 0 ? Eigen::Vector3d(-normal[v] / len) : Eigen::Vector3d::Zero();
          return sim::push_vertex(v, inward, x, mass, graph, cells, prm);
        });
        for(const auto& o : outcomes)
        {
          ++r.pushes;
          r.pushes_not_at_rest += !o.converged;
          r.pushes_inverting += !o.inverted.empty();
          if(!o.inverted.empty())
            r.inverting_vertices.push_back(vertex_of[o.vertex]); // the mesh's numbering, not the solver's
          inverted.insert(inverted.end(), o.inverted.begin(), o.inverted.end());
        }
        visitor.on_progress("mass-spring push", first + count, drawn.size());
      }
    });
    std::sort(inverted.begin(), inverted.end());
    inverted.erase(std::unique(inverted.begin(), inverted.end()), inverted.end());
    r.inverted_tets = std::move(inverted);
    std::sort(r.inverting_vertices.begin(), r.inverting_vertices.end());
    if(!pushed || r.pushes < drawn.size())
    {
      r.status = Mesh_status::cancelled;
      r.message = "cancelled during the mass-spring push";
      return r;
    }
  }
  if(!r.eigen_converged)
  {
    r.status = Mesh_status::failed;
    r.message = "the largest eigenvalue of M^-1 K did not converge";
  }
  else if(!r.cg_converged && r.clamped_vertices < n)
  {
    r.status = Mesh_status::failed;
    r.message = "CG did not reach the relative residual " + std::to_string(options.cg_tolerance) + " in " +
                std::to_string(r.cg_iterations) + " iterations";
  }
  return r;
}

/// `compute_simulation_fitness_3()` without a visitor.
template <class GT>
Simulation_fitness compute_simulation_fitness_3(const Tetrahedral_mesh_3<GT>& mesh,
                                                const Soft_tissue_material& material = {},
                                                const Simulation_fitness_options& options = {})
{
  Default_mesher_visitor visitor;
  return compute_simulation_fitness_3(mesh, material, options, visitor);
}

} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_COMPUTE_SIMULATION_FITNESS_3_H
