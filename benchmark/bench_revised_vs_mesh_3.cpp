// Whole meshers on polyhedral domains (femur, elephant, sphere): the
// library's space, revised and traditional against CGAL's make_mesh_3 (with
// the size mapping of examples/baselines.h), TetGen (-pY, -pq1.414) and Gmsh
// (-3) as external processes, skipped when absent.
//
// Time is the mesher's wall time only (manual time): the quality report that
// gives the counters is computed outside it. Counters: tets, tets_per_s,
// min_dihedral, tets_below_5 / tets_below_10 (tets whose min dihedral angle
// is under 5 / 10 degrees), vertex_pres (fraction of input vertices in the
// mesh), facet_pres, hausdorff_rel (Hausdorff distance / bbox diagonal),
// valid (1 if the mesh passes the validity check); for Mesh_3, TetGen and
// Gmsh also time_ratio (their time / the revised mesher's at the same input
// and g: > 1 means the revised mesher is faster) and tets_ratio (their tets /
// the revised mesher's).
//
// BM_revised_remesh is the revised mesher on the surface remeshed to the
// granularity, with graded layers (--surface remesh --graded-layers; input
// vertices and facets not kept, as with Mesh_3), BM_mesh_3_vs_remesh Mesh_3
// at its tet count.
//
// Run:   bench_revised_vs_mesh_3 --benchmark_counters_tabular=true
// Size mapping check (Mesh_3 over a range of cell-size factors, tets_ratio):
//        RD_CALIBRATE_MESH_3=1 bench_revised_vs_mesh_3 --benchmark_filter=calibrate
#include "../examples/baselines.h"

#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/traditional_delaunay_mesh_3.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>
#include <utility>

using namespace RevisedDelaunay;
namespace bl = RevisedDelaunay::baselines;

