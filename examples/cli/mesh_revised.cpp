// rd_cli::mesh_revised (cli_meshers.h): the revised mesher, once for each of
// the 12 policy combinations the command line can name. Its own translation
// unit, the build's longest, so that the other one compiles beside it.
#include "../cli_meshers.h"

namespace rd_cli {

Mesh_result mesh_revised(const RevisedDelaunay::Surface_mesh_3& surface,
                         const RevisedDelaunay::Revised_delaunay_options& options,
                         const RevisedDelaunay::cli::Policy_choice& policies, Stderr_progress_visitor& visitor)
{
  return RevisedDelaunay::cli::with_core_policies(policies, [&](auto tag) {
    using Policies = typename decltype(tag)::type;
    return RevisedDelaunay::revised_delaunay_mesh_3<CGAL::Default, Policies>(surface, options, visitor);
  });
}

} // namespace rd_cli
