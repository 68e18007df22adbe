// rd_exact_kernel: the revised mesher and the quality check in exact
// constructions (CGAL's Epeck), through geometric traits that count the
// predicate calls they answer. A non-zero count shows that the meshers'
// decisions go through the caller's traits and that no step converts to
// EPICK on the way. No library header is edited for this: the traits are
// defined here. Usage: rd_exact_kernel [SURFACE.off] [GRANULARITY]
// GCC 12 warns "may be used uninitialized" inside CGAL's Epic_converter
// (Sphere_3, reached by the AABB tree's distance queries in Epeck): a false
// positive in CGAL's code, instantiated here; nothing of ours is involved.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "cli_read_surface.h"
#include "cli_report.h"

#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

namespace {

/// Epeck, with the predicates the library uses wrapped to count their calls.
struct Counting_epeck : CGAL::Epeck
{
  static inline unsigned long long orientation_calls = 0, in_sphere_calls = 0, other_calls = 0;

  template <class Base, unsigned long long& counter>
  struct Counted : Base
  {
    template <class... Args>
    decltype(auto) operator()(const Args&... args) const
    {
      ++counter;
      return Base::operator()(args...);
    }
  };

  using Orientation_3 = Counted<CGAL::Epeck::Orientation_3, orientation_calls>;
  using Side_of_oriented_sphere_3 = Counted<CGAL::Epeck::Side_of_oriented_sphere_3, in_sphere_calls>;
  using Side_of_bounded_sphere_3 = Counted<CGAL::Epeck::Side_of_bounded_sphere_3, other_calls>;
  using Coplanar_orientation_3 = Counted<CGAL::Epeck::Coplanar_orientation_3, other_calls>;
  using Collinear_3 = Counted<CGAL::Epeck::Collinear_3, other_calls>;

  Orientation_3 orientation_3_object() const { return Orientation_3(); }
  Side_of_oriented_sphere_3 side_of_oriented_sphere_3_object() const { return Side_of_oriented_sphere_3(); }
  Side_of_bounded_sphere_3 side_of_bounded_sphere_3_object() const { return Side_of_bounded_sphere_3(); }
  Coplanar_orientation_3 coplanar_orientation_3_object() const { return Coplanar_orientation_3(); }
  Collinear_3 collinear_3_object() const { return Collinear_3(); }
};

} // namespace

int main(int argc, char** argv)
{
  using namespace RevisedDelaunay;
  const std::string input = argc > 1 ? argv[1] : "femur.off";
  const int granularity = argc > 2 ? std::stoi(argv[2]) : 10;
  try
  {
    const Surface_mesh_3 read = rd_cli::read_surface(input);
    CGAL::Surface_mesh<CGAL::Epeck::Point_3> surface; // the points converted once, exactly
    CGAL::copy_face_graph(read, surface);

    Revised_delaunay_options options;
    options.granularity = granularity;
    const Mesh_result_3<Counting_epeck> result = revised_delaunay_mesh_3<Counting_epeck>(surface, options);
    if(result.status != Mesh_status::success)
    {
      std::fprintf(stderr, "rd_exact_kernel: the revised mesher failed: %s\n", result.failure.c_str());
      return 1;
    }
    const unsigned long long mesher_orientation = Counting_epeck::orientation_calls,
                             mesher_in_sphere = Counting_epeck::in_sphere_calls;
    const Quality_report q = compute_quality_3(result.mesh, &read); // the input in double: for the Hausdorff distance and volume
    std::printf("%s at g = %d in Epeck: %zu vertices, %zu tets\n", input.c_str(), granularity,
                result.mesh.points.size(), result.mesh.cells.size());
    std::printf("predicate calls through the traits while meshing: orientation %llu, in-sphere %llu\n",
                mesher_orientation, mesher_in_sphere);
    std::printf("all predicate calls through the traits (mesher and quality check): orientation %llu, in-sphere %llu, "
                "other %llu\n",
                Counting_epeck::orientation_calls, Counting_epeck::in_sphere_calls, Counting_epeck::other_calls);
    cli::print_quality_table(std::cout, {{"revised (Epeck)", q}});
    if(mesher_orientation == 0 || mesher_in_sphere == 0)
    {
      std::fprintf(stderr, "rd_exact_kernel: the mesher bypassed the traits (no predicate call counted)\n");
      return 1;
    }
    return q.validity.is_valid() ? 0 : 1;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "rd_exact_kernel: error: %s\n", e.what());
    return 1;
  }
}
