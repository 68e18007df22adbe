// rd_mesh: meshes a closed surface with the library's algorithms and reports
// the quality. See `rd_mesh --help`.
#include "cli_common.h"
#include "cli_report.h"

#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/write_mesh.h>

#include <iostream>
#include <string>
#include <vector>

namespace {

const char* usage =
    "usage: rd_mesh INPUT [options]\n"
    "  INPUT                  closed triangle surface (.off, .obj, .stl, .ply)\n"
    "  --algorithm A          space | revised | traditional | all   (default: space)\n"
    "  --granularity N        cubes along the longest side of the bounding box (default: 10)\n"
    "  --output FILE          .mesh (Medit), .vtu (VTK), .msh (Gmsh 4.1), .node (TetGen)\n"
    "  --report R             table | json   (default: table, on stdout)\n"
    "  --seed N               random seed of the randomized steps (default: 0)\n"
    "  --repair               fill the holes of an open surface\n"
    "  --quiet                no progress on stderr\n"
    "  --help                 this text\n";

struct Options
{
  std::string input;
  std::string algorithm = "space";
  int granularity = 10;
  std::string output;
  std::string report = "table";
  long seed = 0;
  bool repair = false;
  bool quiet = false;
};

Options parse(int argc, char** argv)
{
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for(std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if(i + 1 >= args.size())
        throw rd_cli::Usage_error("option " + a + " needs a value");
      return args[++i];
    };
    if(a == "--help" || a == "-h")
      throw rd_cli::Usage_error("");
    else if(a == "--algorithm")
      o.algorithm = value();
    else if(a == "--granularity")
      o.granularity = int(rd_cli::parse_int(a, value()));
    else if(a == "--output")
      o.output = value();
    else if(a == "--report")
      o.report = value();
    else if(a == "--seed")
      o.seed = rd_cli::parse_int(a, value());
    else if(a == "--repair")
      o.repair = true;
    else if(a == "--quiet")
      o.quiet = true;
    else if(!a.empty() && a[0] == '-')
      throw rd_cli::Usage_error("unknown option " + a);
    else if(o.input.empty())
      o.input = a;
    else
      throw rd_cli::Usage_error("more than one input: " + o.input + " and " + a);
  }
  if(o.input.empty())
    throw rd_cli::Usage_error("no input surface given");
  if(o.algorithm != "space" && o.algorithm != "revised" && o.algorithm != "traditional" && o.algorithm != "all")
    throw rd_cli::Usage_error("unknown algorithm '" + o.algorithm + "'");
  if(o.report != "table" && o.report != "json")
    throw rd_cli::Usage_error("unknown report '" + o.report + "'");
  return o;
}

using namespace RevisedDelaunay;
using RevisedDelaunay::cli::Quality_columns;

Mesh_result_3<> run_algorithm(const std::string& algorithm, const Surface_mesh_3& surface, const Options& o,
                              rd_cli::Stderr_progress_visitor& visitor)
{
  if(algorithm == "space")
  {
    Space_disassembling_options so;
    so.granularity = o.granularity;
    return space_disassembling_mesh_3(surface, so, visitor);
  }
  throw std::runtime_error("algorithm '" + algorithm + "' is not yet available");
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
      std::cerr << "rd_mesh: " << e.what() << "\n";
    std::cerr << usage;
    return (*e.what()) ? 2 : 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_mesh: error: " << e.what() << "\n";
    return 2;
  }

  try
  {
    internal::check_granularity(o.granularity);
    if(!o.output.empty())
      output_format_from_path(o.output); // refuse an unknown format before the work
    if(o.algorithm == "all" && !o.output.empty())
      throw Input_error(Input_error_kind::invalid_parameter, "--output needs a single --algorithm, not 'all'");

    rd_cli::Stderr_progress_visitor visitor;
    visitor.tool = "rd_mesh";
    visitor.quiet = o.quiet;

    Surface_input_options in_options;
    in_options.repair = o.repair;
    Surface_input_report in_report;
    visitor.on_stage_begin("read surface");
    CGAL::Real_timer timer;
    timer.start();
    const Surface_mesh_3 surface = read_surface(o.input, in_options, &in_report);
    visitor.on_stage_end("read surface", timer.time());
    for(const std::string& n : in_report.notices)
      visitor.on_notice(n);

    const std::vector<std::string> algorithms =
        (o.algorithm == "all") ? std::vector<std::string>{"space", "traditional", "revised"}
                               : std::vector<std::string>{o.algorithm};
    Quality_columns columns;
    for(const std::string& algorithm : algorithms)
    {
      visitor.prefix = (algorithms.size() > 1) ? algorithm + ": " : "";
      Mesh_result_3<> result = run_algorithm(algorithm, surface, o, visitor);
      if(result.status != Mesh_status::success)
        throw std::runtime_error(algorithm + " mesher " + to_string(result.status));
      for(const std::string& n : result.notices)
        visitor.on_notice(n);
      Quality_report q = compute_quality_3(result.mesh, &surface);
      q.stage_times = result.stage_times;
      if(!q.validity.is_valid())
        throw std::runtime_error(algorithm + " mesher produced an invalid mesh (" +
                                 std::to_string(q.validity.inverted_cells) + " inverted, " +
                                 std::to_string(q.validity.flat_cells) + " flat, " +
                                 std::to_string(q.validity.non_conforming_facets) + " non-conforming facets, " +
                                 (q.validity.boundary_is_closed_manifold() ? "closed" : "non-manifold") +
                                 " boundary)");
      if(!o.output.empty())
        write_mesh(o.output, result.mesh);
      columns.emplace_back(algorithm, std::move(q));
    }
    if(o.report == "json")
      cli::print_quality_json(std::cout, columns);
    else
      cli::print_quality_table(std::cout, columns);
    return 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_mesh: error: " << e.what() << "\n";
    return 1;
  }
}
