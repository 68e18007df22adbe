// How the revised mesher's time and memory grow with the mesh (issue 14,
// item 4), against TetGen (-pY: the same surface kept, no quality step) and
// Gmsh's HXT (the same surface kept, its own optimization; 1 and 2 threads).
//
// The series: elephant butterfly-subdivided 0 to 3 times (5.6k to 358k
// facets) with the granularity doubled at each level (20, 40, 80, 160), so
// that the spacing follows the surface's edges; then femur and armadillo at
// g = 20 and, when RD_LIVER_SURFACE names the liver's balloon surface
// (scripts/scaling makes it), the liver at g = 12 as scripts/demo meshes it.
// Every mesher reads the same OFF file (17 digits), written once per case.
//
// BM_revised is the library in process (the mesher's wall time, TBB on every
// core); BM_rd_mesh, BM_tetgen_pY and BM_gmsh_hxt are whole processes
// (spawn to exit, reading and writing their files), timed and measured alike:
// peak memory is the child's peak resident set (wait4). Counters: tets,
// us_per_tet (wall time per output tet), tets_per_s, peak_MB, bytes_per_tet
// (peak memory / tets), and for the peers time_ratio (the revised process at
// one thread / the peer: > 1 means the peer is faster).
//
// Run:   bench_scaling --benchmark_counters_tabular=true
// Plot:  scripts/scaling (this benchmark's JSON, then doc/scaling.png and the
//        log-log slopes of time against tets)
#include "../examples/baselines.h"

#include <RevisedDelaunay/butterfly_subdivision.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <string>

using namespace RevisedDelaunay;
namespace bl = RevisedDelaunay::baselines;

