// Delaunay insertion core vs CGAL::Delaunay_triangulation_3 (EPICK, range
// insertion) on identical point sets. Reports points/s (items_per_second),
// tets and bytes_per_tet.
//
// Memory: for our core, bytes_per_tet is Delaunay_3::memory_bytes() (the
// capacities of all its arrays, points and scratch included) over its tets.
// For CGAL it is the growth of glibc's allocated bytes (mallinfo2().uordblks)
// across the construction, over number_of_cells() (finite and infinite), so it
// counts the vertices too, as ours does.
//
// Run: bench_delaunay_3 --benchmark_filter='/1000000' --benchmark_repetitions=3
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/disarrangement.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <benchmark/benchmark.h>
#include <malloc.h>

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
  double tets = 0, bytes = 0, filter_failures = 0;
  for(auto _ : state)
  {
    RD::Delaunay_3<K> dt(pts);
    const auto rep = dt.insert(pts);
    benchmark::DoNotOptimize(rep.inserted);
    tets = static_cast<double>(dt.number_of_cells());
    bytes = static_cast<double>(dt.memory_bytes());
    const auto& pc = dt.statistics().predicates;
    filter_failures = static_cast<double>(pc.filter_failures) /
                      static_cast<double>(pc.in_sphere_calls + pc.orientation_calls);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(pts.size()));
  state.counters["tets"] = tets;
  state.counters["bytes_per_tet"] = bytes / tets;
  state.counters["filter_failure_ratio"] = filter_failures;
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

void arguments(benchmark::internal::Benchmark* b)
{
  for(int kind = 0; kind < 4; ++kind)
    for(int64_t n : {10000, 100000, 1000000})
      b->Args({kind, n});
  b->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(BM_RD_Delaunay_3)->Apply(arguments);
BENCHMARK(BM_CGAL_Delaunay_triangulation_3)->Apply(arguments);

BENCHMARK_MAIN();
