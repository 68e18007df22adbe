// The sliver step's push screening (Sliver_options::secure_boundary_pushes,
// doc/sliver_elimination.md) replayed on a finished mesh: how many boundary
// vertices it tests (the pushed point leaves the star, neighbours held), how
// many of those fold while held, and the time steps of the one-ring test
// with and without its early end. Not built by CMake. From the repository root:
//
//   c++ -std=c++17 -O2 -DNDEBUG -frounding-math -I include -isystem /usr/include/eigen3 \
//       scripts/profile/push_screen.cpp -o push_screen -lgmp -lmpfr -lz
//   ./push_screen femur_revised.mesh      # a mesh written by rd_mesh
#include <RevisedDelaunay/read_mesh.h>
#include <RevisedDelaunay/internal/simulation/mass_spring_push.h>
#include <iostream>
using namespace RevisedDelaunay;
namespace sim = RevisedDelaunay::internal::simulation;
int main(int argc, char** argv) {
  if (argc < 2) { std::cerr << "usage: push_screen MESH\n"; return 2; }
  const auto mesh = read_mesh(argv[1]);
  std::vector<Eigen::Vector3d> x;
  for (const auto& p : mesh.points) x.emplace_back(p.x(), p.y(), p.z());
  const auto mass = sim::volume_masses(x, mesh.cells);
  std::vector<Eigen::Vector3d> normal(x.size(), Eigen::Vector3d::Zero());
  std::vector<char> on_boundary(x.size(), 0);
  for (const auto& b : mesh.boundary) {
    const auto& f = b.vertices;
    const Eigen::Vector3d w = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
    for (Index v : f) { normal[v] += w; on_boundary[v] = 1; }
  }
  const auto graph = sim::make_spring_graph(x, mesh.cells);
  sim::Push_parameters prm;
  prm.rings = 1;
  std::size_t boundary = 0, screened = 0, folded_held = 0, failing = 0, steps_early = 0, steps_full = 0;
  for (Index v = 0; v < x.size(); ++v) {
    if (!on_boundary[v]) continue;
    ++boundary;
    double shortest = 1e300;
    for (std::size_t k = graph.start[v]; k < graph.start[v + 1]; ++k) shortest = std::min(shortest, graph.rest_length[k]);
    const Eigen::Vector3d inward = -normal[v].normalized(), p = x[v] + prm.depth_fraction * shortest * inward;
    bool stays = true;
    for (Index c : graph.cells_of[v]) {
      Eigen::Vector3d q[4];
      for (int i = 0; i < 4; ++i) q[i] = mesh.cells[c][i] == v ? p : x[mesh.cells[c][i]];
      stays = stays && (q[1] - q[0]).cross(q[2] - q[0]).dot(q[3] - q[0]) > 0;
    }
    if (stays) continue;
    ++screened;
    prm.stop_if_held_unfolded = true;
    const auto early = sim::push_vertex(v, inward, x, mass, graph, mesh.cells, prm);
    prm.stop_if_held_unfolded = false;
    const auto full = sim::push_vertex(v, inward, x, mass, graph, mesh.cells, prm);
    steps_early += early.steps; steps_full += full.steps;
    folded_held += early.steps == full.steps; // released: something was folded while held
    failing += !full.inverted.empty();
  }
  std::cout << "boundary vertices " << boundary << ", tested " << screened << ", folded while held " << folded_held
            << ", failing the one-ring test " << failing << "; time steps with the early end " << steps_early
            << ", without " << steps_full << "\n";
}
