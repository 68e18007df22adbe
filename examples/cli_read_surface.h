// The input check (read_surface.h), compiled once for every tool and test
// (examples/cli/read_surface.cpp, the library rd_read_surface): about 45 s of
// each unit's compile time otherwise (session 20), since every tool reads a
// surface.
#ifndef REVISED_DELAUNAY_EXAMPLES_CLI_READ_SURFACE_H
#define REVISED_DELAUNAY_EXAMPLES_CLI_READ_SURFACE_H

#include <RevisedDelaunay/read_surface.h>

#include <string>

namespace rd_cli {

/// `RevisedDelaunay::read_surface`.
RevisedDelaunay::Surface_mesh_3 read_surface(const std::string& path,
                                             const RevisedDelaunay::Surface_input_options& options = {},
                                             RevisedDelaunay::Surface_input_report* report = nullptr);

/// `RevisedDelaunay::prepare_surface` of a `Surface_mesh_3`.
RevisedDelaunay::Surface_mesh_3 prepare_surface(const RevisedDelaunay::Surface_mesh_3& surface,
                                                const RevisedDelaunay::Surface_input_options& options = {},
                                                RevisedDelaunay::Surface_input_report* report = nullptr);

} // namespace rd_cli

#endif // REVISED_DELAUNAY_EXAMPLES_CLI_READ_SURFACE_H
