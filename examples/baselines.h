// The peer meshers of the comparison study, run the same way by rd_compare
// and by the benchmarks: CGAL's Mesh_3 (in process), TetGen and Gmsh (as
// external programs). Each returns its mesh as a Tetrahedral_mesh_3, so that
// compute_quality_3 measures every mesher alike, and the mesher's wall time.
// Header-only, for the tools; it runs processes and writes temporary files,
// which the library itself never does.
#ifndef REVISED_DELAUNAY_EXAMPLES_BASELINES_H
#define REVISED_DELAUNAY_EXAMPLES_BASELINES_H

#include <RevisedDelaunay/Surface_mesh_3.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>
#include <RevisedDelaunay/optimize_surface_3.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/make_mesh_3.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

namespace RevisedDelaunay {
namespace baselines {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = Tetrahedral_mesh_3<Kernel>;

/// How a peer's run ended.
enum class Run_status
{
  ok,     ///< a mesh was produced (its validity is for compute_quality_3 to judge)
  failed, ///< the mesher threw, crashed, timed out or wrote nothing readable
  absent  ///< the program is not installed (or was disabled)
};

inline const char* to_string(Run_status s)
{
  switch(s)
  {
  case Run_status::ok:
    return "ok";
  case Run_status::failed:
    return "failed";
  case Run_status::absent:
    return "absent";
  }
  return "?";
}

/// What a peer run returns.
struct Baseline_result
{
  Run_status status = Run_status::failed;
  /// Why it failed or is absent; empty when ok.
  std::string message;
  Mesh mesh;
  /// Wall time of the mesher: in process, the domain and make_mesh_3; for an
  /// external program, the process from spawn to exit (its file I/O included).
  double seconds = std::numeric_limits<double>::quiet_NaN();
  /// An external program's peak resident set in bytes (0 in process).
  std::size_t peak_bytes = 0;
  /// The command line, or the Mesh_3 criteria, that made the mesh.
  std::string command;
};

// --------------------------------------------------------------------------
// Tet soups to our container
// --------------------------------------------------------------------------

/*!
 * Builds a mesh from points and tets (0-based indices into `points`). Points
 * used by no tet are dropped (Gmsh writes the nodes of every entity), each
 * negatively oriented tet gets its first two vertices swapped (TetGen's
 * convention is the opposite of CGAL's), and a flat tet is kept as it is so
 * that the validity check reports it. Throws std::runtime_error for an index
 * out of range.
 */
inline Mesh mesh_from_tet_soup(const std::vector<Kernel::Point_3>& points,
                               const std::vector<std::array<std::size_t, 4>>& tets, const std::string& who)
{
  Mesh m;
  std::vector<Index> compact(points.size(), no_index);
  m.cells.reserve(tets.size());
  for(const auto& t : tets)
  {
    Mesh::Cell cell;
    for(int k = 0; k < 4; ++k)
    {
      if(t[k] >= points.size())
        throw std::runtime_error(who + ": a tet refers to vertex " + std::to_string(t[k]) + " of " +
                                 std::to_string(points.size()));
      Index& c = compact[t[k]];
      if(c == no_index)
      {
        c = Index(m.points.size());
        m.points.push_back(points[t[k]]);
      }
      cell[k] = c;
    }
    if(CGAL::orientation(m.points[cell[0]], m.points[cell[1]], m.points[cell[2]], m.points[cell[3]]) ==
       CGAL::NEGATIVE)
      std::swap(cell[0], cell[1]);
    m.cells.push_back(cell);
  }
  m.input_vertex.assign(m.points.size(), no_index);
  m.update_adjacency();
  return m;
}

/*!
 * Moves each mesh vertex that lies within `tolerance` (per coordinate) of an
 * input vertex onto it and tags it with that vertex. TetGen writes 17
 * significant digits, Gmsh 16, which does not always give back the double it
 * was given: without this, a vertex a mesher kept would count as lost. The
 * tolerance is far below any mesh spacing (rd_compare uses 1e-10 of the bbox
 * diagonal), so no vertex the mesher moved is snapped. Returns how many
 * vertices were snapped.
 */
inline std::size_t snap_to_input_vertices(Mesh& m, const Surface_mesh_3& surface, double tolerance)
{
  if(!(tolerance > 0))
    return 0;
  const double cell = 2 * tolerance;
  auto key = [cell](double x, double y, double z) {
    return std::array<std::int64_t, 3>{std::int64_t(std::floor(x / cell)), std::int64_t(std::floor(y / cell)),
                                       std::int64_t(std::floor(z / cell))};
  };
  struct Key_hash
  {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const
    {
      std::uint64_t h = std::uint64_t(k[0]);
      h = h * 0x9E3779B97F4A7C15ull ^ std::uint64_t(k[1]);
      h = h * 0x9E3779B97F4A7C15ull ^ std::uint64_t(k[2]);
      return std::size_t(h ^ (h >> 29));
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<Index>, Key_hash> grid;
  std::vector<Kernel::Point_3> input;
  for(auto v : surface.vertices())
  {
    const auto& p = surface.point(v);
    input.push_back(p);
    grid[key(p.x(), p.y(), p.z())].push_back(Index(v.idx()));
  }
  std::size_t snapped = 0;
  for(Index i = 0; i < m.points.size(); ++i)
  {
    const auto& p = m.points[i];
    const auto k = key(p.x(), p.y(), p.z());
    Index best = no_index;
    double best_d = tolerance;
    for(std::int64_t dx = -1; dx <= 1; ++dx)
      for(std::int64_t dy = -1; dy <= 1; ++dy)
        for(std::int64_t dz = -1; dz <= 1; ++dz)
        {
          auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if(it == grid.end())
            continue;
          for(Index v : it->second)
          {
            const auto& q = input[v];
            const double d = std::max({std::abs(p.x() - q.x()), std::abs(p.y() - q.y()), std::abs(p.z() - q.z())});
            if(d <= best_d)
            {
              best_d = d;
              best = v;
            }
          }
        }
    if(best != no_index)
    {
      snapped += !(m.points[i] == input[best]);
      m.points[i] = input[best];
      m.input_vertex[i] = best;
    }
  }
  if(snapped > 0)
  {
    // A snap moves a vertex by ~1e-16 of the diagonal, but it can still flip
    // a flat tet's sign: orient again.
    for(auto& c : m.cells)
      if(CGAL::orientation(m.points[c[0]], m.points[c[1]], m.points[c[2]], m.points[c[3]]) == CGAL::NEGATIVE)
        std::swap(c[0], c[1]);
    m.update_adjacency();
  }
  return snapped;
}

// --------------------------------------------------------------------------
// CGAL Mesh_3
// --------------------------------------------------------------------------

/*!
 * \brief The size mapping from our granularity g onto Mesh_3's criteria.
 *
 * With h = longest bbox side / g (`granularity_spacing()`, the cube edge of
 * Space-Disassembling and the lattice spacing of the revised mesher) and a
 * scale s (1 unless a tet count is matched, see `run_mesh_3()`):
 * `cell_size = s * cell_size_factor * h`, `facet_size = s * facet_size_factor
 * * h`, `facet_distance = s * facet_distance_factor * h`, `facet_angle` 25
 * degrees, `cell_radius_edge_ratio` 3, then Mesh_3's default optimizers
 * (perturb and exude, without their default time limit). No single factor
 * puts Mesh_3 within 20% of the revised mesher's tet count on femur,
 * elephant and sphere (the matching sizes at g = 20 are 0.42 h, 0.64 h and
 * 0.84 h: doc/benchmarks.md), because the revised mesher keeps the input
 * surface and its count depends on it as much as on h; so the comparisons
 * match the count per input (`Tet_count_target`).
 */
struct Mesh_3_size_mapping
{
  double cell_size_factor = 0.7;
  double facet_size_factor = 0.7;
  double facet_distance_factor = 0.07;
  double facet_angle = 25;
  double cell_radius_edge_ratio = 3;
};

/// Matching Mesh_3's tet count to a target (see `run_mesh_3()`).
struct Tet_count_target
{
  std::size_t tets = 0;      ///< 0: no matching, one run at scale 1
  double tolerance = 0.1;    ///< stop when |count / tets - 1| <= tolerance
  int max_runs = 4;
};

using Mesh_3_domain = CGAL::Polyhedral_mesh_domain_3<Surface_mesh_3, Kernel>;
using Mesh_3_triangulation = CGAL::Mesh_triangulation_3<Mesh_3_domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Mesh_3_complex = CGAL::Mesh_complex_3_in_triangulation_3<Mesh_3_triangulation>;

/// The cells of the complex (not the whole triangulation) as our container.
template <class C3T3>
Mesh mesh_from_c3t3(const C3T3& c3t3)
{
  using Vertex_handle = typename C3T3::Triangulation::Vertex_handle;
  std::map<Vertex_handle, std::size_t> id;
  std::vector<Kernel::Point_3> points;
  std::vector<std::array<std::size_t, 4>> tets;
  const auto& tr = c3t3.triangulation();
  auto point = tr.geom_traits().construct_point_3_object();
  for(auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
  {
    std::array<std::size_t, 4> t;
    for(int i = 0; i < 4; ++i)
    {
      const Vertex_handle v = c->vertex(i);
      auto it = id.find(v);
      if(it == id.end())
      {
        it = id.emplace(v, points.size()).first;
        const auto p = point(tr.point(v));
        points.emplace_back(p.x(), p.y(), p.z());
      }
      t[i] = it->second;
    }
    tets.push_back(t);
  }
  return mesh_from_tet_soup(points, tets, "Mesh_3");
}

namespace detail {

inline Baseline_result run_mesh_3_once(const Surface_mesh_3& surface, double h, const Mesh_3_size_mapping& mapping,
                                       double scale)
{
  Baseline_result r;
  const double cell_size = scale * mapping.cell_size_factor * h, facet_size = scale * mapping.facet_size_factor * h,
               facet_distance = scale * mapping.facet_distance_factor * h;
  std::ostringstream cmd;
  cmd.imbue(std::locale::classic());
  cmd.precision(4);
  cmd << "make_mesh_3(Polyhedral_mesh_domain_3, facet_angle=" << mapping.facet_angle
      << ", facet_size=" << facet_size << ", facet_distance=" << facet_distance
      << ", cell_radius_edge_ratio=" << mapping.cell_radius_edge_ratio << ", cell_size=" << cell_size
      << "), sizes = " << scale * mapping.cell_size_factor << " h";
  r.command = cmd.str();

  const auto start = std::chrono::steady_clock::now();
  Mesh_3_domain domain(surface);
  CGAL::Mesh_criteria_3<Mesh_3_triangulation> criteria(
      CGAL::parameters::facet_angle = mapping.facet_angle, CGAL::parameters::facet_size = facet_size,
      CGAL::parameters::facet_distance = facet_distance,
      CGAL::parameters::cell_radius_edge_ratio = mapping.cell_radius_edge_ratio,
      CGAL::parameters::cell_size = cell_size);
  // make_mesh_3 limits perturb and exude to the refinement's running time by
  // default, which makes the mesh depend on the machine's load: no limit.
  const Mesh_3_complex c3t3 =
      CGAL::make_mesh_3<Mesh_3_complex>(domain, criteria, CGAL::parameters::perturb(CGAL::parameters::time_limit = 0),
                                        CGAL::parameters::exude(CGAL::parameters::time_limit = 0));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.mesh = mesh_from_c3t3(c3t3);
  if(r.mesh.cells.empty())
    throw std::runtime_error("Mesh_3 produced no cell in the complex");
  r.status = Run_status::ok;
  return r;
}

} // namespace detail

namespace detail {

/*!
 * Runs `once(scale)` until the tet count is within `target.tolerance` of
 * `target.tets` (once, at scale 1, without a target): each run multiplies
 * the scale by cbrt(count / target), the count going as the inverse cube of
 * the size; at most `target.max_runs` runs. Returns the run closest to the
 * target, its command saying how it was matched.
 */
template <class Once>
Baseline_result match_tet_count(const Tet_count_target& target, const Once& once)
{
  Baseline_result best;
  double best_error = std::numeric_limits<double>::infinity();
  double scale = 1;
  const int runs = target.tets > 0 ? std::max(1, target.max_runs) : 1;
  int done = 0;
  for(int run = 0; run < runs; ++run)
  {
    Baseline_result r = once(scale);
    ++done;
    if(target.tets == 0)
      return r;
    const double ratio = double(r.mesh.cells.size()) / double(target.tets);
    const double error = std::abs(std::log(ratio));
    if(error < best_error)
    {
      best_error = error;
      best = std::move(r);
    }
    if(std::abs(ratio - 1) <= target.tolerance)
      break;
    scale *= std::cbrt(ratio);
  }
  best.command += ", matched to " + std::to_string(target.tets) + " tets in " + std::to_string(done) + " run" +
                  (done > 1 ? "s" : "");
  return best;
}

} // namespace detail

/*!
 * Runs `CGAL::make_mesh_3` on a `Polyhedral_mesh_domain_3` of `surface` with
 * the criteria of `mapping` at granularity g.
 *
 * With a `target.tets`, the sizes are rescaled until the tet count is within
 * `target.tolerance` of it: from scale 1, each run multiplies the scale by
 * cbrt(count / target) (the count goes as the inverse cube of the size), at
 * most `target.max_runs` runs; the result is the run closest to the target,
 * and its time is that run's alone. Deterministic: make_mesh_3 reseeds
 * CGAL's default random generator with 0, and perturb and exude run without
 * a time limit (by default make_mesh_3 stops them after the refinement's own
 * running time, so the mesh would depend on the machine's load).
 * Exceptions become a failed result.
 */
inline Baseline_result run_mesh_3(const Surface_mesh_3& surface, int granularity,
                                  const Mesh_3_size_mapping& mapping = {}, const Tet_count_target& target = {})
{
  try
  {
    const double h = granularity_spacing(surface, granularity);
    return detail::match_tet_count(target,
                                   [&](double scale) { return detail::run_mesh_3_once(surface, h, mapping, scale); });
  }
  catch(const std::exception& e)
  {
    Baseline_result r;
    r.status = Run_status::failed;
    r.message = e.what();
    return r;
  }
}

// --------------------------------------------------------------------------
// External programs
// --------------------------------------------------------------------------

/// Options of the external runs.
struct External_options
{
  /// Path or name of the program; empty: look for the default name on PATH.
  /// "none" disables it (reported as absent).
  std::string program;
  /// The process is killed after this many seconds (a failed run).
  double time_limit = 600;
  /// Keep the temporary directory (its path is in the failure message).
  bool keep_files = false;
  /// Gmsh only: its threads (`-nt`) and its 3D algorithm (`-algo`, e.g.
  /// "hxt"; empty: Gmsh's default, Delaunay).
  int threads = 1;
  std::string gmsh_algorithm_3d;
};

/*!
 * The executable to run: `requested` if it names an executable file (or a
 * name found on PATH), else the environment variable `env` (RD_TETGEN,
 * RD_GMSH) the same way, else `default_name` on PATH. Empty when absent;
 * "none" in either place disables the program.
 */
inline std::string find_program(const std::string& requested, const char* env, const std::string& default_name)
{
  std::string name = requested;
  if(name.empty())
    if(const char* e = std::getenv(env))
      name = e;
  if(name == "none")
    return {};
  if(name.empty())
    name = default_name;
  auto executable = [](const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if(name.find('/') != std::string::npos)
    return executable(name) ? name : std::string();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while(std::getline(dirs, dir, ':'))
    if(!dir.empty() && executable(dir + "/" + name))
      return dir + "/" + name;
  return {};
}

/// A temporary directory, removed with its content on destruction.
class Temporary_directory
{
public:
  explicit Temporary_directory(const std::string& stem)
  {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/" + stem + ".XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if(::mkdtemp(buf.data()) == nullptr)
      throw std::runtime_error("cannot create a temporary directory like " + pattern);
    m_path = buf.data();
  }
  Temporary_directory(const Temporary_directory&) = delete;
  Temporary_directory& operator=(const Temporary_directory&) = delete;
  ~Temporary_directory()
  {
    if(m_keep)
      return;
    std::error_code ec;
    std::filesystem::remove_all(m_path, ec);
  }
  const std::string& path() const { return m_path; }
  void keep() { m_keep = true; }

private:
  std::string m_path;
  bool m_keep = false;
};

namespace detail {

// The peak resident set of process `status_file` (/proc/PID/status) into
// `peak`, once it runs `program`: before its exec the child is a copy of
// this process, and its counters are this process's. Linux only; no-op
// elsewhere or once it has exited.
inline void sample_peak_memory(const std::string& status_file, const std::string& program, std::size_t& peak)
{
  std::ifstream in(status_file);
  std::string line, name = program.substr(program.find_last_of('/') + 1).substr(0, 15); // TASK_COMM_LEN - 1
  bool running = false;
  while(std::getline(in, line))
  {
    if(line.compare(0, 5, "Name:") == 0)
    {
      std::size_t b = line.find_first_not_of(" \t", 5);
      running = b != std::string::npos && line.compare(b, std::string::npos, name) == 0;
      if(!running)
        return;
    }
    else if(running && line.compare(0, 6, "VmHWM:") == 0)
    {
      const std::size_t kb = std::strtoull(line.c_str() + 6, nullptr, 10);
      peak = std::max(peak, kb * 1024);
      return;
    }
  }
}

} // namespace detail

/// How a child process ended.
struct Process_result
{
  int exit_code = -1; ///< valid when it exited
  int signal = 0;     ///< the signal that ended it, or 0
  bool timed_out = false;
  double seconds = 0; ///< wall time from spawn to exit
  std::size_t peak_bytes = 0; ///< the program's peak resident set (VmHWM), sampled every millisecond
  std::string error;  ///< the spawn failed

  bool succeeded() const { return error.empty() && !timed_out && signal == 0 && exit_code == 0; }
};

/*!
 * Runs `args` (args[0] is the program) in directory `dir`, stdout and stderr
 * to `log` (stdin from /dev/null), and waits for it, killing it after
 * `time_limit` seconds. The wall time is measured from just before the fork
 * to the reaping of the child, polled every millisecond; so is the child's
 * peak memory (`VmHWM` of /proc/PID/status), once it runs the program.
 */
inline Process_result run_process(const std::vector<std::string>& args, const std::string& dir,
                                  const std::string& log, double time_limit)
{
  Process_result r;
  // Everything the child needs is prepared before the fork: after it, only
  // async-signal-safe calls.
  std::vector<std::vector<char>> storage;
  std::vector<char*> argv;
  for(const std::string& a : args)
  {
    storage.emplace_back(a.begin(), a.end());
    storage.back().push_back('\0');
  }
  for(auto& s : storage)
    argv.push_back(s.data());
  argv.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if(pid < 0)
  {
    r.error = "fork failed";
    return r;
  }
  if(pid == 0)
  {
    if(::chdir(dir.c_str()) != 0)
      ::_exit(126);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if(fd < 0 || in < 0)
      ::_exit(126);
    ::dup2(in, 0);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  const std::string status_file = "/proc/" + std::to_string(pid) + "/status";
  for(;;)
  {
    detail::sample_peak_memory(status_file, args[0], r.peak_bytes);
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if(w == pid)
      break;
    if(w < 0)
    {
      r.error = "waitpid failed";
      return r;
    }
    if(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > time_limit)
    {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if(r.timed_out)
    return r;
  if(WIFEXITED(status))
  {
    r.exit_code = WEXITSTATUS(status);
    if(r.exit_code == 127 || r.exit_code == 126)
      r.error = "could not run " + args[0] + " (exit " + std::to_string(r.exit_code) + ")";
  }
  else if(WIFSIGNALED(status))
    r.signal = WTERMSIG(status);
  return r;
}

namespace detail {

// Last non-empty lines of a log file, joined on one line: the reason a
// program gave for failing.
inline std::string log_tail(const std::string& path, std::size_t lines = 2)
{
  std::ifstream in(path);
  std::vector<std::string> all;
  std::string line;
  while(std::getline(in, line))
  {
    while(!line.empty() && (line.back() == '\r' || line.back() == ' '))
      line.pop_back();
    if(!line.empty())
      all.push_back(line);
  }
  std::string out;
  for(std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    out += (out.empty() ? "" : " / ") + all[i];
  return out;
}

// Why a program is absent, for the report.
inline std::string absence(const std::string& name, const char* env, const std::string& requested)
{
  std::string asked = requested;
  if(asked.empty())
    if(const char* e = std::getenv(env))
      asked = e;
  if(asked == "none")
    return name + " disabled";
  if(asked.empty())
    return name + " not found on PATH";
  return asked + " not found or not executable";
}

inline std::string describe_failure(const std::string& program, const Process_result& p, const std::string& log)
{
  std::string why;
  if(!p.error.empty())
    why = p.error;
  else if(p.timed_out)
    why = "timed out";
  else if(p.signal != 0)
    why = "killed by signal " + std::to_string(p.signal);
  else
    why = "exit " + std::to_string(p.exit_code);
  const std::string tail = log_tail(log);
  return program + " " + why + (tail.empty() ? "" : ": " + tail);
}

/// The path of `name` (see `find_program`), or empty with `r` marked absent.
inline std::string program_or_absent(Baseline_result& r, const std::string& name, const char* env,
                                     const External_options& options)
{
  const std::string program = find_program(options.program, env, name);
  if(program.empty())
  {
    r.status = Run_status::absent;
    r.message = absence(name, env, options.program);
  }
  return program;
}

/// A peer's run that failed: status, reason and, if asked, its files kept.
inline Baseline_result& failed_run(Baseline_result& r, const std::string& program, const Process_result& p,
                                   const std::string& log, Temporary_directory& dir, bool keep_files)
{
  r.status = Run_status::failed;
  r.message = describe_failure(program, p, log);
  if(keep_files)
  {
    dir.keep();
    r.message += " (files kept in " + dir.path() + ")";
  }
  return r;
}

inline std::ofstream open_output(const std::string& path)
{
  std::ofstream os(path);
  if(!os)
    throw std::runtime_error("cannot write " + path);
  os.imbue(std::locale::classic());
  os.precision(17);
  return os;
}

inline std::ifstream open_input(const std::string& path, const std::string& who)
{
  std::ifstream in(path);
  if(!in)
    throw std::runtime_error(who + " wrote no " + std::filesystem::path(path).filename().string());
  in.imbue(std::locale::classic());
  return in;
}

// Skips blank lines and '#' comments of TetGen's files.
inline bool next_data_line(std::istream& in, std::istringstream& line)
{
  std::string s;
  while(std::getline(in, s))
  {
    const auto hash = s.find('#');
    if(hash != std::string::npos)
      s.erase(hash);
    if(s.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    line.clear();
    line.str(s);
    line.imbue(std::locale::classic());
    return true;
  }
  return false;
}

inline double diagonal(const Surface_mesh_3& s)
{
  CGAL::Bbox_3 b;
  for(auto v : s.vertices())
    b += s.point(v).bbox();
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) +
                   CGAL::square(b.zmax() - b.zmin()));
}

} // namespace detail

/// Relative tolerance of `snap_to_input_vertices()` for the external meshers.
constexpr double snap_tolerance = 1e-10;

/*!
 * Runs TetGen with `switches` (e.g. "pY", "pq1.414") on `surface`, written as
 * an OFF file (17 significant digits) in a temporary directory, and reads
 * back `input.1.node` and `input.1.ele`. Absent if the program is not found.
 */
inline Baseline_result run_tetgen(const Surface_mesh_3& surface, const std::string& switches,
                                  const External_options& options = {})
{
  Baseline_result r;
  const std::string program = detail::program_or_absent(r, "tetgen", "RD_TETGEN", options);
  if(program.empty())
    return r;
  try
  {
    Temporary_directory dir("rd_tetgen");
    const std::string off = dir.path() + "/input.off";
    {
      std::ofstream os = detail::open_output(off);
      os << "OFF\n" << surface.number_of_vertices() << ' ' << surface.number_of_faces() << " 0\n";
      std::vector<std::size_t> index(surface.num_vertices(), 0);
      std::size_t n = 0;
      for(auto v : surface.vertices())
      {
        index[v.idx()] = n++;
        const auto& p = surface.point(v);
        os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
      for(auto f : surface.faces())
      {
        os << 3;
        for(auto v : CGAL::vertices_around_face(surface.halfedge(f), surface))
          os << ' ' << index[v.idx()];
        os << '\n';
      }
      if(!os)
        throw std::runtime_error("cannot write " + off);
    }
    const std::vector<std::string> args{program, "-" + switches, "input.off"};
    r.command = "tetgen -" + switches + " input.off";
    const std::string log = dir.path() + "/tetgen.log";
    const Process_result p = run_process(args, dir.path(), log, options.time_limit);
    r.seconds = p.seconds;
    r.peak_bytes = p.peak_bytes;
    if(!p.succeeded())
      return detail::failed_run(r, "tetgen", p, log, dir, options.keep_files);

    // .node: "n 3 attributes markers", then "index x y z [attributes] [marker]".
    std::vector<Kernel::Point_3> points;
    long first_index = 0;
    {
      std::ifstream in = detail::open_input(dir.path() + "/input.1.node", "tetgen");
      std::istringstream line;
      std::size_t n = 0;
      int dim = 0;
      if(!detail::next_data_line(in, line) || !(line >> n >> dim) || dim != 3)
        throw std::runtime_error("tetgen: bad header in input.1.node");
      points.reserve(n);
      for(std::size_t i = 0; i < n; ++i)
      {
        long id;
        double x, y, z;
        if(!detail::next_data_line(in, line) || !(line >> id >> x >> y >> z))
          throw std::runtime_error("tetgen: input.1.node ends at node " + std::to_string(i));
        if(i == 0)
          first_index = id;
        points.emplace_back(x, y, z);
      }
    }
    // .ele: "n nodes_per_tet attributes", then "index v0 v1 v2 v3 [...]".
    std::vector<std::array<std::size_t, 4>> tets;
    {
      std::ifstream in = detail::open_input(dir.path() + "/input.1.ele", "tetgen");
      std::istringstream line;
      std::size_t n = 0;
      int per = 0;
      if(!detail::next_data_line(in, line) || !(line >> n >> per) || per < 4)
        throw std::runtime_error("tetgen: bad header in input.1.ele");
      tets.reserve(n);
      for(std::size_t i = 0; i < n; ++i)
      {
        long id, v[4];
        if(!detail::next_data_line(in, line) || !(line >> id >> v[0] >> v[1] >> v[2] >> v[3]))
          throw std::runtime_error("tetgen: input.1.ele ends at tet " + std::to_string(i));
        std::array<std::size_t, 4> t;
        for(int k = 0; k < 4; ++k)
        {
          if(v[k] < first_index)
            throw std::runtime_error("tetgen: tet " + std::to_string(i) + " has a bad vertex index");
          t[k] = std::size_t(v[k] - first_index);
        }
        tets.push_back(t);
      }
    }
    r.mesh = mesh_from_tet_soup(points, tets, "tetgen");
    snap_to_input_vertices(r.mesh, surface, snap_tolerance * detail::diagonal(surface));
    if(r.mesh.cells.empty())
      throw std::runtime_error("tetgen wrote no tet");
    r.status = Run_status::ok;
  }
  catch(const std::exception& e)
  {
    r.status = Run_status::failed;
    r.message = e.what();
    r.mesh.clear();
  }
  return r;
}

/*!
 * Runs `gmsh -3` on a .geo file that merges `surface` (written as a Gmsh 2.2
 * ASCII .msh with 17 significant digits: a discrete surface whose triangles
 * Gmsh keeps) and meshes the volume it bounds, with the maximum element size
 * h = longest bbox side / g (`-clmax`), `options.threads` threads (`-nt`) and
 * `options.gmsh_algorithm_3d` (`-algo`) if given; reads back the tets of
 * the .msh (format 2.2) it writes. Absent if the program is not found.
 */
inline Baseline_result run_gmsh(const Surface_mesh_3& surface, int granularity,
                                const External_options& options = {})
{
  Baseline_result r;
  const std::string program = detail::program_or_absent(r, "gmsh", "RD_GMSH", options);
  if(program.empty())
    return r;
  try
  {
    const double h = granularity_spacing(surface, granularity);
    Temporary_directory dir("rd_gmsh");
    {
      std::ofstream os = detail::open_output(dir.path() + "/surface.msh");
      os << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << surface.number_of_vertices() << '\n';
      std::vector<std::size_t> index(surface.num_vertices(), 0);
      std::size_t n = 0;
      for(auto v : surface.vertices())
      {
        index[v.idx()] = ++n;
        const auto& p = surface.point(v);
        os << n << ' ' << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
      // element: id, type 2 (triangle), 2 tags (physical, elementary), nodes
      os << "$EndNodes\n$Elements\n" << surface.number_of_faces() << '\n';
      std::size_t e = 0;
      for(auto f : surface.faces())
      {
        os << ++e << " 2 2 1 1";
        for(auto v : CGAL::vertices_around_face(surface.halfedge(f), surface))
          os << ' ' << index[v.idx()];
        os << '\n';
      }
      os << "$EndElements\n";
      if(!os)
        throw std::runtime_error("cannot write surface.msh");
    }
    {
      std::ofstream os = detail::open_output(dir.path() + "/model.geo");
      os << "Merge \"surface.msh\";\nSurface Loop(1) = {1};\nVolume(1) = {1};\nPhysical Volume(1) = {1};\n";
    }
    std::ostringstream clmax;
    clmax.imbue(std::locale::classic());
    clmax.precision(12);
    clmax << h;
    std::vector<std::string> args{program,  "-3",     "model.geo", "-o", "volume.msh",
                                  "-format", "msh2",   "-clmax",    clmax.str(),
                                  "-nt",     std::to_string(std::max(1, options.threads))};
    if(!options.gmsh_algorithm_3d.empty())
    {
      args.push_back("-algo");
      args.push_back(options.gmsh_algorithm_3d);
    }
    r.command = "gmsh";
    for(std::size_t i = 1; i < args.size(); ++i)
      r.command += " " + args[i];
    const std::string log = dir.path() + "/gmsh.log";
    const Process_result p = run_process(args, dir.path(), log, options.time_limit);
    r.seconds = p.seconds;
    r.peak_bytes = p.peak_bytes;
    if(!p.succeeded())
      return detail::failed_run(r, "gmsh", p, log, dir, options.keep_files);

    std::ifstream in = detail::open_input(dir.path() + "/volume.msh", "gmsh");
    std::vector<Kernel::Point_3> points;
    std::unordered_map<long, std::size_t> node_index;
    std::vector<std::array<std::size_t, 4>> tets;
    std::string section;
    bool nodes_seen = false;
    while(in >> section)
    {
      if(section == "$Nodes")
      {
        std::size_t n = 0;
        in >> n;
        points.reserve(n);
        for(std::size_t i = 0; i < n; ++i)
        {
          long id;
          double x, y, z;
          if(!(in >> id >> x >> y >> z))
            throw std::runtime_error("gmsh: volume.msh ends at node " + std::to_string(i));
          node_index[id] = points.size();
          points.emplace_back(x, y, z);
        }
        nodes_seen = true;
      }
      else if(section == "$Elements")
      {
        std::size_t n = 0;
        in >> n;
        std::string rest;
        std::getline(in, rest);
        for(std::size_t i = 0; i < n; ++i)
        {
          std::string text;
          if(!std::getline(in, text))
            throw std::runtime_error("gmsh: volume.msh ends at element " + std::to_string(i));
          std::istringstream line(text);
          long id, type, ntags;
          line >> id >> type >> ntags;
          for(long t = 0; t < ntags; ++t)
          {
            long tag;
            line >> tag;
          }
          if(type != 4) // 4-node tetrahedron; everything else is not a cell
            continue;
          std::array<std::size_t, 4> t;
          for(int k = 0; k < 4; ++k)
          {
            long v;
            if(!(line >> v))
              throw std::runtime_error("gmsh: bad tetrahedron " + std::to_string(id));
            auto it = node_index.find(v);
            if(it == node_index.end())
              throw std::runtime_error("gmsh: tetrahedron " + std::to_string(id) + " refers to unknown node " +
                                       std::to_string(v));
            t[k] = it->second;
          }
          tets.push_back(t);
        }
      }
    }
    if(!nodes_seen || tets.empty())
      throw std::runtime_error("gmsh wrote no tetrahedron (" + detail::log_tail(log) + ")");
    r.mesh = mesh_from_tet_soup(points, tets, "gmsh");
    snap_to_input_vertices(r.mesh, surface, snap_tolerance * detail::diagonal(surface));
    r.status = Run_status::ok;
  }
  catch(const std::exception& e)
  {
    r.status = Run_status::failed;
    r.message = e.what();
    r.mesh.clear();
  }
  return r;
}

} // namespace baselines
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_EXAMPLES_BASELINES_H
