// Shared by the tests: CGAL's sample surfaces, read (and checked) once per run.
// The input check (read_surface.h) is compiled once for every test unit and
// tool (rd_read_surface): it took about 40 s of each unit's compile time
// (session 20).
#ifndef REVISED_DELAUNAY_TEST_SUPPORT_H
#define REVISED_DELAUNAY_TEST_SUPPORT_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/surface_from_image.h>

#include "../examples/cli_read_surface.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>

#include <map>
#include <string>

namespace rd_test {

/// `RevisedDelaunay::read_surface` and `prepare_surface`, as the tools have
/// them (examples/cli/read_surface.cpp, with assertions on).
using rd_cli::prepare_surface;
using rd_cli::read_surface;

/// `RevisedDelaunay::segment_image` (which ends with the input check), in test/support/.
RevisedDelaunay::Surface_mesh_3 segment_image(const RevisedDelaunay::Voxel_image_3& image,
                                              const RevisedDelaunay::Image_segmentation_options& options,
                                              RevisedDelaunay::Image_segmentation_report* report = nullptr);

/// `file` in CGAL's data/meshes (e.g. "femur.off"), cached.
inline const RevisedDelaunay::Surface_mesh_3& sample_surface(const std::string& file)
{
  static std::map<std::string, RevisedDelaunay::Surface_mesh_3> cache;
  auto it = cache.find(file);
  if(it == cache.end())
    it = cache.emplace(file, rd_test::read_surface(std::string(RD_DATA_DIR) + "/meshes/" + file)).first;
  return it->second;
}

// nx x ny x nz cubes of side h, each split into the 6 Kuhn tets along its
// main diagonal (conforming between neighbours), positively oriented.
inline RevisedDelaunay::Tetrahedral_mesh_3<CGAL::Epick> kuhn_block(int nx, int ny, int nz, double h)
{
  using RevisedDelaunay::Index;
  RevisedDelaunay::Tetrahedral_mesh_3<CGAL::Epick> m;
  auto id = [&](int i, int j, int k) { return Index((k * (ny + 1) + j) * (nx + 1) + i); };
  for(int k = 0; k <= nz; ++k)
    for(int j = 0; j <= ny; ++j)
      for(int i = 0; i <= nx; ++i)
        m.points.emplace_back(i * h, j * h, k * h);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for(int k = 0; k < nz; ++k)
    for(int j = 0; j < ny; ++j)
      for(int i = 0; i < nx; ++i)
        for(const auto& p : perms)
        {
          int c[3] = {i, j, k};
          std::array<Index, 4> t;
          t[0] = id(c[0], c[1], c[2]);
          for(int s = 0; s < 3; ++s)
          {
            ++c[p[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          if(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == CGAL::NEGATIVE)
            std::swap(t[2], t[3]);
          m.cells.push_back(t);
        }
  m.update_adjacency();
  return m;
}

} // namespace rd_test

#endif // REVISED_DELAUNAY_TEST_SUPPORT_H