namespace {

struct Case
{
  const char* label;
  const char* file; // under RD_DATA_DIR; nullptr: RD_LIVER_SURFACE
  int subdivisions;
  int granularity;
};

const Case cases[] = {
    {"elephant_0", "meshes/elephant.off", 0, 20}, {"elephant_1", "meshes/elephant.off", 1, 40},
    {"elephant_2", "meshes/elephant.off", 2, 80}, {"elephant_3", "meshes/elephant.off", 3, 160},
    {"femur", "meshes/femur.off", 0, 20},         {"armadillo", "meshes/armadillo.off", 0, 20},
    {"liver", nullptr, 0, 12},
};
constexpr int case_count = int(sizeof(cases) / sizeof(cases[0]));

// One case's surface and the OFF file every process reads.
struct Prepared
{
  Surface_mesh_3 surface;
  std::unique_ptr<bl::Temporary_directory> dir;
  std::string off;
};

// Empty when the case has no input here (the liver without RD_LIVER_SURFACE).
const Prepared* prepared(int i)
{
  static std::map<int, Prepared> cache;
  if(auto it = cache.find(i); it != cache.end())
    return &it->second;
  const Case& c = cases[i];
  std::string path;
  if(c.file)
    path = std::string(RD_DATA_DIR) + "/" + c.file;
  else if(const char* liver = std::getenv("RD_LIVER_SURFACE"); liver && *liver)
    path = liver;
  else
    return nullptr;
  Prepared p;
  p.surface = read_surface(path);
  if(c.subdivisions > 0)
    butterfly_subdivision(p.surface, CGAL::parameters::number_of_iterations(c.subdivisions));
  p.dir = std::make_unique<bl::Temporary_directory>("rd_scaling");
  p.off = p.dir->path() + "/" + c.label + ".off";
  if(!CGAL::IO::write_polygon_mesh(p.off, p.surface, CGAL::parameters::stream_precision(17)))
    throw std::runtime_error("cannot write " + p.off);
  return &cache.emplace(i, std::move(p)).first->second;
}

double seconds_since(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The directory of this program: rd_mesh is built next to it.
std::string own_directory()
{
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : self.parent_path().string();
}

// The tets of a Medit file (the count after "Tetrahedra"); 0 if none.
double medit_tets(const std::string& path)
{
  std::ifstream in(path);
  std::string word;
  while(in >> word)
    if(word == "Tetrahedra")
    {
      double n = 0;
      in >> n;
      return n;
    }
  return 0;
}

// The revised mesher's process at one thread, per case: the ratios' base.
std::map<int, double>& revised_process_seconds()
{
  static std::map<int, double> s;
  return s;
}

void set_size_counters(benchmark::State& state, double tets, double seconds, std::size_t peak_bytes)
{
  state.counters["tets"] = tets;
  state.counters["us_per_tet"] = tets > 0 ? 1e6 * seconds / tets : 0;
  state.counters["tets_per_s"] = seconds > 0 ? tets / seconds : 0;
  if(peak_bytes > 0)
  {
    state.counters["peak_MB"] = double(peak_bytes) / (1024.0 * 1024.0);
    state.counters["bytes_per_tet"] = tets > 0 ? double(peak_bytes) / tets : 0;
  }
}

const Prepared* begin_case(benchmark::State& state)
{
  const int i = int(state.range(0));
  state.SetLabel(cases[i].label);
  const Prepared* p = prepared(i);
  if(!p)
    state.SkipWithError("no liver surface: set RD_LIVER_SURFACE (scripts/scaling makes one)");
  return p;
}

// rd_mesh as a process, `threads` threads; returns its wall time (0 on failure).
double run_rd_mesh(benchmark::State& state, const Prepared& p, int granularity, int threads, double& tets,
                   std::size_t& peak)
{
  const std::string out = p.dir->path() + "/revised.mesh";
  const std::vector<std::string> args{own_directory() + "/rd_mesh", p.off, "--algorithm", "revised", "--granularity",
                                      std::to_string(granularity), "--threads", std::to_string(threads),
                                      "--report", "none", "--quiet", "--output", out};
  const bl::Process_result r = bl::run_process(args, p.dir->path(), p.dir->path() + "/rd_mesh.log", 3600);
  if(!r.succeeded())
  {
    state.SkipWithError(("rd_mesh failed: " + bl::detail::describe_failure("rd_mesh", r, p.dir->path() + "/rd_mesh.log"))
                            .c_str());
    return 0;
  }
  tets = medit_tets(out);
  peak = r.peak_bytes;
  return r.seconds;
}

} // namespace

// The library in process: the mesher's wall time, with its stage shares.
void BM_revised(benchmark::State& state)
{
  const Prepared* p = begin_case(state);
  if(!p)
    return;
  Revised_delaunay_options o;
  o.granularity = cases[state.range(0)].granularity;
  double seconds = 0, tets = 0, slivers = 0, recovery = 0;
  for(auto _ : state)
  {
    const auto start = std::chrono::steady_clock::now();
    const Mesh_result_3<> r = revised_delaunay_mesh_3(p->surface, o);
    seconds = seconds_since(start);
    state.SetIterationTime(seconds);
    if(r.status != Mesh_status::success)
    {
      state.SkipWithError(("revised mesher failed: " + r.failure).c_str());
      return;
    }
    tets = double(r.mesh.cells.size());
    slivers = recovery = 0;
    for(const Stage_time& t : r.stage_times)
    {
      if(t.stage == "eliminate slivers")
        slivers += t.seconds;
      if(t.stage == "boundary recovery")
        recovery += t.seconds;
    }
  }
  set_size_counters(state, tets, seconds, 0);
  state.counters["surface_facets"] = double(p->surface.number_of_faces());
  state.counters["sliver_share"] = seconds > 0 ? slivers / seconds : 0;
  state.counters["recovery_share"] = seconds > 0 ? recovery / seconds : 0;
}

// rd_mesh as a whole process, range(1) threads.
void BM_rd_mesh(benchmark::State& state)
{
  const Prepared* p = begin_case(state);
  if(!p)
    return;
  const int threads = int(state.range(1));
  double seconds = 0, tets = 0;
  std::size_t peak = 0;
  for(auto _ : state)
  {
    seconds = run_rd_mesh(state, *p, cases[state.range(0)].granularity, threads, tets, peak);
    if(seconds <= 0)
      return;
    state.SetIterationTime(seconds);
  }
  if(threads == 1)
    revised_process_seconds()[int(state.range(0))] = seconds;
  set_size_counters(state, tets, seconds, peak);
}

namespace {

// A peer's counters, with its time against the revised process at one thread
// (run now if BM_rd_mesh did not, e.g. under a filter).
template <class Run>
void run_peer(benchmark::State& state, Run&& run)
{
  const Prepared* p = begin_case(state);
  if(!p)
    return;
  const int i = int(state.range(0));
  bl::Baseline_result r;
  for(auto _ : state)
  {
    r = run(*p);
    if(r.status != bl::Run_status::ok)
    {
      state.SkipWithError((std::string(to_string(r.status)) + ": " + r.message).c_str());
      return;
    }
    state.SetIterationTime(r.seconds);
  }
  set_size_counters(state, double(r.mesh.cells.size()), r.seconds, r.peak_bytes);
  if(!revised_process_seconds().count(i))
  {
    double tets = 0;
    std::size_t peak = 0;
    revised_process_seconds()[i] = run_rd_mesh(state, *p, cases[i].granularity, 1, tets, peak);
  }
  const double revised = revised_process_seconds()[i];
  state.counters["time_ratio"] = r.seconds > 0 ? revised / r.seconds : 0;
}

} // namespace

void BM_tetgen_pY(benchmark::State& state)
{
  run_peer(state, [](const Prepared& p) { return bl::run_tetgen(p.surface, "pYQ"); });
}

// Gmsh's HXT with range(1) threads, at the revised mesher's spacing
// (-clmax = longest bbox side / g).
void BM_gmsh_hxt(benchmark::State& state)
{
  bl::External_options o;
  o.threads = int(state.range(1));
  o.gmsh_algorithm_3d = "hxt";
  o.time_limit = 3600;
  const int g = cases[state.range(0)].granularity;
  run_peer(state, [&](const Prepared& p) { return bl::run_gmsh(p.surface, g, o); });
}

namespace {

void every_case(benchmark::internal::Benchmark* b)
{
  for(int i = 0; i < case_count; ++i)
    b->Args({i, 1});
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
}

void every_case_both_thread_counts(benchmark::internal::Benchmark* b)
{
  for(int i = 0; i < case_count; ++i)
    for(int threads : {1, 2})
      b->Args({i, threads});
  b->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
}

} // namespace

BENCHMARK(BM_revised)->Apply(every_case);
BENCHMARK(BM_rd_mesh)->Apply(every_case_both_thread_counts);
BENCHMARK(BM_tetgen_pY)->Apply(every_case);
BENCHMARK(BM_gmsh_hxt)->Apply(every_case_both_thread_counts);

BENCHMARK_MAIN();
