// The sliver step's push test (Sliver_options::secure_boundary_pushes): the
// mass-spring push of compute_simulation_fitness_3() (paper Fig. 11), run on
// one vertex's neighbourhood, so that the mesher sees which boundary
// vertices a push would leave inside their star, and whether a change of
// the cells around one would bring it back.
#ifndef REVISED_DELAUNAY_INTERNAL_SLIVERS_PUSH_TEST_H
#define REVISED_DELAUNAY_INTERNAL_SLIVERS_PUSH_TEST_H

#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/internal/simulation/mass_spring_push.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/*!
 * Pushes boundary vertex `v` as the fitness check does (inward along
 * `inward` by `depth_fraction` of its shortest edge, held, released), with
 * one ring of vertices free and the next one held, at rest at 1e-4 of the
 * shortest spring (the fitness check: 1e-6). `cells` must hold the
 * whole star of `v` and of each of its neighbours (global vertex indices);
 * `position(u)` gives a vertex's point. The push is scale free (a spring's
 * stiffness is its length, masses are volumes, the step follows both), so
 * the mesh's units do not matter. A push that folds nothing while held is
 * taken to come back and is not released (femur at g = 20: 72 of the 353
 * pushes tested, 5% of the time steps; scripts/profile/push_screen.cpp). True if a tet is left inverted;
 * their places in `cells` go to `inverted` if given.
 */
template <class Position>
bool push_leaves_inverted(Index v, const Eigen::Vector3d& inward, const std::vector<std::array<Index, 4>>& cells,
                          const Position& position, std::vector<Index>* inverted = nullptr)
{
  namespace sim = simulation;
  std::vector<Index> ids;
  ids.reserve(cells.size() * 4);
  for(const auto& t : cells)
    ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  auto local = [&](Index u) { return Index(std::lower_bound(ids.begin(), ids.end(), u) - ids.begin()); };
  std::vector<Eigen::Vector3d> x(ids.size());
  for(std::size_t i = 0; i < ids.size(); ++i)
  {
    const auto p = position(ids[i]);
    x[i] = Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  std::vector<std::array<Index, 4>> local_cells(cells.size());
  for(std::size_t c = 0; c < cells.size(); ++c)
    for(int k = 0; k < 4; ++k)
      local_cells[c][k] = local(cells[c][k]);
  const std::vector<double> mass = sim::volume_masses(x, local_cells);
  const sim::Spring_graph g = sim::make_spring_graph(x, local_cells);
  sim::Push_parameters prm;
  prm.young_modulus = 1;
  prm.rings = 1;
  prm.stop_if_held_unfolded = true;
  // At rest a hundred times sooner than the fitness check's 1e-6: the test
  // asks only whether a tet is left inverted. On 41 of 47 CGAL inputs at
  // g = 20 the meshes are the same bits and on the other 6 their angle
  // counts barely move, for half the step's time on femur
  // (doc/benchmarks.md, section 8). At 1e-3 femur's mesh changes.
  prm.rest_tolerance = 1e-4;
  sim::Push_outcome out = sim::push_vertex(local(v), inward, x, mass, g, local_cells, prm);
  if(inverted != nullptr)
    *inverted = out.inverted;
  return !out.inverted.empty();
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_SLIVERS_PUSH_TEST_H
