// Pushes every 7th boundary vertex of a tet mesh as the mass-spring check
// does (compute_simulation_fitness_3(), doc/simulation.md) and prints the
// time steps, the tets left inverted, the pushes that did not come to rest,
// a hash of each push's steps and inverted tets (equal hashes: the same
// outcomes, bit for bit) and the time. doc/benchmarks.md §7 compares two
// versions of push_vertex() with it. Not built by CMake. From the
// repository root:
//
//   c++ -std=c++17 -O2 -DNDEBUG -frounding-math -I include -isystem /usr/include/eigen3 \
//       scripts/profile/push_steps.cpp -o push_steps -lgmp -lmpfr -lz
//   build/bin/rd_mesh femur.off --algorithm revised --granularity 20 --push-check off --output fn_off.mesh
//   ./push_steps fn_off.mesh 1     # one ring free; 2 for two
#include <RevisedDelaunay/read_mesh.h>
#include <RevisedDelaunay/compute_simulation_fitness_3.h>
#include <iostream>
#include <chrono>
using namespace RevisedDelaunay;
namespace sim = RevisedDelaunay::internal::simulation;
int main(int argc, char** argv) {
  auto mesh = read_mesh(argv[1]);
  int rings = argc > 2 ? std::atoi(argv[2]) : 2;
  std::vector<Eigen::Vector3d> x;
  for (const auto& p : mesh.points) x.emplace_back(p.x(), p.y(), p.z());
  const auto mass = sim::volume_masses(x, mesh.cells);
  std::vector<Eigen::Vector3d> normal(x.size(), Eigen::Vector3d::Zero());
  for (const auto& b : mesh.boundary) {
    const auto& f = b.vertices;
    const Eigen::Vector3d w = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
    for (Index v : f) normal[v] += w;
  }
  const auto graph = sim::make_spring_graph(x, mesh.cells);
  sim::Push_parameters prm; prm.rings = rings; prm.young_modulus = 1;
  unsigned long long h = 1469598103934665603ull, steps = 0; std::size_t inv = 0, nc = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (Index v = 0; v < x.size(); v += 7) {
    if (normal[v].squaredNorm() == 0) continue;
    auto o = sim::push_vertex(v, -normal[v].normalized(), x, mass, graph, mesh.cells, prm);
    steps += o.steps; inv += o.inverted.size(); nc += !o.converged;
    h = (h ^ o.steps) * 1099511628211ull;
    for (auto c : o.inverted) h = (h ^ c) * 1099511628211ull;
  }
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "steps " << steps << " inverted " << inv << " unconverged " << nc << " hash " << h << " time " << s << "\n";
}
