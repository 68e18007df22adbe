// rd_delaunay: tetrahedralize a point cloud with the Delaunay insertion core.
//
//   rd_delaunay POINTS.xyz [--predicates exact|inexact] [--jitter X]
//               [--location walk|grid] [--visibility on|off] [--seed N]
//               [--order sorted|input] [--output OUT.mesh] [--report text|json] [--quiet]
//
// --order input inserts the points in the file's order (the paper's scan
// order for a grid written row by row), not in BRIO/Hilbert order.
//
// Reads one point per line (x y z; blank lines and lines starting with '#'
// are skipped), inserts them into the bounding cube and prints the statistics
// on stdout (progress on stderr). The insertion time excludes I/O. Option
// strings become template instantiations in cli_policies.h.
#include "cli_policies.h"

#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/delaunay/delaunay_validation.h>
#include <RevisedDelaunay/write_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Real_timer.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace RD = RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

namespace {

struct Options
{
  std::string input, output;
  bool exact = true, grid = false, json = false, quiet = false, sorted = true;
  int visibility = -1; // -1: the policy's default
  double jitter = 0.0;
  std::uint64_t seed = 0;
};

[[noreturn]] void usage_error(const std::string& msg)
{
  throw RD::Input_error(RD::Input_error_kind::invalid_parameter, msg);
}

Options parse(int argc, char** argv)
{
  Options o;
  auto value = [&](int& i) -> std::string {
    if(i + 1 >= argc)
      usage_error(std::string("option ") + argv[i] + " needs a value");
    return argv[++i];
  };
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if(a == "--predicates")
    {
      const std::string v = value(i);
      if(v != "exact" && v != "inexact")
        usage_error("--predicates must be exact or inexact, not '" + v + "'");
      o.exact = (v == "exact");
    }
    else if(a == "--location")
    {
      const std::string v = value(i);
      if(v != "walk" && v != "grid")
        usage_error("--location must be walk or grid, not '" + v + "'");
      o.grid = (v == "grid");
    }
    else if(a == "--visibility")
    {
      const std::string v = value(i);
      if(v != "on" && v != "off")
        usage_error("--visibility must be on or off, not '" + v + "'");
      o.visibility = (v == "on");
    }
    else if(a == "--jitter")
    {
      const std::string v = value(i);
      char* end = nullptr;
      o.jitter = std::strtod(v.c_str(), &end);
      if(end == v.c_str() || *end != '\0' || !(o.jitter >= 0.0) || !std::isfinite(o.jitter))
        usage_error("--jitter must be a number >= 0, not '" + v + "'");
    }
    else if(a == "--seed")
    {
      const std::string v = value(i);
      char* end = nullptr;
      o.seed = std::strtoull(v.c_str(), &end, 10);
      if(end == v.c_str() || *end != '\0' || v[0] == '-')
        usage_error("--seed must be a non-negative integer, not '" + v + "'");
    }
    else if(a == "--output")
      o.output = value(i);
    else if(a == "--report")
    {
      const std::string v = value(i);
      if(v != "json" && v != "text")
        usage_error("--report must be text or json, not '" + v + "'");
      o.json = (v == "json");
    }
    else if(a == "--quiet")
      o.quiet = true;
    else if(a == "--order")
    {
      const std::string v = value(i);
      if(v != "sorted" && v != "input")
        usage_error("--order must be sorted or input, not '" + v + "'");
      o.sorted = (v == "sorted");
    }
    else if(!a.empty() && a[0] == '-')
      usage_error("unknown option '" + a + "'");
    else if(o.input.empty())
      o.input = a;
    else
      usage_error("more than one input file ('" + o.input + "', '" + a + "')");
  }
  if(o.input.empty())
    usage_error("usage: rd_delaunay POINTS.xyz [--predicates exact|inexact] [--jitter X] "
                "[--location walk|grid] [--visibility on|off] [--seed N] [--order sorted|input] "
                "[--output OUT.mesh] [--report text|json]");
  if(!o.output.empty())
    RD::output_format_from_path(o.output); // reject a bad extension before the work
  return o;
}

