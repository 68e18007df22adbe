// rd_corotational_fem: a real-time soft-tissue simulation on a tet mesh, the
// use the paper's meshes are for (issue #16, item 5). Co-rotational linear
// P1 elements, implicit Euler, CG warm-started from the last frame's
// velocities; the body is clamped at its lowest 5% in z and pulled at its
// top. Prints frames per second and CG iterations per frame; writes a short
// VTU time series (a .pvd that ParaView opens) with --output.
//
//   rd_corotational_fem MESH [--frames N] [--unit mm|cm|m] [--preconditioner P] [--output DIR] [--threads N]
#include "cli_common.h"
#include "cli_simulation.h"
#include "fem_solver.h"

#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <RevisedDelaunay/read_mesh.h>
#include <RevisedDelaunay/write_mesh.h>


#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

using namespace RevisedDelaunay;
namespace sim = RevisedDelaunay::internal::simulation;
using rd_fem::conjugate_gradients;
using rd_fem::for_range;

namespace {

const char* usage =
    "usage: rd_corotational_fem MESH [options]\n"
    "  MESH               a tet mesh (.mesh, .vtu, .msh)\n"
    "  --frames N         simulated frames of 1/30 s (default: 90)\n"
    "  --unit mm|cm|m     the unit of the coordinates (default: m)\n"
    "  --material E,nu,rho  (default: 3000,0.45,1000)\n"
    "  --cg-tolerance T   CG's residual per frame, relative to the full pull's impulse (default: 1e-4)\n"
    "  --cg-iterations N  cap CG's iterations per frame, as real-time simulators do (default: none)\n"
    "  --preconditioner two-level|jacobi|ichol|cholesky  CG's (default: two-level):\n"
    "                     two-level: block Jacobi plus the rigid motions of vertex groups, solved\n"
    "                     exactly (built on the first frame's matrix, kept);\n"
    "                     jacobi: the diagonal; ichol / cholesky: the incomplete / complete\n"
    "                     Cholesky factor of the first frame's matrix, kept\n"
    "  --aggregate N      two-level: about N vertices per group (default: 48)\n"
    "  --refactor-after N two-level, cholesky: rebuild after a frame that took more than N\n"
    "                     iterations (default: never)\n"
    "  --output DIR       write DIR/frame_K.vtu every 10 frames and DIR/series.pvd\n"
    "  --threads N        threads for the element loop (default: all)\n"
    "  --quiet            no progress on stderr\n";

// The rotation of the polar decomposition F = R S, by Higham's iteration
// X <- (X + X^-T) / 2 (quadratic; a few steps from F). An inverted element
// (det F <= 0) takes its rotation from the SVD with the smallest singular
// direction flipped.
Eigen::Matrix3d rotation_of(const Eigen::Matrix3d& f)
{
  const double det = f.determinant();
  if(det > 1e-12 * std::pow(f.norm(), 3))
  {
    Eigen::Matrix3d x = f;
    for(int k = 0; k < 20; ++k)
    {
      const Eigen::Matrix3d next = 0.5 * (x + x.inverse().transpose());
      const double change = (next - x).squaredNorm();
      x = next;
      if(change < 1e-20)
        break;
    }
    return x;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  if((u * v.transpose()).determinant() < 0)
    u.col(2) = -u.col(2);
  return u * v.transpose();
}

} // namespace

int main(int argc, char** argv)
{
  std::string input, output;
  int frames = 90, threads = 0;
  bool quiet = false;
  double cg_tolerance = 1e-4;
  std::string preconditioner = "two-level";
  std::size_t per_aggregate = 48;
  long cg_max_iterations = 0;
  std::size_t refactor_after = std::size_t(-1) / 2;
  Soft_tissue_material material;
  Length_unit unit = Length_unit::metre;
  try
  {
    rd_cli::for_each_argument(argc, argv, [&](const std::string& a, auto& value) {
      if(a == "--frames")
        frames = int(rd_cli::parse_int(a, value()));
      else if(a == "--unit")
        unit = rd_cli::parse_unit(value());
      else if(a == "--material")
        material = rd_cli::parse_material(value());
      else if(a == "--cg-tolerance")
        cg_tolerance = rd_cli::parse_double(a, value());
      else if(a == "--cg-iterations")
        cg_max_iterations = rd_cli::parse_int(a, value());
      else if(a == "--preconditioner")
      {
        preconditioner = value();
        if(preconditioner != "jacobi" && preconditioner != "ichol" && preconditioner != "cholesky" && preconditioner != "two-level")
          throw rd_cli::Usage_error("--preconditioner expects two-level, jacobi, ichol or cholesky");
      }
      else if(a == "--aggregate")
        per_aggregate = std::size_t(std::max(1L, rd_cli::parse_int(a, value())));
      else if(a == "--refactor-after")
        refactor_after = std::size_t(rd_cli::parse_int(a, value()));
      else if(a == "--output")
        output = value();
      else if(a == "--threads")
        threads = int(rd_cli::parse_int(a, value()));
      else if(a == "--quiet")
        quiet = true;
      else if(!a.empty() && a[0] == '-')
        throw rd_cli::Usage_error("unknown option " + a);
      else
        input = a;
    });
    if(input.empty())
      throw rd_cli::Usage_error("no mesh given");
    if(frames < 1)
      throw rd_cli::Usage_error("--frames must be >= 1");
  }
  catch(const rd_cli::Usage_error& e)
  {
    if(*e.what())
      std::cerr << "rd_corotational_fem: " << e.what() << "\n";
    std::cerr << usage;
    return *e.what() ? 2 : 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_corotational_fem: error: " << e.what() << "\n";
    return 2;
  }
  try
  {
#ifdef CGAL_LINKED_WITH_TBB
    std::optional<tbb::global_control> limit;
    if(threads > 0)
      limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
#endif
    Tetrahedral_mesh_3<> mesh = read_mesh(input);
    const std::size_t n = mesh.points.size(), m = mesh.cells.size();
    const std::vector<Eigen::Vector3d> rest = sim::points_in_metres(mesh, metres_per_unit(unit));
    std::vector<sim::Linear_tet> tets(m);
    std::vector<Eigen::Matrix3d> rest_inverse(m); // Dm^-1
    for(std::size_t e = 0; e < m; ++e)
    {
      if(!sim::make_linear_tet(sim::corners(rest, mesh.cells[e]), tets[e]))
        throw Input_error(Input_error_kind::degenerate_faces, "tet " + std::to_string(e) + " is flat or inverted");
      Eigen::Matrix3d dm;
      for(int k = 0; k < 3; ++k)
        dm.col(k) = rest[mesh.cells[e][k + 1]] - rest[mesh.cells[e][0]];
      rest_inverse[e] = dm.inverse();
    }
    const sim::Lame_parameters lame = sim::lame_parameters(material.young_modulus, material.poisson_ratio);
    const std::vector<double> mass = sim::lumped_masses(n, mesh.cells, tets, material.density);

    // Clamped: the lowest 5% in z. Pulled: the boundary vertices within a
    // tenth of the height of the top, upward, ramped over the first second
    // to a total force that stretches the body by about a tenth.
    double zmin = 1e300, zmax = -1e300;
    for(const auto& p : rest)
    {
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
    const double height = zmax - zmin;
    std::vector<char> fixed(n, 0), pulled(n, 0);
    std::size_t n_fixed = 0, n_pulled = 0;
    for(std::size_t v = 0; v < n; ++v)
      if(rest[v].z() <= zmin + 0.05 * height)
      {
        fixed[v] = 1;
        ++n_fixed;
      }
    for(const Boundary_facet& f : mesh.boundary)
      for(Index v : f.vertices)
        if(rest[v].z() >= zmax - 0.1 * height && !fixed[v] && !pulled[v])
        {
          pulled[v] = 1;
          ++n_pulled;
        }
    double volume = 0;
    for(const auto& t : tets)
      volume += t.volume;
    const double area = volume / height; // a mean cross-section
    const double pull_total = 0.1 * material.young_modulus * area;

    const double dt = 1.0 / 30, alpha = 0.5, beta = 0.01; // Rayleigh damping D = alpha M + beta K
    std::vector<Eigen::Vector3d> x = rest;
    Eigen::VectorXd velocity = Eigen::VectorXd::Zero(Eigen::Index(3 * n));
    // CG's guess: the velocities extrapolated from the last two frames
    // (2 v - v_prev, a fifth fewer iterations); with a cap on the
    // iterations the last frame's, as the extrapolation's error would not
    // be removed and the run drifted away (doc/simulation.md).
    const bool extrapolate = cg_max_iterations <= 0;
    Eigen::VectorXd previous_velocity = velocity;
    sim::Block_matrix_3 system(n, mesh.cells);
    std::vector<std::array<Eigen::Vector3d, 4>> rotated_gradient(m);
    std::vector<Eigen::Matrix<double, 12, 1>> element_force(m);
    const double k_scale = dt * beta + dt * dt;
    const std::size_t n3 = 3 * n;
    Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> ichol;
    Eigen::SimplicialLDLT<sim::Sparse_matrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
    std::size_t builds = 0; // of a kept preconditioner
    rd_fem::Two_level_preconditioner two_level;
    // Each vertex's tets, its place in them and where their blocks go in
    // the vertex's columns: found once, not per frame.
    struct Incidence
    {
      Index cell;
      int q;
      std::array<std::size_t, 4> offset;
    };
    std::vector<std::vector<Incidence>> incident(n);
    for(Index e = 0; e < m; ++e)
      for(int q = 0; q < 4; ++q)
      {
        const Index v = mesh.cells[e][q];
        Incidence in{e, q, {}};
        for(int p = 0; p < 4; ++p)
          in.offset[std::size_t(p)] = system.block_offset(mesh.cells[e][p], v);
        incident[v].push_back(in);
      }

    if(!output.empty())
      std::filesystem::create_directories(output);
    std::vector<std::pair<int, std::string>> written;
    std::size_t total_iterations = 0, max_iterations = 0, last_iterations = 0;
    double element_seconds = 0, assembly_seconds = 0, solve_seconds = 0, setup_seconds = 0;
    double residual = 0, worst_residual = 0;
    // The load's impulse per frame at full pull, the scale of CG's residual.
    const double load_norm = dt * pull_total / std::sqrt(double(std::max<std::size_t>(n_pulled, 1)));
    const std::size_t cg_cap = cg_max_iterations > 0 ? std::size_t(cg_max_iterations) : 3 * n;
    const auto start = std::chrono::steady_clock::now();
    for(int frame = 0; frame < frames; ++frame)
    {
      auto lap = std::chrono::steady_clock::now();
      auto split = [&](double& acc) {
        const auto now = std::chrono::steady_clock::now();
        acc += std::chrono::duration<double>(now - lap).count();
        lap = now;
      };
      // Each element's rotation R and, in the rotated frame, the linear
      // elastic force of u = R^T x - X: with H = sum_b u_b g_b^T (g the
      // shape gradients), node a gets V sigma g_a, sigma = lambda tr(H) I +
      // mu (H + H^T): K u without the 12x12 K. The rotated stiffness
      // R K_ab R^T = V (lambda h_a h_b^T + mu h_b h_a^T + mu (h_a . h_b) I)
      // needs only the rotated gradients h = R g (R I R^T = I), kept here
      // and used by the assembly.
      for_range(m, [&](std::size_t e) {
        const auto& c = mesh.cells[e];
        Eigen::Matrix3d ds;
        for(int k = 0; k < 3; ++k)
          ds.col(k) = x[c[k + 1]] - x[c[0]];
        const Eigen::Matrix3d r = rotation_of(ds * rest_inverse[e]);
        Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
        for(int b = 0; b < 4; ++b)
          h.noalias() += (r.transpose() * x[c[b]] - rest[c[b]]) * tets[e].gradient[std::size_t(b)].transpose();
        Eigen::Matrix3d sigma = lame.mu * (h + h.transpose());
        sigma.diagonal().array() += lame.lambda * h.trace();
        for(int b = 0; b < 4; ++b)
        {
          const Eigen::Vector3d& g = tets[e].gradient[std::size_t(b)];
          element_force[e].segment<3>(3 * b) = r * (tets[e].volume * (sigma * g)); // elastic force, negated
          rotated_gradient[e][std::size_t(b)] = r * g;
        }
      });
      split(element_seconds);
      // Linearized implicit Euler, f_el(x + dt v') ~ f_el(x) - dt K_R v':
      // ((1 + dt alpha) M + (dt beta + dt^2) K_R) v' = M v + dt (f_el(x) + f_ext).
      // Assembled by column blocks (a vertex's), each from the vertex's own
      // elements: no two threads write one entry, and the sums' order is fixed.
      sim::Sparse_matrix& a = system.matrix();
      Eigen::VectorXd rhs(Eigen::Index(3 * n));
      // The mass terms go on the diagonal; a clamped vertex's rows and
      // columns are the identity's (its velocity stays 0).
      double* values = a.valuePtr();
      for_range(n, [&](std::size_t v) {
        system.clear_column(Index(v));
        const std::size_t stride = system.column_stride(Index(v));
        Eigen::Vector3d f = mass[v] * velocity.segment<3>(Eigen::Index(3 * v));
        for(const Incidence& in : incident[v])
        {
          const auto& c = mesh.cells[in.cell];
          for(int p = 0; p < 4; ++p)
          {
            if(fixed[v] || fixed[c[p]])
              continue;
            // Block (p, q) of k_scale R K R^T, q being v's place in the tet.
            const auto& h = rotated_gradient[in.cell];
            const Eigen::Vector3d& hp = h[std::size_t(p)];
            const Eigen::Vector3d& hq = h[std::size_t(in.q)];
            const double w = k_scale * tets[in.cell].volume;
            const double l = w * lame.lambda, u = w * lame.mu, d = u * hp.dot(hq);
            double* block = values + in.offset[p];
            for(int col = 0; col < 3; ++col)
              for(int row = 0; row < 3; ++row)
                block[col * stride + row] += l * hp[row] * hq[col] + u * hq[row] * hp[col] + (row == col ? d : 0.0);
          }
          f -= dt * element_force[in.cell].segment<3>(3 * in.q);
        }
        double* diagonal = values + system.block_offset(Index(v), Index(v));
        for(int i = 0; i < 3; ++i)
          diagonal[i * stride + i] += fixed[v] ? 1.0 : (1 + dt * alpha) * mass[v];
        rhs.segment<3>(Eigen::Index(3 * v)) = fixed[v] ? Eigen::Vector3d::Zero() : f;
      });
      const double ramp = std::min(1.0, (frame + 1) * dt);
      for(std::size_t v = 0; v < n; ++v)
      {
        if(pulled[v])
          rhs(Eigen::Index(3 * v + 2)) += dt * ramp * pull_total / double(n_pulled);
      }
      if(extrapolate)
        for_range(n3, [&](std::size_t i) {
          const Eigen::Index k = Eigen::Index(i);
          const double v = velocity[k];
          velocity[k] = 2 * v - previous_velocity[k];
          previous_velocity[k] = v;
        });
      split(assembly_seconds);
      std::size_t iterations;
      if(preconditioner == "jacobi")
      {
        Eigen::VectorXd inv_diag(a.cols());
        for(Eigen::Index i = 0; i < a.cols(); ++i)
          inv_diag[i] = 1 / a.coeff(i, i);
        iterations = conjugate_gradients(a, rhs, velocity, cg_tolerance, load_norm, cg_cap,
                                         [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
                                           for_range(n3, [&](std::size_t i) {
                                             z[Eigen::Index(i)] = inv_diag[Eigen::Index(i)] * r[Eigen::Index(i)];
                                           });
                                         },
                                         residual);
      }
      else if(preconditioner == "two-level")
      {
        if(frame == 0 || (refactor_after > 0 && last_iterations > refactor_after))
        {
          two_level.build(a, x, fixed, per_aggregate);
          split(setup_seconds);
          ++builds;
        }
        iterations = conjugate_gradients(
            a, rhs, velocity, cg_tolerance, load_norm, cg_cap,
            [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { two_level.apply(r, z); }, residual);
      }
      else if(preconditioner == "cholesky")
      {
        // The complete factor: few iterations, but its triangular solves
        // are serial and its fill large (measured in doc/simulation.md).
        if(frame == 0)
          ldlt.analyzePattern(a);
        if(frame == 0 || (refactor_after > 0 && last_iterations > refactor_after))
        {
          ldlt.factorize(a);
          ++builds;
          split(setup_seconds);
        }
        iterations = conjugate_gradients(
            a, rhs, velocity, cg_tolerance, load_norm, cg_cap,
            [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { z = ldlt.solve(r); }, residual);
      }
      else
      {
        // Incomplete Cholesky of the first frame's system, kept: the rotated
        // stiffness stays close to it while the rotations are moderate.
        if(frame == 0)
        {
          ichol.compute(a);
          split(setup_seconds);
          ++builds;
        }
        iterations = conjugate_gradients(
            a, rhs, velocity, cg_tolerance, load_norm, cg_cap,
            [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { z = ichol.solve(r); }, residual);
      }
      split(solve_seconds);
      total_iterations += iterations;
      last_iterations = iterations;
      worst_residual = std::max(worst_residual, residual);
      max_iterations = std::max(max_iterations, iterations);
      for(std::size_t v = 0; v < n; ++v)
        x[v] += dt * velocity.segment<3>(Eigen::Index(3 * v));

      if(!output.empty() && (frame % 10 == 0 || frame + 1 == frames))
      {
        Tetrahedral_mesh_3<> shot = mesh;
        const double s = 1 / metres_per_unit(unit);
        for(std::size_t v = 0; v < n; ++v)
          shot.points[v] = Tetrahedral_mesh_3<>::Point_3(s * x[v].x(), s * x[v].y(), s * x[v].z());
        const std::string name = "frame_" + std::to_string(frame) + ".vtu";
        write_vtu((std::filesystem::path(output) / name).string(), shot);
        written.emplace_back(frame, name);
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if(!output.empty())
    {
      std::ofstream pvd(std::filesystem::path(output) / "series.pvd");
      pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
      for(const auto& w : written)
        pvd << "    <DataSet timestep=\"" << w.first * dt << "\" file=\"" << w.second << "\"/>\n";
      pvd << "  </Collection>\n</VTKFile>\n";
    }
    double lift = 0;
    for(std::size_t v = 0; v < n; ++v)
      if(pulled[v])
        lift = std::max(lift, x[v].z() - rest[v].z());
    std::size_t inverted = 0;
    for(std::size_t e = 0; e < m; ++e)
    {
      sim::Linear_tet t;
      inverted += !sim::make_linear_tet(sim::corners(x, mesh.cells[e]), t);
    }
    std::cout << "| figure | value |\n|---|---|\n"
              << "| vertices / tets | " << n << " / " << m << " |\n"
              << "| clamped / pulled vertices | " << n_fixed << " / " << n_pulled << " |\n"
              << "| frames (dt = 1/30 s) | " << frames << " |\n"
              << "| frames per second | " << rd_cli::figure(frames / seconds, 4) << " |\n"
              << "| CG iterations per frame (mean / max) | " << rd_cli::figure(double(total_iterations) / frames, 4)
              << " / " << max_iterations << " |\n"
              << "| CG tolerance (of the full pull's impulse) / cap | " << cg_tolerance << " / "
              << (cg_max_iterations > 0 ? std::to_string(cg_max_iterations) : std::string("none")) << " |\n"
              << "| CG's guess | " << (extrapolate ? "2 v - v_prev" : "v") << " |\n"
              << "| preconditioner / builds | " << preconditioner
              << (preconditioner == "two-level" ? " (" + std::to_string(two_level.aggregates()) + " groups)" : std::string())
              << " / " << builds << " |\n"
              << "| preconditioner setup (s) | " << rd_cli::figure(setup_seconds, 3) << " |\n"
              << "| frames per second, setup excluded | " << rd_cli::figure(frames / (seconds - setup_seconds), 4) << " |\n"
              << "| ms per frame: elements / assembly / solve | " << rd_cli::figure(1e3 * element_seconds / frames, 3) << " / "
              << rd_cli::figure(1e3 * assembly_seconds / frames, 3) << " / " << rd_cli::figure(1e3 * solve_seconds / frames, 3) << " |\n"
              << "| worst residual at a frame's end | " << rd_cli::figure(worst_residual, 3) << " |\n"
              << "| largest lift of the pulled vertices (m) | " << rd_cli::figure(lift, 4) << " |\n"
              << "| tets inverted at the end | " << inverted << " |\n";
    if(!quiet && !output.empty())
      std::cerr << "[rd_corotational_fem] wrote " << written.size() << " frames and series.pvd to " << output << "\n";
    return 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_corotational_fem: error: " << e.what() << "\n";
    return 2;
  }
}
