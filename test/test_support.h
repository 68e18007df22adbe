// Shared by the tests: CGAL's sample surfaces, read (and checked) once per run.
#ifndef REVISED_DELAUNAY_TEST_SUPPORT_H
#define REVISED_DELAUNAY_TEST_SUPPORT_H

#include <RevisedDelaunay/read_surface.h>

#include <map>
#include <string>

namespace rd_test {

/// `file` in CGAL's data/meshes (e.g. "femur.off"), cached.
inline const RevisedDelaunay::Surface_mesh_3& sample_surface(const std::string& file)
{
  static std::map<std::string, RevisedDelaunay::Surface_mesh_3> cache;
  auto it = cache.find(file);
  if(it == cache.end())
    it = cache.emplace(file, RevisedDelaunay::read_surface(std::string(RD_DATA_DIR) + "/meshes/" + file)).first;
  return it->second;
}

} // namespace rd_test

#endif // REVISED_DELAUNAY_TEST_SUPPORT_H
