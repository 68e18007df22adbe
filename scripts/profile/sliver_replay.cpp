// The sliver step alone, replayed on the meshes the revised mesher hands it:
// for quick experiments on the sliver step (doc/benchmarks.md §6). Not built
// by CMake (CI does not need it). Build and run, from the repository root:
//
//   F="-std=c++17 -O2 -DNDEBUG -frounding-math -DBOOST_ALL_NO_LIB -DCGAL_EIGEN3_ENABLED -DCGAL_USE_GMPXX=1 -I include -isystem /usr/include/eigen3"
//   c++ $F -DDUMP scripts/profile/sliver_replay.cpp -o sliver_dump -lgmpxx -lmpfr -lgmp
//   c++ $F scripts/profile/sliver_replay.cpp -o sliver_replay -lgmpxx -lmpfr -lgmp
//   ./sliver_dump build/data/meshes/femur.off femur.20 20    # the mesh before the sliver step
//   ./sliver_replay femur.20 [more dumps]                     # one row per dump
//
// The replay prints the step's time, the tets, the min dihedral and the tets
// under 5 and 10 degrees after it, its operations, the exact validity and a
// hash of the points and cells (the same hash means the same mesh). The
// environment varies Sliver_options: RD_PASSES=N, RD_MIN=DEG (the angle mark),
// RD_PT=N (perturbation trials), RD_NOSD=1 (no edge-SD criterion),
// RD_NOGRAD=1, RD_NOSMOOTH=1.
#include <RevisedDelaunay/eliminate_slivers_3.h>
#include <RevisedDelaunay/internal/quality/validation.h>
#ifdef DUMP
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>
#endif

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

using namespace RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

#ifdef DUMP
int main(int argc, char** argv)
{
  if(argc != 4)
    return std::fprintf(stderr, "usage: sliver_dump IN.off OUT G\n"), 2;
  Revised_delaunay_options o;
  o.granularity = std::atoi(argv[3]);
  o.eliminate_slivers = false;
  const auto r = revised_delaunay_mesh_3(read_surface(argv[1]), o);
  const auto& m = r.mesh;
  std::ofstream f(argv[2], std::ios::binary);
  auto put = [&](const void* p, std::size_t n) { f.write(static_cast<const char*>(p), std::streamsize(n)); };
  std::uint64_t n = m.points.size();
  put(&n, 8);
  for(const auto& p : m.points)
  {
    const double x[3] = {p.x(), p.y(), p.z()};
    put(x, 24);
  }
  n = m.input_vertex.size();
  put(&n, 8);
  put(m.input_vertex.data(), 4 * n);
  n = m.cells.size();
  put(&n, 8);
  put(m.cells.data(), 16 * n);
  n = m.boundary.size();
  put(&n, 8);
  for(const auto& b : m.boundary)
  {
    put(b.vertices.data(), 12);
    put(&b.input_facet, 4);
  }
  std::printf("%s: %zu points, %zu cells, status %d\n", argv[1], m.points.size(), m.cells.size(), int(r.status));
  return r.status == Mesh_status::success ? 0 : 1;
}
#else
int main(int argc, char** argv)
{
  auto env = [](const char* name) { return std::getenv(name); };
  for(int a = 1; a < argc; ++a)
  {
    Tetrahedral_mesh_3<K> m;
    std::ifstream f(argv[a], std::ios::binary);
    auto get = [&](void* p, std::size_t n) { f.read(static_cast<char*>(p), std::streamsize(n)); };
    std::uint64_t n = 0;
    get(&n, 8);
    for(std::uint64_t i = 0; i < n; ++i)
    {
      double x[3];
      get(x, 24);
      m.points.emplace_back(x[0], x[1], x[2]);
    }
    get(&n, 8);
    m.input_vertex.resize(n);
    get(m.input_vertex.data(), 4 * n);
    get(&n, 8);
    m.cells.resize(n);
    get(m.cells.data(), 16 * n);
    get(&n, 8);
    for(std::uint64_t i = 0; i < n; ++i)
    {
      Boundary_facet b{};
      get(b.vertices.data(), 12);
      get(&b.input_facet, 4);
      m.boundary.push_back(b);
    }
    if(!f)
      return std::fprintf(stderr, "cannot read %s\n", argv[a]), 2;
    m.update_adjacency();
    std::vector<bool> protect(m.points.size(), false);
    for(const auto& b : m.boundary)
      for(Index v : b.vertices)
        protect[v] = true; // as the revised mesher protects them
    Sliver_options so;
    if(env("RD_PASSES"))
      so.max_passes = std::atoi(env("RD_PASSES"));
    if(env("RD_MIN"))
      so.min_dihedral_deg = std::atof(env("RD_MIN"));
    if(env("RD_PT"))
      so.perturbation_trials = std::atoi(env("RD_PT"));
    if(env("RD_NOSD"))
      so.edge_sd_threshold = 1e9;
    if(env("RD_NOGRAD"))
      so.gradient_moves = false;
    if(env("RD_NOSMOOTH"))
      so.smoothing = false;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = eliminate_slivers_3(m, so, &protect);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool valid = check_validity(m).is_valid();
    std::uint64_t h = 1469598103934665603ull; // FNV-1a of the points and cells
    auto mix = [&](const void* p, std::size_t k) {
      const auto* c = static_cast<const unsigned char*>(p);
      for(std::size_t i = 0; i < k; ++i)
        h = (h ^ c[i]) * 1099511628211ull;
    };
    for(const auto& p : m.points)
    {
      const double x[3] = {p.x(), p.y(), p.z()};
      mix(x, 24);
    }
    mix(m.cells.data(), 16 * m.cells.size());
    std::string name = argv[a];
    name = name.substr(name.rfind('/') + 1);
    std::printf("%-16s %6.3fs tets=%7zu min=%6.2f b5=%4zu b10=%5zu mark=%6zu st=%5zu mv=%6zu fl=%6zu col=%4zu "
                "valid=%d hash=%016llx\n",
                name.c_str(), sec, m.cells.size(), r.min_dihedral_after, r.below_5_after, r.below_10_after,
                r.marked_after, r.steiner_points, r.vertex_moves, r.flips_23 + r.flips_32 + r.flips_44, r.collapses,
                int(valid), static_cast<unsigned long long>(h));
    std::fflush(stdout);
  }
}
#endif
