// Space-Disassembling (paper §2) on CGAL's femur at g = 10, 20 and 40.
// Counters: tets/s (items_per_second), tets, points, bytes per tet.
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>

#include <benchmark/benchmark.h>

#include <string>

using namespace RevisedDelaunay;

namespace {

const Surface_mesh_3& femur()
{
  static const Surface_mesh_3 s = read_surface(std::string(RD_DATA_DIR) + "/meshes/femur.off");
  return s;
}

// Memory of the result: the container's arrays, as allocated.
std::size_t bytes(const Tetrahedral_mesh_3<>& m)
{
  return m.points.capacity() * sizeof(m.points[0]) + m.cells.capacity() * sizeof(m.cells[0]) +
         m.neighbors.capacity() * sizeof(m.neighbors[0]) + m.boundary.capacity() * sizeof(m.boundary[0]) +
         m.input_vertex.capacity() * sizeof(m.input_vertex[0]);
}

void BM_space_disassembling_femur(benchmark::State& state)
{
  Space_disassembling_options o;
  o.granularity = int(state.range(0));
  const AABB_inside_oracle_3<Surface_mesh_3> oracle(femur()); // built once, as a batch user would
  std::size_t tets = 0, points = 0, memory = 0;
  for(auto _ : state)
  {
    Default_mesher_visitor visitor;
    Mesh_result_3<> r = space_disassembling_mesh_3_with_oracle(oracle, o, visitor);
    tets = r.mesh.cells.size();
    points = r.mesh.points.size();
    memory = bytes(r.mesh);
    benchmark::DoNotOptimize(r.mesh.cells.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * tets));
  state.counters["tets"] = double(tets);
  state.counters["points"] = double(points);
  state.counters["bytes_per_tet"] = double(memory) / double(tets);
  state.SetLabel("items/s = tets/s");
}

// The same, including the AABB tree's construction.
void BM_space_disassembling_femur_with_tree(benchmark::State& state)
{
  Space_disassembling_options o;
  o.granularity = int(state.range(0));
  std::size_t tets = 0;
  for(auto _ : state)
  {
    Mesh_result_3<> r = space_disassembling_mesh_3(femur(), o);
    tets = r.mesh.cells.size();
    benchmark::DoNotOptimize(r.mesh.cells.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations() * tets));
  state.counters["tets"] = double(tets);
}

} // namespace

BENCHMARK(BM_space_disassembling_femur)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_space_disassembling_femur_with_tree)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