std::vector<Point> read_xyz(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw RD::Input_error(RD::Input_error_kind::missing_file, "cannot open '" + path + "'");
  std::vector<Point> pts;
  std::string line;
  std::size_t number = 0;
  while(std::getline(in, line))
  {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if(first == std::string::npos || line[first] == '#')
      continue;
    std::istringstream ls(line);
    double x, y, z;
    std::string rest;
    if(!(ls >> x >> y >> z) || (ls >> rest))
      throw RD::Input_error(RD::Input_error_kind::unreadable_file,
                            path + ":" + std::to_string(number) + ": expected three numbers 'x y z'");
    if(!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw RD::Input_error(RD::Input_error_kind::non_finite_coordinates,
                            path + ":" + std::to_string(number) + ": coordinates are not finite");
    pts.emplace_back(x, y, z);
  }
  if(pts.empty())
    throw RD::Input_error(RD::Input_error_kind::empty_input, path + ": no points");
  return pts;
}

struct Field
{
  std::string name;
  double value;
};

template <class DT>
int run(const Options& o, const std::vector<Point>& pts)
{
  DT dt(pts);
  dt.set_spatial_sort(o.sorted);
  RD::Disarrangement_options jitter;
  jitter.magnitude = o.jitter;
  jitter.seed = o.seed;
  if(!o.quiet)
    std::cerr << "[rd_delaunay] inserting " << pts.size() << " points ..." << std::endl;
  CGAL::Real_timer timer;
  timer.start();
  const RD::Insert_report rep = dt.insert(pts, nullptr, jitter);
  timer.stop();
  const auto v = RD::internal::validate_delaunay(dt, 100000);
  const auto& s = dt.statistics();
  const std::vector<Field> fields{
      {"points", double(pts.size())},
      {"inserted", double(rep.inserted)},
      {"duplicates", double(rep.duplicates)},
      {"outside", double(rep.outside)},
      {"failed", double(rep.failed)},
      {"reinserted", double(rep.reinserted)},
      {"lost", double(rep.lost_points.size())},
      {"location_failures", double(s.location_failures)},
      {"invalid_cavities", double(s.invalid_cavities)},
      {"empty_cavities", double(s.empty_cavities)},
      {"vertices", double(dt.number_of_vertices())},
      {"tets", double(dt.number_of_cells())},
      {"mean_cavity_cells", s.mean_cavity_cells()},
      {"max_cavity_cells", double(s.max_cavity_cells)},
      {"in_sphere_calls", double(s.predicates.in_sphere_calls)},
      {"orientation_calls", double(s.predicates.orientation_calls)},
      {"filter_failures", double(s.predicates.filter_failures)},
      {"visibility_repairs", double(s.visibility_repairs)},
      {"repaired_cavities", double(s.repaired_cavities)},
      {"locations", double(s.walks)},
      {"walk_steps", double(s.walk_steps)},
      {"location_tests", double(s.location_tests)},
      {"steps_per_location", s.walks ? double(s.walk_steps + s.location_tests) / double(s.walks) : 0.0},
      {"walk_fallbacks", double(s.walk_fallbacks)},
      {"flat_or_inverted_created", double(s.flat_or_inverted_created)},
      {"inverted_tets", double(v.inverted)},
      {"flat_tets", double(v.flat)},
      {"non_conforming_faces", double(v.non_conforming)},
      {"overlap", v.overlap()},
      {"faces_checked", double(v.faces_checked)},
      {"non_delaunay_faces", double(v.non_delaunay)},
      {"bytes", double(dt.memory_bytes())},
      {"time_disarrange_s", s.time_disarrange},
      {"time_sort_s", s.time_sort},
      {"time_insert_s", s.time_insert},
      {"time_reinsert_s", s.time_reinsert},
      {"time_total_s", timer.time()},
      {"points_per_s", timer.time() > 0 ? double(rep.inserted) / timer.time() : 0.0},
  };
  if(!o.output.empty())
  {
    if(!o.quiet)
      std::cerr << "[rd_delaunay] writing " << o.output << std::endl;
    RD::write_mesh(o.output, dt.to_mesh(false));
  }
  std::cout.precision(10);
  if(o.json)
  {
    std::cout << "{\n  \"predicates\": \"" << (o.exact ? "exact" : "inexact") << "\",\n  \"location\": \""
              << (o.grid ? "grid" : "walk") << "\",\n  \"visibility\": "
              << (DT::Cavity_policy::enabled ? "true" : "false") << ",\n  \"jitter\": " << o.jitter
              << ",\n  \"seed\": " << o.seed;
    for(const Field& f : fields)
      std::cout << ",\n  \"" << f.name << "\": " << f.value;
    std::cout << "\n}\n";
  }
  else
  {
    std::cout << "predicates " << (o.exact ? "exact" : "inexact") << ", location " << (o.grid ? "grid" : "walk")
              << ", visibility " << (DT::Cavity_policy::enabled ? "on" : "off") << ", jitter " << o.jitter
              << ", seed " << o.seed << "\n";
    for(const Field& f : fields)
      std::cout << f.name << " " << f.value << "\n";
  }
  return EXIT_SUCCESS;
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    const Options o = parse(argc, argv);
    const std::vector<Point> pts = read_xyz(o.input);
    RD::cli::Policy_choice choice; // strings become instantiations in cli_policies.h
    choice.predicates = o.exact ? "exact" : "inexact";
    choice.location = o.grid ? "grid" : "walk";
    choice.visibility = o.visibility < 0 ? "auto" : (o.visibility == 1 ? "on" : "off");
    return RD::cli::with_core_policies(choice, [&](auto tag) {
      using P = typename decltype(tag)::type;
      return run<RD::Delaunay_3<K, typename P::Predicates, typename P::Location, typename P::Cavity>>(o, pts);
    });
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_delaunay: error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
