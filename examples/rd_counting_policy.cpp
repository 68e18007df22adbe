// rd_counting_policy: a predicate policy of the user's own, plugged into the
// revised mesher from outside the library. It counts the core's predicate
// calls by their sign and hands every call to the library's exact policy,
// so the mesh is the default one; the counts are what a robustness study
// reads (how often the core meets a degenerate sign). No library header is
// edited. Usage: rd_counting_policy [SURFACE.off] [GRANULARITY]
#include "cli_read_surface.h"
#include "cli_report.h"

#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

namespace {

/// A model of PredicatePolicy (doc/concepts.md): the exact policy, counted.
struct Counting_predicates
{
  static constexpr bool is_exact = true; // its signs are exact: the core may skip the visibility check
  static inline unsigned long long orientation_zero = 0, orientation_calls = 0, in_sphere_zero = 0,
                                   in_sphere_calls = 0;

  void set_coordinate_extent(double extent) { m_exact.set_coordinate_extent(extent); }

  template <class GT, class P>
  CGAL::Orientation orientation(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                RevisedDelaunay::Predicate_counters& c) const
  {
    const CGAL::Orientation o = m_exact.orientation(gt, p, q, r, s, c);
    ++orientation_calls;
    orientation_zero += o == CGAL::ZERO;
    return o;
  }

  template <class GT, class P>
  CGAL::Oriented_side side_of_oriented_sphere(const GT& gt, const P& p, const P& q, const P& r, const P& s,
                                              const P& t, RevisedDelaunay::Predicate_counters& c) const
  {
    const CGAL::Oriented_side o = m_exact.side_of_oriented_sphere(gt, p, q, r, s, t, c);
    ++in_sphere_calls;
    in_sphere_zero += o == CGAL::ON_ORIENTED_BOUNDARY;
    return o;
  }

private:
  RevisedDelaunay::Exact_predicates m_exact;
};

} // namespace

int main(int argc, char** argv)
{
  using namespace RevisedDelaunay;
  const std::string input = argc > 1 ? argv[1] : "femur.off";
  const int granularity = argc > 2 ? std::stoi(argv[2]) : 20;
  try
  {
    const Surface_mesh_3 surface = rd_cli::read_surface(input);
    Revised_delaunay_options options;
    options.granularity = granularity;
    const Mesh_result_3<> result =
        revised_delaunay_mesh_3<CGAL::Default, Core_policies<Counting_predicates>>(surface, options);
    if(result.status != Mesh_status::success)
    {
      std::fprintf(stderr, "rd_counting_policy: the revised mesher failed: %s\n", result.failure.c_str());
      return 1;
    }
    std::printf("%s at g = %d with a user-defined predicate policy: %zu tets\n", input.c_str(), granularity,
                result.mesh.cells.size());
    std::printf("orientation calls %llu (%llu zero), in-sphere calls %llu (%llu on the sphere)\n",
                Counting_predicates::orientation_calls, Counting_predicates::orientation_zero,
                Counting_predicates::in_sphere_calls, Counting_predicates::in_sphere_zero);
    const Quality_report q = compute_quality_3(result.mesh, &surface);
    cli::print_quality_table(std::cout, {{"revised (counted)", q}});
    if(Counting_predicates::orientation_calls == 0 || Counting_predicates::in_sphere_calls == 0)
    {
      std::fprintf(stderr, "rd_counting_policy: the policy was not called\n");
      return 1;
    }
    return q.validity.is_valid() ? 0 : 1;
  }
  catch(const std::exception& e)
  {
    std::fprintf(stderr, "rd_counting_policy: error: %s\n", e.what());
    return 1;
  }
}
