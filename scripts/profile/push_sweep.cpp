// Every boundary vertex of a tet mesh pushed as compute_simulation_fitness_3()'s
// mass-spring check pushes its sample (doc/simulation.md, "Left open"), with,
// for each push that leaves a tet inverted: the tets, their vertices on the
// surface, their min dihedral, and the pushed vertex's star and interior
// neighbours. Not built by CMake. From the repository root:
//
//   c++ -std=c++17 -O2 -DNDEBUG -frounding-math -DCGAL_USE_ZLIB=1 -DREVISED_DELAUNAY_HAS_ZLIB=1 \
//       -DCGAL_LINKED_WITH_TBB -I include -isystem /usr/include/eigen3 scripts/profile/push_sweep.cpp \
//       -o push_sweep -lgmp -lmpfr -lz -ltbb
//   ./push_sweep femur_revised.mesh      # a mesh written by rd_mesh (lengths in metres)
#include <RevisedDelaunay/read_mesh.h>
#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <RevisedDelaunay/internal/quality/quality_measures.h>
#include <iostream>
using namespace RevisedDelaunay;
namespace sim = RevisedDelaunay::internal::simulation;
int main(int argc, char** argv) {
  auto mesh = read_mesh(argv[1]);
  const auto x = sim::points_in_metres(mesh, 1.0);
  const std::size_t n = x.size();
  Soft_tissue_material material;
  std::vector<sim::Linear_tet> tets(mesh.cells.size());
  for (std::size_t e = 0; e < tets.size(); ++e) sim::make_linear_tet(sim::corners(x, mesh.cells[e]), tets[e]);
  const auto mass = sim::lumped_masses(n, mesh.cells, tets, material.density);
  std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
  std::vector<char> onb(n, 0);
  std::vector<Index> surface;
  for (const auto& bf : mesh.boundary) { auto f = bf.vertices;
    const Eigen::Vector3d w = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
    for (Index v : f) { normal[v] += w; surface.push_back(v); onb[v] = 1; } }
  std::sort(surface.begin(), surface.end()); surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
  const auto graph = sim::make_spring_graph(x, mesh.cells);
  Mass_spring_options ms;
  const sim::Push_parameters prm{material.young_modulus, ms.depth_fraction, ms.rings, ms.damping, ms.max_steps, ms.rest_tolerance};
  auto outcomes = sim::run_pushes(surface.size(), [&](std::size_t i) {
    const Index v = surface[i]; const double len = normal[v].norm();
    const Eigen::Vector3d inward = len > 0 ? Eigen::Vector3d(-normal[v] / len) : Eigen::Vector3d::Zero();
    return sim::push_vertex(v, inward, x, mass, graph, mesh.cells, prm); });
  std::size_t bad = 0, total = 0;
  for (const auto& o : outcomes) if (!o.inverted.empty()) {
    ++bad; total += o.inverted.size();
    std::cout << "vertex " << o.vertex << " depth " << o.depth << " conv " << o.converged << " inverted:";
    for (Index c : o.inverted) {
      const auto& t = mesh.cells[c]; int nb = 0; for (Index w : t) nb += onb[w];
      const auto m = RevisedDelaunay::internal::tet_measures(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
      std::cout << " [" << c << " bverts " << nb << " mindih " << m.min_dihedral*57.2958 << " has_p " << (std::find(t.begin(), t.end(), o.vertex)!=t.end()) << "]";
    }
    // star of p: count tets, interior neighbours
    int interior = 0; for (std::size_t k = graph.start[o.vertex]; k < graph.start[o.vertex+1]; ++k) interior += !onb[graph.neighbor[k]];
    std::cout << " star " << graph.cells_of[o.vertex].size() << " interior_nbrs " << interior << "\n";
  }
  std::cout << "pushes " << outcomes.size() << " inverting " << bad << " tets " << total << "\n";
}
