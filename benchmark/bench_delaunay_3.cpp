// Delaunay insertion core vs CGAL::Delaunay_triangulation_3 (EPICK, range
// insertion, which sorts along a Hilbert curve) on identical point sets,
// generated once from a fixed seed: uniform in the unit cube, jittered grid
// (1e-4 of the diagonal), exact grid, sphere surface; N = 1e3 .. 1e6. Also
// CGAL's Parallel_tag triangulation on 2 TBB threads when TBB is found.
// Reports points/s (items_per_second), tets and bytes_per_tet; for our core
// also the share of predicate calls that our double filters could not decide
// (filter_failure_share: they went to CGAL's filtered exact predicate) and
// the share that interval arithmetic could not decide either
// (exact_share: evaluated with multi-precision numbers).
//
// Memory: for our core, bytes_per_tet is Delaunay_3::memory_bytes() (the
// capacities of all its arrays, points and scratch included) over its tets.
// For CGAL it is the growth of glibc's allocated bytes (mallinfo2().uordblks)
// across the construction, over number_of_cells() (finite and infinite), so it
// counts the vertices too, as ours does. For the parallel one, whose memory
// comes from TBB's allocator, it is the capacity of its cell and vertex
// containers (not the lock grid).
//
// Run: bench_delaunay_3 --benchmark_filter='/1000000' --benchmark_repetitions=3
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/delaunay/disarrangement.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <benchmark/benchmark.h>
#include <malloc.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace RD = RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

namespace {

enum Kind { uniform = 0, jittered_grid = 1, exact_grid = 2, sphere = 3 };
const char* kind_name[] = {"uniform", "jittered_grid", "exact_grid", "sphere_surface"};

std::vector<Point> make_points(Kind kind, std::size_t n)
{
  RD::internal::Portable_random rng(20240601u + n * 4 + kind);
  std::vector<Point> pts;
  pts.reserve(n);
  if(kind == uniform)
    for(std::size_t i = 0; i < n; ++i)
    {
      const double x = rng.uniform01(), y = rng.uniform01(), z = rng.uniform01();
      pts.emplace_back(x, y, z);
    }
  else if(kind == sphere)
    while(pts.size() < n)
    {
      const double x = rng.uniform_symmetric(), y = rng.uniform_symmetric(), z = rng.uniform_symmetric();
      const double r = std::sqrt(x * x + y * y + z * z);
      if(r > 0.1 && r <= 1.0)
        pts.emplace_back(x / r, y / r, z / r);
    }
  else
  {
    const int side = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n))));
    const double a = kind == jittered_grid ? 1e-4 * std::sqrt(3.0) * (side - 1) : 0.0;
    for(int k = 0; k < side; ++k)
      for(int j = 0; j < side; ++j)
        for(int i = 0; i < side; ++i)
        {
          const double dx = a * rng.uniform_symmetric(), dy = a * rng.uniform_symmetric(),
                       dz = a * rng.uniform_symmetric();
          pts.emplace_back(i + dx, j + dy, k + dz);
        }
  }
  return pts;
}

// Generated once per (kind, n), outside the timed loops.
const std::vector<Point>& fixture(Kind kind, std::size_t n)
{
  static std::map<std::pair<int, std::size_t>, std::vector<Point>> cache;
  auto key = std::make_pair(static_cast<int>(kind), n);
  auto it = cache.find(key);
  if(it == cache.end())
    it = cache.emplace(key, make_points(kind, n)).first;
  return it->second;
}

