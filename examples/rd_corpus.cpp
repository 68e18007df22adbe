// rd_corpus: the corpus check of the meshers' promises. For each input that
// passes the input checks, and for rotated and scaled copies of it, at each
// granularity: the revised mesher must give a valid (embedded) mesh keeping
// every input facet and vertex, Space-Disassembling a valid (embedded)
// mesh. Prints one line per run and a summary; exits 1 if any run broke a
// promise. See `rd_corpus --help`.
#include "cli_common.h"
#include "cli_meshers.h"
#include "cli_report.h"

#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include <CGAL/IO/OFF.h>
#include <CGAL/Real_timer.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace RevisedDelaunay;

namespace {

const char* usage =
    "usage: rd_corpus [options] INPUT...\n"
    "  --granularity LIST     comma-separated granularities (default: 5,10,20,40)\n"
    "  --variants LIST        comma-separated copies: original, rotate1, rotate2, scale1e-3, scale1e3\n"
    "                         (default: all five); rotateN, for any N, is the rotation of seed N\n"
    "  --algorithms LIST      revised,space (default: both)\n"
    "  --quiet                only the failures and the summary\n"
    "  --save-copies DIR      write each rotated or scaled copy to DIR (OFF, 17 digits), to rerun it\n"
    "Each line: input, copy, algorithm, g, verdict, tets, min dihedral, tets < 5 deg, seconds.\n";

std::vector<std::string> split(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while(std::getline(ss, item, ','))
    if(!item.empty())
      out.push_back(item);
  return out;
}

/// A rotation from a seed: a uniform random unit quaternion.
std::array<std::array<double, 3>, 3> rotation(unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  double q[4], len = 0;
  for(double& x : q)
  {
    x = n(rng);
    len += x * x;
  }
  len = std::sqrt(len);
  for(double& x : q)
    x /= len;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
           {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
           {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

/// The copy `variant` of `surface`, checked again (rounding may break it).
Surface_mesh_3 make_variant(const Surface_mesh_3& surface, const std::string& variant)
{
  Surface_mesh_3 copy = surface;
  if(variant == "original")
    return copy;
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  double scale = 1;
  const std::string digits = variant.size() > 6 && variant.compare(0, 6, "rotate") == 0 ? variant.substr(6) : "";
  if(!digits.empty() && digits.size() <= 9 && digits.find_first_not_of("0123456789") == std::string::npos)
    m = rotation(unsigned(std::stoul(digits))); // rotate1 and rotate2 are the defaults; any seed works
  else if(variant == "scale1e-3")
    scale = 1e-3;
  else if(variant == "scale1e3")
    scale = 1e3;
  else
    throw rd_cli::Usage_error("unknown variant '" + variant + "'");
  for(auto v : copy.vertices())
  {
    const auto& p = copy.point(v);
    const double x[3] = {p.x(), p.y(), p.z()};
    double y[3];
    for(int i = 0; i < 3; ++i)
      y[i] = scale * (m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2]);
    copy.point(v) = Surface_mesh_3::Point(y[0], y[1], y[2]);
  }
  Surface_input_report report;
  return rd_cli::prepare_surface(copy, Surface_input_options(), &report);
}

} // namespace

int main(int argc, char** argv)
{
  std::vector<int> granularities{5, 10, 20, 40};
  std::vector<std::string> variants{"original", "rotate1", "rotate2", "scale1e-3", "scale1e3"};
  std::vector<std::string> algorithms{"revised", "space"};
  std::vector<std::string> inputs;
  bool quiet = false;
  std::string save_dir;
  try
  {
    rd_cli::for_each_argument(argc, argv, [&](const std::string& a, auto& value) {
      if(a == "--granularity")
      {
        granularities.clear();
        for(const std::string& g : split(value()))
          granularities.push_back(int(rd_cli::parse_int(a, g)));
      }
      else if(a == "--variants")
        variants = split(value());
      else if(a == "--algorithms")
        algorithms = split(value());
      else if(a == "--quiet")
        quiet = true;
      else if(a == "--save-copies")
        save_dir = value();
      else if(!a.empty() && a[0] == '-')
        throw rd_cli::Usage_error("unknown option " + a);
      else
        inputs.push_back(a);
    });
    if(inputs.empty())
      throw rd_cli::Usage_error("no input given");
  }
  catch(const rd_cli::Usage_error& e)
  {
    if(*e.what())
      std::cerr << "rd_corpus: " << e.what() << "\n";
    std::cerr << usage;
    return *e.what() ? 2 : 0;
  }

  std::size_t runs = 0, broken = 0, rejected = 0, unmeshed_copies = 0;
  for(const std::string& path : inputs)
  {
    const std::string name = path.substr(path.find_last_of('/') + 1);
    Surface_mesh_3 surface;
    try
    {
      Surface_input_report report;
      surface = rd_cli::read_surface(path, Surface_input_options(), &report);
    }
    catch(const Input_error& e)
    {
      ++rejected;
      std::cout << name << " rejected: " << e.what() << "\n";
      continue;
    }
    for(const std::string& variant : variants)
    {
      Surface_mesh_3 copy;
      try
      {
        copy = make_variant(surface, variant);
        if(!save_dir.empty())
        {
          std::ofstream os(save_dir + "/" + name + "." + variant + ".off");
          if(!CGAL::IO::write_OFF(os, copy, CGAL::parameters::stream_precision(17)))
            throw std::runtime_error("cannot write a copy to " + save_dir);
        }
      }
      catch(const Input_error& e)
      {
        ++unmeshed_copies;
        std::cout << name << " " << variant << " not meshed: the rounded copy fails the input check: " << e.what()
                  << "\n";
        continue;
      }
      for(int g : granularities)
        for(const std::string& algorithm : algorithms)
        {
          ++runs;
          CGAL::Real_timer timer;
          timer.start();
          std::string verdict = "ok";
          Mesh_result_3<> result;
          rd_cli::Stderr_progress_visitor silent; // one line per run is printed below
          silent.quiet = true;
          try
          {
            if(algorithm == "revised")
            {
              Revised_delaunay_options o;
              o.granularity = g;
              result = rd_cli::mesh_revised(copy, o, cli::Policy_choice(), silent);
            }
            else
            {
              Space_disassembling_options o;
              o.granularity = g;
              result = rd_cli::mesh_space(copy, o, silent);
            }
          }
          catch(const std::exception& e)
          {
            verdict = std::string("error: ") + e.what();
          }
          timer.stop();
          Quality_options qo;
          qo.compute_hausdorff = false;
          double min_dihedral = Quality_report::unavailable;
          std::size_t below5 = 0;
          if(verdict == "ok")
          {
            const Quality_report q = rd_cli::quality(result.mesh, &copy, qo);
            min_dihedral = q.min_dihedral;
            below5 = q.slivers_min_dihedral_below_5;
            if(result.status != Mesh_status::success)
              verdict = "failed: " + (result.failure.empty() ? std::string(to_string(result.status)) : result.failure);
            else if(!q.validity.is_valid())
              verdict = "invalid: " + cli::describe_invalid(q.validity);
            else if(algorithm == "revised" && (!result.missing_facets.empty() || !result.missing_vertices.empty()))
              verdict = "lost " + std::to_string(result.missing_facets.size()) + " facets, " +
                        std::to_string(result.missing_vertices.size()) + " vertices";
          }
          const bool ok = verdict == "ok";
          broken += !ok;
          if(!ok || !quiet)
          {
            char line[256];
            std::snprintf(line, sizeof line, "%s %s %s g=%d %s tets=%zu min_dihedral=%.3g below5=%zu seconds=%.2f",
                          name.c_str(), variant.c_str(), algorithm.c_str(), g, ok ? "ok" : "BROKEN",
                          result.mesh.cells.size(), min_dihedral, below5, timer.time());
            std::cout << line << (ok ? "" : " (" + verdict + ")") << std::endl;
          }
        }
    }
  }
  std::cout << "summary: " << runs << " runs, " << broken << " broke a promise; " << rejected
            << " inputs rejected by the input check; " << unmeshed_copies
            << " rounded copies not meshed (they fail the input check)\n";
  return broken == 0 ? 0 : 1;
}