namespace {

const char* input_name[] = {"femur", "elephant", "sphere"};

const Surface_mesh_3& input(int i)
{
  static std::map<int, Surface_mesh_3> cache;
  auto it = cache.find(i);
  if(it == cache.end())
    it = cache.emplace(i, read_surface(std::string(RD_DATA_DIR) + "/meshes/" + input_name[i] + ".off")).first;
  return it->second;
}

double seconds_since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Revised_run
{
  double seconds = 0;
  double tets = 0;
};

// The revised mesher's time and size per (input, g), for the ratios. Filled
// by BM_revised; measured on demand when a peer runs without it (a filter).
// Keyed by (input, g, remesh): `remesh` runs the revised mesher on the
// surface remeshed to the granularity with graded layers (--surface remesh
// --graded-layers), as Mesh_3 also resamples the surface; the others keep
// it (--surface none, the default).
using Run_key = std::tuple<int, int, bool>;
std::map<Run_key, Revised_run>& revised_runs()
{
  static std::map<Run_key, Revised_run> runs;
  return runs;
}

Mesh_result_3<> mesh_revised(int in, int g, bool remesh)
{
  Revised_delaunay_options o;
  o.granularity = g;
  if(remesh)
  {
    o.surface_mode = Surface_mode::remesh;
    o.graded_layers = true;
  }
  return revised_delaunay_mesh_3(input(in), o);
}

const Revised_run& revised_run(int in, int g, bool remesh = false)
{
  auto it = revised_runs().find({in, g, remesh});
  if(it == revised_runs().end())
  {
    const auto start = std::chrono::steady_clock::now();
    const Mesh_result_3<> r = mesh_revised(in, g, remesh);
    Revised_run run{seconds_since(start), double(r.mesh.cells.size())};
    it = revised_runs().emplace(Run_key{in, g, remesh}, run).first;
  }
  return it->second;
}

void set_quality(benchmark::State& state, const Tetrahedral_mesh_3<>& mesh, const Surface_mesh_3& surface,
                 double seconds)
{
  const Quality_report q = compute_quality_3(mesh, &surface);
  state.counters["tets"] = double(q.output_tets);
  state.counters["tets_per_s"] = seconds > 0 ? double(q.output_tets) / seconds : 0;
  state.counters["min_dihedral"] = q.min_dihedral;
  state.counters["tets_below_5"] = double(q.slivers_min_dihedral_below_5);
  state.counters["tets_below_10"] = double(q.slivers_min_dihedral_below_10);
  state.counters["vertex_pres"] = q.vertex_preservation;
  state.counters["facet_pres"] = q.facet_preservation;
  state.counters["hausdorff_rel"] = q.hausdorff_over_diagonal;
  state.counters["valid"] = q.validity.is_valid() ? 1 : 0;
}

void set_ratios(benchmark::State& state, int in, int g, double seconds, double tets, bool remesh = false)
{
  const Revised_run& rev = revised_run(in, g, remesh);
  state.counters["time_ratio"] = rev.seconds > 0 ? seconds / rev.seconds : 0;
  state.counters["tets_ratio"] = rev.tets > 0 ? tets / rev.tets : 0;
}

// --- the library's meshers -------------------------------------------------

template <class Run>
void run_own(benchmark::State& state, Run&& run)
{
  const int in = int(state.range(0));
  state.SetLabel(input_name[in]);
  Mesh_result_3<> r;
  double seconds = 0;
  for(auto _ : state)
  {
    const auto start = std::chrono::steady_clock::now();
    r = run();
    seconds = seconds_since(start);
    state.SetIterationTime(seconds);
  }
  set_quality(state, r.mesh, input(in), seconds);
}

void BM_space(benchmark::State& state)
{
  Space_disassembling_options o;
  o.granularity = int(state.range(1));
  run_own(state, [&] { return space_disassembling_mesh_3(input(int(state.range(0))), o); });
}

void revised(benchmark::State& state, bool remesh)
{
  const int in = int(state.range(0)), g = int(state.range(1));
  double seconds = 0, tets = 0;
  state.SetLabel(input_name[in]);
  Mesh_result_3<> r;
  double total = 0;
  for(auto _ : state)
  {
    const auto start = std::chrono::steady_clock::now();
    r = mesh_revised(in, g, remesh);
    const double t = seconds_since(start);
    total += t;
    state.SetIterationTime(t);
  }
  // The ratios take the mean over the iterations (the mesh is the same).
  seconds = state.iterations() > 0 ? total / double(state.iterations()) : 0;
  tets = double(r.mesh.cells.size());
  revised_runs()[Run_key{in, g, remesh}] = Revised_run{seconds, tets};
  set_quality(state, r.mesh, input(in), seconds);
}

void BM_revised(benchmark::State& state) { revised(state, false); }
void BM_revised_remesh(benchmark::State& state) { revised(state, true); }

void BM_traditional(benchmark::State& state)
{
  run_own(state, [&] { return traditional_delaunay_mesh_3(input(int(state.range(0)))); });
}

// --- peers ----------------------------------------------------------------

// One peer run per iteration; a failed or absent peer ends the benchmark
// with SkipWithError, which Google Benchmark reports without counters.
template <class Run>
void run_peer(benchmark::State& state, int in, int g, Run&& run, bool remesh = false)
{
  state.SetLabel(input_name[in]);
  bl::Baseline_result r;
  for(auto _ : state)
  {
    r = run();
    if(r.status != bl::Run_status::ok)
    {
      state.SkipWithError((std::string(to_string(r.status)) + ": " + r.message).c_str());
      return;
    }
    state.SetIterationTime(r.seconds);
  }
  set_quality(state, r.mesh, input(in), r.seconds);
  set_ratios(state, in, g, r.seconds, double(r.mesh.cells.size()), remesh);
}

void BM_mesh_3(benchmark::State& state)
{
  const int in = int(state.range(0)), g = int(state.range(1));
  // at the revised mesher's tet count (see run_mesh_3 and doc/benchmarks.md)
  bl::Tet_count_target target;
  target.tets = std::size_t(revised_run(in, g).tets);
  run_peer(state, in, g, [&] { return bl::run_mesh_3(input(in), g, bl::Mesh_3_size_mapping(), target); });
}

// Mesh_3 at the tet count of the revised mesher on the remeshed surface;
// its time_ratio is against that run.
void BM_mesh_3_vs_remesh(benchmark::State& state)
{
  const int in = int(state.range(0)), g = int(state.range(1));
  bl::Tet_count_target target;
  target.tets = std::size_t(revised_run(in, g, true).tets);
  run_peer(
      state, in, g, [&] { return bl::run_mesh_3(input(in), g, bl::Mesh_3_size_mapping(), target); }, true);
}

// The size mapping alone (no count matching): Mesh_3 with cell and facet
// sizes = factor * h (and facet distance = factor * h / 10), factor =
// range(2) / 100; tets_ratio shows how far each factor is from the revised
// mesher's count.
void BM_calibrate_mesh_3(benchmark::State& state)
{
  const int in = int(state.range(0)), g = int(state.range(1));
  bl::Mesh_3_size_mapping m;
  m.cell_size_factor = m.facet_size_factor = double(state.range(2)) / 100;
  m.facet_distance_factor = m.cell_size_factor / 10;
  run_peer(state, in, g, [&] { return bl::run_mesh_3(input(in), g, m); });
}

void BM_tetgen_pY(benchmark::State& state)
{
  const int in = int(state.range(0));
  run_peer(state, in, int(state.range(1)), [&] { return bl::run_tetgen(input(in), "pY"); });
}

void BM_tetgen_pq1_414(benchmark::State& state)
{
  const int in = int(state.range(0));
  run_peer(state, in, int(state.range(1)), [&] { return bl::run_tetgen(input(in), "pq1.414"); });
}

void BM_gmsh(benchmark::State& state)
{
  const int in = int(state.range(0)), g = int(state.range(1));
  run_peer(state, in, g, [&] { return bl::run_gmsh(input(in), g); });
}

// (input, g): femur at g = 10, 20, 40 (issue #4's speed target), elephant
// and sphere at 10 and 20 (at 40 the sphere has ~400k tets and Mesh_3 takes
// minutes per run: too long for a shared machine).
void inputs_and_granularities(benchmark::internal::Benchmark* b)
{
  for(int g : {10, 20, 40})
    b->Args({0, g});
  for(int in = 1; in < 3; ++in)
    for(int g : {10, 20})
      b->Args({in, g});
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
}

// Femur at g = 10, 20, 40, for the remeshed-surface pair: Mesh_3 once (it
// takes 8-15 s), the revised mesher three times (about 1 s each), since a
// single run of it varies by a third on a shared machine.
void femur_granularities(benchmark::internal::Benchmark* b)
{
  for(int g : {10, 20, 40})
    b->Args({0, g});
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
}
void femur_granularities_3(benchmark::internal::Benchmark* b)
{
  femur_granularities(b);
  b->Iterations(3);
}

// The size-independent peers (TetGen, traditional) once per input; the g
// argument only picks the revised run of the ratios.
void inputs_only(benchmark::internal::Benchmark* b)
{
  for(int in = 0; in < 3; ++in)
    b->Args({in, 20});
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
}

} // namespace

