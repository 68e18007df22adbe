// rd_implicit_oracle: Space-Disassembling of a domain given by a function
// of the user's, with no surface mesh: the ellipsoid x^2/a^2 + y^2/b^2 +
// z^2/c^2 < 1, through `Implicit_inside_oracle_3` (the functor-only model of
// InsideOracle_3). No library header is edited for this. Prints the quality
// report and the volume against the exact 4/3 pi a b c.
// Usage: rd_implicit_oracle [GRANULARITY] [A B C]
#include "cli_report.h"

#include <RevisedDelaunay/Implicit_inside_oracle_3.h>
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

int main(int argc, char** argv)
{
  using namespace RevisedDelaunay;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const int granularity = argc > 1 ? std::stoi(argv[1]) : 20;
  const double a = argc > 4 ? std::stod(argv[2]) : 2.0, b = argc > 4 ? std::stod(argv[3]) : 1.0,
               c = argc > 4 ? std::stod(argv[4]) : 0.7;
  try
  {
    auto inside = [=](const K::Point_3& p) {
      const double x = p.x() / a, y = p.y() / b, z = p.z() / c;
      return x * x + y * y + z * z < 1;
    };
    const auto oracle = make_implicit_inside_oracle_3<K>(inside, CGAL::Bbox_3(-a, -b, -c, a, b, c));
    Space_disassembling_options options;
    options.granularity = granularity;
    Default_mesher_visitor visitor;
    const Mesh_result_3<K> result = space_disassembling_mesh_3_with_oracle(oracle, options, visitor);
    if(result.status != Mesh_status::success)
    {
      std::fprintf(stderr, "rd_implicit_oracle: Space-Disassembling failed: %s\n", result.failure.c_str());
      return 1;
    }
    for(const std::string& n : result.notices)
      std::printf("note: %s\n", n.c_str());
    const Quality_report q = compute_quality_3(result.mesh, nullptr);
    double volume = 0;
    for(Index k = 0; k < result.mesh.cells.size(); ++k)
      volume += CGAL::to_double(result.mesh.volume(k));
    const double exact = 4.0 / 3.0 * 3.14159265358979323846 * a * b * c;
    std::printf("ellipsoid %g x %g x %g at g = %d: %zu tets, volume %.6g (exact %.6g, error %.3g%%)\n", a, b, c,
                granularity, result.mesh.cells.size(), volume, exact, 100 * std::abs(volume - exact) / exact);
    cli::print_quality_table(std::cout, {{"space (implicit)", q}});
    return q.validity.is_valid() ? 0 : 1;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "rd_implicit_oracle: error: %s\n", e.what());
    return 1;
  }
}
