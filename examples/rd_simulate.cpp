// rd_simulate: how fit a tet mesh is for soft-tissue simulation (issue #16):
// the explicit critical time step and the elements that set it, the
// implicit solve's CG iterations, and the tets a mass-spring push inverts.
// See `rd_simulate --help` and doc/simulation.md.
#include "cli_common.h"
#include "cli_meshers.h"
#include "cli_simulation.h"

#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <RevisedDelaunay/read_mesh.h>
#include <RevisedDelaunay/write_mesh.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <iostream>
#include <optional>
#include <string>

using namespace RevisedDelaunay;

namespace {

const char* usage =
    "usage: rd_simulate MESH [options]\n"
    "  MESH                   a tet mesh: .mesh (Medit), .vtu (VTK XML) or .msh (Gmsh 2.2/4.1 ASCII)\n"
    "  --material E,nu,rho    Young's modulus (Pa), Poisson's ratio, density (kg/m^3)\n"
    "                         (default: 3000,0.45,1000, soft tissue)\n"
    "  --unit mm|cm|m         the unit of the mesh's coordinates (default: m)\n"
    "  --clamp FRACTION       the implicit solve clamps the vertices in this lowest fraction of\n"
    "                         the z extent (default: 0.05)\n"
    "  --pushes N             boundary vertices pushed in the mass-spring check (default: 1000; 0: none)\n"
    "  --seed N               which boundary vertices are pushed (default: 0)\n"
    "  --no-condition         skip the condition number (a sparse Cholesky factorization)\n"
    "  --report table|json    how to print the figures (default: table)\n"
    "  --output F.vtu         also write the mesh with each tet's own critical time step\n"
    "                         (cell field critical_time_step) and the tets the push inverted\n"
    "  --threads N            threads for the push (default: all)\n"
    "  --quiet                no progress on stderr\n"
    "  --help                 this text\n"
    "Exit status: 0 when every figure was computed, 1 when a solver did not converge\n"
    "(the figures are printed), 2 for bad input or options.\n";

struct Options
{
  std::string input, output, report = "table";
  Soft_tissue_material material;
  Simulation_fitness_options fitness;
  int threads = 0;
  bool quiet = false;
};

Options parse(int argc, char** argv)
{
  Options o;
  rd_cli::for_each_argument(argc, argv, [&](const std::string& a, auto& value) {
    if(a == "--material")
      o.material = rd_cli::parse_material(value());
    else if(a == "--unit")
      o.fitness.unit = rd_cli::parse_unit(value());
    else if(a == "--clamp")
      o.fitness.clamp_fraction = rd_cli::parse_double(a, value());
    else if(a == "--pushes")
    {
      const long n = rd_cli::parse_int(a, value());
      if(n < 0)
        throw rd_cli::Usage_error("--pushes must be >= 0");
      o.fitness.mass_spring.pushes = std::size_t(n);
      o.fitness.mass_spring.run = n > 0;
    }
    else if(a == "--seed")
      o.fitness.mass_spring.seed = std::uint32_t(rd_cli::parse_int(a, value()));
    else if(a == "--no-condition")
      o.fitness.condition_number = false;
    else if(a == "--report")
    {
      o.report = value();
      if(o.report != "table" && o.report != "json")
        throw rd_cli::Usage_error("--report expects table or json, got '" + o.report + "'");
    }
    else if(a == "--output")
      o.output = value();
    else if(a == "--threads")
      o.threads = int(rd_cli::parse_int(a, value()));
    else if(a == "--quiet")
      o.quiet = true;
    else if(!a.empty() && a[0] == '-')
      throw rd_cli::Usage_error("unknown option " + a);
    else if(o.input.empty())
      o.input = a;
    else
      throw rd_cli::Usage_error("one mesh only, got '" + o.input + "' and '" + a + "'");
  });
  if(o.input.empty())
    throw rd_cli::Usage_error("no mesh given");
  if(!o.output.empty() && output_format_from_path(o.output) != Output_format::vtu)
    throw rd_cli::Usage_error("--output writes a .vtu file, got '" + o.output + "'");
  return o;
}

} // namespace

int main(int argc, char** argv)
{
  Options o;
  try
  {
    o = parse(argc, argv);
  }
  catch(const rd_cli::Usage_error& e)
  {
    if(*e.what())
      std::cerr << "rd_simulate: " << e.what() << "\n";
    std::cerr << usage;
    return (*e.what()) ? 2 : 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_simulate: error: " << e.what() << "\n";
    return 2;
  }
  try
  {
#ifdef CGAL_LINKED_WITH_TBB
    std::optional<tbb::global_control> thread_limit;
    if(o.threads > 0)
      thread_limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(o.threads));
#endif
    rd_cli::Stderr_progress_visitor visitor;
    visitor.tool = "rd_simulate";
    visitor.quiet = o.quiet;
    Read_mesh_report read_report;
    const Tetrahedral_mesh_3<> mesh = read_mesh(o.input, &read_report);
    if(read_report.flipped_tets)
      visitor.on_notice(std::to_string(read_report.flipped_tets) + " negatively oriented tets reordered");
    const Simulation_fitness f = rd_cli::fitness(mesh, o.material, o.fitness, visitor);
    if(o.report == "json")
      rd_cli::print_fitness_json(std::cout, f, o.material, o.fitness);
    else
      rd_cli::print_fitness_table(std::cout, f, o.material, o.fitness);
    if(!o.output.empty())
    {
      std::vector<double> inverted(mesh.cells.size(), 0.0);
      for(Index c : f.inverted_tets)
        inverted[c] = 1;
      write_vtu(o.output, mesh, {{"critical_time_step", f.element_time_step}, {"inverted_by_push", inverted}});
    }
    if(f.status != Mesh_status::success)
    {
      std::cerr << "rd_simulate: " << to_string(f.status) << ": " << f.message << "\n";
      return 1;
    }
    return 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_simulate: error: " << e.what() << "\n";
    return 2;
  }
}
