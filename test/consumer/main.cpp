// Uses the installed headers: one cube split into 5 tets has 12 boundary facets.
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/space_disassembling/cube_split.h>

int main()
{
  RevisedDelaunay::Tetrahedral_mesh_3<> m;
  for(int c = 0; c < 8; ++c)
    m.points.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  for(const auto& t : RevisedDelaunay::internal::cube_five_tets(false))
    m.cells.push_back({RevisedDelaunay::Index(t[0]), RevisedDelaunay::Index(t[1]), RevisedDelaunay::Index(t[2]),
                       RevisedDelaunay::Index(t[3])});
  const bool ok = m.update_adjacency() == 0 && m.boundary.size() == 12;
  return ok ? 0 : 1;
}
