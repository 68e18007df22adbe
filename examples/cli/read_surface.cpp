// rd_cli::read_surface and rd_cli::prepare_surface (cli_read_surface.h).
#include "../cli_read_surface.h"

namespace rd_cli {

RevisedDelaunay::Surface_mesh_3 read_surface(const std::string& path, const RevisedDelaunay::Surface_input_options& options,
                                             RevisedDelaunay::Surface_input_report* report)
{
  return RevisedDelaunay::read_surface(path, options, report);
}

RevisedDelaunay::Surface_mesh_3 prepare_surface(const RevisedDelaunay::Surface_mesh_3& surface,
                                                const RevisedDelaunay::Surface_input_options& options,
                                                RevisedDelaunay::Surface_input_report* report)
{
  return RevisedDelaunay::prepare_surface(surface, options, report);
}

} // namespace rd_cli