void BM_RD_Delaunay_3(benchmark::State& state)
{
  const Kind kind = static_cast<Kind>(state.range(0));
  const auto& pts = fixture(kind, static_cast<std::size_t>(state.range(1)));
  state.SetLabel(kind_name[kind]);
  double tets = 0, bytes = 0, filter_failures = 0, exact = 0;
  for(auto _ : state)
  {
    RD::Delaunay_3<K> dt(pts);
    const auto rep = dt.insert(pts);
    benchmark::DoNotOptimize(rep.inserted);
    tets = static_cast<double>(dt.number_of_cells());
    bytes = static_cast<double>(dt.memory_bytes());
    const auto& pc = dt.statistics().predicates;
    const double calls = static_cast<double>(pc.in_sphere_calls + pc.orientation_calls);
    filter_failures = static_cast<double>(pc.filter_failures) / calls;
    exact = static_cast<double>(pc.exact_evaluations) / calls;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(pts.size()));
  state.counters["tets"] = tets;
  state.counters["bytes_per_tet"] = bytes / tets;
  state.counters["filter_failure_share"] = filter_failures;
  state.counters["exact_share"] = exact;
}

void BM_CGAL_Delaunay_triangulation_3(benchmark::State& state)
{
  const Kind kind = static_cast<Kind>(state.range(0));
  const auto& pts = fixture(kind, static_cast<std::size_t>(state.range(1)));
  state.SetLabel(kind_name[kind]);
  double tets = 0, bytes = 0;
  for(auto _ : state)
  {
    const std::size_t before = mallinfo2().uordblks;
    CGAL::Delaunay_triangulation_3<K> dt(pts.begin(), pts.end());
    const std::size_t after = mallinfo2().uordblks;
    benchmark::DoNotOptimize(dt.number_of_vertices());
    tets = static_cast<double>(dt.number_of_cells());
    bytes = static_cast<double>(after - before);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(pts.size()));
  state.counters["tets"] = tets;
  state.counters["bytes_per_tet"] = bytes / tets;
}

#ifdef CGAL_LINKED_WITH_TBB
// CGAL's parallel insertion: the points are spatially sorted and inserted by
// TBB tasks guarded by a grid of locks over the bbox (50^3 cells, CGAL's
// demo value); 2 threads, the machine's core count.
void BM_CGAL_Delaunay_triangulation_3_parallel(benchmark::State& state)
{
  using Tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<K>,
                                                   CGAL::Delaunay_triangulation_cell_base_3<K>, CGAL::Parallel_tag>;
  using Parallel_delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
  const Kind kind = static_cast<Kind>(state.range(0));
  const auto& pts = fixture(kind, static_cast<std::size_t>(state.range(1)));
  state.SetLabel(kind_name[kind]);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  CGAL::Bbox_3 box;
  for(const Point& p : pts)
    box += p.bbox();
  double tets = 0, bytes = 0;
  for(auto _ : state)
  {
    Parallel_delaunay::Lock_data_structure locks(box, 50);
    Parallel_delaunay dt(pts.begin(), pts.end(), &locks);
    benchmark::DoNotOptimize(dt.number_of_vertices());
    tets = static_cast<double>(dt.number_of_cells());
    // TBB's scalable allocator bypasses glibc's counters: count the
    // containers' capacity instead (cells and vertices; not the locks).
    bytes = static_cast<double>(dt.tds().cells().capacity() * sizeof(Parallel_delaunay::Cell) +
                                dt.tds().vertices().capacity() * sizeof(Parallel_delaunay::Vertex));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(pts.size()));
  state.counters["tets"] = tets;
  state.counters["bytes_per_tet"] = bytes / tets;
}
#endif

void arguments(benchmark::internal::Benchmark* b)
{
  for(int kind = 0; kind < 4; ++kind)
    for(int64_t n : {1000, 10000, 100000, 1000000})
      b->Args({kind, n});
  b->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(BM_RD_Delaunay_3)->Apply(arguments);
BENCHMARK(BM_CGAL_Delaunay_triangulation_3)->Apply(arguments);
#ifdef CGAL_LINKED_WITH_TBB
// Real time: the work runs on TBB's threads, not only the timed one.
BENCHMARK(BM_CGAL_Delaunay_triangulation_3_parallel)->Apply(arguments)->UseRealTime();
#endif

BENCHMARK_MAIN();