// The share of the revised mesher's time that the boundary recovery takes
// (issue 13: at most 10%), from its own stage times, on femur and armadillo
// at g = 20 with default options. Counters: recovery_s, total_s,
// recovery_share, facets_recovered, steiner_points (of the recovery).
void BM_recovery_share(benchmark::State& state)
{
  static const char* names[] = {"femur", "armadillo"};
  static std::map<int, Surface_mesh_3> surfaces;
  const int i = int(state.range(0));
  if(!surfaces.count(i))
    surfaces.emplace(i, read_surface(std::string(RD_DATA_DIR) + "/meshes/" + names[i] + ".off"));
  Revised_delaunay_options o;
  o.granularity = 20;
  double recovery = 0, total = 0;
  Revised_delaunay_report report;
  for(auto _ : state)
  {
    const Mesh_result_3<> r = revised_delaunay_mesh_3(surfaces.at(i), o, &report);
    benchmark::DoNotOptimize(r.mesh.cells.data());
    recovery = total = 0;
    for(const Stage_time& t : r.stage_times)
    {
      total += t.seconds;
      if(t.stage == "boundary recovery")
        recovery += t.seconds;
    }
  }
  state.SetLabel(names[i]);
  state.counters["recovery_s"] = recovery;
  state.counters["total_s"] = total;
  state.counters["recovery_share"] = total > 0 ? recovery / total : 0;
  state.counters["facets_recovered"] = double(report.facets_recovered);
  state.counters["steiner_points"] = double(report.steiner_points);
}

BENCHMARK(BM_revised)->Apply(inputs_and_granularities);
BENCHMARK(BM_recovery_share)->DenseRange(0, 1)->Iterations(3)->Unit(benchmark::kSecond);
BENCHMARK(BM_mesh_3)->Apply(inputs_and_granularities);
BENCHMARK(BM_revised_remesh)->Apply(femur_granularities_3);
BENCHMARK(BM_mesh_3_vs_remesh)->Apply(femur_granularities);
BENCHMARK(BM_space)->Apply(inputs_and_granularities);
BENCHMARK(BM_traditional)->Apply(inputs_only);
BENCHMARK(BM_gmsh)->Apply(inputs_and_granularities);
BENCHMARK(BM_tetgen_pY)->Apply(inputs_only);
BENCHMARK(BM_tetgen_pq1_414)->Apply(inputs_only);

int main(int argc, char** argv)
{
  // The calibration sweep is long: only on request.
  if(const char* c = std::getenv("RD_CALIBRATE_MESH_3"); c && std::string(c) == "1")
  {
    auto* b = benchmark::RegisterBenchmark("BM_calibrate_mesh_3", BM_calibrate_mesh_3);
    for(int in = 0; in < 3; ++in)
      for(int g : {10, 20})
        for(int factor : {60, 70, 80})
          b->Args({in, g, factor});
    b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
  }
  benchmark::Initialize(&argc, argv);
  if(benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
