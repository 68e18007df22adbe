// rd_robustness: when is random disarrangement enough, and when are exact
// predicates needed? A sweep of the Delaunay insertion core over jitter
// magnitudes, predicate / visibility / location policies and degenerate
// inputs, each run in its own child process with a time limit.
//
//   rd_robustness [--surface FILE.off | --data-dir DIR] [--output-dir DIR]
//                 [--inputs grid,cospherical,coplanar,surface10,surface20,slivers]
//                 [--jitters 0,1e-14,...] [--predicates exact,inexact]
//                 [--visibility on,off] [--location walk,grid] [--seeds N]
//                 [--jobs N] [--time-limit S] [--quick] [--no-plots] [--quiet]
//                 [--inject-faults]
//
// Writes DIR/robustness.csv (one row per run), DIR/robustness_summary.csv
// (one row per input, policy and jitter), the gnuplot data and script, and
// runs gnuplot for DIR/robustness_failure.png and DIR/robustness_tets.png.
// The markdown summary table goes to stdout, progress to stderr. A run that
// crashes or hangs is recorded and classified; the tool itself goes on.
// POSIX only (fork, pipe, waitpid, alarm, setrlimit).
#include "cli_policies.h"
#include "cli_read_surface.h"

#include <RevisedDelaunay/AABB_inside_oracle_3.h>
#include <RevisedDelaunay/Delaunay_policies.h>
#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/delaunay_3.h>
#include <RevisedDelaunay/internal/delaunay/delaunay_validation.h>
#include <RevisedDelaunay/internal/delaunay/disarrangement.h>
#include <RevisedDelaunay/internal/revised/preset_points.h>
#include <RevisedDelaunay/internal/revised/radial_filter.h>
#include <RevisedDelaunay/optimize_surface_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Real_timer.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace RD = RevisedDelaunay;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Oracle = RD::AABB_inside_oracle_3<RD::Surface_mesh_3, K>;

