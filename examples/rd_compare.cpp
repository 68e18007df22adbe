// rd_compare: the paper's Table 1, measured, for a list of inputs: the
// library's three meshers and the peers (CGAL Mesh_3, TetGen, Gmsh) at the
// same granularity, side by side, one markdown table per input on stdout.
// See `rd_compare --help`.
#include "baselines.h"
#include "cli_common.h"
#include "cli_meshers.h"
#include "cli_report.h"
#include "cli_simulation.h"

#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/traditional_delaunay_mesh_3.h>
#include <RevisedDelaunay/internal/io/atomic_file.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <cstdio>
#include <iostream>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <ostream>
#include <string>
#include <vector>

using namespace RevisedDelaunay;
namespace bl = RevisedDelaunay::baselines;

namespace {

const char* usage =
    "usage: rd_compare [options] INPUT...\n"
    "  INPUT                  closed triangle surfaces (.off, .obj, .stl, .ply)\n"
    "  --granularity N        cubes along the longest bbox side, h = side / N, for every mesher (default: 20)\n"
    "  --csv FILE             also write every number as CSV (one line per input and mesher)\n"
    "  --seed N               seed of the revised mesher's randomized steps (default: 0)\n"
    "  --tetgen PATH          TetGen executable, or 'none' (default: $RD_TETGEN, else tetgen on PATH)\n"
    "  --gmsh PATH            Gmsh executable, or 'none' (default: $RD_GMSH, else gmsh on PATH)\n"
    "  --time-limit S         kill an external mesher after S seconds (default: 600)\n"
    "  --match-tets on|off    rescale Mesh_3's sizes until its tet count is within 10% of the\n"
    "                         revised mesher's (default: on; off: the size mapping alone)\n"
    "  --simulation on|off    the simulation rows (rd_simulate's critical time step, CG iterations and\n"
    "                         the tets a mass-spring push inverts; default: on)\n"
    "  --unit mm|cm|m         the unit of the coordinates for the simulation rows (default: m)\n"
    "  --quiet                no progress on stderr\n"
    "  --help                 this text\n"
    "Columns: space, revised, traditional (this library), Mesh_3 (CGAL make_mesh_3, sizes from h and\n"
    "the tet count: see doc/benchmarks.md), TetGen -pY, TetGen -pq1.414, Gmsh (-3 -clmax h). A mesher that fails\n"
    "shows why in its column. Exit 0 when every input was read, 1 otherwise (no CSV is written then).\n";

struct Options
{
  std::vector<std::string> inputs;
  int granularity = 20;
  std::string csv;
  long seed = 0;
  std::string tetgen;
  std::string gmsh;
  double time_limit = 600;
  bool match_tets = true;
  bool simulation = true;
  Length_unit unit = Length_unit::metre;
  bool quiet = false;
};

Options parse(int argc, char** argv)
{
  Options o;
  rd_cli::for_each_argument(argc, argv, [&](const std::string& a, auto& value) {
    if(a == "--granularity")
      o.granularity = int(rd_cli::parse_int(a, value()));
    else if(a == "--csv")
      o.csv = value();
    else if(a == "--seed")
      o.seed = rd_cli::parse_int(a, value());
    else if(a == "--tetgen")
      o.tetgen = value();
    else if(a == "--gmsh")
      o.gmsh = value();
    else if(a == "--time-limit")
    {
      o.time_limit = rd_cli::parse_double(a, value());
      if(!(o.time_limit > 0))
        throw rd_cli::Usage_error("--time-limit must be > 0");
    }
    else if(a == "--match-tets")
    {
      const std::string v = value();
      if(v != "on" && v != "off")
        throw rd_cli::Usage_error("--match-tets expects on or off, got '" + v + "'");
      o.match_tets = (v == "on");
    }
    else if(a == "--simulation")
    {
      const std::string v = value();
      if(v != "on" && v != "off")
        throw rd_cli::Usage_error("--simulation expects on or off, got '" + v + "'");
      o.simulation = (v == "on");
    }
    else if(a == "--unit")
      o.unit = rd_cli::parse_unit(value());
    else if(a == "--quiet")
      o.quiet = true;
    else if(!a.empty() && a[0] == '-')
      throw rd_cli::Usage_error("unknown option " + a);
    else
      o.inputs.push_back(a);
  });
  if(o.inputs.empty())
    throw rd_cli::Usage_error("no input surface given");
  return o;
}

// One column of the table: how the mesher's run ended and, if it made a
// mesh, its report.
struct Column
{
  std::string name;
  std::string status = "ok"; // ok | invalid: ... | failed: ... | absent: ...
  bool has_report = false;
  Quality_report quality;
  double seconds = Quality_report::unavailable;
  std::string command;
  bool has_fitness = false;
  Simulation_fitness fitness;
  std::string fitness_error; // why there is no fitness, when there is none
};

// The quality report, then the simulation fitness with rd_simulate's
// defaults (no condition number: it needs a factorization per mesher).
void measure(Column& col, const Tetrahedral_mesh_3<>& mesh, const Surface_mesh_3& surface, const Options& o)
{
  col.quality = rd_cli::quality(mesh, &surface);
  col.has_report = true;
  if(!col.quality.validity.is_valid())
    col.status = "invalid: " + cli::describe_invalid(col.quality.validity);
  // The figures need positive tets only (a non-manifold boundary, as Mesh_3
  // may give, still simulates); the function refuses anything less.
  if(!o.simulation)
    return;
  try
  {
    Simulation_fitness_options so;
    so.unit = o.unit;
    so.condition_number = false;
    rd_cli::Stderr_progress_visitor quiet; // the figures' stages are not shown
    quiet.quiet = true;
    col.fitness = rd_cli::fitness(mesh, Soft_tissue_material(), so, quiet);
    col.has_fitness = true;
  }
  catch(const std::exception& e)
  {
    col.fitness_error = e.what();
  }
}

// The library's meshers, as `rd_mesh --algorithm all` runs them (defaults,
// same granularity; traditional keeps the convex hull, like vtkDelaunay3D).
Column run_own(const std::string& name, const Surface_mesh_3& surface, const Options& o,
               rd_cli::Stderr_progress_visitor& visitor)
{
  Column col;
  col.name = name;
  try
  {
    const auto start = std::chrono::steady_clock::now();
    Mesh_result_3<> result;
    if(name == "space")
    {
      Space_disassembling_options so;
      so.granularity = o.granularity;
      result = rd_cli::mesh_space(surface, so, visitor);
    }
    else if(name == "revised")
    {
      Revised_delaunay_options ro;
      ro.granularity = o.granularity;
      ro.seed = unsigned(o.seed);
      result = rd_cli::mesh_revised(surface, ro, cli::Policy_choice(), visitor);
    }
    else
      result = rd_cli::mesh_traditional(surface, Traditional_delaunay_options(), visitor);
    col.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if(result.status == Mesh_status::cancelled)
    {
      col.status = "failed: cancelled";
      return col;
    }
    measure(col, result.mesh, surface, o);
    // A mesh that lost what its mesher promises is shown, marked failed.
    if(result.status == Mesh_status::failed)
      col.status = "failed: " + result.failure;
  }
  catch(const std::exception& e)
  {
    col.status = std::string("failed: ") + e.what();
  }
  return col;
}

Column from_baseline(const std::string& name, bl::Baseline_result r, const Surface_mesh_3& surface,
                     const Options& o)
{
  Column col;
  col.name = name;
  col.seconds = r.seconds;
  col.command = r.command;
  if(r.status != bl::Run_status::ok)
  {
    col.status = std::string(to_string(r.status)) + ": " + r.message;
    return col;
  }
  try
  {
    measure(col, r.mesh, surface, o);
  }
  catch(const std::exception& e)
  {
    col.status = std::string("failed: ") + e.what();
    col.has_report = false;
  }
  return col;
}

// The rows of the table: the paper's Table 1 criteria plus the standard
// ones, read off cli_report.h's field list (same labels and formats as
// rd_mesh's table), and the time.
struct Row
{
  std::string label;
  std::string csv_key;
  std::function<std::string(const Column&)> table;
  std::function<std::string(const Column&)> csv;
};

std::string csv_number(double x)
{
  if(!std::isfinite(x))
    return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

const std::vector<Row>& rows()
{
  static const std::vector<Row> list = [] {
    std::vector<Row> r;
    r.push_back({"status", "status", [](const Column& c) { return c.status; },
                 [](const Column& c) { return c.status; }});
    auto field = [&r](const char* group, const char* key, const char* label = nullptr) {
      for(const cli::Quality_field& f : cli::quality_fields())
        if(std::string(f.group) == group && std::string(f.key) == key)
        {
          const cli::Quality_field copy = f;
          r.push_back({label ? label : f.label, std::string(group) + "." + key,
                       [copy](const Column& c) {
                         return c.has_report ? cli::detail::table_text(copy.kind, copy.get(c.quality)) : "—";
                       },
                       [copy](const Column& c) {
                         if(!c.has_report)
                           return std::string();
                         return copy.kind == cli::Quality_field::flag ? std::string(copy.get(c.quality) != 0 ? "1" : "0")
                                                                      : csv_number(copy.get(c.quality));
                       }});
          return;
        }
      throw std::logic_error(std::string("rd_compare: no quality field ") + group + "." + key);
    };
    field("mesh", "output_points");
    field("mesh", "output_tets");
    r.push_back({"time [s]", "time.seconds",
                 [](const Column& c) {
                   return std::isfinite(c.seconds) ? cli::detail::table_text(cli::Quality_field::real, c.seconds)
                                                   : std::string("—");
                 },
                 [](const Column& c) { return csv_number(c.seconds); }});
    field("slivers", "edge_sd", "slivers: edge SD/mean > 0.25 (paper)");
    field("slivers", "min_dihedral_below_5");
    field("slivers", "min_dihedral_below_10");
    field("mesh", "interior_tets");
    field("boundary", "input_vertices_preserved");
    field("boundary", "vertex_preservation");
    field("boundary", "input_facets_preserved");
    field("boundary", "facet_preservation");
    field("dihedral", "min_deg");
    field("shape", "min_radius_ratio");
    field("shape", "mean_radius_ratio");
    field("boundary", "hausdorff_distance");
    field("boundary", "hausdorff_over_diagonal");
    field("volume", "volume_error");
    // Simulation fitness (compute_simulation_fitness_3.h, doc/simulation.md).
    auto fitness = [&r](const char* label, const char* key, std::function<double(const Simulation_fitness&)> get,
                        bool integer) {
      r.push_back({label, std::string("simulation.") + key,
                   [get, integer](const Column& c) {
                     if(!c.has_fitness)
                       return c.fitness_error.empty() ? std::string("—") : "n/a: " + c.fitness_error;
                     const double v = get(c.fitness);
                     return integer ? std::to_string(static_cast<long long>(v)) : rd_cli::figure(v, 3);
                   },
                   [get](const Column& c) { return c.has_fitness ? csv_number(get(c.fitness)) : std::string(); }});
    };
    fitness("critical time step [s]", "critical_time_step",
            [](const Simulation_fitness& f) { return f.critical_time_step; }, false);
    fitness("smallest element step [s]", "min_element_time_step",
            [](const Simulation_fitness& f) { return f.min_element_time_step; }, false);
    fitness("CG iterations", "cg_iterations", [](const Simulation_fitness& f) { return double(f.cg_iterations); },
            true);
    fitness("tets inverted by the push", "inverted_tets",
            [](const Simulation_fitness& f) { return double(f.inverted_tets.size()); }, true);
    return r;
  }();
  return list;
}

// Markdown cells cannot hold '|' or line breaks.
std::string cell(std::string s)
{
  std::string out;
  for(char ch : s)
  {
    if(ch == '|')
      out += "\\|";
    else if(ch == '\n' || ch == '\r' || ch == '\t')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

void print_markdown(std::ostream& os, const std::string& input, const Surface_mesh_3& surface, int g, double h,
                    const std::vector<Column>& columns)
{
  os << "### " << std::filesystem::path(input).filename().string() << "\n\n"
     << surface.number_of_vertices() << " input vertices, " << surface.number_of_faces()
     << " input facets; granularity " << g << ", h = " << cli::detail::format("%.4g", h) << ".\n\n";
  os << "| criterion |";
  for(const Column& c : columns)
    os << ' ' << cell(c.name) << " |";
  os << "\n|---|";
  for(std::size_t i = 0; i < columns.size(); ++i)
    os << "---:|";
  os << '\n';
  for(const Row& row : rows())
  {
    os << "| " << cell(row.label) << " |";
    for(const Column& c : columns)
      os << ' ' << cell(row.table(c)) << " |";
    os << '\n';
  }
  os << '\n';
  for(const Column& c : columns)
    if(!c.command.empty())
      os << "- " << c.name << ": `" << c.command << "`\n";
  os << std::endl;
}

std::string csv_field(const std::string& s)
{
  if(s.find_first_of(",\"\n\r") == std::string::npos)
    return s;
  std::string out = "\"";
  for(char ch : s)
    out += (ch == '"') ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

} // namespace

int main(int argc, char** argv)
{
  Options o;
  try
  {
    o = parse(argc, argv);
    internal::check_granularity(o.granularity);
  }
  catch(const rd_cli::Usage_error& e)
  {
    if(*e.what())
      std::cerr << "rd_compare: " << e.what() << "\n";
    std::cerr << usage;
    return (*e.what()) ? 2 : 0;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_compare: error: " << e.what() << "\n";
    return 2;
  }

  rd_cli::Stderr_progress_visitor visitor;
  visitor.tool = "rd_compare";
  visitor.quiet = o.quiet;
  auto progress = [&](const std::string& text) {
    if(!o.quiet)
      std::cerr << "[rd_compare] " << text << std::endl;
  };

  std::ostringstream csv;
  csv.imbue(std::locale::classic());
  csv << "input,granularity,mesher";
  for(const Row& row : rows())
    csv << ',' << row.csv_key;
  csv << ",command\n";

  int failures = 0;
  for(const std::string& input : o.inputs)
  {
    try
    {
      progress(input + ": reading");
      const Surface_mesh_3 surface = rd_cli::read_surface(input);
      const double h = granularity_spacing(surface, o.granularity);
      std::vector<Column> columns;
      for(const char* name : {"space", "revised", "traditional"})
      {
        visitor.prefix = std::filesystem::path(input).filename().string() + ": " + name + ": ";
        columns.push_back(run_own(name, surface, o, visitor));
      }
      bl::External_options tetgen, gmsh;
      tetgen.program = o.tetgen;
      gmsh.program = o.gmsh;
      tetgen.time_limit = gmsh.time_limit = o.time_limit;
      const std::string stem = std::filesystem::path(input).filename().string() + ": ";
      auto peer = [&](const std::string& name, const std::function<bl::Baseline_result()>& run) {
        progress(stem + name + " ...");
        columns.push_back(from_baseline(name, run(), surface, o));
        progress(stem + name + ": " + columns.back().status + ", " +
                 cli::detail::table_text(cli::Quality_field::real, columns.back().seconds) + " s");
      };
      // Mesh_3 at the revised mesher's tet count (no single size factor
      // matches it on every input: see baselines.h).
      bl::Tet_count_target target;
      if(o.match_tets && columns[1].has_report)
        target.tets = columns[1].quality.output_tets;
      peer("Mesh_3", [&] { return bl::run_mesh_3(surface, o.granularity, bl::Mesh_3_size_mapping(), target); });
      peer("TetGen -pY", [&] { return bl::run_tetgen(surface, "pY", tetgen); });
      peer("TetGen -pq1.414", [&] { return bl::run_tetgen(surface, "pq1.414", tetgen); });
      peer("Gmsh", [&] { return bl::run_gmsh(surface, o.granularity, gmsh); });

      print_markdown(std::cout, input, surface, o.granularity, h, columns);
      for(const Column& c : columns)
      {
        csv << csv_field(input) << ',' << o.granularity << ',' << csv_field(c.name);
        for(const Row& row : rows())
          csv << ',' << csv_field(row.csv(c));
        csv << ',' << csv_field(c.command) << '\n';
      }
    }
    catch(const std::exception& e)
    {
      std::cerr << "rd_compare: error: " << input << ": " << e.what() << "\n";
      ++failures;
    }
  }

  if(failures > 0)
  {
    if(!o.csv.empty())
      std::cerr << "rd_compare: " << o.csv << " not written (" << failures << " input(s) failed)\n";
    return 1;
  }
  if(!o.csv.empty())
  {
    try
    {
      internal::write_file_atomically(o.csv, [&](std::ostream& os) { os << csv.str(); });
    }
    catch(const std::exception& e)
    {
      std::cerr << "rd_compare: error: " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}