namespace {

// --- options -------------------------------------------------------------------

struct Options
{
  std::string surface; // organ-like input for surface10 / surface20
  std::string output_dir = "robustness_out";
  std::vector<std::string> inputs{"grid", "cospherical", "coplanar", "surface10", "surface20", "slivers"};
  std::vector<double> jitters{0, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2};
  std::vector<bool> exact{true, false};      // predicates
  std::vector<bool> visibility{true, false}; // cavity check
  std::vector<bool> grid{false, true};       // location
  int seeds = 10;
  int jobs = 2;
  double time_limit = 20; // seconds per run
  bool quick = false;     // small inputs
  bool plots = true;
  bool quiet = false;
  // Test of the process machinery: the child of run 0 crashes, that of run 1 hangs.
  bool inject_faults = false;
};

[[noreturn]] void usage_error(const std::string& msg)
{
  throw RD::Input_error(RD::Input_error_kind::invalid_parameter, msg);
}

std::vector<std::string> split(const std::string& s)
{
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while(std::getline(in, item, ','))
    if(!item.empty())
      out.push_back(item);
  return out;
}

double parse_double(const std::string& option, const std::string& v)
{
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if(end == v.c_str() || *end != '\0' || !std::isfinite(x))
    usage_error(option + " expects numbers, not '" + v + "'");
  return x;
}

template <class T>
std::vector<bool> parse_pair(const std::string& option, const std::string& v, const T& yes, const T& no)
{
  std::vector<bool> out;
  for(const std::string& s : split(v))
  {
    if(s == yes)
      out.push_back(true);
    else if(s == no)
      out.push_back(false);
    else
      usage_error(option + " takes " + yes + " and/or " + no + ", not '" + s + "'");
  }
  if(out.empty())
    usage_error(option + " needs at least one value");
  return out;
}

const std::set<std::string>& known_inputs()
{
  static const std::set<std::string> k{"grid", "cospherical", "coplanar", "surface10", "surface20", "slivers"};
  return k;
}

Options parse(int argc, char** argv)
{
  Options o;
  std::string data_dir = RD_DATA_DIR;
  auto value = [&](int& i) -> std::string {
    if(i + 1 >= argc)
      usage_error(std::string("option ") + argv[i] + " needs a value");
    return argv[++i];
  };
  bool seeds_given = false, jitters_given = false;
  for(int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if(a == "--surface")
      o.surface = value(i);
    else if(a == "--data-dir")
      data_dir = value(i);
    else if(a == "--output-dir")
      o.output_dir = value(i);
    else if(a == "--inputs")
    {
      o.inputs = split(value(i));
      for(const std::string& s : o.inputs)
        if(!known_inputs().count(s))
          usage_error("unknown input '" + s + "' (grid, cospherical, coplanar, surface10, surface20, slivers)");
      if(o.inputs.empty())
        usage_error("--inputs needs at least one input");
    }
    else if(a == "--jitters")
    {
      o.jitters.clear();
      for(const std::string& s : split(value(i)))
      {
        const double j = parse_double("--jitters", s);
        if(j < 0)
          usage_error("--jitters must be >= 0");
        o.jitters.push_back(j);
      }
      if(o.jitters.empty())
        usage_error("--jitters needs at least one value");
      jitters_given = true;
    }
    else if(a == "--predicates")
      o.exact = parse_pair("--predicates", value(i), std::string("exact"), std::string("inexact"));
    else if(a == "--visibility")
      o.visibility = parse_pair("--visibility", value(i), std::string("on"), std::string("off"));
    else if(a == "--location")
      o.grid = parse_pair("--location", value(i), std::string("grid"), std::string("walk"));
    else if(a == "--seeds")
    {
      o.seeds = static_cast<int>(parse_double("--seeds", value(i)));
      if(o.seeds < 1 || o.seeds > 1000)
        usage_error("--seeds must be in [1, 1000]");
      seeds_given = true;
    }
    else if(a == "--jobs")
    {
      o.jobs = static_cast<int>(parse_double("--jobs", value(i)));
      if(o.jobs < 1 || o.jobs > 64)
        usage_error("--jobs must be in [1, 64]");
    }
    else if(a == "--time-limit")
    {
      o.time_limit = parse_double("--time-limit", value(i));
      if(!(o.time_limit >= 1) || o.time_limit > 3600)
        usage_error("--time-limit must be in [1, 3600] seconds");
    }
    else if(a == "--quick")
      o.quick = true;
    else if(a == "--no-plots")
      o.plots = false;
    else if(a == "--quiet")
      o.quiet = true;
    else if(a == "--inject-faults")
      o.inject_faults = true;
    else
      usage_error("unknown option '" + a +
                  "'\nusage: rd_robustness [--surface FILE | --data-dir DIR] [--output-dir DIR] [--inputs LIST] "
                  "[--jitters LIST] [--predicates LIST] [--visibility LIST] [--location LIST] [--seeds N] "
                  "[--jobs N] [--time-limit S] [--quick] [--no-plots] [--quiet] [--inject-faults]");
  }
  if(o.quick)
  {
    // A sweep for tests: small inputs, fewer seeds and jitters unless given.
    if(!seeds_given)
      o.seeds = 2;
    if(!jitters_given)
      o.jitters = {0, 1e-10, 1e-4};
  }
  if(o.surface.empty())
    o.surface = data_dir + "/meshes/ellipsoid.off";
  return o;
}

// --- inputs --------------------------------------------------------------------

/// One point set of the sweep. For surface inputs, `points` are the surface
/// vertices (never moved, inserted first) and `interior` the preset points.
struct Input
{
  std::vector<Point> points;
  std::vector<Point> interior;
  bool is_surface = false;
  const Oracle* oracle = nullptr; // for the tets inside the surface
};

template <class T>
void shuffle(std::vector<T>& v, RD::internal::Portable_random& rng)
{
  for(std::size_t i = v.size(); i > 1; --i)
    std::swap(v[i - 1], v[static_cast<std::size_t>(rng.next() % i)]);
}

std::vector<Point> unique_points(std::vector<Point> pts)
{
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

// n^3 integer points: every cube of 8 is co-spherical, every face co-circular.
std::vector<Point> exact_grid(int n, RD::internal::Portable_random& rng)
{
  std::vector<Point> p;
  for(int k = 0; k < n; ++k)
    for(int j = 0; j < n; ++j)
      for(int i = 0; i < n; ++i)
        p.emplace_back(i, j, k);
  shuffle(p, rng);
  return p;
}

// Integer points with x^2 + y^2 + z^2 = r2 (exactly co-spherical in double),
// a seeded 85% of them, translated by a seeded integer vector.
std::vector<Point> cospherical(int r2, RD::internal::Portable_random& rng)
{
  const int r = static_cast<int>(std::sqrt(static_cast<double>(r2)));
  const double t[3] = {double(rng.next() % 100), double(rng.next() % 100), double(rng.next() % 100)};
  std::vector<Point> p;
  for(int x = -r; x <= r; ++x)
    for(int y = -r; y <= r; ++y)
    {
      const int z2 = r2 - x * x - y * y;
      if(z2 < 0)
        continue;
      const int z = static_cast<int>(std::lround(std::sqrt(static_cast<double>(z2))));
      if(z * z != z2)
        continue;
      for(int s : {1, -1})
      {
        if(z == 0 && s < 0)
          continue;
        if(rng.uniform01() < 0.85)
          p.emplace_back(x + t[0], y + t[1], s * z + t[2]);
      }
    }
  shuffle(p, rng);
  return p;
}

// Seeded integer points on five planes: the faces z = 0, z = L, x = 0, y = L
// of a box and the slanted plane x + y + z = L (exact in double). Many
// co-planar quadruples and, on the axis planes, co-circular ones.
std::vector<Point> coplanar(int per_plane, RD::internal::Portable_random& rng)
{
  const int L = 64;
  std::vector<Point> p;
  auto u = [&]() { return static_cast<double>(rng.next() % (L + 1)); };
  for(int i = 0; i < per_plane; ++i)
  {
    p.emplace_back(u(), u(), 0.0);
    p.emplace_back(u(), u(), double(L));
    p.emplace_back(0.0, u(), u());
    p.emplace_back(u(), double(L), u());
    const double x = u(), y = static_cast<double>(rng.next() % static_cast<std::uint64_t>(L + 1 - x));
    p.emplace_back(x, y, L - x - y);
  }
  p = unique_points(p);
  shuffle(p, rng);
  return p;
}

// Near-degenerate sliver clusters: around each seeded centre, the corners of
// a square in a random plane moved off it by +-1e-12 of its size (four points
// nearly co-planar and co-circular: a sliver), and points on the square's
// circumsphere placed by rounded floating-point arithmetic (co-spherical up
// to rounding, not exactly).
std::vector<Point> sliver_clusters(int clusters, RD::internal::Portable_random& rng)
{
  std::vector<Point> p;
  for(int c = 0; c < clusters; ++c)
  {
    const double cx = rng.uniform01(), cy = rng.uniform01(), cz = rng.uniform01();
    const double r = 0.01 + 0.01 * rng.uniform01();
    // orthonormal frame (e1, e2, n) from a random direction
    double n[3] = {rng.uniform_symmetric(), rng.uniform_symmetric(), rng.uniform_symmetric() + 0.1};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for(double& x : n)
      x /= nn;
    double e1[3] = {n[1], -n[0], 0.0};
    if(std::fabs(n[2]) > 0.9)
      e1[0] = 0, e1[1] = n[2], e1[2] = -n[1];
    const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for(double& x : e1)
      x /= n1;
    const double e2[3] = {n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]};
    const double phase = 6.283185307179586 * rng.uniform01();
    for(int k = 0; k < 4; ++k)
    {
      const double a = phase + 1.5707963267948966 * k;
      const double off = ((k & 1) ? 1e-12 : -1e-12) * r;
      double q[3];
      for(int m = 0; m < 3; ++m)
        q[m] = r * (std::cos(a) * e1[m] + std::sin(a) * e2[m]) + off * n[m];
      p.emplace_back(cx + q[0], cy + q[1], cz + q[2]);
    }
    for(int k = 0; k < 4; ++k)
    {
      double d[3] = {rng.uniform_symmetric(), rng.uniform_symmetric(), rng.uniform_symmetric()};
      const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      p.emplace_back(cx + r * d[0] / dn, cy + r * d[1] / dn, cz + r * d[2] / dn);
    }
  }
  p = unique_points(p);
  shuffle(p, rng);
  return p;
}

/// The surface input as the revised mesher prepares it (§3.2, §3.4, §3.6):
/// optimized surface, its vertices, the cubic preset lattice (the paper's)
/// filtered by the radial test with the mesher's default margins.
struct Surface_input
{
  RD::Surface_mesh_3 surface;
  std::unique_ptr<Oracle> oracle;
  std::vector<Point> surface_points, interior;
};

std::unique_ptr<Surface_input> prepare_surface(const std::string& path, int granularity)
{
  const RD::Surface_mesh_3 input = rd_cli::read_surface(path);
  const RD::Revised_delaunay_options defaults;
  auto s = std::make_unique<Surface_input>();
  RD::Surface_optimization_options so;
  // The paper's §3.2: the surface optimized to the granularity (the mesher
  // itself keeps the surface as given by default).
  so.mode = RD::Surface_mode::automatic;
  const double h = RD::granularity_spacing(input, granularity);
  so.target_edge_length = h;
  s->surface = RD::optimize_surface_3(input, so, nullptr);
  s->surface.collect_garbage();
  for(auto v : s->surface.vertices())
    s->surface_points.push_back(s->surface.point(v));
  s->oracle = std::make_unique<Oracle>(s->surface);
  const std::vector<Point> lattice = RD::internal::preset_points<Point>(
      CGAL::Polygon_mesh_processing::bbox(input), granularity, RD::Lattice::cubic);
  RD::internal::Radial_filter_counts counts;
  s->interior = RD::internal::radial_filter(*s->oracle, s->surface, lattice, defaults.surface_margin * h,
                                            defaults.facet_protection, counts);
  return s;
}

// --- one run ---------------------------------------------------------------------

enum Outcome : int
{
  ok = 0,
  degraded = 1,
  crashed = 2,
  timed_out = 3
};
const char* outcome_name(int o)
{
  static const char* n[] = {"ok", "degraded", "crashed", "timed_out"};
  return (o >= 0 && o < 4) ? n[o] : "?";
}

/// What a child reports through its pipe (plain data: same binary on both ends).
struct Record
{
  int outcome = ok;
  std::uint64_t points = 0, inserted = 0, duplicates = 0, skipped = 0, lost = 0, missing = 0,
                boundary_lost = 0, tets = 0, tets_inside = 0, inverted = 0, flat = 0, non_conforming = 0,
                overshared = 0, hull_errors = 0, non_delaunay = 0, faces_checked = 0, location_failures = 0,
                invalid_cavities = 0, empty_cavities = 0, visibility_repairs = 0, walk_fallbacks = 0,
                filter_failures = 0;
  double overlap = 0, seconds = 0;
  char detail[96] = {0};
};

// Relative excess of sum |volume| over the cube's volume counted as overlap:
// well above the rounding of summing ~1e5 double volumes.
constexpr double overlap_tolerance = 1e-9;

struct Task
{
  std::size_t input; // index in the prepared inputs
  std::string input_name;
  bool exact, visibility, grid;
  double jitter;
  int seed;
};

template <class D>
Record run_core(const Input& in, const Task& t)
{
  Record r;
  std::vector<Point> all = in.points;
  all.insert(all.end(), in.interior.begin(), in.interior.end());
  // The core's cube is built on the surface's box for surface inputs (as the
  // revised mesher does), on the points' box otherwise.
  D dt(D::bbox_of(in.points));
  RD::Disarrangement_options jitter;
  jitter.magnitude = t.jitter;
  jitter.seed = static_cast<std::uint64_t>(t.seed);
  CGAL::Real_timer timer;
  timer.start();
  std::vector<RD::Insert_report> reps;
  RD::Index first_interior = RD::Index(dt.number_of_vertices());
  if(in.is_surface)
  {
    // surface points are never moved; the interior ones are
    reps.push_back(dt.insert(in.points));
    first_interior = RD::Index(dt.number_of_vertices());
    reps.push_back(dt.insert(in.interior, nullptr, jitter));
  }
  else
    reps.push_back(dt.insert(in.points, nullptr, jitter));
  timer.stop();
  r.seconds = timer.time();
  r.points = all.size();
  for(const RD::Insert_report& rep : reps)
  {
    r.inserted += rep.inserted;
    r.duplicates += rep.duplicates;
    r.skipped += rep.outside + rep.failed;
  }
  r.lost = dt.lost_vertices().size();
  const auto& st = dt.statistics();
  r.location_failures = st.location_failures;
  r.invalid_cavities = st.invalid_cavities;
  r.empty_cavities = st.empty_cavities;
  r.visibility_repairs = st.visibility_repairs;
  r.walk_fallbacks = st.walk_fallbacks;
  r.filter_failures = st.predicates.filter_failures;

  // Exact checks (EPICK predicates): orientation, adjacency, hull, volume,
  // empty sphere on a seeded sample of 20000 faces.
  const RD::internal::Delaunay_validation v = RD::internal::validate_delaunay(dt, 20000, 1);
  r.tets = v.cells;
  r.inverted = v.inverted;
  r.flat = v.flat;
  r.non_conforming = v.non_conforming;
  r.hull_errors = v.bad_hull_facets + (v.hull_facets != 12 ? 1 : 0);
  r.non_delaunay = v.non_delaunay;
  r.faces_checked = v.faces_checked;
  r.overlap = v.overlap();

  // Face conformity by counting: a vertex triple on more than two cells means
  // overlapping tets, whatever the neighbour links say.
  std::vector<std::array<RD::Index, 3>> faces;
  faces.reserve(4 * dt.number_of_cells());
  std::vector<char> used(dt.number_of_vertices(), 0);
  for(RD::Index c = 0; c < dt.cell_capacity(); ++c)
  {
    if(!dt.is_cell(c))
      continue;
    for(int i = 0; i < 4; ++i)
    {
      used[dt.vertex(c, i)] = 1;
      std::array<RD::Index, 3> f{dt.vertex(c, (i + 1) & 3), dt.vertex(c, (i + 2) & 3), dt.vertex(c, (i + 3) & 3)};
      std::sort(f.begin(), f.end());
      faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end());
  for(std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i;
    while(j < faces.size() && faces[j] == faces[i])
      ++j;
    if(j - i > 2)
      ++r.overshared;
    i = j;
  }

  // Input points that are no vertex of any cell (skipped or lost); for the
  // surface input, the surface vertices among them are lost boundary points.
  std::vector<char> present(all.size(), 0);
  for(RD::Index u = 0; u < dt.number_of_vertices(); ++u)
    if(!dt.is_corner(u) && used[u])
    {
      // input indices restart at 0 for each insert() call: the interior
      // points were inserted after every surface point
      const RD::Index k = dt.input_index(u);
      const bool interior = in.is_surface && u >= first_interior;
      const std::size_t idx = interior ? in.points.size() + k : k;
      if(idx < present.size())
        present[idx] = 1;
    }
  // duplicates are present through the vertex they equal
  for(std::size_t q = 0; q < reps.size(); ++q)
    for(const auto& d : reps[q].duplicate_of)
      present[(q == 1 ? in.points.size() : 0) + d.first] = 1;
  for(std::size_t i = 0; i < present.size(); ++i)
    if(!present[i])
    {
      ++r.missing;
      if(in.is_surface && i < in.points.size())
        ++r.boundary_lost;
    }

  if(in.oracle != nullptr)
    for(RD::Index c = 0; c < dt.cell_capacity(); ++c)
    {
      if(!dt.is_cell(c))
        continue;
      bool corner = false;
      for(int i = 0; i < 4; ++i)
        corner = corner || dt.is_corner(dt.vertex(c, i));
      if(corner)
        continue;
      const Point g = CGAL::centroid(dt.point(dt.vertex(c, 0)), dt.point(dt.vertex(c, 1)),
                                     dt.point(dt.vertex(c, 2)), dt.point(dt.vertex(c, 3)));
      if((*in.oracle)(g) == CGAL::ON_BOUNDED_SIDE)
        ++r.tets_inside;
    }

  // Degraded: the run ended but its result is not a valid tetrahedralization
  // of every input point (see doc/robustness.md).
  const bool bad = r.missing > 0 || r.inverted > 0 || r.flat > 0 || r.non_conforming > 0 || r.overshared > 0 ||
                   r.hull_errors > 0 || std::fabs(r.overlap) > overlap_tolerance;
  r.outcome = bad ? degraded : ok;
  return r;
}

Record run_task(const Input& in, const Task& t)
{
  RD::cli::Policy_choice choice;
  choice.predicates = t.exact ? "exact" : "inexact";
  choice.location = t.grid ? "grid" : "walk";
  choice.visibility = t.visibility ? "on" : "off";
  return RD::cli::with_core_policies(choice, [&](auto tag) {
    using P = typename decltype(tag)::type;
    return run_core<RD::Delaunay_3<K, typename P::Predicates, typename P::Location, typename P::Cavity>>(in, t);
  });
}

// --- child processes ----------------------------------------------------------------

void set_detail(Record& r, const std::string& s)
{
  std::snprintf(r.detail, sizeof r.detail, "%s", s.c_str());
  for(char* c = r.detail; *c; ++c)
    if(*c == ',' || *c == '\n' || *c == '"')
      *c = ' ';
}

[[noreturn]] void child_main(const Input& in, const Task& t, int fd, double time_limit, int fault)
{
  // A runaway inexact run must not take the machine's memory: cap it, so
  // that it fails (bad_alloc, classified as a crash) instead.
  struct rlimit lim;
  lim.rlim_cur = lim.rlim_max = rlim_t(2) << 30;
  setrlimit(RLIMIT_AS, &lim);
  alarm(static_cast<unsigned>(std::ceil(time_limit))); // SIGALRM ends a hang
  if(fault == 1)
    raise(SIGSEGV);
  if(fault == 2)
    for(volatile unsigned long spin = 0;; spin = spin + 1)
    {
    }
  Record r;
  try
  {
    r = run_task(in, t);
  }
  catch(const std::exception& e)
  {
    r = Record();
    r.outcome = crashed;
    set_detail(r, std::string("exception: ") + e.what());
  }
  const char* p = reinterpret_cast<const char*>(&r);
  std::size_t left = sizeof r;
  while(left > 0)
  {
    const ssize_t w = write(fd, p, left);
    if(w <= 0)
      _exit(3);
    p += w;
    left -= static_cast<std::size_t>(w);
  }
  close(fd);
  _exit(0); // no destructors or atexit handlers of the parent's state
}

struct Running
{
  pid_t pid;
  int fd;
  std::size_t task;
  CGAL::Real_timer clock;
};

Record finish(int status, int fd, double wall)
{
  Record r;
  std::vector<char> buf;
  char tmp[4096];
  for(;;)
  {
    const ssize_t n = read(fd, tmp, sizeof tmp);
    if(n > 0)
      buf.insert(buf.end(), tmp, tmp + n);
    else if(n < 0 && errno == EINTR)
      continue;
    else
      break;
  }
  close(fd);
  if(WIFEXITED(status) && WEXITSTATUS(status) == 0 && buf.size() == sizeof(Record))
  {
    std::memcpy(&r, buf.data(), sizeof r);
    return r;
  }
  r.outcome = crashed;
  r.seconds = wall;
  if(WIFSIGNALED(status))
  {
    const int sig = WTERMSIG(status);
    if(sig == SIGALRM) // the child's own alarm: the time limit
    {
      r.outcome = timed_out;
      set_detail(r, "time limit");
    }
    else
      set_detail(r, std::string("signal ") + strsignal(sig));
  }
  else
    set_detail(r, "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                      " without a record");
  return r;
}

std::vector<Record> run_all(const std::vector<Input>& inputs, const std::vector<Task>& tasks, const Options& o)
{
  std::vector<Record> records(tasks.size());
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  CGAL::Real_timer total;
  total.start();
  std::cout.flush();
  std::cerr.flush();
  while(done < tasks.size())
  {
    while(next < tasks.size() && running.size() < static_cast<std::size_t>(o.jobs))
    {
      int fds[2];
      if(pipe(fds) != 0)
        throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
      const pid_t pid = fork();
      if(pid < 0)
        throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
      if(pid == 0)
      {
        close(fds[0]);
        for(const Running& r : running)
          close(r.fd);
        const int fault = o.inject_faults && next < 2 ? static_cast<int>(next) + 1 : 0;
        child_main(inputs[tasks[next].input], tasks[next], fds[1], o.time_limit, fault);
      }
      close(fds[1]);
      Running r{pid, fds[0], next, CGAL::Real_timer()};
      r.clock.start();
      running.push_back(r);
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if(pid < 0)
    {
      if(errno == EINTR)
        continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    auto it = std::find_if(running.begin(), running.end(), [&](const Running& r) { return r.pid == pid; });
    if(it == running.end())
      continue;
    records[it->task] = finish(status, it->fd, it->clock.time());
    running.erase(it);
    ++done;
    if(!o.quiet && (done % 200 == 0 || done == tasks.size()))
      std::cerr << "[rd_robustness] " << done << "/" << tasks.size() << " runs, " << std::fixed
                << std::setprecision(1) << total.time() << " s" << std::defaultfloat << std::endl;
  }
  return records;
}

// --- outputs -------------------------------------------------------------------------

std::string combo_name(bool exact, bool vis, bool grid)
{
  return std::string(exact ? "exact" : "inexact") + "/" + (grid ? "grid" : "walk") + "/" + (vis ? "vis-on" : "vis-off");
}

std::string fmt(double x)
{
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

void write_csv(const std::string& path, const std::vector<Task>& tasks, const std::vector<Record>& rec)
{
  std::ofstream out(path);
  if(!out)
    throw std::runtime_error("cannot write '" + path + "'");
  out << "input,predicates,visibility,location,jitter,seed,outcome,detail,points,inserted,duplicates,skipped,lost,"
         "missing,boundary_lost,tets,tets_inside,inverted,flat,non_conforming_faces,overshared_faces,hull_errors,"
         "overlap_volume,non_delaunay_faces,faces_checked,location_failures,invalid_cavities,empty_cavities,"
         "visibility_repairs,walk_fallbacks,filter_failures,time_s\n";
  for(std::size_t i = 0; i < tasks.size(); ++i)
  {
    const Task& t = tasks[i];
    const Record& r = rec[i];
    out << t.input_name << ',' << (t.exact ? "exact" : "inexact") << ',' << (t.visibility ? "on" : "off") << ','
        << (t.grid ? "grid" : "walk") << ',' << fmt(t.jitter) << ',' << t.seed << ',' << outcome_name(r.outcome)
        << ',' << r.detail << ',' << r.points << ',' << r.inserted << ',' << r.duplicates << ',' << r.skipped << ','
        << r.lost << ',' << r.missing << ',' << r.boundary_lost << ',' << r.tets << ',' << r.tets_inside << ','
        << r.inverted << ',' << r.flat << ',' << r.non_conforming << ',' << r.overshared << ',' << r.hull_errors
        << ',' << fmt(r.overlap) << ',' << r.non_delaunay << ',' << r.faces_checked << ',' << r.location_failures
        << ',' << r.invalid_cavities << ',' << r.empty_cavities << ',' << r.visibility_repairs << ','
        << r.walk_fallbacks << ',' << r.filter_failures << ',' << fmt(r.seconds) << '\n';
  }
  if(!out)
    throw std::runtime_error("error writing '" + path + "'");
}

/// Runs of one input, policy combination and jitter.
struct Group
{
  std::size_t runs = 0, count[4] = {0, 0, 0, 0}, non_delaunay_runs = 0;
  double tets = 0, tets_inside = 0, missing = 0, boundary_lost = 0, seconds = 0;
  double failure_rate() const { return runs ? double(count[1] + count[2] + count[3]) / double(runs) : 0.0; }
  double mean(double s) const { return runs ? s / double(runs) : 0.0; }
};

using Group_key = std::tuple<std::string, int, double>; // input, combo index, jitter

int combo_index(bool exact, bool vis, bool grid) { return (exact ? 0 : 4) + (grid ? 2 : 0) + (vis ? 0 : 1); }

std::map<Group_key, Group> summarize(const std::vector<Task>& tasks, const std::vector<Record>& rec)
{
  std::map<Group_key, Group> g;
  for(std::size_t i = 0; i < tasks.size(); ++i)
  {
    const Task& t = tasks[i];
    const Record& r = rec[i];
    Group& x = g[Group_key(t.input_name, combo_index(t.exact, t.visibility, t.grid), t.jitter)];
    ++x.runs;
    ++x.count[r.outcome];
    x.non_delaunay_runs += (r.outcome <= degraded && r.non_delaunay > 0);
    x.tets += double(r.tets);
    x.tets_inside += double(r.tets_inside);
    x.missing += double(r.missing);
    x.boundary_lost += double(r.boundary_lost);
    x.seconds += r.seconds;
  }
  return g;
}

const std::array<std::string, 8>& combo_names()
{
  static const std::array<std::string, 8> n{combo_name(true, true, false),  combo_name(true, false, false),
                                            combo_name(true, true, true),   combo_name(true, false, true),
                                            combo_name(false, true, false), combo_name(false, false, false),
                                            combo_name(false, true, true),  combo_name(false, false, true)};
  return n;
}

void write_summary(const std::string& path, const std::map<Group_key, Group>& groups)
{
  std::ofstream out(path);
  if(!out)
    throw std::runtime_error("cannot write '" + path + "'");
  out << "input,policy,jitter,runs,ok,degraded,crashed,timed_out,failure_rate,non_delaunay_runs,mean_tets,"
         "mean_tets_inside,mean_missing,mean_boundary_lost,mean_time_s\n";
  for(const auto& kv : groups)
  {
    const Group& x = kv.second;
    out << std::get<0>(kv.first) << ',' << combo_names()[std::get<1>(kv.first)] << ',' << fmt(std::get<2>(kv.first))
        << ',' << x.runs << ',' << x.count[0] << ',' << x.count[1] << ',' << x.count[2] << ',' << x.count[3] << ','
        << fmt(x.failure_rate()) << ',' << x.non_delaunay_runs << ',' << fmt(x.mean(x.tets)) << ','
        << fmt(x.mean(x.tets_inside)) << ',' << fmt(x.mean(x.missing)) << ',' << fmt(x.mean(x.boundary_lost))
        << ',' << fmt(x.mean(x.seconds)) << '\n';
  }
}

// Jitter 0 cannot sit on a log axis: it is drawn at 1e-16, labelled "0".
constexpr double zero_position = 1e-16;

// gnuplot data: one block per input (separated by two blank lines, for
// `index`), rows by jitter, one column per policy combination (NaN if absent).
void write_dat(const std::string& path, const std::vector<std::string>& inputs, const std::vector<double>& jitters,
               const std::map<Group_key, Group>& groups, bool tets)
{
  std::ofstream out(path);
  out << "# jitter";
  for(const std::string& n : combo_names())
    out << ' ' << n;
  out << '\n';
  for(const std::string& in : inputs)
  {
    out << "# " << in << '\n';
    for(double j : jitters)
    {
      out << fmt(j > 0 ? j : zero_position);
      for(int c = 0; c < 8; ++c)
      {
        const auto it = groups.find(Group_key(in, c, j));
        if(it == groups.end())
          out << " NaN";
        else if(!tets)
          out << ' ' << fmt(100.0 * it->second.failure_rate());
        else
        {
          const Group& x = it->second;
          out << ' ' << fmt(x.mean(x.tets_inside > 0 ? x.tets_inside : x.tets));
        }
      }
      out << '\n';
    }
    out << "\n\n";
  }
}

std::string input_title(const std::string& in)
{
  if(in == "grid")
    return "exact regular grid";
  if(in == "cospherical")
    return "co-spherical points";
  if(in == "coplanar")
    return "co-planar points";
  if(in == "surface10")
    return "surface, g = 10";
  if(in == "surface20")
    return "surface, g = 20";
  return "near-degenerate sliver clusters";
}

void write_gnuplot(const std::string& dir, const std::vector<std::string>& inputs, const std::vector<double>& jitters,
                   const std::string& surface_name)
{
  std::ofstream gp(dir + "/robustness_plots.gp");
  const int n = static_cast<int>(inputs.size());
  const int cols = n >= 3 ? 3 : n, rows = (n + cols - 1) / cols;
  gp << "# Written by rd_robustness; run in this directory: gnuplot robustness_plots.gp\n"
     << "set terminal pngcairo size " << 520 * cols << "," << 400 * rows + 100 << " font 'sans,9'\n"
     << "set logscale x\nset grid\nunset key\n"
     << "set xtics (";
  bool first = true;
  for(double j : jitters)
  {
    gp << (first ? "" : ", ") << "\"" << (j > 0 ? fmt(j) : "0") << "\" " << fmt(j > 0 ? j : zero_position);
    first = false;
  }
  gp << ")\nset xtics rotate by -45\nset xlabel 'jitter (fraction of the bbox diagonal)'\n";
  // exact: dashed, cool colours; inexact: solid, warm colours
  const char* colours[8] = {"#1b9e77", "#66c2a5", "#386cb0", "#80b1d3", "#d95f02", "#e41a1c", "#e6ab02", "#984ea3"};
  std::string styles[8];
  for(int c = 0; c < 8; ++c)
    styles[c] = std::string("lc rgb '") + colours[c] + "' pt " + std::to_string(4 + c);
  // One legend for all panels, at the bottom of the canvas: a key per panel
  // would not fit beside it, a horizontal key is sized to one panel.
  for(int c = 0; c < 8; ++c)
  {
    const double x = 0.08 + 0.22 * (c % 4), y = c < 4 ? 0.07 : 0.03;
    gp << "set arrow " << c + 1 << " from screen " << x << "," << y << " to screen " << x + 0.03 << "," << y
       << " nohead lw 1.5 lc rgb '" << colours[c] << "' dt " << (c < 4 ? 2 : 1) << "\n"
       << "set label " << c + 1 << " '" << combo_names()[c] << "' at screen " << x + 0.035 << "," << y
       << " left font 'sans,9' textcolor rgb '" << colours[c] << "'\n";
  }
  // On the failure plot, lines that coincide (walk and grid mostly do) are
  // moved apart vertically by (c - 3.5) * 0.8 percentage points.
  auto plots = [&](const std::string& png, const std::string& dat, const std::string& ylabel,
                   const std::string& title, bool yrange01) {
    gp << "set output '" << png << "'\nset multiplot layout " << rows << "," << cols << " title '" << title
       << "' margins 0.06,0.98," << (rows > 1 ? 0.16 : 0.3) << ",0.92 spacing 0.07," << (rows > 1 ? 0.14 : 0.1)
       << "\nset ylabel '" << ylabel << "'\n";
    if(yrange01)
      gp << "set yrange [-5:105]\n";
    else
      gp << "set autoscale y\n";
    for(int i = 0; i < n; ++i)
    {
      std::string t = input_title(inputs[i]);
      if(inputs[i].rfind("surface", 0) == 0)
        t += " (" + surface_name + ")";
      gp << "set title '" << t << "'\nplot ";
      for(int c = 0; c < 8; ++c)
      {
        gp << (c ? ", \\\n     " : "") << "'" << dat << "' index " << i << " using 1:";
        if(yrange01)
          gp << "($" << c + 2 << " + " << fmt(0.8 * (c - 3.5)) << ")";
        else
          gp << c + 2;
        gp << " with linespoints lw 1.5 " << styles[c] << " dt " << (c < 4 ? 2 : 1) << " title '"
           << combo_names()[c] << "'";
      }
      gp << "\n";
    }
    gp << "unset multiplot\n";
  };
  plots("robustness_failure.png", "robustness_failure.dat", "failure rate (%)",
        "Runs degraded, crashed or timed out, by policy (predicates/location/visibility); "
        "lines offset by up to 2.8 points to stay apart",
        true);
  plots("robustness_tets.png", "robustness_tets.dat", "mean tet count",
        "Tet count (surface: tets inside the surface; others: all tets of the cube)", false);
}

std::string basename_of(const std::string& path)
{
  const auto p = path.find_last_of('/');
  return p == std::string::npos ? path : path.substr(p + 1);
}

void print_markdown(std::ostream& out, const std::vector<std::string>& inputs, const std::vector<double>& jitters,
                    const std::map<Group_key, Group>& groups)
{
  // failure rate in % per policy (rows) and jitter (columns), over all inputs
  out << "| policy |";
  for(double j : jitters)
    out << ' ' << fmt(j) << " |";
  out << "\n| --- |";
  for(std::size_t k = 0; k < jitters.size(); ++k)
    out << " --- |";
  out << '\n';
  for(int c = 0; c < 8; ++c)
  {
    bool any = false;
    std::ostringstream row;
    row << "| " << combo_names()[c] << " |";
    for(double j : jitters)
    {
      std::size_t runs = 0, failed = 0;
      for(const std::string& in : inputs)
      {
        const auto it = groups.find(Group_key(in, c, j));
        if(it == groups.end())
          continue;
        runs += it->second.runs;
        failed += it->second.count[1] + it->second.count[2] + it->second.count[3];
      }
      any = any || runs > 0;
      row << ' ' << (runs ? fmt(100.0 * double(failed) / double(runs)) : std::string("-")) << " |";
    }
    if(any)
      out << row.str() << '\n';
  }
}

// Why the runs that ended were degraded, per policy, over all inputs and jitters.
void print_causes(std::ostream& out, const std::vector<Task>& tasks, const std::vector<Record>& rec)
{
  std::map<int, std::array<std::size_t, 7>> c; // runs, degraded, missing, inverted/flat, faces, volume, not Delaunay
  for(std::size_t i = 0; i < tasks.size(); ++i)
  {
    const Record& r = rec[i];
    auto& x = c[combo_index(tasks[i].exact, tasks[i].visibility, tasks[i].grid)];
    ++x[0];
    if(r.outcome == degraded)
    {
      ++x[1];
      x[2] += r.missing > 0;
      x[3] += (r.inverted + r.flat) > 0;
      x[4] += (r.non_conforming + r.overshared + r.hull_errors) > 0;
      x[5] += std::fabs(r.overlap) > overlap_tolerance;
    }
    x[6] += r.outcome <= degraded && r.non_delaunay > 0;
  }
  out << "| policy | runs | degraded | missing points | inverted or flat tets | non-conforming faces | volume overlap "
         "| not Delaunay (sampled faces) |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for(const auto& kv : c)
  {
    out << "| " << combo_names()[kv.first] << " |";
    for(std::size_t v : kv.second)
      out << ' ' << v << " |";
    out << '\n';
  }
}

} // namespace

int main(int argc, char** argv)
{
  try
  {
    const Options o = parse(argc, argv);
    CGAL::Real_timer timer;
    timer.start();
    std::error_code ec;
    std::filesystem::create_directories(o.output_dir, ec);
    if(ec || !std::filesystem::is_directory(o.output_dir))
      throw std::runtime_error("cannot create '" + o.output_dir + "': " + ec.message());

    // Inputs, made once in the parent: the children get them by fork.
    const int grid_n = o.quick ? 5 : 12, sphere_r2 = o.quick ? 425 : 5525, plane_n = o.quick ? 40 : 300,
              clusters = o.quick ? 20 : 150;
    std::map<int, std::unique_ptr<Surface_input>> surfaces;
    std::vector<Input> inputs;
    std::vector<Task> tasks;
    for(const std::string& name : o.inputs)
    {
      int g = 0;
      if(name == "surface10" || name == "surface20")
      {
        g = name == "surface10" ? 10 : 20;
        if(!o.quiet)
          std::cerr << "[rd_robustness] preparing " << o.surface << " at granularity " << g << std::endl;
        surfaces[g] = prepare_surface(o.surface, g);
      }
      for(int seed = 0; seed < o.seeds; ++seed)
      {
        // seeded per input and seed (FNV-1a of the name: same on every library)
        std::uint64_t h = 1469598103934665603ull;
        for(char ch : name)
          h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
        RD::internal::Portable_random rng(h + 1000003ull * std::uint64_t(seed));
        Input in;
        if(name == "grid")
          in.points = exact_grid(grid_n, rng);
        else if(name == "cospherical")
          in.points = cospherical(sphere_r2, rng);
        else if(name == "coplanar")
          in.points = coplanar(plane_n, rng);
        else if(name == "slivers")
          in.points = sliver_clusters(clusters, rng);
        else
        {
          const Surface_input& s = *surfaces[g];
          in.is_surface = true;
          in.points = s.surface_points;
          in.interior = s.interior;
          shuffle(in.interior, rng); // the seed changes the insertion order
          in.oracle = s.oracle.get();
        }
        inputs.push_back(std::move(in));
        for(bool exact : o.exact)
          for(bool grid : o.grid)
            for(bool vis : o.visibility)
              for(double j : o.jitters)
                tasks.push_back(Task{inputs.size() - 1, name, exact, vis, grid, j, seed});
      }
      if(!o.quiet)
        std::cerr << "[rd_robustness] " << name << ": " << inputs.back().points.size() + inputs.back().interior.size()
                  << " points" << std::endl;
    }
    if(!o.quiet)
      std::cerr << "[rd_robustness] " << tasks.size() << " runs on " << o.jobs << " processes, time limit "
                << o.time_limit << " s each" << std::endl;

    const std::vector<Record> records = run_all(inputs, tasks, o);
    const auto groups = summarize(tasks, records);
    write_csv(o.output_dir + "/robustness.csv", tasks, records);
    write_summary(o.output_dir + "/robustness_summary.csv", groups);
    write_dat(o.output_dir + "/robustness_failure.dat", o.inputs, o.jitters, groups, false);
    write_dat(o.output_dir + "/robustness_tets.dat", o.inputs, o.jitters, groups, true);
    write_gnuplot(o.output_dir, o.inputs, o.jitters, basename_of(o.surface));
    if(o.plots)
    {
      const std::string cmd = "cd '" + o.output_dir + "' && gnuplot robustness_plots.gp";
      if(std::system(cmd.c_str()) != 0)
        std::cerr << "[rd_robustness] warning: gnuplot failed or is missing; the data and script are in "
                  << o.output_dir << std::endl;
    }

    std::size_t count[4] = {0, 0, 0, 0}, exact_failures = 0;
    for(std::size_t i = 0; i < tasks.size(); ++i)
    {
      ++count[records[i].outcome];
      exact_failures += tasks[i].exact && records[i].outcome != ok;
    }
    std::cout << "Failure rate (%) over all inputs, by policy (predicates/location/visibility) and jitter:\n\n";
    print_markdown(std::cout, o.inputs, o.jitters, groups);
    std::cout << "\nDegraded runs by cause (a run may have several), all inputs and jitters:\n\n";
    print_causes(std::cout, tasks, records);
    std::cout << "\nruns " << tasks.size() << ": ok " << count[0] << ", degraded " << count[1] << ", crashed "
              << count[2] << ", timed out " << count[3] << "; exact-predicate failures " << exact_failures
              << "; wall time " << fmt(timer.time()) << " s\n";
    return EXIT_SUCCESS;
  }
  catch(const std::exception& e)
  {
    std::cerr << "rd_robustness: error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
